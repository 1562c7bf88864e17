// hbf-top: a live monitor of a run in the terminal (docs/running.md,
// "Watching a run: hbf-top"). It only listens.
//
//   hbf-top [--lcm-url URL] [--run-id ID] [--interval S]
#include <cmath>
#include <iostream>
#include <string>

#include <boost/program_options.hpp>

#include "common/bus_params.h"
#include "common/command_line.h"
#include "common/lcm_url.h"
#include "common/number_parse.h"
#include "common/process_main.h"
#include "monitor/top_process.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return hbf::RunMain("hbf-top", [&]() -> int {
    hbf::TopOptions options;
    po::options_description description(
        "hbf-top: a live view of an hbf run in the terminal (only listens; "
        "q or Ctrl-C quits, exit 0).\noptions");
    description.add_options()("help,h", "print this help");
    hbf::AddBusOptions(&description, &options.bus,
                       "LCM URL of the run (run_local.sh prints it)", false);
    description.add_options()(
        "run-id", po::value<int64_t>(&options.run_id)->default_value(0),
        "the run to follow (0 = the first announced, then the next)")(
        "interval", po::value<double>(&options.interval_s)->default_value(0.25),
        "seconds between frames, 0.05 .. 10");
    if (!hbf::ParseCommandLine(argc, argv, description)) return hbf::kExitOk;
    // The URL, the key file and the ttl=1 policy, before anything starts.
    hbf::CheckBusParams(options.bus);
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
