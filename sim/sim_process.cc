#include "sim/sim_process.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "common/channels.h"
#include "common/clock.h"
#include "common/files.h"
#include "common/lcm_bus.h"
#include "common/process_main.h"
#include "common/signals.h"
#include "common/version.h"
#include "hbf/arbiter_status_t.hpp"
#include "hbf/episode_result_t.hpp"
#include "hbf/final_action_t.hpp"
#include "hbf/learner_status_t.hpp"
#include "hbf/ready_t.hpp"
#include "hbf/run_announce_t.hpp"
#include "hbf/run_end_t.hpp"
#include "hbf/step_t.hpp"
#include "sim/env_factory.h"
#include "sim/experiment_schedule.h"
#include "sim/half_cheetah.h"
#include "sim/mujoco_model.h"

namespace hbf {

namespace {

constexpr int64_t kAnnouncePeriodUs = 1'000'000;
constexpr int kPollMs = 20;
// Copies sent of each unanswered message (episode end, episode result).
constexpr int kEndRepeats = 3;

enum AnnouncePhase : int8_t { kWaiting = 0, kRunning = 1, kEnding = 2 };

bool FileExists(const std::string& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0;
}

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = static_cast<long>(seconds + 0.5);
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof(text), "%ldh%02ldm", s / 3600, (s / 60) % 60);
  } else if (s >= 60) {
    std::snprintf(text, sizeof(text), "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(text, sizeof(text), "%lds", s);
  }
  return text;
}

}  // namespace

class SimProcess::Impl {
 public:
  Impl(RunConfig config, std::string effective_ini)
      : config_(std::move(config)), effective_ini_(std::move(effective_ini)) {}

  int Run();

 private:
  // Set-up.
  void PrepareRunFolder();
  void Subscribe();
  void WaitForPeers();

  // The experiment loop.
  bool RunEpisode(int64_t episode, bool test);
  // Publishes a step and, when it needs an action, waits for it. Returns
  // false when the run must stop (signal or a lost arbiter).
  bool PublishStep(const Eigen::VectorXd* prev_obs,
                   const Eigen::VectorXd* prev_action, double reward,
                   bool absorbing, bool timeout, bool needs_action,
                   int64_t episode, int episode_step, bool test,
                   Eigen::VectorXd* action);
  bool WaitForAction(int64_t step, Eigen::VectorXd* action);

  // Housekeeping while waiting.
  void Poll(int timeout_ms);
  void MaybeAnnounce(bool force = false);
  void MaybeProgress(bool force);
  void EndRun(int8_t status, const std::string& reason);
  void WriteStatus(const std::string& status);
  void PrintSummary() const;

  RunConfig config_;
  std::string effective_ini_;
  std::unique_ptr<Environment> env_;
  std::unique_ptr<LcmBus> bus_;
  ExperimentSchedule schedule_;

  // Run state.
  int8_t phase_ = kWaiting;
  int64_t announce_seq_ = 0;
  int64_t last_announce_us_ = 0;
  int64_t start_us_ = 0;
  int64_t step_ = 0;  // next step_t.step
  int64_t learning_steps_ = 0;
  int64_t learning_episodes_ = 0;
  int64_t episodes_ = 0;
  double last_test_return_ = NAN;
  std::vector<double> test_returns_;
  int64_t last_progress_us_ = 0;
  std::string failure_;

  // What the peers said.
  std::set<int> ready_members_;
  bool arbiter_ready_ = false;
  std::vector<int8_t> arbiter_live_;  // the arbiter's view of the members
  int64_t arbiter_seen_us_ = 0;
  int64_t awaited_step_ = -1;
  bool action_arrived_ = false;
  final_action_t action_msg_{};
  int64_t bad_actions_ = 0;
  int64_t stale_actions_ = 0;
  int64_t resent_steps_ = 0;
  step_t last_step_msg_{};  // repeated while its action is awaited
  int64_t safe_actions_ = 0;
  int64_t missing_member_steps_ = 0;
  std::vector<int64_t> active_count_;  // learning steps in the active set
  int64_t decided_learning_steps_ = 0;

  // Output files.
  std::unique_ptr<CsvWriter> results_;
  std::unique_ptr<CsvWriter> episodes_csv_;
  std::unique_ptr<CsvWriter> actions_csv_;
};

