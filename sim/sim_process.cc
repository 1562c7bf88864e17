#include "sim/sim_process.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "common/boundary_stop.h"
#include "common/bus_params.h"
#include "common/channels.h"
#include "common/clock.h"
#include "common/files.h"
#include "common/lcm_bus.h"
#include "common/memory_monitor.h"
#include "common/process_main.h"
#include "common/signals.h"
#include "common/thread_priority.h"
#include "hbf/arbiter_status_t.hpp"
#include "hbf/episode_result_t.hpp"
#include "hbf/final_action_t.hpp"
#include "hbf/learner_status_t.hpp"
#include "hbf/ready_t.hpp"
#include "hbf/run_announce_t.hpp"
#include "hbf/run_end_t.hpp"
#include "hbf/step_t.hpp"
#include "plant/external_plant.h"
#include "run/episode_loop.h"
#include "run/member_absence.h"
#include "run/member_resources.h"
#include "run/member_watch.h"
#include "run/monitor_wakeup.h"
#include "run/outcome.h"
#include "run/publish_watch.h"
#include "run/realtime_report.h"
#include "run/results_files.h"
#include "run/run_folder.h"
#include "run/run_report.h"
#include "run/silence_watch.h"
#include "run/skipped_ticks.h"
#include "run/start_gate.h"
#include "run/step_exchange.h"
#include "run/tick_schedule.h"
#include "sim/env_factory.h"
#include "sim/experiment_schedule.h"
#include "sim/run_checkpointer.h"

namespace hbf {

namespace {

constexpr int64_t kAnnouncePeriodUs = 1'000'000;
constexpr int kPollMs = 20;
// A loop that did not come round for this long was stopped or starved.
constexpr int64_t kStallUs = 250'000;
// Copies sent of each unanswered message (episode end, episode result).
constexpr int kEndRepeats = 3;
// How long the members and the arbiter have to write their parts of a
// checkpoint set.
constexpr int64_t kCheckpointTimeoutUs = 60'000'000;
// How often hbf-sim looks at the machine's memory monitor between two ticks,
// and how near the next tick a wake-up would only crowd its chain
// (docs/real-time.md, "The machine's memory monitor").
constexpr int64_t kWakeupPollUs = 2'000;
constexpr int64_t kWakeupMarginUs = 1'000;

}  // namespace

class SimProcess::Impl : public EpisodeDriver {
 public:
  Impl(RunConfig config, Settings settings, std::optional<ResumePoint> resume)
      : config_(std::move(config)),
        settings_(std::move(settings)),
        effective_ini_(settings_.ToIni()),
        resume_(std::move(resume)) {}

  int Run();

 private:
  // Set-up.
  // run.env = external: waits for the plant and completes the config with
  // what it declared. False (the run folder written as failed) when none
  // joined.
  bool JoinPlant();
  // Serves the bus while the plant is awaited; false on a stop.
  bool ServePlantWait(int64_t timeout_us);
  void FailBeforeStart(const std::string& reason);
  void PrepareRunFolder();
  // A resumed run: its counters from the set, its files cut back to it.
  void RestoreFromSet();
  // Writes a whole-run checkpoint set after `episode` when one is due.
  void MaybeCheckpoint(int64_t episode, bool test);
  // Takes the set that follows `episode`; "" when it was committed, else
  // why not.
  std::string TakeSet(int64_t episode);
  // A stop signal (docs/resume.md, "Stopping a run"): true when the run
  // must stop now; false while none came or the run stops at the end of
  // the episode in progress with a set (the first Ctrl-C of a running run
  // with sets).
  bool StopNow();
  // At the boundary before `next_episode` after a deferred stop: the set
  // for it, unless it was just taken; the stop's words for the status.
  void StopAtBoundary(int64_t next_episode);
  void Subscribe();
  void WaitForPeers();

  // The experiment loop: one episode through the shared loop, and each of
  // its steps (EpisodeDriver).
  bool RunOneEpisode(int64_t episode, bool test);
  bool OnStep(const EpisodeStep& step, Eigen::VectorXd* action) override;
  step_t MakeStep(const EpisodeStep& step) const;
  void PublishStep(const step_t& msg);
  bool WaitForAction(Eigen::VectorXd* action);
  void CountDecision(const final_action_t& msg);
  void RecordAction(const Eigen::VectorXd& action, int64_t step, bool test,
                    bool safe, const char* source);

  // Real time (docs/real-time.md): the step at its tick, the action by the
  // deadline or the held one.
  void StartRealtime();
  bool OnRealtimeStep(const EpisodeStep& step, Eigen::VectorXd* action);
  // Ticks the plant skipped (its own clock or, for a plant process, the
  // states its sequence skipped).
  int64_t SkippedTicks() const;
  // Serves the bus until `until_us` (monotonic), or until the awaited
  // action arrived when `until_action`; false on a stop or a lost peer.
  bool ServeUntil(int64_t until_us, bool until_action);
  std::vector<MemberTiming> MemberTimings() const;
  // True (and the run's failure set) when no member is alive any more.
  bool NoMemberLeft(int64_t now_us);

  // Housekeeping while waiting.
  void Poll(int timeout_ms);
  // A gap in the sim's own loop (it was stopped or starved) is not the
  // others' silence.
  void CheckStall();
  void MaybeAnnounce(bool force = false);
  // Real time: wakes the run's processes (an extra announcement, which all
  // of them receive) when a sample of the machine's memory monitor is over
  // and the next tick, due at `next_tick_us`, is not too near (MonitorWakeup).
  void MaybeWakeAfterMonitor(int64_t next_tick_us);
  // How long a wait between two ticks may last: the wake-ups' poll, or the
  // loop's usual kPollMs without them.
  int64_t WaitSliceUs() const;
  // What the wake-ups do, or did, for the run's output.
  std::string DescribeMonitorWakeup() const;
  void MaybeProgress(bool force);
  void EndRun(const Outcome& outcome);
  // A completed run's outcome: "completed", or "completed, but" what
  // happened (members lost for a while, ticks skipped).
  Outcome CompletedOutcome() const;
  void WriteStatus(const std::string& status);
  // Prints the summary and writes summary.txt; returns the write error, or
  // "" when it was written.
  std::string PrintSummary(const Outcome& outcome) const;

