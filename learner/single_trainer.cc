#include "learner/single_trainer.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "common/files.h"
#include "common/random.h"
#include "learner/checkpoint.h"
#include "learner/ddpg_agent.h"
#include "run/episode_loop.h"
#include "run/results_files.h"
#include "run/resume_set.h"
#include "run/sim_checkpoint.h"
#include "sim/env_factory.h"
#include "sim/experiment_schedule.h"

namespace hbf {
namespace {

// Streams derived from the run seed.
constexpr uint64_t kEnvStream = 10;
constexpr uint64_t kMemberStream = 11;
constexpr uint64_t kReplayStream = 12;
// The learner's part of a set is named as member 0's.
constexpr int kPart = 0;

// config.ini of the run folder: what the run is, checked on resume.
std::string ConfigIni(const SingleTrainerOptions& options,
                      const DdpgConfig& config) {
  std::string ini = "[run]\nenv = " + options.env +
                    "\nsteps = " + std::to_string(options.steps) +
                    "\nseed = " + std::to_string(options.seed) +
                    "\ngrl_compat = " + (options.grl_compat ? "1" : "0") +
                    "\nlearning = " + (options.learning ? "1" : "0") +
                    "\ncheckpoint_in = " + options.checkpoint_in +
                    "\n\n[ddpg]\n";
  for (const auto& [key, value] : DdpgConfigEntries(config)) {
    ini += key + " = " + value + "\n";
  }
  return ini;
}

// Writes set `set` (the index of the next episode) of the run in `out_dir`
// and removes the older ones: the agent with its replay memory, then the
// counters, then the manifest that commits them (run/resume_set.h).
void WriteSet(const std::string& out_dir, int64_t set, const RunTally& tally,
              const Rng& env_rng, double wall_s, const DdpgAgent& agent) {
  const std::string dir = ResumeDir(out_dir);
  MakeDirectories(dir);
  SaveCheckpoint(agent, dir + "/" + MemberSetFile(kPart, set),
                 /*include_replay=*/true);
  SimCheckpoint state;
  state.set = set;
  state.tally = tally;
  state.env_rng = env_rng.GetState();
  state.wall_s = wall_s;
  WriteFileAtomically(dir + "/" + SimStateFile(set),
                      EncodeSimCheckpoint(state));
  ResumeManifest manifest;
  manifest.set = set;
  manifest.learning_steps = tally.learning_steps;
  manifest.learning_episodes = tally.learning_episodes;
  manifest.members = {kPart};
  manifest.files = {DescribeSetFile(dir, MemberSetFile(kPart, set)),
                    DescribeSetFile(dir, SimStateFile(set))};
  WriteManifest(dir, manifest);
  RemoveSetsBefore(dir, set);
}

bool Exists(const std::string& path) {
  return ::access(path.c_str(), F_OK) == 0;
}

// The test rows of results.csv (after it was cut back to a set).
std::vector<TestResult> ReadTests(const std::string& path) {
  std::vector<TestResult> tests;
  std::istringstream in(ReadFile(path));
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string a, b, c, d;
    if (!std::getline(cells, a, ',') || !std::getline(cells, b, ',') ||
        !std::getline(cells, c, ',') || !std::getline(cells, d)) {
      throw std::runtime_error("'" + path + "': a row without 4 cells");
    }
    tests.push_back({std::stoll(a), std::stoll(b), std::stod(c), std::stod(d)});
  }
  return tests;
}

// One agent choosing the actions of an episode, in the original's order:
// the next action first (also at a timeout, where it is not executed), then
// store and train; at an absorbing state no action.
class AgentDriver : public EpisodeDriver {
 public:
  AgentDriver(DdpgAgent* agent, RunTally* tally)
      : agent_(agent), tally_(tally) {}

