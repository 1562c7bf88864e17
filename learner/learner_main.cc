// hbf-learner: one ensemble member of a run (docs/running.md).
//   hbf-learner --member N [--lcm-url URL] [--run-id ID] [--out DIR] [--resume]
#include <iostream>
#include <string>

#include <boost/program_options.hpp>

#include "common/bus_params.h"
#include "common/channels.h"
#include "common/command_line.h"
#include "common/lcm_bus.h"
#include "common/process_main.h"
#include "common/settings.h"
#include "common/signals.h"
#include "learner/learner_process.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return hbf::RunMain("hbf-learner", [&]() -> int {
    hbf::LearnerOptions options;
    po::options_description description(
        "hbf-learner: joins a run announced by hbf-sim as one ensemble "
        "member; its hyperparameters come from the run's configuration "
        "([ddpg] and [member.N]).\noptions");
    description.add_options()("help,h", "print this help")(
        "member", po::value<int>(&options.member)->required(),
        "member id, 0..N-1");
    hbf::AddBusOptions(&description, &options.bus, "LCM URL of the run");
    description.add_options()(
        "run-id", po::value<int64_t>(&options.run_id)->default_value(0),
        "run to join (0 = the first announced)")(
        "out", po::value<std::string>(&options.out)->default_value(""),
        "folder for learner files (default: the run's run.out)")(
        "join-timeout",
        po::value<double>(&options.join_timeout_s)->default_value(0),
        "seconds to wait for a run (0 = forever)")(
        "resume", po::bool_switch(&options.resume),
        "start from this member's last checkpoint in the run's checkpoint "
        "folder, if any (rejoining a running run)")(
        "rejoin-timeout",
        po::value<double>(&options.rejoin_timeout_s)->default_value(-1),
        "seconds to wait for a lost sim to come back before giving up "
        "(negative = the run's learner.rejoin_timeout_s)");
    if (!hbf::ParseCommandLine(argc, argv, description)) return hbf::kExitOk;
    if (options.member < 0 || options.member >= hbf::kMaxMembers) {
      throw hbf::ConfigError("--member " + std::to_string(options.member) +
                             ": accepted 0.." +
                             std::to_string(hbf::kMaxMembers - 1));
    }
    // The URL, the key file and the ttl=1 policy, before anything starts.
    hbf::CheckBusParams(options.bus);
    hbf::InstallStopHandlers();
    hbf::LearnerProcess learner(options);
    return learner.Run();
  });
}
