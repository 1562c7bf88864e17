#include "arbiter/arbiter_process.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <stdexcept>
#include <vector>

#include "arbiter/strategy.h"
#include "common/channels.h"
#include "common/clock.h"
#include "common/files.h"
#include "common/lcm_bus.h"
#include "common/process_main.h"
#include "common/run_config.h"
#include "common/run_watcher.h"
#include "common/signals.h"
#include "hbf/arbiter_status_t.hpp"
#include "hbf/episode_result_t.hpp"
#include "hbf/final_action_t.hpp"
#include "hbf/learner_status_t.hpp"
#include "hbf/proposal_t.hpp"
#include "hbf/ready_t.hpp"
#include "hbf/run_announce_t.hpp"
#include "hbf/run_end_t.hpp"
#include "hbf/step_t.hpp"

namespace hbf {

namespace {

constexpr int kPollMs = 5;
constexpr int64_t kReadyPeriodUs = 1'000'000;
// Proposals are kept for steps up to this far past the last step seen, so
// that a proposal overtaking its step message is not lost.
constexpr int64_t kLookaheadSteps = 2;

// The proposals received for one step.
struct StepProposals {
  std::vector<std::optional<std::vector<float>>> actions;  // per member
  std::vector<bool> invalid;                               // wrong width
  std::vector<bool> test;  // the proposal's test flag
};

// Per member, per episode.
struct MemberEpisodeStats {
  int64_t active_steps = 0;
  int64_t missing = 0;
  int64_t invalid = 0;
};

}  // namespace

class ArbiterProcess::Impl {
 public:
  explicit Impl(ArbiterOptions options) : options_(std::move(options)) {}
  int Run();

 private:
  void JoinRun();
  void Subscribe();
  void OnProposal(const proposal_t& msg);
  void OnStep(const step_t& msg);
  void SettleWaited();
  bool ReadyToDecide() const;
  void Decide();
  void PublishStatus(bool force);
  void WriteEpisodeRows(int64_t episode, bool test);
  void WriteSummary(const std::string& outcome);
  StepProposals& ProposalsFor(int64_t step);

  ArbiterOptions options_;
  std::unique_ptr<LcmBus> bus_;
  std::unique_ptr<RunWatcher> watcher_;
  const run_announce_t* announce_ = nullptr;  // the watcher's, once joined
  RunConfig config_;
  std::unique_ptr<Strategy> strategy_;
  int n_ = 0;
  int k_ = 0;

  // Liveness of the members and of the sim.
  std::vector<int64_t> last_heard_us_;
  std::vector<int> consecutive_missed_;

  // The step being decided.
  bool pending_ = false;
  int64_t pending_step_ = -1;
  bool pending_test_ = false;
  int64_t pending_since_us_ = 0;
  std::vector<bool> waited_;  // members waited for at this step
  bool waited_settled_ = false;
  int64_t last_seen_step_ = -1;
  int64_t last_decided_step_ = -1;
  std::map<int64_t, StepProposals> proposals_;

  // Inputs and outputs of a decision, sized once.
  ActionMatrix matrix_;
  std::vector<ProposalStatus> status_;

  // Counters.
  int64_t steps_decided_ = 0;
  int64_t missing_ = 0;
  int64_t invalid_ = 0;
  int64_t ignored_ = 0;
  int64_t safe_actions_ = 0;
  double decide_us_max_ = 0;
  double decide_us_sum_ = 0;
  std::vector<MemberEpisodeStats> episode_stats_;
  int64_t episode_steps_ = 0;
  std::vector<int64_t> run_active_steps_;
  int64_t run_learning_steps_ = 0;

