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
#include "common/signals.h"
#include "common/thread_priority.h"
#include "hbf/arbiter_status_t.hpp"
#include "hbf/checkpoint_done_t.hpp"
#include "hbf/episode_result_t.hpp"
#include "hbf/final_action_t.hpp"
#include "hbf/learner_status_t.hpp"
#include "hbf/proposal_t.hpp"
#include "hbf/ready_t.hpp"
#include "hbf/run_announce_t.hpp"
#include "hbf/run_checkpoint_t.hpp"
#include "hbf/run_end_t.hpp"
#include "hbf/step_t.hpp"
#include "run/arbiter_checkpoint.h"
#include "run/joined_run.h"
#include "run/member_claim.h"
#include "run/outcome.h"
#include "run/proposal_gathering.h"
#include "run/publish_watch.h"
#include "run/resume_set.h"
#include "run/run_config.h"
#include "run/run_watcher.h"
#include "run/silence_watch.h"

namespace hbf {

namespace {

constexpr int kPollMs = 5;
constexpr int64_t kReadyPeriodUs = 1'000'000;
constexpr int64_t kStatusPeriodUs = 100'000;
// A main loop that did not come round for this long was stopped or starved.
constexpr int64_t kStallUs = 250'000;

// Per member, per episode.
struct MemberEpisodeStats {
  int64_t active_steps = 0;
  int64_t missing = 0;
  int64_t invalid = 0;
  int64_t late = 0;  // proposals that came after their step was decided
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
  void Decide();
  void PublishStatus(bool force);
  void WriteEpisodeRows(int64_t episode, bool test);
  void WriteSummary(const std::string& outcome);
  // Whole-run checkpoint sets (docs/resume.md): the arbiter's part, and a
  // resumed run's histories and counters from it.
  void OnRunCheckpoint(const run_checkpoint_t& msg);
  void LoadFromSet();

  ArbiterOptions options_;
  std::unique_ptr<LcmBus> bus_;
  std::unique_ptr<RunWatcher> watcher_;
  JoinedRun run_;
  bool joined_ = false;
  std::unique_ptr<Strategy> strategy_;
  std::unique_ptr<ProposalGathering> gathering_;
  int n_ = 0;
  int k_ = 0;

  // Counters.
  ArbiterTotals totals_;  // of the run (a resumed run's go on)
  int64_t ignored_ = 0;
  double decide_us_max_ = 0;
  double decide_us_sum_ = 0;
  int64_t decisions_timed_ = 0;  // by this process (not a resumed run's)
  std::vector<MemberEpisodeStats> episode_stats_;
  int64_t episode_steps_ = 0;

