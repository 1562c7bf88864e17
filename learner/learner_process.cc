#include "learner/learner_process.h"

#include <pthread.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "common/channels.h"
#include "common/clock.h"
#include "common/files.h"
#include "common/huge_pages.h"
#include "common/lcm_bus.h"
#include "common/pi_mutex.h"
#include "common/process_main.h"
#include "common/signals.h"
#include "common/thread_priority.h"
#include "hbf/checkpoint_done_t.hpp"
#include "hbf/checkpoint_request_t.hpp"
#include "hbf/learner_status_t.hpp"
#include "hbf/proposal_t.hpp"
#include "hbf/ready_t.hpp"
#include "hbf/run_announce_t.hpp"
#include "hbf/run_checkpoint_t.hpp"
#include "hbf/run_end_t.hpp"
#include "hbf/step_t.hpp"
#include "learner/acting_policy.h"
#include "learner/background_trainer.h"
#include "learner/checkpoint.h"
#include "learner/checkpoint_files.h"
#include "learner/ddpg_agent.h"
#include "learner/policy_snapshot.h"
#include "run/joined_run.h"
#include "run/learner_steps.h"
#include "run/member_claim.h"
#include "run/outcome.h"
#include "run/publish_watch.h"
#include "run/resume_set.h"
#include "run/run_config.h"
#include "run/run_watcher.h"
#include "run/silence_watch.h"
#include "run/sim_contact.h"
#include "run/transition_record.h"

namespace hbf {

namespace {

constexpr int64_t kReadyPeriodUs = 1'000'000;
// A main loop that did not come round for this long was stopped or starved.
constexpr int64_t kStallUs = 250'000;
// The main loop's wait when no message comes: long enough not to wake a
// real-time acting thread between every two steps (each wake-up of a
// SCHED_FIFO thread queues before the next member's turn), short enough
// for the stall detector above and the timers, whose periods are 1 s and
// more.
constexpr int kIdleWaitMs = 100;
// Real time: a trainer more than this many steps' worth of updates behind
// drops the oldest owed updates (docs/real-time.md, "Learners").
constexpr int64_t kBacklogSteps = 100;

}  // namespace

class LearnerProcess::Impl {
 public:
  explicit Impl(LearnerOptions options) : options_(std::move(options)) {}
  ~Impl() { StopHeartbeat(); }
  int Run();

 private:
  void JoinRun();
  bool ClaimMember();
  void OnReadyMessage(const ready_t& msg);
  void WatchPublishing(int64_t now);
  void BuildAgent();
  void StartRealtime();
  // The agent's figures: the trainer's report in real time (the agent
  // belongs to the training thread), else the agent's own.
  LearnerStats Stats() const;
  int64_t ReplaySize() const;
  void Subscribe();
  void HandleInbox();
  void OnStep(const step_t& msg, int64_t received_us, int64_t backlog_through);
  void EndEpisode(const step_t& msg);
  // Writes a checkpoint, `what` ("final checkpoint", "checkpoint TAG"); on
  // failure says so and returns the reason ("final checkpoint could not be
  // written: ..."), else "".
  std::string Checkpoint(const std::string& path, const std::string& what);
  // A resumed run (docs/resume.md): the agent from its part of the set,
  // the replay memory from the run's transition record.
  void LoadFromSet(int64_t set, int64_t transitions);
  // --resume (a restarted learner): the newest of its own checkpoints and
  // its parts of the run's committed sets; "" when there is none.
  std::string LoadRestartPoint();
  // Writes this member's part of the requested whole-run checkpoint set,
  // once every step before it was handled, and answers.
  void MaybeWriteSetPart();
  void UpdateSnapshot();
  void StartHeartbeat();
  void StopHeartbeat();
  void HeartbeatLoop();

  LearnerOptions options_;
  std::unique_ptr<LcmBus> bus_;
  std::unique_ptr<RunWatcher> watcher_;
  JoinedRun run_;
  bool joined_ = false;
  RunConfig& config_ = run_.config;
  MemberConfig member_;
  std::unique_ptr<DdpgAgent> agent_;
  // Real time: acting on snapshots of the actor, training in a thread.
  std::unique_ptr<PolicySnapshot> policy_snapshot_;
  std::unique_ptr<ActingPolicy> acting_;
  std::unique_ptr<BackgroundTrainer> trainer_;
  int64_t episode_dropped_start_ = 0;
  // Proposal latency (step received to proposal published) this episode.
  int64_t episode_proposals_ = 0;
  double episode_propose_us_sum_ = 0;
  int64_t episode_propose_us_max_ = 0;
  int obs_dim_ = 0;
  int action_dim_ = 0;
  std::string out_;

