// hbf-train-single: one DDPG learner against one environment, in-process
// (the paper's "single policy" baseline). See docs/learner.md.

#include <exception>
#include <iostream>
#include <string>

#include <boost/program_options.hpp>

#include "common/process_main.h"
#include "common/signals.h"
#include "learner/ddpg_config.h"
#include "learner/single_trainer.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  hbf::SingleTrainerOptions options;
  po::options_description desc("hbf-train-single options");
  desc.add_options()("help", "print this help")(
      "env", po::value<std::string>(&options.env)->default_value("pendulum"),
      "environment: pendulum, cart_pole, cart_double_pole, half_cheetah")(
      "steps", po::value<int64_t>(&options.steps)->default_value(100000),
      "learning steps (checked at episode start)")(
      "seed", po::value<uint64_t>(&options.seed)->default_value(0), "run seed")(
      "out", po::value<std::string>(&options.out_dir),
      "results folder (results.csv, episodes.csv, checkpoint)")(
      "grl-compat", po::bool_switch(&options.grl_compat),
      "reproduce the original code's quirks")(
      "checkpoint-in", po::value<std::string>(&options.checkpoint_in),
      "start from this checkpoint")(
      "no-learning", "act but never train (e.g. a loaded checkpoint)")(
      "save-replay", po::bool_switch(&options.save_replay),
      "include the replay memory in the final checkpoint")(
      "checkpoint-every-episodes",
      po::value<int>(&options.checkpoint_every_episodes)->default_value(10),
      "with --out: a whole-run checkpoint set every this many learning "
      "episodes, to resume from (0 = none; docs/resume.md)")(
      "resume", po::bool_switch(&options.resume),
      "continue the run in --out from its newest set (the same options)");
  // The defaults are the original single agent's (OU noise), not the
  // ensemble member's (SingleAgentDdpgDefaults).
  const hbf::DdpgConfig defaults = hbf::SingleAgentDdpgDefaults();
  for (const hbf::ConfigKey& key : hbf::DdpgConfigTable().Keys()) {
    desc.add_options()(
        key.name.c_str(),
        po::value<std::string>()->default_value(
            hbf::GetDdpgConfigValue(defaults, key.name)),
        ("DDPG: " + key.help + " (" + key.Accepted() + ")").c_str());
  }
  try {
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, desc), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << desc << "\n";
      return 0;
    }
    options.learning = vm.count("no-learning") == 0;
    for (const auto& key : hbf::DdpgConfigKeys()) {
      hbf::SetDdpgConfigValue(&options.ddpg, key, vm[key].as<std::string>());
    }
    hbf::ValidateOrThrow(options.ddpg);
  } catch (const std::exception& e) {
    std::cerr << "hbf-train-single: " << e.what() << "\n"
              << "(run with --help for the options)\n";
    return 2;
  }
  options.progress = &std::cout;
  if (options.out_dir.empty()) options.checkpoint_every_episodes = 0;
  // Ctrl-C / SIGTERM: the episode in progress ends (a few seconds at most
  // for one learner), a set is written, and the run can be resumed (exit
  // 3).
  hbf::InstallStopHandlers();
  options.stop_requested = [] { return hbf::StopRequested(); };
  try {
    const hbf::SingleTrainerResult result = hbf::RunSingleTrainer(options);
    if (result.stopped) {
      std::cout << "stopped by signal " << hbf::StopSignal() << " after "
                << result.learning_steps << " learning steps"
                << (options.checkpoint_every_episodes > 0
                        ? "; continue with the same options and --resume"
                        : "")
                << "\n";
      return hbf::kExitStopped;
    }
    std::cout << "done: " << result.learning_steps << " learning steps, "
              << result.learning_episodes << " learning episodes, "
              << result.updates << " updates, " << result.tests.size()
              << " test episodes, mean of the last 10 "
              << "test returns " << result.MeanLastTestReturns(10)
              << (result.diverged ? " (diverged)" : "") << "\n";
  } catch (const std::invalid_argument& e) {
    std::cerr << "hbf-train-single: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hbf-train-single: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