  final_action_t last_action_{};  // repeated when its step is repeated
  int64_t repeated_actions_ = 0;
  int64_t last_episode_written_ = -1;
  int8_t state_ = arbiter_status_t::WAITING;
  bool ended_ = false;
  PeriodicTimer status_timer_{kStatusPeriodUs};
  PeriodicTimer ready_timer_{kReadyPeriodUs};
  StallDetector stall_{kStallUs};
  int64_t stalls_ = 0;
  std::unique_ptr<CsvWriter> episodes_csv_;
  std::unique_ptr<CsvWriter> decisions_csv_;  // final_actions.csv
  std::string out_;
  DuplicateMembers duplicates_;
  // Members that joined the run late: (member, first step it took part in).
  std::vector<std::pair<int, int64_t>> joined_at_;
  checkpoint_done_t set_answer_{};  // repeated for repeats of its request
  bool set_answered_ = false;
  PublishWatch publish_watch_;
};

ArbiterProcess::ArbiterProcess(ArbiterOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {}

ArbiterProcess::~ArbiterProcess() = default;

int ArbiterProcess::Run() { return impl_->Run(); }

void ArbiterProcess::Impl::JoinRun() {
  watcher_ = std::make_unique<RunWatcher>(bus_.get(), options_.run_id);
  if (!watcher_->WaitForRun(options_.join_timeout_s, "arbiter")) return;
  run_ = ReadAnnouncement(watcher_->announce());
  joined_ = true;
  n_ = run_.num_members;
  k_ = run_.action_dim;
  bus_->SetRunFilter(run_.announce.run_id);
  strategy_ = MakeRunStrategy(run_);
  ProposalGathering::Rules rules;
  rules.deadline_us = static_cast<int64_t>(run_.config.deadline_ms * 1000);
  rules.heartbeat_timeout_us =
      static_cast<int64_t>(run_.config.heartbeat_timeout_ms * 1000);
  rules.silent_steps = run_.config.silent_steps;
  if (run_.config.realtime) {
    // The plant does not wait: decide in time for the sim's deadline.
    rules.deadline_us = ArbiterRealtimeDeadlineUs(run_.config);
    const std::string priority =
        run_.config.realtime_priority
            ? MakeProcessRealtime(kArbiterFifoPriority).what
            : std::string("normal priority (run.realtime_priority = false)");
    std::fprintf(
        stderr, "[arbiter] real time: decides within %s ms of a step; %s\n",
        FormatShort(rules.deadline_us * 1e-3).c_str(), priority.c_str());
  }
  gathering_ = std::make_unique<ProposalGathering>(n_, k_, rules);
  episode_stats_.assign(static_cast<size_t>(n_), MemberEpisodeStats{});
  totals_.active_steps.assign(static_cast<size_t>(n_), 0);
  totals_.late.assign(static_cast<size_t>(n_), 0);
  out_ = options_.out.empty() ? run_.config.out : options_.out;
  MakeDirectories(out_);
  const bool resumed = run_.announce.resume_set >= 0;
  const CsvWriter::Mode mode =
      resumed ? CsvWriter::Mode::kAppend : CsvWriter::Mode::kTruncate;
  if (resumed) LoadFromSet();
  std::vector<std::string> header = {
      "episode",      "test",           "member",  "steps",   "active_steps",
      "active_share", "moving_average", "missing", "invalid", "late"};
  episodes_csv_ =
      std::make_unique<CsvWriter>(out_ + "/arbiter.csv", header, mode);
  if (run_.config.record_actions) {
    // Every final action as published (run.record_actions), to check the
    // sim's actions.csv against.
    std::vector<std::string> columns = {"step", "test", "safe"};
    for (int j = 0; j < k_; ++j) columns.push_back("a" + std::to_string(j));
    decisions_csv_ =
        std::make_unique<CsvWriter>(out_ + "/final_actions.csv", columns, mode);
  }
  state_ = arbiter_status_t::READY;
  std::fprintf(stderr, "[arbiter] joined run %lld: %d members, %s\n",
               static_cast<long long>(run_.announce.run_id), n_,
               DescribeStrategy(run_.config.strategy).c_str());
}

void ArbiterProcess::Impl::LoadFromSet() {
  const int64_t set = run_.announce.resume_set;
  const std::string path = ResumeDir(out_) + "/" + ArbiterStateFile(set);
  ArbiterCheckpoint state;
  try {
    state = ReadArbiterCheckpoint(path, n_);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument("the run resumes from set " +
                                std::to_string(set) + ": " + e.what());
  }
  if (state.run_id != run_.announce.run_id || state.set != set) {
    throw std::invalid_argument(path + " is not set " + std::to_string(set) +
                                " of run " +
                                std::to_string(run_.announce.run_id));
  }
  strategy_->SetMovingAverages(state.learning_average, state.test_average);
  strategy_->SetTookPart(state.learning_took_part, state.test_took_part);
  totals_ = state.totals;
  last_episode_written_ = set - 1;
  // The rows after the set are redone.
  CutCsvRows(out_ + "/arbiter.csv", "episode", set);
  CutCsvRows(out_ + "/final_actions.csv", "step", state.next_step);
  std::fprintf(stderr, "[arbiter] resumed from checkpoint set %lld\n",
               static_cast<long long>(set));
}

void ArbiterProcess::Impl::OnRunCheckpoint(const run_checkpoint_t& msg) {
  if (msg.run_id != run_.announce.run_id) return;
  if (!set_answered_ || msg.set != set_answer_.set) {
    checkpoint_done_t answer{};
    answer.run_id = run_.announce.run_id;
    answer.set = msg.set;
    answer.role = checkpoint_done_t::ROLE_ARBITER;
    answer.member = -1;
    ArbiterCheckpoint state;
    state.run_id = run_.announce.run_id;
    state.set = msg.set;
    state.next_step = msg.last_step + 1;
    state.learning_average = strategy_->MovingAverage(false);
    state.test_average = strategy_->MovingAverage(true);
    state.learning_took_part = strategy_->TookPart(false);
    state.test_took_part = strategy_->TookPart(true);
    state.totals = totals_;
    const std::string dir = ResumeDir(out_);
    const std::string file = ArbiterStateFile(msg.set);
    try {
      MakeDirectories(dir);
      WriteFileAtomically(dir + "/" + file, EncodeArbiterCheckpoint(state));
      answer.file = file;
    } catch (const std::runtime_error& e) {
      answer.error = e.what();
      std::fprintf(stderr, "[arbiter] checkpoint set %lld: %s\n",
                   static_cast<long long>(msg.set), e.what());
    }
    set_answer_ = answer;
    set_answered_ = true;
  }
  set_answer_.utime = WallMicros();
  bus_->Publish(kCheckpointDoneChannel, set_answer_);
}

void ArbiterProcess::Impl::OnProposal(const proposal_t& msg) {
  const ProposalGathering::ProposalVerdict verdict = gathering_->OnProposal(
      msg.member, msg.step, msg.test, msg.action, MonotonicMicros());
  if (verdict == ProposalGathering::ProposalVerdict::kAdmitted) return;
  ignored_++;  // unknown member, late, replayed, far ahead, or duplicate
  if (verdict == ProposalGathering::ProposalVerdict::kStale) {
    // Its step was decided without it: never used for a later step.
    totals_.late[static_cast<size_t>(msg.member)]++;
    episode_stats_[static_cast<size_t>(msg.member)].late++;
  }
}

void ArbiterProcess::Impl::OnStep(const step_t& msg) {
  if (msg.observation_dim != run_.observation_dim || msg.action_dim != k_ ||
      msg.state_dim != run_.state_dim ||
      static_cast<int>(msg.observation.size()) != msg.observation_dim ||
      static_cast<int>(msg.prev_action.size()) != k_) {
    // Not a step of this run's sim (a forged or corrupted message): it must
    // not move the step counter.
    ignored_++;
    return;
  }
  watcher_->Heard();
  if (state_ == arbiter_status_t::READY) state_ = arbiter_status_t::RUNNING;
  using Verdict = ProposalGathering::StepVerdict;
  Verdict verdict = gathering_->OnStep(msg.step, msg.needs_action, msg.test,
                                       MonotonicMicros());
  if (verdict == Verdict::kDecideFirst) {
    // A new step while one is undecided means the sim moved on (it never
    // does in lockstep); decide the old one now so nothing waits forever.
    Decide();
    verdict = gathering_->OnStep(msg.step, msg.needs_action, msg.test,
                                 MonotonicMicros());
  }
  if (verdict == Verdict::kRepeatDecided) {
    // The sim repeats a step whose action it did not get: say it again.
    last_action_.utime = WallMicros();
    bus_->Publish(kActionChannel, last_action_);
    repeated_actions_++;
  } else if (verdict == Verdict::kIgnored) {
    ignored_++;  // duplicate or old step message
  }
  if (!msg.needs_action && msg.episode > last_episode_written_) {
    // The episode's end, in order with its steps (the same channel): its
    // rows hold exactly its decisions, whenever the result message comes.
    last_episode_written_ = msg.episode;
    WriteEpisodeRows(msg.episode, msg.test);
  }
}

void ArbiterProcess::Impl::Decide() {
  const int64_t start = MonotonicMicros();
  const ProposalGathering::Closed closed = gathering_->Close();
  const Decision& d =
      strategy_->Decide(*closed.proposals, *closed.status, closed.test);
  const int64_t decided = MonotonicMicros();

  final_action_t msg{};
  msg.utime = WallMicros();
  msg.run_id = run_.announce.run_id;
  msg.step = closed.step;
  msg.test = closed.test;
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
      std::min<int64_t>(INT32_MAX, start - closed.pending_since_us));
  msg.decide_us = static_cast<int32_t>(decided - start);
  bus_->Publish(kActionChannel, msg);
  last_action_ = msg;
  if (decisions_csv_) {
    std::vector<std::string> row = {std::to_string(msg.step),
                                    msg.test ? "1" : "0",
                                    msg.safe_action ? "1" : "0"};
    for (const float a : msg.action) row.push_back(FormatExact(a));
    decisions_csv_->WriteRow(row);
  }

  for (int m : d.joined) {
    // It joined the run late (docs/strategies.md, "Members that join late").
    std::fprintf(stderr,
                 "[arbiter] member %d joined at step %lld (%s history): its "
                 "moving average starts at %s, the lowest of the members "
                 "before it\n",
                 m, static_cast<long long>(closed.step),
                 closed.test ? "test" : "learning",
                 FormatShort(d.moving_average[m]).c_str());
    if (!closed.test) joined_at_.emplace_back(m, closed.step);
  }

  // Book-keeping.
  totals_.steps_decided++;
  totals_.missing += d.num_missing;
  totals_.invalid += d.num_invalid;
  if (d.safe) totals_.safe_actions++;
  decide_us_sum_ += static_cast<double>(decided - start);
  decisions_timed_++;
  decide_us_max_ =
      std::max(decide_us_max_, static_cast<double>(decided - start));
  episode_steps_++;
  for (int id : d.active)
    episode_stats_[static_cast<size_t>(id)].active_steps++;
  if (!closed.test) {
    totals_.learning_steps++;
    for (int id : d.active) totals_.active_steps[static_cast<size_t>(id)]++;
  }
  for (int m = 0; m < n_; ++m) {
    const ProposalStatus s = d.received[static_cast<size_t>(m)];
    if (s == ProposalStatus::kMissing)
      episode_stats_[static_cast<size_t>(m)].missing++;
    if (s == ProposalStatus::kInvalid)
      episode_stats_[static_cast<size_t>(m)].invalid++;
  }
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
         std::to_string(s.invalid), std::to_string(s.late)});
  }
  episode_stats_.assign(static_cast<size_t>(n_), MemberEpisodeStats{});
  episode_steps_ = 0;
}

