#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "learner/ddpg_config.h"

namespace hbf {

/// The DDPG defaults of a learner trained alone. They differ from
/// DdpgConfig's (the ensemble member's) in the exploration noise only: the
/// original's single agent explored with its Ornstein-Uhlenbeck process,
/// theta = 0.15 and sigma = 1 in action units, where the ensemble members
/// added i.i.d. Gaussian noise (docs/learner.md, "Exploration").
DdpgConfig SingleAgentDdpgDefaults();

/// What hbf-train-single runs: one DDPG learner on one environment,
/// in-process, with the ensemble's experiment protocol.
struct SingleTrainerOptions {
  std::string env = "pendulum";  // a name MakeEnvironment accepts
  int64_t steps = 100000;        // learning steps (checked at episode start)
  uint64_t seed = 0;             // run seed: environment, member and replay
  std::string out_dir;           // results folder; empty = write nothing
  bool grl_compat = false;       // the original's quirks (env and targets)
  DdpgConfig ddpg = SingleAgentDdpgDefaults();
  std::string checkpoint_in;  // start from this checkpoint if not empty
  bool learning = true;       // false: act (with noise) but never train
  bool save_replay = false;   // include the replay memory in the checkpoint
  std::ostream* progress = nullptr;  // progress lines; null = silent
  double progress_interval_s = 5.0;  // wall seconds between progress lines
  // Whole-run checkpoint sets in out_dir/resume (docs/resume.md, "A single
  // learner"): one after every this many learning episodes (0 = none).
  int checkpoint_every_episodes = 0;
  // Continue the run in out_dir from its newest set instead of starting it.
  bool resume = false;
  // Asked between two episodes: true stops the run there, after a set
  // when sets are on (a stop signal).
  std::function<bool()> stop_requested;
};

/// One test episode's row of results.csv.
struct TestResult {
  int64_t learning_episodes = 0;
  int64_t learning_steps = 0;
  double test_return = 0;
  double wall_s = 0;
};

/// What a run returns.
struct SingleTrainerResult {
  std::vector<TestResult> tests;
  int64_t learning_steps = 0;
  int64_t learning_episodes = 0;
  int64_t updates = 0;
  bool diverged = false;
  double wall_s = 0;
  bool stopped = false;           // stop_requested ended it early
  int64_t resumed_from_set = -1;  // the set it continued from, -1 = none
  int64_t sets_written = 0;
  /// Mean of the last `n` test returns (all of them if fewer).
  double MeanLastTestReturns(int n) const;
};

/// Runs the protocol: episode e is a test episode when e % 11 == 10 (no
/// noise, no learning), the others learn; a learning episode starts while
/// fewer than `steps` learning steps are done, so the last one completes,
/// and the test episode closing a block always runs (ExperimentSchedule, as
/// hbf-sim).
/// Timeouts bootstrap, failures are absorbing. With out_dir set, writes
/// results.csv (one row per test episode), episodes.csv (one row per
/// episode), config.ini and, at the end, checkpoint.bin; with sets on, a
/// set (the agent with its replay memory, the schedule's counters and the
/// environment's start-state generator) every checkpoint_every_episodes
/// learning episodes and at a stop, removed once the run completed. A run
/// resumed from a set is bit-identical to the same run uninterrupted (its
/// files but for wall_s). Throws std::invalid_argument for bad options
/// (a resume that cannot be done: no set, other options, a completed run)
/// and std::runtime_error for files.
SingleTrainerResult RunSingleTrainer(const SingleTrainerOptions& options);

}  // namespace hbf