  // Step handling.
  std::unique_ptr<LearnerSteps> steps_;
  std::deque<step_t> inbox_;      // received, not yet handled
  std::deque<int64_t> inbox_us_;  // when each was received (monotonic)
  int64_t dropped_updates_ = 0;   // updates owed for backlog steps, dropped
  StallDetector stall_{kStallUs};
  int64_t ignored_ = 0;
  int64_t idle_since_us_ = 0;  // when the learner last finished working
  bool ended_ = false;
  int64_t episode_updates_start_ = 0;
  Eigen::VectorXd obs_, prev_obs_, prev_action_;
  int64_t repeated_proposals_ = 0;
  int64_t last_checkpoint_request_utime_ = 0;
  std::string checkpoint_failure_;  // the first requested checkpoint failed
  // Whole-run checkpoint sets: the request waiting for its steps, and the
  // answer to the last one written (repeated for repeats of its request).
  std::optional<run_checkpoint_t> set_request_;
  checkpoint_done_t set_answer_{};
  bool set_answered_ = false;
  std::unique_ptr<CsvWriter> episodes_csv_;

  // Heartbeat, published from its own thread.
  PiMutex snapshot_mutex_;  // shared with the heartbeat thread
  learner_status_t snapshot_{};
  std::atomic<bool> heartbeat_stop_{false};
  std::condition_variable heartbeat_wake_;
  std::thread heartbeat_;
  std::atomic<int8_t> state_{learner_status_t::WAITING};
  PeriodicTimer ready_timer_{kReadyPeriodUs};