SimProcess::SimProcess(RunConfig config, std::string effective_ini)
    : impl_(std::make_unique<Impl>(std::move(config),
                                   std::move(effective_ini))) {}

SimProcess::~SimProcess() = default;

int SimProcess::Run() { return impl_->Run(); }

void SimProcess::Impl::PrepareRunFolder() {
  MakeDirectories(config_.out);
  if (FileExists(config_.out + "/status")) {
    throw std::invalid_argument("run folder '" + config_.out +
                                "' already holds a run (it has a status "
                                "file); choose another run.out");
  }
  WriteStatus("running");
  WriteFileAtomically(config_.out + "/config.ini", effective_ini_);
  std::string versions;
  versions +=
      "hbf " + std::string(kHbfVersion) + " (" + kHbfGitRevision + ")\n";
  versions += "mujoco " + MujocoVersion() + "\n";
  versions += "env " + config_.env + "\n";
  if (config_.env == "half_cheetah") {
    const std::string model =
        ResolveHalfCheetahModelPath(config_.env_options.half_cheetah_model);
    versions += "half_cheetah_model " + model + "\n";
    versions += "half_cheetah_model_fnv1a64 " + FileHashHex(model) + "\n";
  }
  versions += "grl_compat " +
              std::string(config_.env_options.grl_compat ? "true" : "false") +
              "\n";
  WriteFileAtomically(config_.out + "/versions.txt", versions);
  results_ = std::make_unique<CsvWriter>(
      config_.out + "/results.csv",
      std::vector<std::string>{"learning_episodes", "learning_steps",
                               "test_return", "wall_s"});
  episodes_csv_ = std::make_unique<CsvWriter>(
      config_.out + "/episodes.csv",
      std::vector<std::string>{"episode", "test", "steps", "return", "absorbed",
                               "learning_episodes", "learning_steps",
                               "wall_s"});
  if (config_.record_actions) {
    std::vector<std::string> header = {"step", "test", "safe"};
    for (int i = 0; i < env_->Spec().action_dim; ++i) {
      header.push_back("a" + std::to_string(i));
    }
    actions_csv_ =
        std::make_unique<CsvWriter>(config_.out + "/actions.csv", header);
  }
}

void SimProcess::Impl::WriteStatus(const std::string& status) {
  WriteFileAtomically(config_.out + "/status", status + "\n");
}

void SimProcess::Impl::Subscribe() {
  bus_->Subscribe<ready_t>(kReadyChannel,
                           [this](const ready_t& msg, const std::string&) {
                             if (msg.role == 2) {
                               arbiter_ready_ = true;
                               arbiter_seen_us_ = MonotonicMicros();
                             } else if (msg.role == 1 && msg.member >= 0 &&
                                        msg.member < config_.num_members()) {
                               ready_members_.insert(msg.member);
                             }
                           });
  bus_->Subscribe<arbiter_status_t>(
      kArbiterStatusChannel,
      [this](const arbiter_status_t& msg, const std::string&) {
        arbiter_seen_us_ = MonotonicMicros();
        arbiter_live_ = msg.live;
      });
  bus_->Subscribe<final_action_t>(
      kActionChannel, [this](const final_action_t& msg, const std::string&) {
        arbiter_seen_us_ = MonotonicMicros();
        if (msg.step != awaited_step_ || action_arrived_) {
          stale_actions_++;
          return;
        }
        action_msg_ = msg;
        action_arrived_ = true;
      });
}

void SimProcess::Impl::Poll(int timeout_ms) {
  const int64_t until = MonotonicMicros() + int64_t{timeout_ms} * 1000;
  do {
    MaybeAnnounce();
    const int64_t left_ms = (until - MonotonicMicros()) / 1000;
    if (bus_->HandleTimeout(static_cast<int>(
            std::max<int64_t>(0, std::min<int64_t>(left_ms, kPollMs)))) == 0 &&
        left_ms <= 0) {
      break;
    }
    if (action_arrived_) break;
  } while (MonotonicMicros() < until && !StopRequested());
}