void ArbiterProcess::Impl::PublishStatus(bool force) {
  const int64_t now = MonotonicMicros();
  if (!status_timer_.Due(now, force)) return;
  arbiter_status_t msg{};
  msg.utime = WallMicros();
  msg.run_id = joined_ ? run_.announce.run_id : 0;
  msg.state = state_;
  msg.steps_decided = totals_.steps_decided;
  msg.missing = totals_.missing;
  msg.invalid = totals_.invalid;
  msg.ignored = ignored_;
  msg.safe_actions = totals_.safe_actions;
  msg.num_members = n_;
  msg.live.resize(static_cast<size_t>(n_));
  for (int m = 0; m < n_; ++m) {
    msg.live[static_cast<size_t>(m)] = gathering_->Waited(m, now);
  }
  msg.late = totals_.late;
  bus_->Publish(kArbiterStatusChannel, msg);
  if (state_ == arbiter_status_t::READY && ready_timer_.Due(now)) {
    // Repeated until the run starts: a lost ready must not stall the start.
    bus_->Publish(kReadyChannel,
                  MakeReady(run_.announce.run_id, ready_t::ROLE_ARBITER, -1));
  }
}

void ArbiterProcess::Impl::WriteSummary(const std::string& outcome) {
  std::string text = "outcome " + outcome + "\n";
  text += "strategy " + DescribeStrategy(run_.config.strategy) + "\n";
  text += "steps_decided " + std::to_string(totals_.steps_decided) + "\n";
  text += "member_steps_missing " + std::to_string(totals_.missing) + "\n";
  text += "proposals_invalid " + std::to_string(totals_.invalid) + "\n";
  text += "proposals_ignored " + std::to_string(ignored_) + "\n";
  text += "safe_actions " + std::to_string(totals_.safe_actions) + "\n";
  text += "actions_repeated " + std::to_string(repeated_actions_) + "\n";
  text += "stalls " + std::to_string(stalls_) + "\n";
  text += "bus_undecodable " +
          std::to_string(bus_->counters().decode_errors.load()) + "\n";
  text += "bus_foreign_run " +
          std::to_string(bus_->counters().foreign_run.load()) + "\n";
  text += "bus_unauthenticated " +
          std::to_string(bus_->counters().unauthenticated.load()) + "\n";
  text += "bus_publish_errors " +
          std::to_string(bus_->counters().publish_errors.load()) + "\n";
  text += "duplicate_members " + std::to_string(duplicates_.count()) + "\n";
  for (const auto& [member, step] : joined_at_) {
    text += "member " + std::to_string(member) + " joined_at_step " +
            std::to_string(step) + "\n";
  }
  text += "decide_us_mean " +
          FormatShort(decisions_timed_ > 0 ? decide_us_sum_ / decisions_timed_
                                           : 0) +
          "\n";
  text += "decide_us_max " + FormatShort(decide_us_max_) + "\n";
  for (int m = 0; m < n_; ++m) {
    text +=
        "member " + std::to_string(m) + " active_share_learning " +
        FormatShort(totals_.learning_steps > 0
                        ? static_cast<double>(
                              totals_.active_steps[static_cast<size_t>(m)]) /
                              totals_.learning_steps
                        : 0.0) +
        "\n";
  }
  for (int m = 0; m < n_; ++m) {
    text += "member " + std::to_string(m) + " late_proposals " +
            std::to_string(totals_.late[static_cast<size_t>(m)]) + "\n";
  }
  WriteFileAtomically(out_ + "/arbiter_summary.txt", text);
}