  // One member id, one process (MemberClaim); the sim's silence and its
  // return (SimContact); whether this learner's messages leave it.
  std::unique_ptr<MemberClaim> claim_;
  ProcessIdentity answered_claimant_;
  std::unique_ptr<SimContact> contact_;
  PublishWatch publish_watch_;
};

LearnerProcess::LearnerProcess(LearnerOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {}

LearnerProcess::~LearnerProcess() = default;

int LearnerProcess::Run() { return impl_->Run(); }

void LearnerProcess::Impl::JoinRun() {
  watcher_ = std::make_unique<RunWatcher>(bus_.get(), options_.run_id);
  if (!watcher_->WaitForRun(options_.join_timeout_s,
                            "learner " + std::to_string(options_.member))) {
    return;
  }
  run_ = ReadAnnouncement(watcher_->announce());
  joined_ = true;
  if (options_.member >= config_.num_members()) {
    throw std::invalid_argument(
        "member " + std::to_string(options_.member) + " is not in run " +
        std::to_string(run_.announce.run_id) + ", which has members 0.." +
        std::to_string(config_.num_members() - 1));
  }
  bus_->SetRunFilter(run_.announce.run_id);
  member_ = config_.members[static_cast<size_t>(options_.member)];
  out_ = options_.out.empty() ? config_.out : options_.out;
  if (!options_.out.empty() && !config_.checkpoint_dir_set) {
    // A learner given its own folder (e.g. on another machine) keeps its
    // checkpoints there too.
    config_.checkpoint_dir = out_ + "/checkpoints";
  }
}

bool LearnerProcess::Impl::ClaimMember() {
  // Before any file is opened: a second process of this member id must not
  // touch learner_NN.csv or the checkpoints.
  const ProcessIdentity self{HostName(), static_cast<int32_t>(::getpid())};
  claim_ =
      std::make_unique<MemberClaim>(options_.member, self, MonotonicMicros());
  bus_->Subscribe<ready_t>(
      kReadyChannel,
      [this](const ready_t& msg, const std::string&) { OnReadyMessage(msg); });
  bus_->Subscribe<learner_status_t>(
      LearnerStatusChannel(options_.member),
      [this](const learner_status_t& msg, const std::string&) {
        claim_->OnHeartbeat(msg.member, MonotonicMicros());
      });
  while (!StopRequested()) {
    const int64_t now = MonotonicMicros();
    if (claim_->ClaimDue(now)) {
      bus_->Publish(kReadyChannel, MakeReady(run_.announce.run_id, kRoleClaim,
                                             options_.member));
    }
    switch (claim_->Check(now)) {
      case MemberClaim::Verdict::kAlone:
        return true;
      case MemberClaim::Verdict::kTaken:
        throw std::invalid_argument(
            "member " + std::to_string(options_.member) + " of run " +
            std::to_string(run_.announce.run_id) + " is already taken by " +
            claim_->taken_by() + " (this process: " + self.Describe() +
            "); refusing to run a second learner of one member");
      case MemberClaim::Verdict::kClaiming:
        break;
    }
    bus_->HandleTimeout(20);
  }
  return false;
}

void LearnerProcess::Impl::OnReadyMessage(const ready_t& msg) {
  if (msg.role != ready_t::ROLE_LEARNER && msg.role != kRoleClaim) return;
  const ProcessIdentity from{msg.host, msg.pid};
  claim_->OnReady(msg.role, msg.member, from, MonotonicMicros());
  if (!claim_->AnswerDue()) return;
  // Another process claims this member id: tell it who holds it.
  bus_->Publish(
      kReadyChannel,
      MakeReady(run_.announce.run_id, ready_t::ROLE_LEARNER, options_.member));
  if (claim_->claimant() != answered_claimant_) {
    answered_claimant_ = claim_->claimant();
    std::fprintf(stderr,
                 "[learner %d] %s claims member %d too: told it that this "
                 "process (pid %d on host %s) holds it\n",
                 options_.member, from.Describe().c_str(), options_.member,
                 static_cast<int>(::getpid()), HostName().c_str());
  }
}

void LearnerProcess::Impl::WatchPublishing(int64_t now) {
  const BusCounters& c = bus_->counters();
  const PublishWatch::Report report =
      publish_watch_.Tick(now, c.published.load(), c.publish_errors.load());
  if (report.kind == PublishWatch::Report::Kind::kNone) return;
  std::fprintf(stderr, "[learner %d] %s%s\n", options_.member,
               PublishWatch::Describe(report, bus_->LastPublishError()).c_str(),
               report.kind == PublishWatch::Report::Kind::kFailing
                   ? "; the run goes on without this member until it can"
                   : "");
}

void LearnerProcess::Impl::BuildAgent() {
  const run_announce_t& a = run_.announce;
  obs_dim_ = run_.observation_dim;
  action_dim_ = run_.action_dim;
  const Eigen::VectorXd& lo = run_.action_min;
  const Eigen::VectorXd& hi = run_.action_max;
  steps_ = std::make_unique<LearnerSteps>(a.run_id, obs_dim_, action_dim_);
  // Real time: the agent's networks and replay memory on malloc's heap, so
  // that StartRealtime() can put them in huge pages.
  if (config_.realtime && config_.huge_pages) KeepLargeAllocationsOnHeap();
  agent_ = std::make_unique<DdpgAgent>(member_.ddpg, obs_dim_, lo, hi,
                                       MemberSeed(config_, options_.member),
                                       config_.replay_seed);
  std::string source = "from scratch";
  try {
    agent_->set_learning(member_.learning);
    if (options_.resume) {
      // Restarted during its run: the newest of its own checkpoints (the
      // final one of an earlier run, one written on request) and its parts
      // of the run's whole-run checkpoint sets.
      const std::string from = LoadRestartPoint();
      if (!from.empty()) source = "from its last checkpoint " + from;
    } else if (run_.announce.resume_set >= 0) {
      const std::string part =
          ResumeDir(out_) + "/" +
          MemberSetFile(options_.member, run_.announce.resume_set);
      if (::access(part.c_str(), F_OK) == 0) {
        LoadFromSet(run_.announce.resume_set, run_.announce.resume_transitions);
        source = "from checkpoint set " +
                 std::to_string(run_.announce.resume_set) + " (run resumed)";
      } else {
        // Lost when that set was written: its newest part of an older one.
        const std::string from = LoadRestartPoint();
        source = from.empty() ? std::string(
                                    "from scratch (it has no part in "
                                    "any checkpoint set)")
                              : "from its last checkpoint " + from;
      }
    } else if (!member_.checkpoint.empty()) {
      LoadCheckpoint(member_.checkpoint, agent_.get());
      source = "from " + member_.checkpoint;
    }
  } catch (const std::runtime_error& e) {
    // A checkpoint that does not fit is bad input, not a run-time failure.
    throw std::invalid_argument("member " + std::to_string(options_.member) +
                                ": " + e.what());
  }
  agent_->set_learning(member_.learning);
  obs_.resize(obs_dim_);
  prev_obs_.resize(obs_dim_);
  prev_action_.resize(action_dim_);
  MakeDirectories(out_);
  MakeDirectories(config_.checkpoint_dir);
  char name[32];
  std::snprintf(name, sizeof(name), "/learner_%02d.csv", options_.member);
  const bool resumed_run = run_.announce.resume_set >= 0;
  // A resumed run redoes the episodes after its set (a learner restarted
  // during it keeps what it wrote since).
  if (resumed_run && !options_.resume) {
    CutCsvRows(out_ + name, "episode", run_.announce.resume_set);
  }
  // A resumed learner (restarted during its run) keeps the rows it wrote.
  episodes_csv_ = std::make_unique<CsvWriter>(
      out_ + name,
      std::vector<std::string>{
          "episode", "test", "steps", "updates", "critic_loss", "mean_q",
          "update_us", "update_cpu_us", "replay_size", "nonfinite",
          "nonfinite_actions", "diverged", "updates_per_step",
          "updates_dropped", "propose_us_mean", "propose_us_max"},
      options_.resume || resumed_run ? CsvWriter::Mode::kAppend
                                     : CsvWriter::Mode::kTruncate);
  std::fprintf(stderr,
               "[learner %d] joined run %lld (%s, %d-%d %s, learning %s), "
               "%s\n",
               options_.member, static_cast<long long>(a.run_id), a.env.c_str(),
               member_.ddpg.layer1, member_.ddpg.layer2,
               GetDdpgConfigValue(member_.ddpg, "activation").c_str(),
               member_.learning ? "on" : "off", source.c_str());
}

std::string LearnerProcess::Impl::LoadRestartPoint() {
  const std::string own =
      NewestOwnCheckpoint(config_.checkpoint_dir, options_.member);
  // The newest committed set with a part of this member.
  const NewestSet newest = FindNewestSet(out_, options_.member);
  ResumeManifest m = newest.manifest;
  std::string part = newest.found ? ResumeDir(out_) + "/" +
                                        MemberSetFile(options_.member, m.set)
                                  : "";
  if (!newest.found) {
    // A folder of its own (another host): its newest part, which holds its
    // replay memory too; whether hbf-sim committed that set does not
    // matter to a restart, which rejoins the running run.
    const int64_t set = NewestMemberPart(ResumeDir(out_), options_.member);
    if (set >= 0) {
      m.set = set;
      part = ResumeDir(out_) + "/" + MemberSetFile(options_.member, set);
    }
  }
  const auto mtime = [](const std::string& path) {
    struct stat info {};
    return ::stat(path.c_str(), &info) == 0
               ? info.st_mtim.tv_sec * 1'000'000'000LL + info.st_mtim.tv_nsec
               : -1LL;
  };
  if (!part.empty() && (own.empty() || mtime(part) >= mtime(own))) {
    LoadFromSet(m.set, m.transitions);
    return part;
  }
  if (!own.empty()) LoadCheckpoint(own, agent_.get());
  return own;
}

void LearnerProcess::Impl::LoadFromSet(int64_t set, int64_t transitions) {
  const std::string dir = ResumeDir(out_);
  const std::string path = dir + "/" + MemberSetFile(options_.member, set);
  if (::access(path.c_str(), F_OK) != 0) {
    throw std::runtime_error(
        "the run resumes from set " + std::to_string(set) + ", but " + path +
        " is missing (this member had no part in it, or its folder is "
        "another one: --out)");
  }
  LoadCheckpoint(path, agent_.get());
  if (!member_.learning || agent_->memory().size() > 0 || transitions == 0) {
    return;
  }
  // The memory from the record: every learning transition the sim
  // published, as this member stored it (a non-finite reward never was).
  const int64_t stored = agent_->stats().transitions;
  int64_t remembered = 0;
  Eigen::VectorXd obs(obs_dim_), action(action_dim_), next_obs(obs_dim_);
  ReadTransitionRecord(
      dir + "/" + kTransitionRecordFile, run_.announce.run_id, obs_dim_,
      action_dim_, transitions, [&](const RecordedTransition& t) {
        if (!std::isfinite(t.reward)) return;
        for (int i = 0; i < obs_dim_; ++i) {
          obs[i] = t.observation[static_cast<size_t>(i)];
          next_obs[i] = t.next_observation[static_cast<size_t>(i)];
        }
        for (int i = 0; i < action_dim_; ++i) {
          action[i] = t.action[static_cast<size_t>(i)];
        }
        agent_->Remember(obs, action, t.reward, next_obs, t.absorbing);
        ++remembered;
      });
  if (remembered != stored) {
    // It missed transitions (lost for a while) or heard more than the sim
    // recorded: its memory is the record's, its counters its own.
    std::fprintf(stderr,
                 "[learner %d] warning: its checkpoint counts %lld stored "
                 "transitions, the run's record %lld; its memory holds the "
                 "record's newest %d\n",
                 options_.member, static_cast<long long>(stored),
                 static_cast<long long>(remembered), agent_->memory().size());
  }
}

void LearnerProcess::Impl::MaybeWriteSetPart() {
  if (!set_request_) return;
  const run_checkpoint_t request = *set_request_;
  // Every step before the set first (they come on another queue).
  if (request.last_step >= 0 && steps_->sequence().last() < request.last_step) {
    return;
  }
  set_request_.reset();
  const std::string dir = ResumeDir(out_);
  const std::string file = MemberSetFile(options_.member, request.set);
  checkpoint_done_t answer{};
  answer.run_id = run_.announce.run_id;
  answer.set = request.set;
  answer.role = checkpoint_done_t::ROLE_LEARNER;
  answer.member = options_.member;
  try {
    MakeDirectories(dir);
    // In the run's own folder the memory is rebuilt from hbf-sim's record;
    // a learner keeping a folder of its own stores its memory with it.
    const bool own_folder = !SameFolder(out_, config_.out);
    if (trainer_) {
      std::exception_ptr error;
      trainer_->WithAgent([&](DdpgAgent& agent) {
        try {
          SaveCheckpoint(agent, dir + "/" + file, own_folder);
        } catch (...) {
          error = std::current_exception();
        }
      });
      if (error) std::rethrow_exception(error);
    } else {
      SaveCheckpoint(*agent_, dir + "/" + file, own_folder);
    }
    // Its own parts only: the folder may be shared with other members.
    if (own_folder && set_answered_) {
      RemoveMemberPartsBefore(dir, options_.member, set_answer_.set);
    }
    answer.file = file;
  } catch (const std::exception& e) {
    answer.error = e.what();
    std::fprintf(stderr, "[learner %d] checkpoint set %lld: %s\n",
                 options_.member, static_cast<long long>(request.set),
                 e.what());
  }
  set_answer_ = answer;
  set_answered_ = true;
  set_answer_.utime = WallMicros();
  bus_->Publish(kCheckpointDoneChannel, set_answer_);
}

void LearnerProcess::Impl::StartRealtime() {
  // Before the heartbeat and the trainer start: the acting thread and the
  // LCM receive thread become real-time; the threads started after them
  // set their own (lower) priority.
  const std::string acting =
      config_.realtime_priority
          ? MakeProcessRealtime(kLearnerFifoPriority).what
          : std::string("normal priority (run.realtime_priority = false)");
  policy_snapshot_ =
      std::make_unique<PolicySnapshot>(agent_->ddpg().actor().params());
  acting_ = std::make_unique<ActingPolicy>(
      agent_->ddpg().actor(), agent_->action_min(), agent_->action_max(),
      policy_snapshot_.get());
  // Everything the training touches is allocated by now (the replay
  // memory's pages come later, in huge pages too).
  const std::string memory =
      config_.huge_pages ? AdviseHeapHugePages().what
                         : std::string("4 KiB pages (run.huge_pages = false)");
  const DdpgConfig& d = member_.ddpg;
  const int64_t max_owed = std::max<int64_t>(
      1, (kBacklogSteps * d.replay_steps + d.batch_size - 1) / d.batch_size);
  trainer_ =
      std::make_unique<BackgroundTrainer>(agent_.get(), policy_snapshot_.get(),
                                          max_owed, config_.realtime_priority);
  // After the trainer started, so that only the acting thread (and the
  // heartbeat, started later) keeps to the CPU: training is throughput
  // work the scheduler may balance. Pinned, the 16 members of a step wake
  // on their CPUs at once instead of the scheduler pushing real-time
  // threads between CPUs (docs/real-time.md, "Scheduling").
  const std::string cpu =
      config_.pin_members ? PinThreadToCpu(options_.member).what
                          : std::string("any CPU (run.pin_members = false)");
  std::fprintf(stderr,
               "[learner %d] real time: acting thread %s, %s; training "
               "thread %s; %s\n",
               options_.member, acting.c_str(), cpu.c_str(),
               trainer_->priority().c_str(), memory.c_str());
}

LearnerStats LearnerProcess::Impl::Stats() const {
  if (!trainer_) return agent_->stats();
  LearnerStats stats = trainer_->report().stats;
  stats.nonfinite_actions += acting_->nonfinite_actions();
  return stats;
}

int64_t LearnerProcess::Impl::ReplaySize() const {
  return trainer_ ? trainer_->report().replay_size
                  : static_cast<int64_t>(agent_->memory().size());
}

void LearnerProcess::Impl::UpdateSnapshot() {
  const LearnerStats stats = Stats();
  const int64_t replay_size = ReplaySize();
  std::lock_guard<PiMutex> lock(snapshot_mutex_);
  snapshot_.run_id = run_.announce.run_id;
  snapshot_.member = options_.member;
  snapshot_.last_step = steps_->sequence().last();
  snapshot_.transitions = stats.transitions;
  snapshot_.updates = stats.updates;
  snapshot_.replay_size = replay_size;
  snapshot_.critic_loss = stats.MeanCriticLoss();
  snapshot_.actor_q = stats.MeanQ();
  snapshot_.update_us = stats.MeanUpdateUs();
  snapshot_.nonfinite = stats.nonfinite + stats.nonfinite_actions;
  snapshot_.ignored = ignored_;
}

void LearnerProcess::Impl::HeartbeatLoop() {
  pthread_setname_np(pthread_self(), "hbf-heartbeat");
  // Started by a real-time acting thread: the heartbeat is no control work.
  if (trainer_) MakeThreadNormal();
  const auto period = std::chrono::microseconds(
      static_cast<int64_t>(1e6 / std::max(1.0, config_.heartbeat_hz)));
  std::mutex wait_mutex;
  while (!heartbeat_stop_) {
    learner_status_t msg{};
    {
      std::lock_guard<PiMutex> lock(snapshot_mutex_);
      msg = snapshot_;
    }
    msg.utime = WallMicros();
    msg.state = state_.load();
    bus_->Publish(LearnerStatusChannel(options_.member), msg);
    std::unique_lock<std::mutex> lock(wait_mutex);
    heartbeat_wake_.wait_for(lock, period,
                             [this] { return heartbeat_stop_.load(); });
  }
}

void LearnerProcess::Impl::StartHeartbeat() {
  UpdateSnapshot();
  heartbeat_ = std::thread([this] { HeartbeatLoop(); });
}

void LearnerProcess::Impl::StopHeartbeat() {
  if (!heartbeat_.joinable()) return;
  heartbeat_stop_ = true;
  heartbeat_wake_.notify_all();
  heartbeat_.join();
}

void LearnerProcess::Impl::HandleInbox() {
  const int64_t backlog_through = steps_->BacklogThrough(inbox_);
  while (!inbox_.empty()) {
    const step_t msg = std::move(inbox_.front());
    const int64_t received_us = inbox_us_.front();
    inbox_.pop_front();
    inbox_us_.pop_front();
    OnStep(msg, received_us, backlog_through);
  }
}

void LearnerProcess::Impl::OnStep(const step_t& msg, int64_t received_us,
                                  int64_t backlog_through) {
  using Kind = LearnerSteps::Plan::Kind;
  const LearnerSteps::Plan plan = steps_->OnStep(msg, backlog_through);
  switch (plan.kind) {
    case Kind::kWrongDimensions:
      ignored_++;
      if (plan.first_report) {
        std::fprintf(stderr,
                     "[learner %d] ignoring step %lld: dimensions (%d, %d) "
                     "differ from the run's (%d, %d)\n",
                     options_.member, static_cast<long long>(msg.step),
                     msg.observation_dim, msg.action_dim, obs_dim_,
                     action_dim_);
      }
      return;
    case Kind::kRepeatProposal:
      // Never recomputed: the same bits as the first time.
      steps_->last_proposal().utime = WallMicros();
      bus_->Publish(ProposalChannel(options_.member), steps_->last_proposal());
      repeated_proposals_++;
      return;
    case Kind::kIgnored:
      ignored_++;
      return;
    case Kind::kEndRepeat:
      return;
    case Kind::kHandle:
      break;
  }
  state_ = learner_status_t::RUNNING;
  const int64_t start = MonotonicMicros();
  for (int i = 0; i < obs_dim_; ++i) {
    obs_[i] = msg.observation[static_cast<size_t>(i)];
  }
  if (plan.episode_start) {
    agent_->EpisodeStart();  // the noise, which the trainer never touches
    episode_updates_start_ = Stats().updates;
    if (trainer_) episode_dropped_start_ = trainer_->report().dropped_updates;
    episode_proposals_ = 0;
    episode_propose_us_sum_ = 0;
    episode_propose_us_max_ = 0;
  }
  // 1. The proposal for the new observation, before any training on the
  //    previous transition (the original order).
  if (plan.propose) {
    Eigen::VectorXd action;
    bool nonfinite = false;
    if (acting_) {
      // Real time: the newest published weights, never a wait for an
      // update.
      nonfinite =
          !acting_->Act(obs_, msg.test ? nullptr : &agent_->noise(), &action);
    } else {
      const int64_t nonfinite_before = agent_->stats().nonfinite_actions;
      action = agent_->Act(obs_, /*explore=*/!msg.test);
      nonfinite = agent_->stats().nonfinite_actions != nonfinite_before;
    }
    // A non-finite actor output (a diverged member) is proposed as NaN, so
    // that the arbiter excludes and counts it, rather than as the stand-in
    // Act() returns, which would still take part in the ensemble.
    proposal_t proposal{};
    proposal.run_id = run_.announce.run_id;
    proposal.step = msg.step;
    proposal.member = options_.member;
    proposal.test = msg.test;
    proposal.action_dim = action_dim_;
    proposal.action.resize(static_cast<size_t>(action_dim_));
    for (int i = 0; i < action_dim_; ++i) {
      proposal.action[static_cast<size_t>(i)] =
          nonfinite ? NAN : static_cast<float>(action[i]);
    }
    // From the step's arrival: a step that waited behind training counts.
    proposal.compute_us = static_cast<int32_t>(std::min<int64_t>(
        INT32_MAX, MonotonicMicros() - std::min(start, received_us)));
    proposal.utime = WallMicros();
    bus_->Publish(ProposalChannel(options_.member), proposal);
    steps_->Proposed(proposal);
    episode_proposals_++;
    episode_propose_us_sum_ += proposal.compute_us;
    episode_propose_us_max_ =
        std::max<int64_t>(episode_propose_us_max_, proposal.compute_us);
  }
  // 2. Store the shared transition and train (learning episodes only).
  if (plan.store) {
    for (int i = 0; i < obs_dim_; ++i) {
      prev_obs_[i] = msg.prev_observation[static_cast<size_t>(i)];
    }
    for (int i = 0; i < action_dim_; ++i) {
      prev_action_[i] = msg.prev_action[static_cast<size_t>(i)];
    }
    if (trainer_) {
      // Real time: stored and trained on in the training thread; a backlog
      // is bounded there, not here.
      trainer_->Add(
          {prev_obs_, prev_action_, msg.reward, obs_, msg.absorbing != 0});
    } else {
      agent_->Observe(prev_obs_, prev_action_, msg.reward, obs_, msg.absorbing);
      if (plan.train) agent_->Train();
      if (plan.skip_updates) dropped_updates_ += agent_->DropOwedUpdates();
    }
  }
  if (plan.bad_reward) ignored_++;  // a non-finite reward is never learned from
  if (plan.end_episode) EndEpisode(msg);
  UpdateSnapshot();
  idle_since_us_ = MonotonicMicros();
}

void LearnerProcess::Impl::EndEpisode(const step_t& msg) {
  const LearnerStats stats = Stats();
  const int64_t updates = stats.updates - episode_updates_start_;
  const int64_t steps = steps_->episode_steps();
  const int64_t dropped =
      trainer_ ? trainer_->report().dropped_updates - episode_dropped_start_
               : 0;
  episodes_csv_->WriteRow(
      {std::to_string(msg.episode), msg.test ? "1" : "0", std::to_string(steps),
       std::to_string(updates), FormatShort(stats.MeanCriticLoss()),
       FormatShort(stats.MeanQ()), FormatShort(stats.MeanUpdateUs()),
       FormatShort(stats.MeanUpdateCpuUs()), std::to_string(ReplaySize()),
       std::to_string(stats.nonfinite), std::to_string(stats.nonfinite_actions),
       stats.diverged ? "1" : "0",
       FormatShort(steps > 0 ? static_cast<double>(updates) / steps : 0.0),
       std::to_string(dropped),
       FormatShort(episode_proposals_ > 0
                       ? episode_propose_us_sum_ / episode_proposals_
                       : 0.0),
       std::to_string(episode_propose_us_max_)});
  if (trainer_) {
    trainer_->ResetWindow();
  } else {
    agent_->ResetWindowStats();
  }
}

std::string LearnerProcess::Impl::Checkpoint(const std::string& path,
                                             const std::string& what) {
  try {
    if (trainer_) {
      // Between two updates, the training thread held meanwhile.
      std::exception_ptr error;
      trainer_->WithAgent([&](DdpgAgent& agent) {
        try {
          SaveCheckpoint(agent, path, config_.save_replay);
        } catch (...) {
          error = std::current_exception();
        }
      });
      if (error) std::rethrow_exception(error);
    } else {
      SaveCheckpoint(*agent_, path, config_.save_replay);
    }
    std::fprintf(stderr, "[learner %d] checkpoint %s\n", options_.member,
                 path.c_str());
    return "";
  } catch (const std::exception& e) {
    const std::string failure = what + " could not be written: " + e.what();
    std::fprintf(stderr, "[learner %d] %s\n", options_.member, failure.c_str());
    return failure;
  }
}

void LearnerProcess::Impl::Subscribe() {
  // The step is the control path: read by this thread itself.
  bus_->SubscribeDirect<step_t>(kStepChannel,
                                [this](const step_t& msg, const std::string&) {
                                  // Handled after the queue is drained
                                  // (HandleInbox), so that a learner that fell
                                  // behind sees how far behind it is.
                                  watcher_->Heard();
                                  inbox_.push_back(msg);
                                  inbox_us_.push_back(MonotonicMicros());
                                });
  bus_->Subscribe<run_end_t>(
      kRunEndChannel,
      [this](const run_end_t&, const std::string&) { ended_ = true; });
  bus_->Subscribe<run_checkpoint_t>(
      kRunCheckpointChannel,
      [this](const run_checkpoint_t& msg, const std::string&) {
        if (msg.run_id != run_.announce.run_id) return;
        if (set_answered_ && msg.set == set_answer_.set) {
          // A repeat: the answer may have been lost.
          set_answer_.utime = WallMicros();
          bus_->Publish(kCheckpointDoneChannel, set_answer_);
          return;
        }
        set_request_ = msg;
      });
  bus_->Subscribe<checkpoint_request_t>(
      kCheckpointChannel,
      [this](const checkpoint_request_t& msg, const std::string&) {
        if (msg.member != -1 && msg.member != options_.member) return;
        if (!ValidCheckpointTag(msg.tag)) {
          ignored_++;
          return;
        }
        if (msg.utime == last_checkpoint_request_utime_) return;  // repeat
        last_checkpoint_request_utime_ = msg.utime;
        char name[96];
        std::snprintf(name, sizeof(name), "/member_%02d.%s.ckpt",
                      options_.member, msg.tag.c_str());
        // A lost requested checkpoint fails this member at the end of the
        // run; until then it goes on learning and proposing.
        const std::string failure =
            Checkpoint(config_.checkpoint_dir + name, "checkpoint " + msg.tag);
        if (checkpoint_failure_.empty()) checkpoint_failure_ = failure;
      });
}

int LearnerProcess::Impl::Run() {
  bus_ = OpenBus(options_.bus,
                 "[learner " + std::to_string(options_.member) + "]");
  JoinRun();
  if (!joined_) return kExitStopped;
  if (!ClaimMember()) return kExitStopped;
  BuildAgent();
  if (config_.realtime) StartRealtime();
  Subscribe();
  if (config_.realtime) {
    std::fprintf(stderr, "[learner %d] %s\n", options_.member,
                 ConfigureRealtimeReceive(bus_.get(), config_.realtime_priority)
                     .c_str());
  }
  state_ = learner_status_t::READY;
  StartHeartbeat();
  // Once at once: a learner that joins a running run (a restart, a join)
  // gets its first step before the ready timer's first round, and its
  // ready message is how hbf-top and the arbiter learn which process holds
  // the member.
  bus_->Publish(
      kReadyChannel,
      MakeReady(run_.announce.run_id, ready_t::ROLE_LEARNER, options_.member));
  watcher_->Heard();
  idle_since_us_ = MonotonicMicros();
  const double rejoin_s = options_.rejoin_timeout_s >= 0
                              ? options_.rejoin_timeout_s
                              : config_.rejoin_timeout_s;
  contact_ = std::make_unique<SimContact>(
      static_cast<int64_t>(config_.peer_timeout_s * 1e6),
      static_cast<int64_t>(rejoin_s * 1e6));

  Outcome outcome = Outcome::Completed();
  while (!ended_) {
    // HBF_RUN_END may have come before its subscription (a late joiner);
    // the sim's last announcements say the same.
    if (watcher_->run_ending()) break;
    if (watcher_->StopNow("learner " + std::to_string(options_.member))) {
      outcome = Outcome::StoppedBySignal(StopSignal());
      break;
    }
    try {
      const int64_t poll_start = MonotonicMicros();
      bus_->HandleTimeout(kIdleWaitMs);
      bus_->HandlePending();
      watcher_->Polled(poll_start);
    } catch (const std::runtime_error& e) {
      // A handler's file error (learner_NN.csv on a full disk) or the bus.
      outcome = Outcome::Failed(e.what());
      break;
    }
    int64_t now = MonotonicMicros();
    if (const int64_t gap = stall_.Tick(now)) {
      watcher_->Paused(gap);
      contact_->Paused(gap);
    }
    if (!inbox_.empty()) {
      try {
        HandleInbox();
      } catch (const std::runtime_error& e) {
        outcome = Outcome::Failed(e.what());  // learner_NN.csv unwritable
        break;
      }
      now = MonotonicMicros();
      stall_.Tick(now);  // its own work is no stall
    }
    try {
      MaybeWriteSetPart();
    } catch (const std::runtime_error& e) {
      outcome = Outcome::Failed(e.what());  // the bus
      break;
    }
    if (state_ == learner_status_t::READY && ready_timer_.Due(now)) {
      // Repeated until the first step: a lost ready must not stall a start.
      bus_->Publish(kReadyChannel,
                    MakeReady(run_.announce.run_id, ready_t::ROLE_LEARNER,
                              options_.member));
    }
    WatchPublishing(now);
    // Silence is measured from whichever is later, the sim's last message
    // or the end of this learner's own work (training is not silence); a
    // lost sim is waited for (learner.rejoin_timeout_s) before giving up.
    contact_->Heard(watcher_->last_heard_us());
    contact_->Heard(idle_since_us_);
    const SimContact::Event event = contact_->Check(now);
    if (event == SimContact::Event::kLost) {
      std::fprintf(stderr,
                   "[learner %d] sim lost: silent for %s s; waiting up to %s "
                   "s more for it to come back\n",
                   options_.member,
                   FormatShort(contact_->SilentSeconds(now), 3).c_str(),
                   FormatShort(rejoin_s).c_str());
    } else if (event == SimContact::Event::kBack) {
      std::fprintf(stderr,
                   "[learner %d] sim back after %s s of silence: rejoining "
                   "the run\n",
                   options_.member,
                   FormatShort(contact_->last_outage_s(), 3).c_str());
    } else if (event == SimContact::Event::kGiveUp) {
      outcome = Outcome::Failed(
          "sim lost: silent for " +
          FormatShort(contact_->SilentSeconds(now), 3) + " s" +
          (rejoin_s > 0 ? " (gave up waiting for it to come back)" : ""));
      break;
    }
  }
  outcome = RunWatcher::AfterTheRun(outcome);
  state_ = learner_status_t::FINISHED;
  if (trainer_) trainer_->Stop();  // after the update in progress
  // A checkpoint that could not be written loses the agent: a failure of
  // this member, also after a stop (unless it already failed otherwise).
  const std::string failure = Checkpoint(
      MemberCheckpointPath(config_, options_.member), "final checkpoint");
  if (checkpoint_failure_.empty()) checkpoint_failure_ = failure;
  if (outcome.kind != Outcome::Kind::kFailed && !checkpoint_failure_.empty()) {
    outcome = Outcome::Failed(checkpoint_failure_);
  }
  UpdateSnapshot();
  StopHeartbeat();
  std::fprintf(stderr,
               "[learner %d] %s: %lld transitions, %lld updates, %lld "
               "non-finite, %lld ignored, %lld step gaps, %lld proposals "
               "repeated, %lld backlog steps caught up (%lld updates "
               "dropped), %d rejoins; bus: %lld undecodable, %lld "
               "foreign-run, %lld unauthenticated, %lld publish errors%s\n",
               options_.member, outcome.reason.c_str(),
               static_cast<long long>(agent_->stats().transitions),
               static_cast<long long>(agent_->stats().updates),
               static_cast<long long>(agent_->stats().nonfinite),
               static_cast<long long>(ignored_),
               static_cast<long long>(steps_->sequence().gaps()),
               static_cast<long long>(repeated_proposals_),
               static_cast<long long>(steps_->backlog_steps()),
               static_cast<long long>(
                   dropped_updates_ +
                   (trainer_ ? trainer_->report().dropped_updates : 0)),
               contact_->rejoins(),
               static_cast<long long>(bus_->counters().decode_errors.load()),
               static_cast<long long>(bus_->counters().foreign_run.load()),
               static_cast<long long>(bus_->counters().unauthenticated.load()),
               static_cast<long long>(bus_->counters().publish_errors.load()),
               bus_->counters().publish_errors.load() > 0
                   ? (" (last: " + bus_->LastPublishError() + ")").c_str()
                   : "");
  if (outcome.kind == Outcome::Kind::kFailed) {
    std::fprintf(stderr, "[learner %d] failed: %s\n", options_.member,
                 outcome.reason.c_str());
  }
  return outcome.exit_code();
}

}  // namespace hbf