  RunConfig config_;
  Settings settings_;
  std::string effective_ini_;
  std::optional<ResumePoint> resume_;
  std::unique_ptr<RunCheckpointer> checkpointer_;
  int64_t first_episode_ = 0;       // a resumed run's: its set
  int64_t resumes_ = 0;             // times this run was resumed, this one too
  std::string checkpoint_failure_;  // the first set that was not written
  int64_t last_set_taken_ = -1;     // the set last asked for (committed or not)
  std::string last_set_failure_;    // why it was not committed, "" if it was
  SimStopRule stop_rule_;
  std::string stop_detail_;   // what a deferred stop left, for the status
  std::vector<int8_t> live_;  // per member, the arbiter's latest status
  std::unique_ptr<Environment> env_;
  ExternalPlant* external_ = nullptr;  // env_, when it is a plant process
  std::unique_ptr<LcmBus> bus_;
  std::unique_ptr<StartGate> start_gate_;
  std::unique_ptr<StepExchange> exchange_;
  MemberWatch members_{0};
  ExperimentSchedule schedule_;

  // Run state.
  int8_t phase_ = run_announce_t::WAITING;
  int64_t announce_seq_ = 0;
  PeriodicTimer announce_timer_{kAnnouncePeriodUs};
  StallDetector stall_{kStallUs};
  int64_t stalled_us_ = 0;  // hbf-sim did not run, while the run ran
  int64_t start_us_ = 0;
  int64_t step_ = 0;  // next step_t.step
  int64_t episode_ = 0;
  RunTally tally_;
  int64_t last_progress_us_ = 0;
  int64_t training_from_ = 0;  // the learning step the first member trains at
  StepRate step_rate_;         // the progress line's steps/s (from it on)
  std::string failure_;

  // What the arbiter said.
  DecisionTotals decisions_;  // of the run (a resumed run's go on)
  std::unique_ptr<MemberAbsence> absence_;  // members the run went on without
  PublishWatch publish_watch_;

  // Output files.
  std::unique_ptr<RunFolder> folder_;
  std::unique_ptr<ResultsFiles> results_;
  std::unique_ptr<CsvWriter> actions_csv_;

  // Real time.
  std::string priority_;        // what the scheduler granted (real time)
  std::string memory_monitor_;  // the machine's, "" when none (real time)
  std::unique_ptr<MemoryMonitorWatch> monitor_watch_;  // when one runs
  // Wakes the run's processes after each of its samples (its own watch:
  // monitor_watch_ marks the ticks).
  std::unique_ptr<MemoryMonitorWatch> wakeup_watch_;
  std::unique_ptr<MonitorWakeup> monitor_wakeup_;
  int64_t last_wakeup_us_ = -1;  // when it last woke the run (monotonic)
  int64_t last_tick_us_ = -1;    // when the last step went out
  std::unique_ptr<TickSchedule> ticks_;
  int64_t deadline_us_ = 0;  // the awaited final action's (monotonic)
  std::unique_ptr<RealtimeReport> realtime_;
  Eigen::VectorXd held_action_;          // the action executed at the last step
  int64_t action_arrived_us_ = 0;        // when the awaited action came
  Eigen::VectorXd safe_action_;          // zero, clamped into the bounds
  std::vector<int64_t> late_proposals_;  // per member (arbiter status)
  std::vector<int64_t> member_updates_;  // per member (learner heartbeats)
  std::vector<int64_t> member_owed_;     // updates the ratio asks for
};

SimProcess::SimProcess(RunConfig config, Settings settings,
                       std::optional<ResumePoint> resume)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(settings),
                                   std::move(resume))) {}

SimProcess::~SimProcess() = default;

int SimProcess::Run() { return impl_->Run(); }

bool SimProcess::Impl::ServePlantWait(int64_t timeout_us) {
  CheckStall();
  MaybeAnnounce();
  // A plant process keeps its own clock: its next state is due a period
  // after the last one came.
  if (external_ && external_->state_heard_us() > 0) {
    MaybeWakeAfterMonitor(external_->state_heard_us() + WallPeriodUs(config_));
  }
  bus_->HandleTimeoutUs(std::min(timeout_us, WaitSliceUs()));
  CheckStall();
  return !StopNow();
}

bool SimProcess::Impl::JoinPlant() {
  PlantSession::Options options;
  options.run_id = config_.run_id;
  options.plant_name = config_.plant_name;
  options.realtime = config_.realtime;
  options.resend_us = static_cast<int64_t>(config_.resend_ms * 1000);
  options.timeout_us = static_cast<int64_t>(config_.plant_timeout_s * 1e6);
  auto plant = std::make_unique<ExternalPlant>(
      bus_.get(), options,
      [this](int64_t timeout_us) { return ServePlantWait(timeout_us); },
      "[sim]");
  external_ = plant.get();
  env_ = std::move(plant);
  std::fprintf(stderr, "[sim] run %lld: waiting for %s on %s\n",
               static_cast<long long>(config_.run_id),
               config_.plant_name.empty()
                   ? "a plant (any name)"
                   : ("plant " + config_.plant_name).c_str(),
               bus_->url().c_str());
  try {
    external_->Join(
        MonotonicMicros() + static_cast<int64_t>(config_.start_timeout_s * 1e6),
        "run.start_timeout_s");
    const EnvSpec& spec = env_->Spec();
    if (config_.realtime && config_.control_period_ms <= 0) {
      // The plant's control step, announced like an environment's.
      settings_.Set("run.control_period_ms",
                    FormatExact(spec.control_step_s * 1000));
      config_ = ResolveRunConfig(&settings_);
      effective_ini_ = settings_.ToIni();
    }
  } catch (const std::exception& e) {
    // No plant, a stop, or a plant whose period the real-time keys cannot
    // take (a ConfigError): the run fails before it started.
    FailBeforeStart(StopRequested() ? "stopped while waiting for the plant"
                                    : e.what());
    return false;
  }
  const EnvSpec& spec = env_->Spec();
  const plant_spec_t& declared = external_->session().spec();
  std::fprintf(
      stderr,
      "[sim] plant %s joined: action %d, state %d, observation %d "
      "(%s, %d network inputs), control step %s ms, time limit %d "
      "steps\n",
      spec.name.c_str(), spec.action_dim, spec.state_dim, spec.observation_dim,
      declared.encoding == plant_spec_t::ENCODE_RAW ? "encoded by hbf-sim"
                                                    : "already encoded",
      spec.encoded_dim, FormatShort(spec.control_step_s * 1000).c_str(),
      spec.max_episode_steps);
  if (config_.realtime) {
    external_->SetTickPeriodUs(WallPeriodUs(config_));
  }
  const std::string warning = CheckMemberMemory(
      config_, spec.encoded_dim, spec.action_dim, PhysicalMemoryBytes());
  if (!warning.empty()) {
    std::fprintf(stderr, "[sim] warning: %s\n", warning.c_str());
  }
  return true;
}