  bool OnStep(const EpisodeStep& step, Eigen::VectorXd* action) override {
    const bool explore = !step.test;
    if (!step.has_transition) {
      agent_->EpisodeStart();
      *action = agent_->Act(*step.observation, explore);
      return true;
    }
    if (!step.test) tally_->learning_steps++;
    Eigen::VectorXd next_action;
    if (!step.absorbing) next_action = agent_->Act(*step.observation, explore);
    if (!step.test) {
      agent_->Observe(*step.prev_observation, *step.prev_action, step.reward,
                      *step.observation, step.absorbing);
      agent_->Train();
    }
    if (step.needs_action) *action = std::move(next_action);
    return true;
  }

 private:
  DdpgAgent* agent_;
  RunTally* tally_;
};

}  // namespace

DdpgConfig SingleAgentDdpgDefaults() {
  DdpgConfig config;
  config.noise = NoiseKind::kOu;
  config.noise_theta = 0.15;
  config.noise_sigma = 1.0;
  return config;
}

double SingleTrainerResult::MeanLastTestReturns(int n) const {
  if (tests.empty() || n <= 0) return 0;
  const size_t count = std::min(tests.size(), static_cast<size_t>(n));
  double sum = 0;
  for (size_t i = tests.size() - count; i < tests.size(); ++i) {
    sum += tests[i].test_return;
  }
  return sum / static_cast<double>(count);
}

