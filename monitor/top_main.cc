// hbf-top: a live monitor of a run in the terminal (docs/running.md,
// "Watching a run: hbf-top"). It only listens.
//
//   hbf-top [--lcm-url URL] [--run-id ID] [--interval S]
#include <cmath>
#include <iostream>
#include <string>

#include <boost/program_options.hpp>

#include "common/lcm_url.h"
#include "common/number_parse.h"
#include "common/process_main.h"
#include "common/run_key_policy.h"
#include "monitor/top_process.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return hbf::RunMain("hbf-top", [&]() -> int {
    hbf::TopOptions options;
    po::options_description description(
        "hbf-top: a live view of an hbf run in the terminal (only listens; "
        "q or Ctrl-C quits, exit 0).\noptions");
    description.add_options()("help,h", "print this help")(
        "lcm-url",
        po::value<std::string>(&options.url)
            ->default_value(hbf::kDefaultLcmUrl),
        "LCM URL of the run (run_local.sh prints it)")(
        "key-file", po::value<std::string>(&options.key_file),
        "run key file (hbf-keygen FILE; required for ttl=1 unless --insecure)")(
        "insecure", po::bool_switch(&options.insecure),
        "run a ttl=1 URL without a key (isolated networks only; warns)")(
        "run-id", po::value<int64_t>(&options.run_id)->default_value(0),
        "the run to follow (0 = the first announced, then the next)")(
        "interval", po::value<double>(&options.interval_s)->default_value(0.25),
        "seconds between frames, 0.05 .. 10");
    po::variables_map vm;
    try {
      po::store(po::parse_command_line(argc, argv, description), vm);
      if (vm.count("help") != 0) {
        std::cout << description;
        return hbf::kExitOk;
      }
      po::notify(vm);
    } catch (const po::error& e) {
      throw hbf::ConfigError(std::string("command line: ") + e.what());
    }
    hbf::ValidateLcmUrl(options.url);
    // The key file and the ttl=1 policy, before anything starts.
    hbf::ResolveRunKey(options.url, options.key_file, options.insecure);
    if (!std::isfinite(options.interval_s) || options.interval_s < 0.05 ||
        options.interval_s > 10) {
      throw hbf::ConfigError("--interval " +
                             std::to_string(options.interval_s) +
                             ": accepted 0.05 .. 10 seconds");
    }
    if (options.run_id < 0) {
      throw hbf::ConfigError("--run-id must be 0 (any) or a run id");
    }
    return hbf::RunTop(options);
  });
}