void SimProcess::Impl::FailBeforeStart(const std::string& reason) {
  const Outcome failed = Outcome::Failed(reason);
  std::fprintf(stderr, "[sim] %s\n", reason.c_str());
  folder_ = std::make_unique<RunFolder>(config_.out);
  folder_->WriteConfig(effective_ini_, settings_.config_files());
  folder_->WriteVersions(config_.env, config_.env_options);
  WriteStatus(failed.status_line());
  WriteFileAtomically(config_.out + "/summary.txt",
                      "[sim] run " + std::to_string(config_.run_id) +
                          " failed before it started: " + reason +
                          "\n[sim] files: " + config_.out + "\n");
  // Whoever joined already hears that the run is over.
  EndRun(failed);
}

void SimProcess::Impl::PrepareRunFolder() {
  if (resume_) {
    // Its config.ini and versions.txt stay as the run wrote them.
    folder_ = std::make_unique<RunFolder>(config_.out, RunFolder::Resumed{});
    RestoreFromSet();
    WriteStatus("running");
  } else {
    folder_ = std::make_unique<RunFolder>(config_.out);
    WriteStatus("running");
    folder_->WriteConfig(effective_ini_, settings_.config_files());
    folder_->WriteVersions(config_.env, config_.env_options);
  }
  const CsvWriter::Mode mode =
      resume_ ? CsvWriter::Mode::kAppend : CsvWriter::Mode::kTruncate;
  results_ = std::make_unique<ResultsFiles>(config_.out, resume_.has_value());
  if (config_.record_actions) {
    std::vector<std::string> header = {"step", "test", "safe"};
    for (int i = 0; i < env_->Spec().action_dim; ++i) {
      header.push_back("a" + std::to_string(i));
    }
    // Real time: where the executed action came from (final, held, safe).
    if (config_.realtime) header.push_back("source");
    actions_csv_ =
        std::make_unique<CsvWriter>(config_.out + "/actions.csv", header, mode);
  }
  if (config_.checkpoint_every_episodes > 0 && !external_) {
    RunCheckpointer::Options options;
    options.run_folder = config_.out;
    options.run_id = config_.run_id;
    options.observation_dim = env_->Spec().encoded_dim;
    options.action_dim = env_->Spec().action_dim;
    options.num_members = config_.num_members();
    options.every_episodes = config_.checkpoint_every_episodes;
    options.resend_us = static_cast<int64_t>(config_.resend_ms * 1000);
    options.timeout_us = kCheckpointTimeoutUs;
    checkpointer_ = std::make_unique<RunCheckpointer>(
        bus_.get(), options, resume_ ? &resume_->manifest : nullptr);
  }
}

void SimProcess::Impl::RestoreFromSet() {
  const SimCheckpoint& state = resume_->state;
  const std::string& out = config_.out;
  // The rows written after the set are redone: cut them back first.
  CutCsvRows(out + "/episodes.csv", "episode", state.set);
  KeepCsvRows(out + "/results.csv",
              static_cast<int64_t>(state.tally.test_returns.size()));
  // The arbiter and the learners cut their own files (they may keep them
  // in folders of their own).
  CutCsvRows(out + "/actions.csv", "step", state.next_step);
  CutCsvRows(out + "/ticks.csv", "step", state.next_step);
  CutCsvRows(out + "/realtime.csv", "episode", state.set);
  env_->start_state_rng()->SetState(state.env_rng);
  first_episode_ = state.set;
  step_ = state.next_step;
  tally_ = state.tally;
  decisions_ = state.decisions;
  resumes_ = state.resumes + 1;
  std::fprintf(stderr,
               "[sim] resuming run %lld from checkpoint set %lld: episode "
               "%lld, %lld learning steps, %lld transitions (resume %lld)\n",
               static_cast<long long>(config_.run_id),
               static_cast<long long>(state.set),
               static_cast<long long>(state.set),
               static_cast<long long>(state.tally.learning_steps),
               static_cast<long long>(state.transitions),
               static_cast<long long>(resumes_));
  for (const std::string& why : resume_->passed_over) {
    std::fprintf(stderr, "[sim] passed over a newer set: %s\n", why.c_str());
  }
}

void SimProcess::Impl::MaybeCheckpoint(int64_t episode, bool test) {
  if (!checkpointer_ || !checkpointer_->Due(test, tally_.learning_episodes)) {
    return;
  }
  const std::string failure = TakeSet(episode);
  if (!failure.empty() && checkpoint_failure_.empty()) {
    checkpoint_failure_ = failure;
  }
}

bool SimProcess::Impl::StopNow() {
  const bool now = stop_rule_.StopNow(
      ReadStopSignals(),
      phase_ == run_announce_t::RUNNING && checkpointer_ && failure_.empty());
  if (stop_rule_.TakeNewlyDeferred()) {
    std::fprintf(stderr,
                 "[sim] stop (signal %d): the run stops at the end of episode "
                 "%lld (step %lld now) with a whole-run set, to resume from "
                 "it; stop again to stop at once (from the previous set)\n",
                 StopSignal(), static_cast<long long>(episode_),
                 static_cast<long long>(step_));
    MaybeAnnounce(/*force=*/true);  // phase STOPPING: the others follow
  }
  return now;
}

void SimProcess::Impl::StopAtBoundary(int64_t next_episode) {
  if (next_episode == first_episode_) {
    // Nothing ran since the run started or resumed.
    stop_detail_ = resume_ ? "before an episode ran; set " +
                                 std::to_string(resume_->manifest.set) +
                                 " still holds the run"
                           : "before its first episode";
    return;
  }
  // The set of this boundary, unless the periodic one was just taken.
  if (last_set_taken_ != next_episode) {
    const std::string failure = TakeSet(next_episode - 1);
    if (!failure.empty() && checkpoint_failure_.empty()) {
      checkpoint_failure_ = failure;
    }
  }
  stop_detail_ = "at the end of episode " + std::to_string(next_episode - 1);
  stop_detail_ += last_set_failure_.empty()
                      ? ", set " + std::to_string(next_episode) + " written"
                      : ", but its set could not be written (" +
                            last_set_failure_ +
                            "); the previous set holds the run";
}

std::string SimProcess::Impl::TakeSet(int64_t episode) {
  last_set_taken_ = episode + 1;
  SimCheckpoint state;
  state.run_id = static_cast<int64_t>(config_.run_id);
  state.set = episode + 1;
  state.next_step = step_;
  state.tally = tally_;
  state.env_rng = env_->start_state_rng()->GetState();
  state.wall_s = (MonotonicMicros() - start_us_) * 1e-6;
  state.decisions = decisions_;
  state.resumes = resumes_;
  // The members the arbiter waits for: a lost one has no part to write.
  std::vector<int> members;
  for (int m = 0; m < config_.num_members(); ++m) {
    if (live_.empty() || live_[static_cast<size_t>(m)] != 0) {
      members.push_back(m);
    }
  }
  const std::string failure = checkpointer_->Take(
      state, members, step_ - 1,
      [this] {
        CheckStall();
        MaybeAnnounce();
        bus_->HandleTimeout(kPollMs);
        return !StopNow();
      },
      [this](int m) {
        return live_.empty() || live_[static_cast<size_t>(m)] != 0;
      });
  // Real time: the plant's clock waited for the set between two episodes
  // (no tick was due); it goes on a period from now.
  if (ticks_) ticks_->Restart(MonotonicMicros() + WallPeriodUs(config_));
  last_set_failure_ = failure;
  return failure;
}

