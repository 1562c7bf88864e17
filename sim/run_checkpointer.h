#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hbf/step_t.hpp"
#include "run/checkpoint_round.h"
#include "run/resume_set.h"
#include "run/sim_checkpoint.h"
#include "run/transition_record.h"

namespace hbf {

class LcmBus;

/// hbf-sim's whole-run checkpoints (docs/resume.md): it records the run's
/// learning transitions once for all members, and at an episode boundary
/// asks the arbiter and the members for their parts of a set, then writes
/// its own and commits the set with its manifest.
class RunCheckpointer {
 public:
  struct Options {
    std::string run_folder;
    int64_t run_id = 0;
    int observation_dim = 0;
    int action_dim = 0;
    int num_members = 0;
    int every_episodes = 0;  // run.checkpoint_every_episodes
    int64_t resend_us = 0;
    int64_t timeout_us = 0;  // a round's answers must come within this
  };

  /// Subscribes to the answers. `resumed`: the set a resumed run starts
  /// from (the record is cut back to it), or null for a new run.
  RunCheckpointer(LcmBus* bus, Options options,
                  const ResumeManifest* resumed = nullptr);

  /// Records the learning transition a published step carries.
  void Record(const step_t& msg);
  int64_t transitions() const { return record_->count(); }

  /// Whether a set is due after the episode that just ended (a learning
  /// episode that completes a multiple of every_episodes).
  bool Due(bool test_episode, int64_t learning_episodes) const;

  /// Takes set `state.set` from the processes in `members` and the
  /// arbiter; `serve` serves the bus for a while and returns false on a
  /// stop; a member for which `alive` turns false meanwhile has no part in
  /// the set. Returns "" when the set was committed, else why not (the run
  /// goes on; the previous set stays).
  std::string Take(SimCheckpoint state, std::vector<int> members,
                   int64_t last_step, const std::function<bool()>& serve,
                   const std::function<bool(int)>& alive);

  int64_t sets_written() const { return sets_written_; }
  int64_t sets_failed() const { return sets_failed_; }
  const std::string& last_failure() const { return last_failure_; }

 private:
  LcmBus* bus_;
  Options options_;
  std::string resume_dir_;
  std::unique_ptr<TransitionRecordWriter> record_;
  std::unique_ptr<CheckpointRound> round_;
  int64_t sets_written_ = 0;
  int64_t sets_failed_ = 0;
  std::string last_failure_;
};

}  // namespace hbf