void ArbiterProcess::Impl::Subscribe() {
  // Steps and proposals are the control path: read by this thread itself.
  bus_->SubscribeDirect<step_t>(
      kStepChannel,
      [this](const step_t& msg, const std::string&) { OnStep(msg); });
  bus_->SubscribeDirect<proposal_t>(
      kProposalChannelPattern,
      [this](const proposal_t& msg, const std::string&) { OnProposal(msg); });
  bus_->Subscribe<learner_status_t>(
      kLearnerStatusChannelPattern,
      [this](const learner_status_t& msg, const std::string&) {
        gathering_->OnHeartbeat(msg.member, MonotonicMicros());
      });
  bus_->Subscribe<ready_t>(
      kReadyChannel, [this](const ready_t& msg, const std::string&) {
        if (msg.role == ready_t::ROLE_LEARNER) {
          gathering_->OnReady(msg.member, MonotonicMicros());
        }
        if (const auto dup = duplicates_.OnReady(
                msg.role, msg.member, {msg.host, msg.pid}, MonotonicMicros())) {
          std::fprintf(stderr,
                       "[arbiter] member %d is claimed by two processes: %s "
                       "holds it, %s is refused\n",
                       dup->member, dup->holder.Describe().c_str(),
                       dup->refused.Describe().c_str());
        }
      });
  bus_->Subscribe<episode_result_t>(
      kEpisodeChannel, [this](const episode_result_t& msg, const std::string&) {
        // Normally written at the episode's end step; this is for an end
        // whose three copies were all lost. Sent several times by the sim:
        // write each episode once, in order.
        if (msg.episode <= last_episode_written_) return;
        last_episode_written_ = msg.episode;
        WriteEpisodeRows(msg.episode, msg.test);
      });
  bus_->Subscribe<run_end_t>(
      kRunEndChannel,
      [this](const run_end_t&, const std::string&) { ended_ = true; });
  bus_->Subscribe<run_checkpoint_t>(
      kRunCheckpointChannel,
      [this](const run_checkpoint_t& msg, const std::string&) {
        OnRunCheckpoint(msg);
      });
}