SingleTrainerResult RunSingleTrainer(const SingleTrainerOptions& options) {
  if (options.steps < 0) {
    throw std::invalid_argument("steps must be >= 0");
  }
  DdpgConfig config = options.ddpg;
  if (options.grl_compat) config.grl_target_init = true;
  EnvOptions env_options;
  env_options.grl_compat = options.grl_compat;
  std::unique_ptr<Environment> env = MakeEnvironment(options.env, env_options);
  const EnvSpec& spec = env->Spec();
  env->Seed(Rng::Derived(options.seed, kEnvStream).NextU64());
  DdpgAgent agent(config, spec.encoded_dim, spec.action_min, spec.action_max,
                  Rng::Derived(options.seed, kMemberStream).NextU64(),
                  Rng::Derived(options.seed, kReplayStream).NextU64());
  if (!options.checkpoint_in.empty() && !options.resume) {
    LoadCheckpoint(options.checkpoint_in, &agent);
  }
  if (options.checkpoint_every_episodes < 0) {
    throw std::invalid_argument("checkpoint_every_episodes must be >= 0");
  }
  if ((options.resume || options.checkpoint_every_episodes > 0) &&
      options.out_dir.empty()) {
    throw std::invalid_argument(
        "checkpoint sets and --resume need a results folder (--out)");
  }

  SingleTrainerResult result;
  RunTally tally;
  int64_t first_episode = 0;
  double wall_before = 0;  // a resumed run's wall time so far
  std::unique_ptr<ResultsFiles> files;
  const std::string ini = ConfigIni(options, config);
  const std::string& out = options.out_dir;
  if (options.resume) {
    const std::string why = "--resume " + out + ": ";
    if (!Exists(out + "/config.ini")) {
      throw std::invalid_argument(why + "not a run folder (no config.ini)");
    }
    if (Exists(out + "/checkpoint.bin")) {
      throw std::invalid_argument(
          why + "the run is complete (it has its final checkpoint.bin)");
    }
    if (ReadFile(out + "/config.ini") != ini) {
      throw std::invalid_argument(
          why +
          "the run was started with other options; its config.ini "
          "is:\n" +
          ReadFile(out + "/config.ini"));
    }
    const NewestSet newest = FindNewestSet(out, kPart);
    if (!newest.found) {
      std::string refused;
      for (const std::string& r : newest.refused) refused += "; " + r;
      throw std::invalid_argument(why + "no complete checkpoint set in " +
                                  ResumeDir(out) + refused);
    }
    const int64_t set = newest.manifest.set;
    const std::string dir = ResumeDir(out);
    const SimCheckpoint state =
        ReadSimCheckpoint(dir + "/" + SimStateFile(set));
    LoadCheckpoint(dir + "/" + MemberSetFile(kPart, set), &agent);
    env->start_state_rng()->SetState(state.env_rng);
    // The rows written after the set are redone: cut them back first.
    CutCsvRows(out + "/episodes.csv", "episode", set);
    KeepCsvRows(out + "/results.csv",
                static_cast<int64_t>(state.tally.test_returns.size()));
    result.tests = ReadTests(out + "/results.csv");
    first_episode = set;
    tally = state.tally;
    wall_before = state.wall_s;
    result.resumed_from_set = set;
    files = std::make_unique<ResultsFiles>(out, /*append=*/true);
    if (options.progress != nullptr) {
      *options.progress << "resuming from checkpoint set " << set
                        << ": episode " << set << ", " << tally.learning_steps
                        << " learning steps" << std::endl;
    }
  } else if (!out.empty()) {
    MakeDirectories(out);
    WriteFileAtomically(out + "/config.ini", ini);
    files = std::make_unique<ResultsFiles>(out);
  }
  agent.set_learning(options.learning);

  const auto start = std::chrono::steady_clock::now();
  auto wall = [&start, wall_before] {
    return wall_before + std::chrono::duration<double>(
                             std::chrono::steady_clock::now() - start)
                             .count();
  };
  AgentDriver driver(&agent, &tally);
  double last_progress = wall_before;
  int64_t last_progress_steps = tally.learning_steps;
  // The same protocol as hbf-sim (sim/experiment_schedule.h): the budget is
  // checked at each learning episode's start, and the test episode closing
  // a block of 10 learning episodes always runs.
  int64_t last_set = first_episode;  // the set last written (or resumed)
  ExperimentSchedule schedule;
  schedule.learning_steps = options.steps;
  for (int64_t e = first_episode;
       schedule.StartsEpisode(e, tally.learning_steps); ++e) {
    if (options.stop_requested && options.stop_requested()) {
      // At the boundary before episode e: a set, unless it was just taken.
      if (options.checkpoint_every_episodes > 0 && e != first_episode &&
          e != last_set) {
        WriteSet(out, e, tally, *env->start_state_rng(), wall(), agent);
        result.sets_written++;
      }
      result.stopped = true;
      break;
    }
    const bool test = schedule.IsTestEpisode(e);
    const EpisodeOutcome outcome =
        RunEpisode(env.get(), test, /*float32_wire=*/false, &driver);
    tally.Add(test, outcome);
    const double now = wall();
    if (files) files->Write(e, test, outcome, tally, now);
    if (options.checkpoint_every_episodes > 0 && !test &&
        tally.learning_episodes % options.checkpoint_every_episodes == 0) {
      WriteSet(out, e + 1, tally, *env->start_state_rng(), now, agent);
      result.sets_written++;
      last_set = e + 1;
    }
    if (test) {
      result.tests.push_back(TestResult{tally.learning_episodes,
                                        tally.learning_steps,
                                        outcome.episode_return, now});
    }
    if (options.progress != nullptr &&
        (now - last_progress >= options.progress_interval_s ||
         tally.learning_steps >= options.steps)) {
      const double rate = (tally.learning_steps - last_progress_steps) /
                          std::max(now - last_progress, 1e-9);
      *options.progress << "steps " << tally.learning_steps << "/"
                        << options.steps << "  episodes " << e + 1
                        << "  last test return "
                        << (result.tests.empty()
                                ? std::string("-")
                                : FormatShort(result.tests.back().test_return))
                        << "  " << FormatShort(rate, 4) << " steps/s"
                        << "  updates " << agent.stats().updates
                        << (agent.diverged() ? "  DIVERGED" : "") << std::endl;
      last_progress = now;
      last_progress_steps = tally.learning_steps;
    }
  }
  result.learning_steps = tally.learning_steps;
  result.learning_episodes = tally.learning_episodes;
  result.updates = agent.stats().updates;
  result.diverged = agent.diverged();
  result.wall_s = wall();
  if (!out.empty() && !result.stopped) {
    SaveCheckpoint(agent, out + "/checkpoint.bin", options.save_replay);
    // Complete: its final checkpoint holds the end, the sets only disk.
    RemoveSetsBefore(ResumeDir(out), INT64_MAX);
    ::rmdir(ResumeDir(out).c_str());
  }
  return result;
}

}  // namespace hbf