void SimProcess::Impl::MaybeAnnounce(bool force) {
  const int64_t now = MonotonicMicros();
  if (!force && now - last_announce_us_ < kAnnouncePeriodUs) return;
  last_announce_us_ = now;
  const EnvSpec& spec = env_->Spec();
  run_announce_t msg{};
  msg.utime = WallMicros();
  msg.run_id = config_.run_id;
  msg.seq = announce_seq_++;
  msg.phase = phase_;
  msg.env = config_.env;
  msg.observation_dim = spec.encoded_dim;
  msg.state_dim = spec.state_dim;
  msg.action_dim = spec.action_dim;
  msg.action_min.assign(spec.action_min.data(),
                        spec.action_min.data() + spec.action_dim);
  msg.action_max.assign(spec.action_max.data(),
                        spec.action_max.data() + spec.action_dim);
  msg.num_members = config_.num_members();
  msg.strategy = config_.strategy.name;
  msg.seed = static_cast<int64_t>(config_.seed);
  msg.replay_seed = static_cast<int64_t>(config_.replay_seed);
  msg.config_text = effective_ini_;
  msg.steps_done = learning_steps_;
  bus_->Publish(kRunChannel, msg);
}

void SimProcess::Impl::WaitForPeers() {
  const int n = config_.num_members();
  std::fprintf(stderr,
               "[sim] run %lld: %s, %d members, strategy %s; waiting for the "
               "members and the arbiter on %s\n",
               static_cast<long long>(config_.run_id), config_.env.c_str(), n,
               config_.strategy.name.c_str(), bus_->url().c_str());
  const int64_t deadline =
      MonotonicMicros() + static_cast<int64_t>(config_.start_timeout_s * 1e6);
  MaybeAnnounce(true);
  while (!StopRequested()) {
    Poll(100);
    // Start when every member is ready and the arbiter hears every one of
    // them (it would not wait for a member it has not heard yet, and the
    // first steps would then differ from run to run).
    bool all = arbiter_ready_ && static_cast<int>(ready_members_.size()) == n &&
               static_cast<int>(arbiter_live_.size()) == n;
    for (size_t m = 0; all && m < arbiter_live_.size(); ++m) {
      all = arbiter_live_[m] != 0;
    }
    if (all) break;
    if (MonotonicMicros() >= deadline) {
      if (!arbiter_ready_) {
        throw std::runtime_error(
            "no arbiter joined within run.start_timeout_s = " +
            FormatShort(config_.start_timeout_s) + " s");
      }
      std::string absent;
      for (int m = 0; m < n; ++m) {
        if (ready_members_.count(m) == 0) {
          absent += (absent.empty() ? "" : " ") + std::to_string(m);
        }
      }
      std::fprintf(stderr,
                   "[sim] start timeout: starting with %zu of %d members "
                   "(absent: %s)\n",
                   ready_members_.size(), n, absent.c_str());
      break;
    }
  }
  if (!StopRequested() && static_cast<int>(ready_members_.size()) == n) {
    std::fprintf(stderr, "[sim] all %d members and the arbiter are ready\n", n);
  }
}

bool SimProcess::Impl::WaitForAction(int64_t step, Eigen::VectorXd* action) {
  const EnvSpec& spec = env_->Spec();
  const int64_t resend_us = static_cast<int64_t>(config_.resend_ms * 1000);
  int64_t last_sent_us = MonotonicMicros();
  while (!action_arrived_) {
    if (StopRequested()) return false;
    Poll(kPollMs);
    if (action_arrived_) break;
    if (MonotonicMicros() - last_sent_us >= resend_us) {
      // The step, a proposal or the action may have been lost: say it again
      // (the arbiter repeats a decided action, learners their proposal).
      last_step_msg_.utime = WallMicros();
      bus_->Publish(kStepChannel, last_step_msg_);
      last_sent_us = MonotonicMicros();
      resent_steps_++;
    }
    const double silent_s = (MonotonicMicros() - arbiter_seen_us_) * 1e-6;
    if (silent_s > config_.peer_timeout_s) {
      failure_ = "arbiter lost: silent for " + FormatShort(silent_s, 3) +
                 " s while step " + std::to_string(step) + " waited";
      return false;
    }
  }
  const final_action_t& msg = action_msg_;
  if (msg.safe_action) safe_actions_++;
  missing_member_steps_ += msg.num_missing;
  bool good = msg.action_dim == spec.action_dim &&
              static_cast<int>(msg.action.size()) == spec.action_dim;
  for (int i = 0; good && i < spec.action_dim; ++i) {
    good = std::isfinite(msg.action[i]);
  }
  if (!good) {
    // The arbiter guarantees finite actions of the right width; if one is
    // not, count it and apply the safe action rather than pass it on.
    bad_actions_++;
    *action = Eigen::VectorXd::Zero(spec.action_dim)
                  .cwiseMax(spec.action_min)
                  .cwiseMin(spec.action_max);
  } else {
    for (int i = 0; i < spec.action_dim; ++i) {
      (*action)[i] = std::clamp(static_cast<double>(msg.action[i]),
                                spec.action_min[i], spec.action_max[i]);
    }
  }
  if (actions_csv_) {
    std::vector<std::string> row = {std::to_string(step), msg.test ? "1" : "0",
                                    msg.safe_action ? "1" : "0"};
    for (int i = 0; i < spec.action_dim; ++i) {
      row.push_back(FormatExact((*action)[i]));
    }
    actions_csv_->WriteRow(row);
  }
  if (!msg.test) {
    decided_learning_steps_++;
    for (int id : msg.active) {
      if (id >= 0 && id < static_cast<int>(active_count_.size())) {
        active_count_[static_cast<size_t>(id)]++;
      }
    }
  }
  return true;
}