  final_action_t last_action_{};  // repeated when its step is repeated
  int64_t repeated_actions_ = 0;
  int64_t last_episode_written_ = -1;
  int8_t state_ = 0;
  bool ended_ = false;
  int64_t last_status_us_ = 0;
  int64_t last_ready_us_ = 0;
  std::unique_ptr<CsvWriter> episodes_csv_;
  std::string out_;
};

ArbiterProcess::ArbiterProcess(ArbiterOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {}

ArbiterProcess::~ArbiterProcess() = default;

int ArbiterProcess::Run() { return impl_->Run(); }

void ArbiterProcess::Impl::JoinRun() {
  watcher_ = std::make_unique<RunWatcher>(bus_.get(), options_.run_id);
  if (!watcher_->WaitForRun(options_.join_timeout_s, "arbiter")) return;
  announce_ = &watcher_->announce();
  config_ = ParseEffectiveConfig(announce_->config_text);
  n_ = announce_->num_members;
  k_ = announce_->action_dim;
  if (n_ != config_.num_members() || n_ < 1 || n_ > kMaxMembers || k_ < 1 ||
      k_ > kMaxActionDim ||
      static_cast<int>(announce_->action_min.size()) != k_ ||
      static_cast<int>(announce_->action_max.size()) != k_) {
    throw std::invalid_argument("inconsistent run announcement (members " +
                                std::to_string(n_) + ", action_dim " +
                                std::to_string(k_) + ")");
  }
  bus_->SetRunFilter(announce_->run_id);
  Eigen::VectorXd lo(k_), hi(k_);
  for (int i = 0; i < k_; ++i) {
    lo[i] = announce_->action_min[static_cast<size_t>(i)];
    hi[i] = announce_->action_max[static_cast<size_t>(i)];
  }
  strategy_ = std::make_unique<Strategy>(config_.strategy, n_, lo, hi);
  matrix_ = ActionMatrix::Zero(n_, k_);
  status_.assign(static_cast<size_t>(n_), ProposalStatus::kMissing);
  last_heard_us_.assign(static_cast<size_t>(n_), INT64_MIN / 2);
  consecutive_missed_.assign(static_cast<size_t>(n_), 0);
  waited_.assign(static_cast<size_t>(n_), false);
  episode_stats_.assign(static_cast<size_t>(n_), MemberEpisodeStats{});
  run_active_steps_.assign(static_cast<size_t>(n_), 0);
  out_ = options_.out.empty() ? config_.out : options_.out;
  MakeDirectories(out_);
  std::vector<std::string> header = {
      "episode",      "test",           "member",  "steps",  "active_steps",
      "active_share", "moving_average", "missing", "invalid"};
  episodes_csv_ = std::make_unique<CsvWriter>(out_ + "/arbiter.csv", header);
  state_ = 1;
  std::fprintf(stderr, "[arbiter] joined run %lld: %d members, %s\n",
               static_cast<long long>(announce_->run_id), n_,
               DescribeStrategy(config_.strategy).c_str());
}

StepProposals& ArbiterProcess::Impl::ProposalsFor(int64_t step) {
  auto it = proposals_.find(step);
  if (it == proposals_.end()) {
    StepProposals fresh;
    fresh.actions.resize(static_cast<size_t>(n_));
    fresh.invalid.assign(static_cast<size_t>(n_), false);
    fresh.test.assign(static_cast<size_t>(n_), false);
    it = proposals_.emplace(step, std::move(fresh)).first;
  }
  return it->second;
}

void ArbiterProcess::Impl::OnProposal(const proposal_t& msg) {
  if (msg.member < 0 || msg.member >= n_) {
    ignored_++;
    return;
  }
  const size_t m = static_cast<size_t>(msg.member);
  last_heard_us_[m] = MonotonicMicros();
  consecutive_missed_[m] = 0;  // it speaks again
  if (msg.step <= last_decided_step_ ||
      msg.step > last_seen_step_ + kLookaheadSteps) {
    ignored_++;  // late, replayed, or far in the future
    return;
  }
  StepProposals& slot = ProposalsFor(msg.step);
  if (slot.actions[m] || slot.invalid[m]) {
    ignored_++;  // duplicate
    return;
  }
  const bool width_ok =
      msg.action_dim == k_ && static_cast<int>(msg.action.size()) == k_;
  if (!width_ok) {
    slot.invalid[m] = true;
  } else {
    slot.actions[m] = msg.action;
    slot.test[m] = msg.test;
  }
}

void ArbiterProcess::Impl::OnStep(const step_t& msg) {
  if (msg.observation_dim != announce_->observation_dim ||
      msg.action_dim != k_ || msg.state_dim != announce_->state_dim ||
      static_cast<int>(msg.observation.size()) != msg.observation_dim ||
      static_cast<int>(msg.prev_action.size()) != k_) {
    // Not a step of this run's sim (a forged or corrupted message): it must
    // not move the step counter.
    ignored_++;
    return;
  }
  watcher_->Heard();
  if (state_ == 1) state_ = 2;
  if (msg.step <= last_seen_step_) {
    if (msg.step == last_decided_step_ && msg.needs_action) {
      // The sim repeats a step whose action it did not get: say it again.
      last_action_.utime = WallMicros();
      bus_->Publish(kActionChannel, last_action_);
      repeated_actions_++;
    } else if (msg.needs_action) {
      ignored_++;  // duplicate or old step message
    }  // an episode end is sent several times by design: not counted
    return;
  }
  last_seen_step_ = msg.step;
  if (!msg.needs_action) return;
  if (pending_) {
    // A new step while one is undecided means the sim moved on (it never
    // does in lockstep); decide the old one now so nothing waits forever.
    Decide();
  }
  pending_ = true;
  pending_step_ = msg.step;
  pending_test_ = msg.test;
  pending_since_us_ = MonotonicMicros();
  // Who is waited for is settled once the messages queued behind this one
  // are handled (SettleWaited): if this process was descheduled for a
  // while, heartbeats still in its queue must not make members look dead.
  waited_settled_ = false;
}

void ArbiterProcess::Impl::SettleWaited() {
  const int64_t now = MonotonicMicros();
  const int64_t heartbeat_us =
      static_cast<int64_t>(config_.heartbeat_timeout_ms * 1000);
  for (size_t m = 0; m < static_cast<size_t>(n_); ++m) {
    waited_[m] = now - last_heard_us_[m] <= heartbeat_us &&
                 consecutive_missed_[m] < config_.silent_steps;
  }
  waited_settled_ = true;
}

bool ArbiterProcess::Impl::ReadyToDecide() const {
  if (!pending_ || !waited_settled_) return false;
  const int64_t now = MonotonicMicros();
  if (now - pending_since_us_ >=
      static_cast<int64_t>(config_.deadline_ms * 1000)) {
    return true;
  }
  auto it = proposals_.find(pending_step_);
  const int64_t heartbeat_us =
      static_cast<int64_t>(config_.heartbeat_timeout_ms * 1000);
  for (size_t m = 0; m < static_cast<size_t>(n_); ++m) {
    const bool answered = it != proposals_.end() &&
                          (it->second.actions[m] || it->second.invalid[m]);
    if (answered) continue;
    // Still waited for: alive by its heartbeat and not silent for steps.
    if (waited_[m] && now - last_heard_us_[m] <= heartbeat_us) return false;
  }
  return true;
}

void ArbiterProcess::Impl::Decide() {
  const int64_t start = MonotonicMicros();
  auto it = proposals_.find(pending_step_);
  for (int m = 0; m < n_; ++m) {
    const size_t i = static_cast<size_t>(m);
    status_[i] = ProposalStatus::kMissing;
    if (it != proposals_.end()) {
      const StepProposals& slot = it->second;
      if (slot.invalid[i] ||
          (slot.actions[i] && slot.test[i] != pending_test_)) {
        // Wrong width, or a proposal made for the other kind of episode.
        status_[i] = ProposalStatus::kInvalid;
      } else if (slot.actions[i]) {
        const std::vector<float>& a = *slot.actions[i];
        for (int j = 0; j < k_; ++j) {
          matrix_(m, j) = static_cast<double>(a[static_cast<size_t>(j)]);
        }
        status_[i] = ProposalStatus::kUsable;
      }
    }
    if (status_[i] == ProposalStatus::kMissing) {
      consecutive_missed_[i]++;
    }
  }
  const Decision& d = strategy_->Decide(matrix_, status_, pending_test_);
  const int64_t decided = MonotonicMicros();

  final_action_t msg{};
  msg.utime = WallMicros();
  msg.run_id = announce_->run_id;
  msg.step = pending_step_;
  msg.test = pending_test_;
  msg.action_dim = k_;
  msg.action.resize(static_cast<size_t>(k_));
  for (int j = 0; j < k_; ++j) {
    msg.action[static_cast<size_t>(j)] = static_cast<float>(d.action[j]);
  }
  // Rounding to float may step past a bound that float cannot hold
  // exactly: keep the published action inside the bounds.
  for (int j = 0; j < k_; ++j) {
    float& a = msg.action[static_cast<size_t>(j)];
    const double lo = strategy_->action_min()[j];
    const double hi = strategy_->action_max()[j];
    while (a < lo) a = std::nextafter(a, INFINITY);
    while (a > hi) a = std::nextafter(a, -INFINITY);
  }
  msg.safe_action = d.safe;
  msg.num_members = n_;
  msg.received.resize(static_cast<size_t>(n_));
  msg.moving_average.resize(static_cast<size_t>(n_));
  for (int m = 0; m < n_; ++m) {
    msg.received[static_cast<size_t>(m)] =
        static_cast<int8_t>(d.received[static_cast<size_t>(m)]);
    msg.moving_average[static_cast<size_t>(m)] = d.moving_average[m];
  }
  msg.num_active = static_cast<int32_t>(d.active.size());
  msg.active.assign(d.active.begin(), d.active.end());
  msg.num_received = d.num_usable;
  msg.num_missing = d.num_missing;
  msg.wait_us = static_cast<int32_t>(
      std::min<int64_t>(INT32_MAX, start - pending_since_us_));
  msg.decide_us = static_cast<int32_t>(decided - start);
  bus_->Publish(kActionChannel, msg);
  last_action_ = msg;

  // Book-keeping.
  steps_decided_++;
  missing_ += d.num_missing;
  invalid_ += d.num_invalid;
  if (d.safe) safe_actions_++;
  decide_us_sum_ += static_cast<double>(decided - start);
  decide_us_max_ =
      std::max(decide_us_max_, static_cast<double>(decided - start));
  episode_steps_++;
  for (int id : d.active)
    episode_stats_[static_cast<size_t>(id)].active_steps++;
  if (!pending_test_) {
    run_learning_steps_++;
    for (int id : d.active) run_active_steps_[static_cast<size_t>(id)]++;
  }
  for (int m = 0; m < n_; ++m) {
    const ProposalStatus s = d.received[static_cast<size_t>(m)];
    if (s == ProposalStatus::kMissing)
      episode_stats_[static_cast<size_t>(m)].missing++;
    if (s == ProposalStatus::kInvalid)
      episode_stats_[static_cast<size_t>(m)].invalid++;
  }
  last_decided_step_ = pending_step_;
  pending_ = false;
  proposals_.erase(proposals_.begin(),
                   proposals_.upper_bound(last_decided_step_));
}

void ArbiterProcess::Impl::WriteEpisodeRows(int64_t episode, bool test) {
  const Eigen::VectorXd& ma = strategy_->MovingAverage(test);
  for (int m = 0; m < n_; ++m) {
    const MemberEpisodeStats& s = episode_stats_[static_cast<size_t>(m)];
    const double share =
        episode_steps_ > 0
            ? static_cast<double>(s.active_steps) / episode_steps_
            : 0.0;
    episodes_csv_->WriteRow(
        {std::to_string(episode), test ? "1" : "0", std::to_string(m),
         std::to_string(episode_steps_), std::to_string(s.active_steps),
         FormatShort(share, 6), FormatExact(ma[m]), std::to_string(s.missing),
         std::to_string(s.invalid)});
  }
  episode_stats_.assign(static_cast<size_t>(n_), MemberEpisodeStats{});
  episode_steps_ = 0;
}

void ArbiterProcess::Impl::PublishStatus(bool force) {
  const int64_t now = MonotonicMicros();
  if (!force && now - last_status_us_ < 100'000) return;
  last_status_us_ = now;
  arbiter_status_t msg{};
  msg.utime = WallMicros();
  msg.run_id = announce_ ? announce_->run_id : 0;
  msg.state = state_;
  msg.steps_decided = steps_decided_;
  msg.missing = missing_;
  msg.invalid = invalid_;
  msg.ignored = ignored_;
  msg.safe_actions = safe_actions_;
  msg.num_members = n_;
  msg.live.resize(static_cast<size_t>(n_));
  const int64_t heartbeat_us =
      static_cast<int64_t>(config_.heartbeat_timeout_ms * 1000);
  for (size_t m = 0; m < static_cast<size_t>(n_); ++m) {
    msg.live[m] = now - last_heard_us_[m] <= heartbeat_us &&
                  consecutive_missed_[m] < config_.silent_steps;
  }
  bus_->Publish(kArbiterStatusChannel, msg);
  if (state_ == 1 && now - last_ready_us_ >= kReadyPeriodUs) {
    // Repeated until the run starts: a lost ready must not stall the start.
    last_ready_us_ = now;
    bus_->Publish(kReadyChannel, MakeReady(announce_->run_id, 2, -1));
  }
}

void ArbiterProcess::Impl::WriteSummary(const std::string& outcome) {
  std::string text = "outcome " + outcome + "\n";
  text += "strategy " + DescribeStrategy(config_.strategy) + "\n";
  text += "steps_decided " + std::to_string(steps_decided_) + "\n";
  text += "member_steps_missing " + std::to_string(missing_) + "\n";
  text += "proposals_invalid " + std::to_string(invalid_) + "\n";
  text += "proposals_ignored " + std::to_string(ignored_) + "\n";
  text += "safe_actions " + std::to_string(safe_actions_) + "\n";
  text += "actions_repeated " + std::to_string(repeated_actions_) + "\n";
  text += "bus_undecodable " +
          std::to_string(bus_->counters().decode_errors.load()) + "\n";
  text += "bus_foreign_run " +
          std::to_string(bus_->counters().foreign_run.load()) + "\n";
  text +=
      "decide_us_mean " +
      FormatShort(steps_decided_ > 0 ? decide_us_sum_ / steps_decided_ : 0) +
      "\n";
  text += "decide_us_max " + FormatShort(decide_us_max_) + "\n";
  for (int m = 0; m < n_; ++m) {
    text += "member " + std::to_string(m) + " active_share_learning " +
            FormatShort(run_learning_steps_ > 0
                            ? static_cast<double>(
                                  run_active_steps_[static_cast<size_t>(m)]) /
                                  run_learning_steps_
                            : 0.0) +
            "\n";
  }
  WriteFileAtomically(out_ + "/arbiter_summary.txt", text);
}

void ArbiterProcess::Impl::Subscribe() {
  bus_->Subscribe<step_t>(
      kStepChannel,
      [this](const step_t& msg, const std::string&) { OnStep(msg); });
  bus_->Subscribe<proposal_t>(
      kProposalChannelPattern,
      [this](const proposal_t& msg, const std::string&) { OnProposal(msg); });
  bus_->Subscribe<learner_status_t>(
      kLearnerStatusChannelPattern,
      [this](const learner_status_t& msg, const std::string&) {
        if (msg.member >= 0 && msg.member < n_) {
          last_heard_us_[static_cast<size_t>(msg.member)] = MonotonicMicros();
        }
      });
  bus_->Subscribe<ready_t>(
      kReadyChannel, [this](const ready_t& msg, const std::string&) {
        if (msg.role == 1 && msg.member >= 0 && msg.member < n_) {
          last_heard_us_[static_cast<size_t>(msg.member)] = MonotonicMicros();
          consecutive_missed_[static_cast<size_t>(msg.member)] = 0;
        }
      });
  bus_->Subscribe<episode_result_t>(
      kEpisodeChannel, [this](const episode_result_t& msg, const std::string&) {
        // Sent several times by the sim: write each episode once, in order.
        if (msg.episode <= last_episode_written_) return;
        last_episode_written_ = msg.episode;
        WriteEpisodeRows(msg.episode, msg.test);
      });
  bus_->Subscribe<run_end_t>(
      kRunEndChannel,
      [this](const run_end_t&, const std::string&) { ended_ = true; });
}

int ArbiterProcess::Impl::Run() {
  bus_ = std::make_unique<LcmBus>(options_.lcm_url,
                                  options_.recv_buf_size > 0
                                      ? options_.recv_buf_size
                                      : kDefaultReceiveBufferBytes);
  JoinRun();
  if (!announce_) return kExitStopped;
  Subscribe();
  watcher_->Heard();
  PublishStatus(true);
  std::string outcome = "completed";
  int code = kExitOk;
  while (!ended_) {
    if (StopRequested()) {
      outcome = "stopped by signal " + std::to_string(StopSignal());
      code = kExitStopped;
      break;
    }
    bus_->HandleTimeout(kPollMs);
    while (bus_->HandleTimeout(0) > 0) {
    }
    if (pending_ && !waited_settled_) SettleWaited();
    if (ReadyToDecide()) Decide();
    PublishStatus(false);
    const double sim_silent_s =
        (MonotonicMicros() - watcher_->last_heard_us()) * 1e-6;
    if (sim_silent_s > config_.peer_timeout_s) {
      outcome = "sim lost: silent for " + FormatShort(sim_silent_s, 3) + " s";
      code = kExitFailure;
      break;
    }
  }
  if (pending_) Decide();
  state_ = 3;
  PublishStatus(true);
  WriteSummary(outcome);
  std::fprintf(
      stderr,
      "[arbiter] %s: %lld steps decided, %lld member-steps missing, "
      "%lld invalid, %lld ignored, %lld safe actions\n",
      outcome.c_str(), static_cast<long long>(steps_decided_),
      static_cast<long long>(missing_), static_cast<long long>(invalid_),
      static_cast<long long>(ignored_), static_cast<long long>(safe_actions_));
  return code;
}

}  // namespace hbf
