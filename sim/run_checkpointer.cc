#include "sim/run_checkpointer.h"

#include <unistd.h>

#include <cstdio>
#include <stdexcept>

#include "common/channels.h"
#include "common/clock.h"
#include "common/files.h"
#include "common/lcm_bus.h"

namespace hbf {

RunCheckpointer::RunCheckpointer(LcmBus* bus, Options options,
                                 const ResumeManifest* resumed)
    : bus_(bus),
      options_(std::move(options)),
      resume_dir_(ResumeDir(options_.run_folder)) {
  MakeDirectories(resume_dir_);
  record_ = std::make_unique<TransitionRecordWriter>(
      resume_dir_ + "/" + kTransitionRecordFile, options_.run_id,
      options_.observation_dim, options_.action_dim,
      resumed != nullptr ? resumed->transitions : -1);
  bus_->Subscribe<checkpoint_done_t>(
      kCheckpointDoneChannel,
      [this](const checkpoint_done_t& msg, const std::string&) {
        if (round_) round_->OnDone(msg);
      });
}

void RunCheckpointer::Record(const step_t& msg) {
  if (!msg.has_transition || msg.test) return;
  record_->Append(msg.prev_observation.data(), msg.prev_action.data(),
                  msg.reward, msg.observation.data(), msg.absorbing);
}

bool RunCheckpointer::Due(bool test_episode, int64_t learning_episodes) const {
  return options_.every_episodes > 0 && !test_episode &&
         learning_episodes > 0 &&
         learning_episodes % options_.every_episodes == 0;
}

std::string RunCheckpointer::Take(SimCheckpoint state, std::vector<int> members,
                                  int64_t last_step,
                                  const std::function<bool()>& serve,
                                  const std::function<bool(int)>& alive) {
  const int64_t started = MonotonicMicros();
  std::string failure;
  try {
    // The record first: a set counts on every transition before it.
    record_->Flush();
    state.transitions = record_->count();
    run_checkpoint_t request{};
    request.utime = WallMicros();
    request.run_id = options_.run_id;
    request.set = state.set;
    request.last_step = last_step;
    request.transitions = state.transitions;
    round_ = std::make_unique<CheckpointRound>(
        request, members, started, options_.resend_us, options_.timeout_us);
    bus_->Publish(kRunCheckpointChannel, request);
    CheckpointRound::Wait wait = CheckpointRound::Wait::kWaiting;
    while (true) {
      if (!serve()) {
        failure = "stopped while it was written";
        break;
      }
      for (int m : std::vector<int>(round_->members())) {
        if (!alive(m) && round_->MemberLost(m)) {
          std::fprintf(stderr,
                       "[sim] member %d was lost while checkpoint set %lld "
                       "was written: the set goes on without its part\n",
                       m, static_cast<long long>(state.set));
        }
      }
      wait = round_->Poll(MonotonicMicros());
      if (wait == CheckpointRound::Wait::kResend) {
        request.utime = WallMicros();
        bus_->Publish(kRunCheckpointChannel, request);
      } else if (wait == CheckpointRound::Wait::kFailed) {
        failure = round_->failure();
        break;
      } else if (wait == CheckpointRound::Wait::kDone) {
        break;
      }
    }
    if (failure.empty()) {
      WriteFileAtomically(resume_dir_ + "/" + SimStateFile(state.set),
                          EncodeSimCheckpoint(state));
      ResumeManifest manifest;
      manifest.run_id = options_.run_id;
      manifest.set = state.set;
      manifest.next_step = state.next_step;
      manifest.transitions = state.transitions;
      manifest.learning_steps = state.tally.learning_steps;
      manifest.learning_episodes = state.tally.learning_episodes;
      manifest.members = round_->members();
      manifest.files.push_back(
          DescribeSetFile(resume_dir_, SimStateFile(state.set)));
      for (const std::string& file : round_->Files()) {
        // A learner that keeps a folder of its own (another host) checks
        // its file itself when it resumes.
        if (::access((resume_dir_ + "/" + file).c_str(), F_OK) == 0) {
          manifest.files.push_back(DescribeSetFile(resume_dir_, file));
        }
      }
      WriteManifest(resume_dir_, manifest);
      PruneSets(resume_dir_, manifest, options_.num_members);
    }
  } catch (const std::runtime_error& e) {
    failure = e.what();
  }
  const size_t written_members = round_ ? round_->members().size() : 0;
  round_.reset();
  if (failure.empty()) {
    sets_written_++;
    std::fprintf(stderr,
                 "[sim] checkpoint set %lld written (%zu members, %lld "
                 "transitions) in %s s\n",
                 static_cast<long long>(state.set), written_members,
                 static_cast<long long>(state.transitions),
                 FormatShort((MonotonicMicros() - started) * 1e-6, 3).c_str());
    return "";
  }
  sets_failed_++;
  last_failure_ = "checkpoint set " + std::to_string(state.set) +
                  " not written: " + failure;
  std::fprintf(stderr, "[sim] %s; the run goes on (the previous set stays)\n",
               last_failure_.c_str());
  return last_failure_;
}

}  // namespace hbf
