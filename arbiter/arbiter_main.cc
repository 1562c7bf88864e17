// hbf-arbiter: the ensemble strategy of a run (docs/running.md).
//   hbf-arbiter [--lcm-url URL] [--run-id ID] [--out DIR]
#include <cstdio>
#include <iostream>
#include <string>

#include <boost/program_options.hpp>

#include "arbiter/arbiter_process.h"
#include "common/bus_params.h"
#include "common/command_line.h"
#include "common/process_main.h"
#include "common/signals.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return hbf::RunMain("hbf-arbiter", [&]() -> int {
    hbf::ArbiterOptions options;
    po::options_description description(
        "hbf-arbiter: joins a run announced by hbf-sim and arbitrates its "
        "ensemble; the strategy and deadlines come from the run's "
        "configuration.\noptions");
    description.add_options()("help,h", "print this help");
    hbf::AddBusOptions(&description, &options.bus, "LCM URL of the run");
    description.add_options()(
        "run-id", po::value<int64_t>(&options.run_id)->default_value(0),
        "run to join (0 = the first announced)")(
        "out", po::value<std::string>(&options.out)->default_value(""),
        "folder for arbiter files (default: the run's run.out)")(
        "join-timeout",
        po::value<double>(&options.join_timeout_s)->default_value(0),
        "seconds to wait for a run (0 = forever)");
    if (!hbf::ParseCommandLine(argc, argv, description)) return hbf::kExitOk;
    // The URL, the key file and the ttl=1 policy, before anything starts.
    hbf::CheckBusParams(options.bus);
    hbf::InstallStopHandlers();
    hbf::ArbiterProcess arbiter(options);
    return arbiter.Run();
  });
}