void SimProcess::Impl::WriteStatus(const std::string& status) {
  folder_->WriteStatus(status);
}

void SimProcess::Impl::Subscribe() {
  bus_->Subscribe<ready_t>(kReadyChannel,
                           [this](const ready_t& msg, const std::string&) {
                             if (start_gate_->OnReady(msg)) {
                               exchange_->HeardArbiter(MonotonicMicros());
                             }
                           });
  bus_->Subscribe<arbiter_status_t>(
      kArbiterStatusChannel,
      [this](const arbiter_status_t& msg, const std::string&) {
        exchange_->HeardArbiter(MonotonicMicros());
        start_gate_->OnArbiterStatus(msg);
        members_.OnArbiterStatus(msg, MonotonicMicros());
        if (msg.num_members == config_.num_members() &&
            msg.late.size() == late_proposals_.size()) {
          late_proposals_ = msg.late;
        }
        if (msg.num_members == config_.num_members() &&
            static_cast<int>(msg.live.size()) == config_.num_members()) {
          live_ = msg.live;
        }
      });
  // The final action is the control path: read by this thread itself.
  bus_->SubscribeDirect<final_action_t>(
      kActionChannel, [this](const final_action_t& msg, const std::string&) {
        const int64_t now = MonotonicMicros();
        if (config_.realtime && exchange_->awaiting() && now > deadline_us_) {
          // Real time: it came after the deadline (the wait noticed it only
          // now): late, never applied.
          exchange_->Expire();
        }
        if (exchange_->OnAction(msg, now)) action_arrived_us_ = now;
      });
  if (!config_.realtime) return;
  bus_->Subscribe<learner_status_t>(
      kLearnerStatusChannelPattern,
      [this](const learner_status_t& msg, const std::string&) {
        if (msg.member < 0 || msg.member >= config_.num_members()) return;
        const size_t m = static_cast<size_t>(msg.member);
        const DdpgConfig& d = config_.members[m].ddpg;
        member_updates_[m] = msg.updates;
        member_owed_[m] =
            config_.members[m].learning
                ? OwedUpdates(msg.transitions, d.observation_steps,
                              d.replay_steps, d.batch_size)
                : 0;
      });
}

void SimProcess::Impl::CheckStall() {
  if (const int64_t gap = stall_.Tick(MonotonicMicros())) {
    // hbf-sim was stopped or starved: the arbiter's silence meanwhile is
    // not the arbiter's.
    if (exchange_) exchange_->Paused(gap);
    if (phase_ == run_announce_t::RUNNING) stalled_us_ += gap;
    members_.Paused(gap);
    if (external_) external_->Paused(gap);
  }
}

void SimProcess::Impl::Poll(int timeout_ms) {
  CheckStall();
  const BusCounters& c = bus_->counters();
  const PublishWatch::Report report = publish_watch_.Tick(
      MonotonicMicros(), c.published.load(), c.publish_errors.load());
  if (report.kind != PublishWatch::Report::Kind::kNone) {
    std::fprintf(
        stderr, "[sim] %s\n",
        PublishWatch::Describe(report, bus_->LastPublishError()).c_str());
  }
  const int64_t until = MonotonicMicros() + int64_t{timeout_ms} * 1000;
  do {
    MaybeAnnounce();
    const int64_t left_ms = (until - MonotonicMicros()) / 1000;
    if (bus_->HandleTimeout(static_cast<int>(
            std::max<int64_t>(0, std::min<int64_t>(left_ms, kPollMs)))) == 0 &&
        left_ms <= 0) {
      break;
    }
    if (exchange_->arrived()) break;
  } while (MonotonicMicros() < until && !StopNow());
  // Stopped inside the wait (SIGSTOP): the gap must be known before the
  // caller judges the arbiter's silence.
  CheckStall();
}

void SimProcess::Impl::MaybeAnnounce(bool force) {
  // A plant process is described only once it has joined.
  if (!env_ || (external_ && !external_->session().joined())) return;
  if (!announce_timer_.Due(MonotonicMicros(), force)) return;
  const EnvSpec& spec = env_->Spec();
  run_announce_t msg{};
  msg.utime = WallMicros();
  msg.run_id = config_.run_id;
  msg.seq = announce_seq_++;
  // STOPPING tells the others that the Ctrl-C they got too ends the run at
  // the episode's end, after a set.
  msg.phase = phase_ == run_announce_t::RUNNING && stop_rule_.at_boundary()
                  ? run_announce_t::STOPPING
                  : phase_;
  // A plant process is named by its own name: external:NAME.
  msg.env =
      external_ ? std::string(kExternalEnv) + ":" + spec.name : config_.env;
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
  msg.steps_done = tally_.learning_steps;
  msg.resume_set = resume_ ? resume_->manifest.set : -1;
  msg.resume_transitions = resume_ ? resume_->manifest.transitions : 0;
  bus_->Publish(kRunChannel, msg);
}

void SimProcess::Impl::MaybeWakeAfterMonitor(int64_t next_tick_us) {
  if (!monitor_wakeup_) return;
  const bool ran = wakeup_watch_->RanSinceLastAsked();
  const int64_t now = MonotonicMicros();
  if (monitor_wakeup_->Check(ran, now, next_tick_us)) {
    MaybeAnnounce(/*force=*/true);
    last_wakeup_us_ = now;
  }
}

int64_t SimProcess::Impl::WaitSliceUs() const {
  return monitor_wakeup_ ? monitor_wakeup_->poll_us() : int64_t{kPollMs} * 1000;
}

std::string SimProcess::Impl::DescribeMonitorWakeup() const {
  if (!monitor_wakeup_) {
    return "hbf-sim does not wake the run's processes after the monitor's "
           "samples (run.monitor_wakeup = false)";
  }
  const int64_t woken = monitor_wakeup_->wakeups();
  const int64_t too_late = monitor_wakeup_->too_late();
  if (woken + too_late == 0) {
    return "hbf-sim wakes the run's processes after each of the monitor's "
           "samples, between two ticks (run.monitor_wakeup)";
  }
  return "hbf-sim woke the run's processes after " + std::to_string(woken) +
         " of the monitor's samples; " + std::to_string(too_late) +
         " ended too near a tick (run.monitor_wakeup)";
}