bool SimProcess::Impl::PublishStep(const Eigen::VectorXd* prev_obs,
                                   const Eigen::VectorXd* prev_action,
                                   double reward, bool absorbing, bool timeout,
                                   bool needs_action, int64_t episode,
                                   int episode_step, bool test,
                                   Eigen::VectorXd* action) {
  const EnvSpec& spec = env_->Spec();
  const Eigen::VectorXd obs = env_->EncodedObservation();
  const Eigen::VectorXd state = env_->State();
  step_t msg{};
  msg.utime = WallMicros();
  msg.run_id = config_.run_id;
  msg.step = step_;
  msg.episode = static_cast<int32_t>(episode);
  msg.episode_step = episode_step;
  msg.test = test;
  msg.needs_action = needs_action;
  msg.observation_dim = spec.encoded_dim;
  msg.state_dim = spec.state_dim;
  msg.action_dim = spec.action_dim;
  msg.has_transition = prev_obs != nullptr;
  if (prev_obs != nullptr) {
    msg.prev_observation.assign(prev_obs->data(),
                                prev_obs->data() + spec.encoded_dim);
    msg.prev_action.assign(prev_action->data(),
                           prev_action->data() + spec.action_dim);
  } else {
    msg.prev_observation.assign(static_cast<size_t>(spec.encoded_dim), 0.f);
    msg.prev_action.assign(static_cast<size_t>(spec.action_dim), 0.f);
  }
  msg.reward = reward;
  msg.absorbing = absorbing;
  msg.timeout = timeout;
  msg.observation.assign(obs.data(), obs.data() + spec.encoded_dim);
  msg.state.assign(state.data(), state.data() + spec.state_dim);
  awaited_step_ = needs_action ? step_ : -1;
  action_arrived_ = false;
  bus_->Publish(kStepChannel, msg);
  if (!needs_action) {
    // An episode end is not answered, so it cannot be repeated on demand:
    // send it again so that one lost datagram does not cost the learners
    // the episode's last transition (receivers drop the duplicates).
    for (int i = 1; i < kEndRepeats; ++i) bus_->Publish(kStepChannel, msg);
  }
  last_step_msg_ = std::move(msg);
  const int64_t this_step = step_++;
  if (!needs_action) return true;
  return WaitForAction(this_step, action);
}

