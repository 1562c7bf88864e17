// hbf-checkpoint: asks the learners of a running run to write a checkpoint
// now (HBF_CHECKPOINT). Each learner writes
// <checkpoint dir>/member_NN.<tag>.ckpt.
//
//   hbf-checkpoint --lcm-url URL --run-id ID [--member M] [--tag TAG]
#include <chrono>
#include <iostream>
#include <string>
#include <thread>

#include <boost/program_options.hpp>

#include "common/bus_params.h"
#include "common/channels.h"
#include "common/clock.h"
#include "common/command_line.h"
#include "common/lcm_bus.h"
#include "common/process_main.h"
#include "common/settings.h"
#include "hbf/checkpoint_request_t.hpp"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return hbf::RunMain("hbf-checkpoint", [&]() -> int {
    std::string tag;
    hbf::BusParams bus_params;
    int64_t run_id = 0;
    int member = -1;
    po::options_description description(
        "hbf-checkpoint: asks learners of a run to checkpoint now.\noptions");
    description.add_options()("help,h", "print this help");
    hbf::AddBusOptions(&description, &bus_params, "LCM URL of the run", false);
    description.add_options()("run-id", po::value<int64_t>(&run_id)->required(),
                              "run addressed")(
        "member", po::value<int>(&member)->default_value(-1),
        "member addressed (-1 = all)")(
        "tag", po::value<std::string>(&tag)->default_value("request"),
        "file-name tag: letters, digits, '-' and '_'");
    if (!hbf::ParseCommandLine(argc, argv, description)) return hbf::kExitOk;
    hbf::CheckBusParams(bus_params);  // before the bus starts
    if (member < -1 || member >= hbf::kMaxMembers) {
      throw hbf::ConfigError("--member " + std::to_string(member) +
                             ": accepted -1 (all) or 0.." +
                             std::to_string(hbf::kMaxMembers - 1));
    }
    if (tag.empty() || tag.size() > 64 ||
        tag.find_first_not_of("abcdefghijklmnopqrstuvwxyz"
                              "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_") !=
            std::string::npos) {
      throw hbf::ConfigError("--tag '" + tag +
                             "': letters, digits, '-' and '_' only");
    }
    const std::unique_ptr<hbf::LcmBus> bus =
        hbf::OpenBus(bus_params, "[hbf-checkpoint]");
    hbf::checkpoint_request_t request{};
    request.utime = hbf::WallMicros();  // the learners' duplicate filter
    request.run_id = run_id;
    request.member = member;
    request.tag = tag;
    // Sent three times: LCM may lose one; the learners act once per utime.
    for (int i = 0; i < 3; ++i) {
      bus->Publish(hbf::kCheckpointChannel, request);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return hbf::kExitOk;
  });
}