void SimProcess::Impl::WaitForPeers() {
  const int n = config_.num_members();
  std::fprintf(stderr,
               "[sim] run %lld: %s, %d members, strategy %s; waiting for the "
               "members and the arbiter on %s\n",
               static_cast<long long>(config_.run_id), config_.env.c_str(), n,
               config_.strategy.name.c_str(), bus_->url().c_str());
  MaybeAnnounce(true);
  while (!StopRequested()) {
    Poll(100);
    const StartGate::Verdict verdict = start_gate_->Check(MonotonicMicros());
    if (verdict == StartGate::Verdict::kStart) break;
    if (verdict == StartGate::Verdict::kNoArbiter) {
      throw std::runtime_error(
          "no arbiter joined within run.start_timeout_s = " +
          FormatShort(config_.start_timeout_s) + " s");
    }
    if (verdict == StartGate::Verdict::kStartWithoutSome) {
      std::fprintf(stderr,
                   "[sim] start timeout: starting with %d of %d members "
                   "(absent: %s)\n",
                   start_gate_->members_ready(), n,
                   start_gate_->Absent().c_str());
      break;
    }
  }
  if (!StopRequested() && start_gate_->members_ready() == n) {
    std::fprintf(stderr, "[sim] all %d members and the arbiter are ready\n", n);
  }
}

bool SimProcess::Impl::WaitForAction(Eigen::VectorXd* action) {
  while (true) {
    if (StopNow()) return false;
    Poll(kPollMs);
    const int64_t now = MonotonicMicros();
    const StepExchange::Wait wait = exchange_->Poll(now);
    // The arbiter answers at once when it waits for nobody: without this
    // the run would race to its end on safe actions.
    if (NoMemberLeft(now)) return false;
    if (wait == StepExchange::Wait::kArrived) break;
    if (wait == StepExchange::Wait::kResend) {
      step_t repeat = exchange_->last_step();
      repeat.utime = WallMicros();
      bus_->Publish(kStepChannel, repeat);
    }
    if (wait == StepExchange::Wait::kArbiterLost) {
      failure_ = "arbiter lost: silent for " +
                 FormatShort(exchange_->arbiter_silent_s(now), 3) +
                 " s while step " +
                 std::to_string(exchange_->last_step().step) + " waited";
      return false;
    }
  }
  const final_action_t& msg = exchange_->action();
  CountDecision(msg);
  exchange_->Apply(action);
  RecordAction(*action, msg.step, msg.test, msg.safe_action, nullptr);
  return true;
}

void SimProcess::Impl::CountDecision(const final_action_t& msg) {
  if (msg.safe_action) decisions_.safe_actions++;
  decisions_.missing_member_steps += msg.num_missing;
  if (msg.num_members == config_.num_members()) {
    absence_->OnDecision(msg.received);
  }
  if (!msg.test) {
    decisions_.learning_steps++;
    for (int id : msg.active) {
      if (id >= 0 && id < static_cast<int>(decisions_.active_count.size())) {
        decisions_.active_count[static_cast<size_t>(id)]++;
      }
    }
  }
}

void SimProcess::Impl::RecordAction(const Eigen::VectorXd& action, int64_t step,
                                    bool test, bool safe, const char* source) {
  if (!actions_csv_) return;
  std::vector<std::string> row = {std::to_string(step), test ? "1" : "0",
                                  safe ? "1" : "0"};
  for (int i = 0; i < action.size(); ++i) row.push_back(FormatExact(action[i]));
  if (source != nullptr) row.push_back(source);
  actions_csv_->WriteRow(row);
}

step_t SimProcess::Impl::MakeStep(const EpisodeStep& step) const {
  const EnvSpec& spec = env_->Spec();
  const Eigen::VectorXd state = env_->State();
  step_t msg{};
  msg.utime = WallMicros();
  msg.run_id = config_.run_id;
  msg.step = step_;
  msg.episode = static_cast<int32_t>(episode_);
  msg.episode_step = step.episode_step;
  msg.test = step.test;
  msg.needs_action = step.needs_action;
  msg.observation_dim = spec.encoded_dim;
  msg.state_dim = spec.state_dim;
  msg.action_dim = spec.action_dim;
  msg.has_transition = step.has_transition;
  if (step.has_transition) {
    msg.prev_observation.assign(
        step.prev_observation->data(),
        step.prev_observation->data() + spec.encoded_dim);
    msg.prev_action.assign(step.prev_action->data(),
                           step.prev_action->data() + spec.action_dim);
  } else {
    msg.prev_observation.assign(static_cast<size_t>(spec.encoded_dim), 0.f);
    msg.prev_action.assign(static_cast<size_t>(spec.action_dim), 0.f);
  }
  msg.reward = step.reward;
  msg.absorbing = step.absorbing;
  msg.timeout = step.timeout;
  msg.observation.assign(step.observation->data(),
                         step.observation->data() + spec.encoded_dim);
  msg.state.assign(state.data(), state.data() + spec.state_dim);
  return msg;
}

void SimProcess::Impl::PublishStep(const step_t& msg) {
  bus_->Publish(kStepChannel, msg);
  if (!msg.needs_action) {
    // An episode end is not answered, so it cannot be repeated on demand:
    // send it again so that one lost datagram does not cost the learners
    // the episode's last transition (receivers drop the duplicates).
    for (int i = 1; i < kEndRepeats; ++i) bus_->Publish(kStepChannel, msg);
  }
  exchange_->Sent(msg, MonotonicMicros());
  if (checkpointer_) checkpointer_->Record(msg);
  step_++;
}

bool SimProcess::Impl::OnStep(const EpisodeStep& step,
                              Eigen::VectorXd* action) {
  if (step.has_transition && !step.test) tally_.learning_steps++;
  if (config_.realtime) return OnRealtimeStep(step, action);
  PublishStep(MakeStep(step));
  if (!step.needs_action) return true;
  if (!WaitForAction(action)) return false;
  if (step.has_transition) MaybeProgress(false);
  return true;
}