bool SimProcess::Impl::RunEpisode(int64_t episode, bool test) {
  const EnvSpec& spec = env_->Spec();
  env_->Reset(test);
  Eigen::VectorXd action(spec.action_dim);
  double episode_return = 0;
  bool absorbed = false;
  int steps = 0;
  // The step messages carry encoded observations as float32; the learners
  // store exactly what they were sent.
  Eigen::VectorXd obs = env_->EncodedObservation().cast<float>().cast<double>();
  if (!PublishStep(nullptr, nullptr, 0, false, false, true, episode, 0, test,
                   &action)) {
    return false;
  }
  while (true) {
    const Eigen::VectorXd applied =
        action.cast<float>().cast<double>();  // what the learners store
    const StepResult result = env_->Step(applied);
    steps++;
    episode_return += result.reward;
    if (!test) learning_steps_++;
    const bool end = result.absorbing || result.timeout;
    const Eigen::VectorXd next_obs =
        env_->EncodedObservation().cast<float>().cast<double>();
    if (!PublishStep(&obs, &applied, result.reward, result.absorbing,
                     result.timeout, !end, episode, steps, test, &action)) {
      return false;
    }
    obs = next_obs;
    if (end) {
      absorbed = result.absorbing;
      break;
    }
    MaybeProgress(false);
  }
  if (!test) learning_episodes_++;
  episodes_++;
  const double wall_s = (MonotonicMicros() - start_us_) * 1e-6;
  episodes_csv_->WriteRow(
      {std::to_string(episode), test ? "1" : "0", std::to_string(steps),
       FormatExact(episode_return), absorbed ? "1" : "0",
       std::to_string(learning_episodes_), std::to_string(learning_steps_),
       FormatShort(wall_s, 6)});
  if (test) {
    results_->WriteRow({std::to_string(learning_episodes_),
                        std::to_string(learning_steps_),
                        FormatExact(episode_return), FormatShort(wall_s, 6)});
    last_test_return_ = episode_return;
    test_returns_.push_back(episode_return);
  }
  episode_result_t result{};
  result.utime = WallMicros();
  result.run_id = config_.run_id;
  result.episode = static_cast<int32_t>(episode);
  result.test = test;
  result.steps = steps;
  result.episode_return = episode_return;
  result.absorbed = absorbed;
  result.learning_episodes = static_cast<int32_t>(learning_episodes_);
  result.learning_steps = learning_steps_;
  result.wall_s = wall_s;
  for (int i = 0; i < kEndRepeats; ++i) bus_->Publish(kEpisodeChannel, result);
  MaybeProgress(test);
  return true;
}

void SimProcess::Impl::MaybeProgress(bool force) {
  if (!config_.progress) return;
  const int64_t now = MonotonicMicros();
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const int64_t period = tty ? 500'000 : 10'000'000;
  if (!force && now - last_progress_us_ < period) return;
  last_progress_us_ = now;
  const double elapsed = (now - start_us_) * 1e-6;
  const double rate = elapsed > 0 ? learning_steps_ / elapsed : 0;
  const double eta = rate > 0 ? (config_.steps - learning_steps_) / rate : NAN;
  char line[256];
  std::snprintf(
      line, sizeof(line),
      "[sim] steps %lld/%lld (%.0f%%) | episodes %lld | last test "
      "%s | %.1f steps/s | ETA %s",
      static_cast<long long>(learning_steps_),
      static_cast<long long>(config_.steps),
      100.0 * std::min<double>(
                  1.0, static_cast<double>(learning_steps_) / config_.steps),
      static_cast<long long>(episodes_),
      std::isnan(last_test_return_) ? "-"
                                    : FormatShort(last_test_return_, 6).c_str(),
      rate, FormatDuration(eta).c_str());
  if (tty) {
    std::fprintf(stderr, "\r%-110s", line);
  } else {
    std::fprintf(stderr, "%s\n", line);
  }
  std::fflush(stderr);
}

