// hbf-keygen: writes a random run key (docs/security.md, "Authenticated
// traffic"): 32 bytes from libsodium's randombytes into a new file of mode
// 0600, for --key-file / lcm.key_file.
//
//   hbf-keygen FILE [--force]
#include <sodium.h>

#include <iostream>
#include <string>

#include <boost/program_options.hpp>

#include "common/key_file.h"
#include "common/positional_command_line.h"
#include "common/process_main.h"
#include "common/settings.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return hbf::RunMain("hbf-keygen", [&]() -> int {
    std::string path;
    bool force = false;
    po::options_description description(
        "hbf-keygen FILE: writes a new random run key (32 bytes, mode 0600) "
        "to FILE; give it to every process of the run with --key-file FILE "
        "(hbf-sim: --lcm.key_file FILE).\noptions");
    description.add_options()("help,h", "print this help")(
        "force", po::bool_switch(&force), "replace FILE if it exists");
    const po::variables_map vm =
        hbf::ParsePositionalCommandLine(argc, argv, description, &path);
    if (vm.count("help") != 0) {
      std::cout << "usage: hbf-keygen FILE [--force]\n" << description;
      return hbf::kExitOk;
    }
    if (path.empty()) {
      throw hbf::ConfigError("usage: hbf-keygen FILE [--force] (try --help)");
    }
    if (sodium_init() < 0) throw std::runtime_error("libsodium cannot start");
    hbf::RunKey key{};
    randombytes_buf(key.data(), key.size());
    hbf::WriteKeyFile(path, key, force);
    sodium_memzero(key.data(), key.size());
    std::cout << "hbf-keygen: wrote a run key to " << path
              << " (mode 0600); copy it to every host of the run with that "
                 "mode and pass --key-file "
              << path << "\n";
    return hbf::kExitOk;
  });
}