void SimProcess::Impl::StartRealtime() {
  const int64_t period = WallPeriodUs(config_);
  const int64_t deadline = WallActionDeadlineUs(config_);
  std::fprintf(stderr,
               "[sim] real time: a tick every %s ms (control period %s ms, "
               "time scale %s), final actions due %s ms after the tick; tick "
               "thread %s\n",
               FormatShort(period * 1e-3).c_str(),
               FormatShort(config_.control_period_ms).c_str(),
               FormatShort(config_.time_scale).c_str(),
               FormatShort(deadline * 1e-3).c_str(), priority_.c_str());
  const MemoryMonitors monitors = FindMemoryMonitors();
  memory_monitor_ = monitors.Describe();
  if (!memory_monitor_.empty()) {
    std::fprintf(stderr, "[sim] real time: %s\n", memory_monitor_.c_str());
    monitor_watch_ = std::make_unique<MemoryMonitorWatch>(monitors.pids);
    if (config_.monitor_wakeup) {
      wakeup_watch_ = std::make_unique<MemoryMonitorWatch>(monitors.pids);
      monitor_wakeup_ =
          std::make_unique<MonitorWakeup>(kWakeupPollUs, kWakeupMarginUs);
    }
    std::fprintf(stderr, "[sim] real time: %s\n",
                 DescribeMonitorWakeup().c_str());
  }
  ticks_ = std::make_unique<TickSchedule>(period, deadline);
  const EnvSpec& spec = env_->Spec();
  safe_action_ = Eigen::VectorXd::Zero(spec.action_dim)
                     .cwiseMax(spec.action_min)
                     .cwiseMin(spec.action_max);
  held_action_ = safe_action_;
  const size_t n = static_cast<size_t>(config_.num_members());
  late_proposals_.assign(n, 0);
  member_updates_.assign(n, 0);
  member_owed_.assign(n, 0);
}

std::vector<MemberTiming> SimProcess::Impl::MemberTimings() const {
  std::vector<MemberTiming> members(late_proposals_.size());
  for (size_t m = 0; m < members.size(); ++m) {
    members[m].late_proposals = late_proposals_[m];
    members[m].updates = member_updates_[m];
    members[m].owed_updates = member_owed_[m];
  }
  return members;
}

bool SimProcess::Impl::NoMemberLeft(int64_t now_us) {
  if (!members_.AllLost(now_us)) return false;
  failure_ = "no member left: none has been alive for " +
             FormatShort(members_.absent_s(now_us), 3) +
             " s (the arbiter's view) at step " +
             std::to_string(exchange_->last_step().step);
  return true;
}

bool SimProcess::Impl::ServeUntil(int64_t until_us, bool until_action) {
  while (!StopNow()) {
    CheckStall();
    int64_t now = MonotonicMicros();
    if (until_action && exchange_->arrived()) return true;
    if (now >= until_us) return true;
    if (NoMemberLeft(now)) return false;
    if (exchange_->arbiter_silent_s(now) > config_.peer_timeout_s) {
      failure_ = "arbiter lost: silent for " +
                 FormatShort(exchange_->arbiter_silent_s(now), 3) +
                 " s at step " + std::to_string(exchange_->last_step().step);
      return false;
    }
    MaybeAnnounce();
    // Between two ticks (the one due at `until_us`).
    if (!until_action) MaybeWakeAfterMonitor(until_us);
    now = MonotonicMicros();
    const int64_t wait_us = std::min<int64_t>(
        until_us - now, until_action ? int64_t{kPollMs} * 1000 : WaitSliceUs());
    if (until_action && config_.realtime) {
      // Within a real-time step only the final action wakes the tick
      // thread; statuses wait the few milliseconds to the deadline.
      bus_->HandleControlTimeoutUs(wait_us);
    } else {
      bus_->HandleTimeoutUs(wait_us);
    }
  }
  return false;
}

int64_t SimProcess::Impl::SkippedTicks() const {
  return external_ ? external_->session().counters().lost : ticks_->skipped();
}

bool SimProcess::Impl::OnRealtimeStep(const EpisodeStep& step,
                                      Eigen::VectorXd* action) {
  // The plant's clock: the step goes out at its tick, not when the last
  // one was decided. A plant process keeps its own: its state has just
  // come, at its tick.
  if (!external_ && !ServeUntil(ticks_->NextDue(MonotonicMicros()), false)) {
    return false;
  }
  if (!step.needs_action) {
    // An episode end executes nothing: it goes out at once.
    PublishStep(MakeStep(step));
    return true;
  }
  int64_t lateness = 0;
  if (external_) {
    lateness = external_->tick_late_us();
    deadline_us_ = external_->state_heard_us() + WallActionDeadlineUs(config_);
  } else {
    lateness = ticks_->Fire(MonotonicMicros());
    deadline_us_ = ticks_->deadline_us();
  }
  step_t msg = MakeStep(step);
  const bool test = msg.test;
  PublishStep(msg);
  const int64_t published_us = MonotonicMicros();
  if (!ServeUntil(deadline_us_, true)) return false;
  ActionSource source;
  int64_t latency_us = -1;
  bool safe = false;
  if (exchange_->arrived()) {
    latency_us = action_arrived_us_ - published_us;
    const final_action_t& decided = exchange_->action();
    CountDecision(decided);
    // An unusable final action (counted bad) is replaced by the safe one.
    source = exchange_->Apply(action) == StepExchange::Applied::kGood
                 ? ActionSource::kFinal
                 : ActionSource::kSafe;
    safe = decided.safe_action || source == ActionSource::kSafe;
  } else {
    // Missed: the plant moves on with the action it already has; the
    // late final action is never applied to this or a later step.
    exchange_->Expire();
    const bool first = step.episode_step == 0;
    *action = first ? safe_action_ : held_action_;
    source = first ? ActionSource::kSafe : ActionSource::kHeld;
    safe = first;
  }
  held_action_ = *action;
  // A plant process gets the action only when it was decided in time;
  // otherwise it holds its previous one by itself.
  if (external_) external_->SetNextActionFresh(source != ActionSource::kHeld);
  // Read once the step is decided, not before it goes out: a run of the
  // monitor since the last tick is one before this one's chain.
  const bool monitor_ran =
      monitor_watch_ && monitor_watch_->RanSinceLastAsked();
  // A wake-up since the last tick went out: how long before this one.
  const int64_t wakeup_lead_us =
      last_wakeup_us_ > last_tick_us_ ? published_us - last_wakeup_us_ : -1;
  last_tick_us_ = published_us;
  realtime_->OnTick({msg.step, episode_, test, lateness, latency_us, source,
                     published_us, monitor_ran, wakeup_lead_us});
  RecordAction(*action, msg.step, test, safe, ActionSourceName(source));
  if (step.has_transition) MaybeProgress(false);
  return true;
}

bool SimProcess::Impl::RunOneEpisode(int64_t episode, bool test) {
  episode_ = episode;
  const EpisodeOutcome outcome =
      RunEpisode(env_.get(), test, /*float32_wire=*/true, this);
  if (!outcome.finished) return false;
  tally_.Add(test, outcome);
  const double wall_s = (MonotonicMicros() - start_us_) * 1e-6;
  results_->Write(episode, test, outcome, tally_, wall_s);
  if (realtime_) {
    realtime_->OnLateActions(exchange_->late_actions());
    realtime_->EndEpisode(episode, test, MemberTimings(), SkippedTicks());
  }
  episode_result_t result{};
  result.utime = WallMicros();
  result.run_id = config_.run_id;
  result.episode = static_cast<int32_t>(episode);
  result.test = test;
  result.steps = outcome.steps;
  result.episode_return = outcome.episode_return;
  result.absorbed = outcome.absorbed;
  result.learning_episodes = static_cast<int32_t>(tally_.learning_episodes);
  result.learning_steps = tally_.learning_steps;
  result.wall_s = wall_s;
  for (int i = 0; i < kEndRepeats; ++i) bus_->Publish(kEpisodeChannel, result);
  MaybeProgress(test);
  return true;
}