void SimProcess::Impl::EndRun(int8_t status, const std::string& reason) {
  phase_ = kEnding;
  run_end_t msg{};
  msg.run_id = config_.run_id;
  msg.status = status;
  msg.reason = reason;
  msg.learning_steps = learning_steps_;
  msg.episodes = static_cast<int32_t>(episodes_);
  // Sent a few times: a lost end message must not leave a process waiting.
  for (int i = 0; i < 3; ++i) {
    msg.utime = WallMicros();
    bus_->Publish(kRunEndChannel, msg);
    MaybeAnnounce(true);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

void SimProcess::Impl::PrintSummary() const {
  const double elapsed = (MonotonicMicros() - start_us_) * 1e-6;
  std::string summary;
  const size_t n = test_returns_.size();
  const size_t window = std::min<size_t>(10, n);
  double end_performance = NAN;
  if (window > 0) {
    double sum = 0;
    for (size_t i = n - window; i < n; ++i) sum += test_returns_[i];
    end_performance = sum / window;
  }
  int best = -1;
  for (size_t m = 0; m < active_count_.size(); ++m) {
    if (best < 0 ||
        active_count_[m] > active_count_[static_cast<size_t>(best)]) {
      best = static_cast<int>(m);
    }
  }
  char text[1024];
  std::snprintf(
      text, sizeof(text),
      "\n[sim] run %lld finished: %lld learning steps, %lld episodes "
      "(%zu tests) in %s, %.1f steps/s\n"
      "[sim] end performance (mean of the last %zu test returns): %s\n",
      static_cast<long long>(config_.run_id),
      static_cast<long long>(learning_steps_),
      static_cast<long long>(episodes_), n, FormatDuration(elapsed).c_str(),
      elapsed > 0 ? learning_steps_ / elapsed : 0.0, window,
      window > 0 ? FormatShort(end_performance, 6).c_str() : "-");
  summary += text;
  if (best >= 0 && decided_learning_steps_ > 0) {
    std::snprintf(text, sizeof(text),
                  "[sim] most often in the active set: member %d, %.1f%% of "
                  "learning steps\n",
                  best,
                  100.0 * active_count_[static_cast<size_t>(best)] /
                      decided_learning_steps_);
    summary += text;
  }
  std::snprintf(text, sizeof(text),
                "[sim] safe actions %lld, member-steps missing %lld, bad "
                "actions %lld, stale actions %lld, steps resent %lld; bus: "
                "%lld undecodable, %lld foreign-run\n[sim] files: %s\n",
                static_cast<long long>(safe_actions_),
                static_cast<long long>(missing_member_steps_),
                static_cast<long long>(bad_actions_),
                static_cast<long long>(stale_actions_),
                static_cast<long long>(resent_steps_),
                static_cast<long long>(bus_->counters().decode_errors.load()),
                static_cast<long long>(bus_->counters().foreign_run.load()),
                config_.out.c_str());
  summary += text;
  std::fputs(summary.c_str(), stderr);
  try {
    WriteFileAtomically(config_.out + "/summary.txt", summary.substr(1));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "[sim] %s\n", e.what());
  }
}

int SimProcess::Impl::Run() {
  env_ = MakeEnvironment(config_.env, config_.env_options);
  env_->Seed(config_.seed);
  const EnvSpec& spec = env_->Spec();
  if (spec.encoded_dim > kMaxObservationDim ||
      spec.action_dim > kMaxActionDim) {
    throw std::invalid_argument("environment " + config_.env +
                                " is wider than the protocol allows");
  }
  active_count_.assign(static_cast<size_t>(config_.num_members()), 0);
  schedule_.learning_steps = config_.steps;
  schedule_.test_interval = config_.test_interval;
  schedule_.max_episodes = config_.max_episodes;

  bus_ = std::make_unique<LcmBus>(config_.lcm_url, config_.recv_buf_size);
  bus_->SetRunFilter(config_.run_id);
  PrepareRunFolder();
  Subscribe();
  try {
    WaitForPeers();
  } catch (const std::runtime_error& e) {
    WriteStatus(std::string("failed: ") + e.what());
    EndRun(2, e.what());
    throw;
  }

  phase_ = kRunning;
  start_us_ = MonotonicMicros();
  arbiter_seen_us_ = MonotonicMicros();
  MaybeAnnounce(true);
  bool completed = true;
  for (int64_t episode = 0; schedule_.StartsEpisode(episode, learning_steps_);
       ++episode) {
    if (StopRequested() ||
        !RunEpisode(episode, schedule_.IsTestEpisode(episode))) {
      completed = false;
      break;
    }
  }
  if (config_.progress && ::isatty(STDERR_FILENO)) std::fputs("\n", stderr);

  if (completed) {
    EndRun(0, "completed");
    PrintSummary();
    WriteStatus("completed");
    return kExitOk;
  }
  if (!failure_.empty()) {
    std::fprintf(stderr, "[sim] %s\n", failure_.c_str());
    EndRun(2, failure_);
    WriteStatus("failed: " + failure_);
    PrintSummary();
    return kExitFailure;
  }
  const std::string reason =
      "stopped by signal " + std::to_string(StopSignal());
  std::fprintf(stderr, "[sim] %s\n", reason.c_str());
  EndRun(1, reason);
  WriteStatus("stopped: " + reason);
  PrintSummary();
  return kExitStopped;
}

}  // namespace hbf
