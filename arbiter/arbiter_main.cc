// hbf-arbiter: the ensemble strategy of a run (docs/running.md).
//   hbf-arbiter [--lcm-url URL] [--run-id ID] [--out DIR]
#include <cstdio>
#include <iostream>
#include <string>

#include <boost/program_options.hpp>

#include "arbiter/arbiter_process.h"
#include "common/lcm_bus.h"
#include "common/process_main.h"
#include "common/run_key_policy.h"
#include "common/settings.h"
#include "common/signals.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return hbf::RunMain("hbf-arbiter", [&]() -> int {
    hbf::ArbiterOptions options;
    po::options_description description(
        "hbf-arbiter: joins a run announced by hbf-sim and arbitrates its "
        "ensemble; the strategy and deadlines come from the run's "
        "configuration.\noptions");
    description.add_options()("help,h", "print this help")(
        "lcm-url",
        po::value<std::string>(&options.lcm_url)
            ->default_value(hbf::kDefaultLcmUrl),
        "LCM URL of the run")(
        "key-file", po::value<std::string>(&options.key_file),
        "run key file (hbf-keygen FILE; required for ttl=1 unless --insecure)")(
        "insecure", po::bool_switch(&options.insecure),
        "run a ttl=1 URL without a key (isolated networks only; warns)")(
        "recv-buf-size",
        po::value<int>(&options.recv_buf_size)->default_value(0),
        "udpm receive buffer, bytes (0 = default)")(
        "run-id", po::value<int64_t>(&options.run_id)->default_value(0),
        "run to join (0 = the first announced)")(
        "out", po::value<std::string>(&options.out)->default_value(""),
        "folder for arbiter files (default: the run's run.out)")(
        "join-timeout",
        po::value<double>(&options.join_timeout_s)->default_value(0),
        "seconds to wait for a run (0 = forever)");
    po::variables_map vm;
    try {
      po::store(po::parse_command_line(argc, argv, description), vm);
      po::notify(vm);
    } catch (const po::error& e) {
      throw hbf::ConfigError(std::string("command line: ") + e.what());
    }
    if (vm.count("help") != 0) {
      std::cout << description;
      return hbf::kExitOk;
    }
    hbf::ValidateLcmUrl(options.lcm_url);
    // The key file and the ttl=1 policy, before anything starts.
    hbf::ResolveRunKey(options.lcm_url, options.key_file, options.insecure);
    hbf::InstallStopHandlers();
    hbf::ArbiterProcess arbiter(options);
    return arbiter.Run();
  });
}
