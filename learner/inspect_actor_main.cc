// hbf-inspect-actor: is a learner's actor still able to learn? Measures
// every actor of a run folder at the states of a few probe episodes: how
// much of its tanh output sits exactly on a bound, where no gradient
// reaches it (docs/learner.md, "The frozen actor").
//
//   hbf-inspect-actor RUN_FOLDER [--episodes N] [--seed S]
#include <iostream>
#include <string>

#include <boost/program_options.hpp>

#include "common/positional_command_line.h"
#include "common/process_main.h"
#include "common/settings.h"
#include "learner/actor_inspection.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return hbf::RunMain("hbf-inspect-actor", [&]() -> int {
    hbf::ActorInspectionOptions options;
    po::options_description description(
        "hbf-inspect-actor RUN_FOLDER: loads every learner of an ensemble "
        "run folder (config.ini, checkpoints/member_NN.ckpt) or of a "
        "results folder of hbf-train-single (config.ini, checkpoint.bin) "
        "and prints, per actor, its output pre-activation range and the "
        "share of its outputs exactly on a bound (no gradient there); FROZEN "
        "when that is all of them.\noptions");
    description.add_options()("help,h", "print this help")(
        "episodes",
        po::value<int>(&options.episodes)->default_value(options.episodes),
        "probe episodes (>= 1; the first a test episode of the actor)")(
        "seed", po::value<uint64_t>(&options.seed)->default_value(1),
        "seed of the probe episodes' start states");
    const po::variables_map vm = hbf::ParsePositionalCommandLine(
        argc, argv, description, &options.run_dir);
    if (vm.count("help") != 0) {
      std::cout << "usage: hbf-inspect-actor RUN_FOLDER [--episodes N] "
                   "[--seed S]\n"
                << description;
      return hbf::kExitOk;
    }
    if (options.run_dir.empty()) {
      throw hbf::ConfigError(
          "usage: hbf-inspect-actor RUN_FOLDER [--episodes N] [--seed S] "
          "(try --help)");
    }
    std::cout << hbf::FormatInspection(hbf::InspectActors(options));
    return hbf::kExitOk;
  });
}