int ArbiterProcess::Impl::Run() {
  bus_ = OpenBus(options_.bus, "[arbiter]");
  JoinRun();
  if (!joined_) return kExitStopped;
  Subscribe();
  if (run_.config.realtime) {
    std::fprintf(
        stderr, "[arbiter] %s\n",
        ConfigureRealtimeReceive(bus_.get(), run_.config.realtime_priority)
            .c_str());
  }
  watcher_->Heard();
  PublishStatus(true);
  Outcome outcome = Outcome::Completed();
  while (!ended_) {
    // HBF_RUN_END may have come before its subscription (a late joiner);
    // the sim's last announcements say the same.
    if (watcher_->run_ending()) break;
    if (watcher_->StopNow("arbiter")) {
      outcome = Outcome::StoppedBySignal(StopSignal());
      break;
    }
    try {
      // In real time the wait ends at the pending step's deadline to the
      // microsecond, not at the next 5 ms poll.
      const int64_t poll_start = MonotonicMicros();
      int64_t wait_us = kPollMs * 1000;
      if (gathering_->pending() && run_.config.realtime) {
        wait_us = std::clamp<int64_t>(
            gathering_->DeadlineUs() - MonotonicMicros(), 0, wait_us);
        // Only a proposal wakes it within a step; what LCM has meanwhile
        // is taken with the next proposal or after the decision.
        bus_->HandleControlTimeoutUs(wait_us);
      } else {
        bus_->HandleTimeoutUs(wait_us);
      }
      bus_->HandlePending();
      watcher_->Polled(poll_start);
    } catch (const std::runtime_error& e) {
      // A handler's file error (arbiter.csv on a full disk) or the bus.
      outcome = Outcome::Failed(e.what());
      break;
    }
    const int64_t now = MonotonicMicros();
    if (const int64_t gap = stall_.Tick(now)) {
      // This process was stopped or starved: the members' and the sim's
      // silence meanwhile is not theirs (their messages may still be
      // unread in the socket).
      gathering_->Paused(gap);
      watcher_->Paused(gap);
      stalls_++;
    }
    if (gathering_->pending() && !gathering_->settled()) {
      gathering_->Settle(now);
    }
    if (gathering_->ReadyToDecide(MonotonicMicros())) Decide();
    PublishStatus(false);
    {
      const BusCounters& c = bus_->counters();
      const PublishWatch::Report report = publish_watch_.Tick(
          MonotonicMicros(), c.published.load(), c.publish_errors.load());
      if (report.kind != PublishWatch::Report::Kind::kNone) {
        std::fprintf(
            stderr, "[arbiter] %s\n",
            PublishWatch::Describe(report, bus_->LastPublishError()).c_str());
      }
    }
    // Judged at `now`, the time the stall check saw: a stop (SIGSTOP)
    // while deciding or publishing above is caught by the next round's
    // stall check, and must not count as the sim's silence in this one.
    const double sim_silent_s = (now - watcher_->last_heard_us()) * 1e-6;
    if (sim_silent_s > run_.config.peer_timeout_s) {
      outcome = Outcome::Failed("sim lost: silent for " +
                                FormatShort(sim_silent_s, 3) + " s");
      break;
    }
  }
  if (gathering_->pending()) Decide();
  outcome = RunWatcher::AfterTheRun(outcome);
  state_ = arbiter_status_t::FINISHED;
  PublishStatus(true);
  try {
    WriteSummary(outcome.reason);
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "[arbiter] %s\n", e.what());
    if (outcome.completed()) outcome = Outcome::Failed(e.what());
  }
  std::fprintf(
      stderr,
      "[arbiter] %s: %lld steps decided, %lld member-steps missing, "
      "%lld invalid, %lld ignored, %lld safe actions, %lld publish errors\n",
      outcome.reason.c_str(), static_cast<long long>(totals_.steps_decided),
      static_cast<long long>(totals_.missing),
      static_cast<long long>(totals_.invalid), static_cast<long long>(ignored_),
      static_cast<long long>(totals_.safe_actions),
      static_cast<long long>(bus_->counters().publish_errors.load()));
  if (outcome.kind == Outcome::Kind::kFailed) {
    std::fprintf(stderr, "[arbiter] failed: %s\n", outcome.reason.c_str());
  }
  return outcome.exit_code();
}

}  // namespace hbf