void SimProcess::Impl::MaybeProgress(bool force) {
  if (!config_.progress) return;
  const int64_t now = MonotonicMicros();
  const double elapsed_s = (now - start_us_) * 1e-6;
  step_rate_.Add(elapsed_s, tally_.learning_steps);
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const int64_t period = tty ? 500'000 : 10'000'000;
  if (!force && now - last_progress_us_ < period) return;
  last_progress_us_ = now;
  std::string line = ProgressLine(tally_, config_.steps, elapsed_s,
                                  step_rate_.Recent(), training_from_);
  if (realtime_) {
    char text[96];
    std::snprintf(text, sizeof(text), " | missed %lld | p99 latency %.2f ms",
                  static_cast<long long>(realtime_->missed()),
                  realtime_->RecentLatencyP99() * 1e-3);
    line += text;
  }
  if (tty) {
    std::fprintf(stderr, "\r%-110s", line.c_str());
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

Outcome SimProcess::Impl::CompletedOutcome() const {
  std::vector<std::string> incidents;
  bool not_as_asked = false;
  if (absence_->any()) {
    incidents.push_back(absence_->Describe());
    not_as_asked = true;
  }
  if (config_.realtime) {
    const hbf::SkippedTicks skipped{SkippedTicks(), stalled_us_,
                                    external_ != nullptr};
    if (skipped.skipped > 0) incidents.push_back(skipped.Describe());
    not_as_asked = not_as_asked || skipped.Fail(config_.max_skipped_ticks);
  }
  if (!checkpoint_failure_.empty()) {
    // Asked for, not done: a resume would have to go back further.
    incidents.push_back(checkpoint_failure_);
    not_as_asked = true;
  }
  if (incidents.empty()) return Outcome::Completed();
  std::string why = incidents[0];
  for (size_t i = 1; i < incidents.size(); ++i) why += "; " + incidents[i];
  return Outcome::CompletedBut(why, not_as_asked);
}

void SimProcess::Impl::EndRun(const Outcome& outcome) {
  phase_ = run_announce_t::ENDING;
  run_end_t msg{};
  msg.run_id = config_.run_id;
  msg.status = outcome.run_end_status();
  msg.reason = outcome.reason;
  msg.learning_steps = tally_.learning_steps;
  msg.episodes = static_cast<int32_t>(tally_.episodes);
  // Sent a few times: a lost end message must not leave a process waiting.
  for (int i = 0; i < 3; ++i) {
    msg.utime = WallMicros();
    bus_->Publish(kRunEndChannel, msg);
    MaybeAnnounce(true);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (external_) external_->Stop();
}

std::string SimProcess::Impl::PrintSummary(const Outcome& outcome) const {
  const double elapsed = (MonotonicMicros() - start_us_) * 1e-6;
  std::string summary;
  const size_t n = tally_.test_returns.size();
  const size_t window = std::min<size_t>(10, n);
  const double end_performance = tally_.EndPerformance(10);
  int best = -1;
  for (size_t m = 0; m < decisions_.active_count.size(); ++m) {
    if (best < 0 || decisions_.active_count[m] >
                        decisions_.active_count[static_cast<size_t>(best)]) {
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
      static_cast<long long>(tally_.learning_steps),
      static_cast<long long>(tally_.episodes), n,
      FormatDuration(elapsed).c_str(),
      elapsed > 0 ? tally_.learning_steps / elapsed : 0.0, window,
      window > 0 ? FormatShort(end_performance, 6).c_str() : "-");
  summary += text;
  if (!outcome.completed()) summary += "[sim] " + outcome.status_line() + "\n";
  if (best >= 0 && decisions_.learning_steps > 0) {
    std::snprintf(text, sizeof(text),
                  "[sim] most often in the active set: member %d, %.1f%% of "
                  "learning steps\n",
                  best,
                  100.0 * decisions_.active_count[static_cast<size_t>(best)] /
                      decisions_.learning_steps);
    summary += text;
  }
  std::snprintf(text, sizeof(text),
                "[sim] safe actions %lld, member-steps missing %lld, bad "
                "actions %lld, stale actions %lld, steps resent %lld; bus: "
                "%lld undecodable, %lld foreign-run, %lld unauthenticated, "
                "%lld publish errors\n",
                static_cast<long long>(decisions_.safe_actions),
                static_cast<long long>(decisions_.missing_member_steps),
                static_cast<long long>(exchange_->bad_actions()),
                static_cast<long long>(exchange_->stale_actions()),
                static_cast<long long>(exchange_->resent_steps()),
                static_cast<long long>(bus_->counters().decode_errors.load()),
                static_cast<long long>(bus_->counters().foreign_run.load()),
                static_cast<long long>(bus_->counters().unauthenticated.load()),
                static_cast<long long>(bus_->counters().publish_errors.load()));
  summary += text;
  if (realtime_) {
    if (!memory_monitor_.empty()) {
      summary += "[sim] real time: " + memory_monitor_ + "\n";
      summary += "[sim] real time: " + DescribeMonitorWakeup() + "\n";
    }
    summary += realtime_->Summary(MemberTimings(), SkippedTicks(),
                                  exchange_->late_actions());
  }
  if (external_) summary += "[sim] " + external_->Describe() + "\n";
  if (resumes_ > 0) {
    summary += "[sim] resumed " + std::to_string(resumes_) +
               (resumes_ == 1 ? " time" : " times") +
               "; this part from checkpoint set " +
               std::to_string(resume_->manifest.set) + " (episode " +
               std::to_string(resume_->manifest.set) + ")\n";
  }
  if (checkpointer_) {
    summary += "[sim] checkpoint sets: " +
               std::to_string(checkpointer_->sets_written()) + " written, " +
               std::to_string(checkpointer_->sets_failed()) +
               " not written, in " + ResumeDir(config_.out) + "\n";
  }
  if (outcome.incidents()) {
    // Members lost for a while wherever they ran (of other hosts too, which
    // the launch script on this host cannot watch), ticks skipped.
    summary += "[sim] " + outcome.status_line() + "\n";
  }
  summary += "[sim] files: " + config_.out + "\n";
  std::fputs(summary.c_str(), stderr);
  try {
    WriteFileAtomically(config_.out + "/summary.txt", summary.substr(1));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "[sim] %s\n", e.what());
    return e.what();
  }
  return "";
}

int SimProcess::Impl::Run() {
  if (config_.realtime) {
    // Before the bus starts its receive thread, so that it inherits the
    // priority.
    priority_ =
        config_.realtime_priority
            ? MakeProcessRealtime(kSimFifoPriority).what
            : std::string("normal priority (run.realtime_priority = false)");
  }
  bus_ = OpenBus(BusParams{config_.lcm_url, config_.key_file, config_.insecure,
                           config_.recv_buf_size},
                 "[sim]");
  bus_->SetRunFilter(config_.run_id);
  if (config_.external_plant()) {
    if (!JoinPlant()) return kExitFailure;
  } else {
    env_ = MakeEnvironment(config_.env, config_.env_options);
  }
  env_->Seed(config_.seed);
  const EnvSpec& spec = env_->Spec();
  if (spec.encoded_dim > kMaxObservationDim ||
      spec.action_dim > kMaxActionDim) {
    throw std::invalid_argument("environment " + config_.env +
                                " is wider than the protocol allows");
  }
  decisions_.active_count.assign(static_cast<size_t>(config_.num_members()), 0);
  // In real time a member is missing whenever it is late; it is absent
  // only when missing for as long as the arbiter's heartbeat timeout.
  const int64_t absent_after =
      config_.realtime
          ? std::max<int64_t>(config_.silent_steps,
                              static_cast<int64_t>(std::ceil(
                                  config_.heartbeat_timeout_ms * 1000 /
                                  std::max<int64_t>(1, WallPeriodUs(config_)))))
          : config_.silent_steps;
  absence_ = std::make_unique<MemberAbsence>(config_.num_members(),
                                             static_cast<int>(absent_after));
  schedule_.learning_steps = config_.steps;
  schedule_.test_interval = config_.test_interval;
  schedule_.max_episodes = config_.max_episodes;
  StepExchange::Timing timing;
  timing.resend_us = static_cast<int64_t>(config_.resend_ms * 1000);
  timing.peer_timeout_us = static_cast<int64_t>(config_.peer_timeout_s * 1e6);
  exchange_ =
      std::make_unique<StepExchange>(spec.action_min, spec.action_max, timing);
  members_ = MemberWatch(timing.peer_timeout_us);
  start_gate_ = std::make_unique<StartGate>(
      config_.num_members(),
      MonotonicMicros() + static_cast<int64_t>(config_.start_timeout_s * 1e6));

  if (config_.realtime) StartRealtime();
  PrepareRunFolder();
  if (config_.realtime) {
    realtime_ = std::make_unique<RealtimeReport>(
        config_.out, config_.num_members(), resume_.has_value());
  }
  Subscribe();
  if (config_.realtime) {
    std::fprintf(stderr, "[sim] %s\n",
                 ConfigureRealtimeReceive(bus_.get(), config_.realtime_priority)
                     .c_str());
  }
  try {
    WaitForPeers();
  } catch (const std::runtime_error& e) {
    const Outcome failed = Outcome::Failed(e.what());
    WriteStatus(failed.status_line());
    EndRun(failed);
    throw;
  }

  phase_ = run_announce_t::RUNNING;
  for (const MemberConfig& member : config_.members) {
    if (member.learning) {
      training_from_ =
          std::max<int64_t>(training_from_, member.ddpg.observation_steps);
    }
  }
  step_rate_ = StepRate(training_from_);
  start_us_ = MonotonicMicros();
  if (ticks_) ticks_->Start(start_us_);
  // A resumed run's wall time goes on from the set's.
  if (resume_) start_us_ -= static_cast<int64_t>(resume_->state.wall_s * 1e6);
  exchange_->HeardArbiter(MonotonicMicros());
  members_.Start(MonotonicMicros());
  MaybeAnnounce(true);
  bool completed = true;
  try {
    for (int64_t episode = first_episode_;
         schedule_.StartsEpisode(episode, tally_.learning_steps); ++episode) {
      const bool test = schedule_.IsTestEpisode(episode);
      if (StopNow()) {
        completed = false;
        break;
      }
      if (stop_rule_.at_boundary()) {  // a deferred stop: here it ends
        StopAtBoundary(episode);
        completed = false;
        break;
      }
      if (!RunOneEpisode(episode, test)) {
        completed = false;
        break;
      }
      MaybeCheckpoint(episode, test);
    }
  } catch (const std::runtime_error& e) {
    // A file that cannot be written (e.g. a full disk), the bus, or a lost
    // plant: the run fails, ends for the others, and says why (a stop
    // interrupting the wait for a plant is a stop).
    if (!stop_rule_.StopNow(ReadStopSignals(), false)) failure_ = e.what();
    completed = false;
  }
  if (!completed && stop_rule_.at_boundary() && stop_detail_.empty()) {
    const bool peer_lost = failure_.rfind("arbiter lost", 0) == 0 ||
                           failure_.rfind("no member left", 0) == 0;
    if (failure_.empty()) {
      stop_detail_ = "at once, on a second signal, in episode " +
                     std::to_string(episode_) +
                     " (the previous set holds the run)";
    } else if (peer_lost) {
      // The same stop most likely reached them alone first: the run was
      // asked to stop, and it did, short of the episode's end.
      stop_detail_ = "in episode " + std::to_string(episode_) +
                     ", before its end: " + failure_ +
                     " (the previous set holds the run)";
      failure_.clear();
    }
  }
  if (config_.progress && ::isatty(STDERR_FILENO)) std::fputs("\n", stderr);

  Outcome stopped = Outcome::StoppedBySignal(StopSignal());
  if (!stop_detail_.empty()) stopped.reason += ", " + stop_detail_;
  const Outcome outcome =
      !completed ? !failure_.empty() ? Outcome::Failed(failure_) : stopped
                 : CompletedOutcome();
  if (!outcome.completed() || outcome.incidents()) {
    std::fprintf(stderr, "[sim] %s\n", outcome.reason.c_str());
  }
  EndRun(outcome);
  Outcome final_outcome = outcome;
  bool status_written = true;
  const auto write_final_status = [&] {
    try {
      WriteStatus(final_outcome.status_line());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "[sim] %s\n", e.what());
      status_written = false;
    }
  };
  if (outcome.completed()) {
    // A summary that cannot be written fails the run: the status says so.
    const std::string error = PrintSummary(outcome);
    if (!error.empty()) final_outcome = Outcome::Failed(error);
    write_final_status();
  } else {
    write_final_status();
    PrintSummary(outcome);
  }
  // A status that still says "running" must not end as a success.
  return status_written ? final_outcome.exit_code() : kExitFailure;
}

}  // namespace hbf
