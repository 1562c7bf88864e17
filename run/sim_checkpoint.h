#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/random.h"
#include "run/results_files.h"

namespace hbf {

/// What hbf-sim counts of the arbiter's decisions over the whole run (its
/// summary), which a resumed run goes on from.
struct DecisionTotals {
  int64_t safe_actions = 0;
  int64_t missing_member_steps = 0;
  int64_t learning_steps = 0;         // decided in learning episodes
  std::vector<int64_t> active_count;  // per member, learning steps active
};

/// hbf-sim's part of a whole-run checkpoint set (run/resume_set.h), taken
/// between two episodes: everything the rest of the run depends on. The
/// environment itself needs only its start-state generator there, since
/// every episode starts from a fresh reset.
struct SimCheckpoint {
  int64_t run_id = 0;
  int64_t set = 0;          // episodes finished: the next one's index
  int64_t next_step = 0;    // the next step_t.step
  int64_t transitions = 0;  // learning transitions recorded
  RunTally tally;
  Rng::FullState env_rng{};
  double wall_s = 0;  // the run's wall time so far (results.csv's wall_s)
  DecisionTotals decisions;
  int64_t resumes = 0;  // resumes before this set
};

/// The framed bytes of sim.set_S.state.
std::string EncodeSimCheckpoint(const SimCheckpoint& state);
/// Reads and checks sim.set_S.state at `path`; throws std::runtime_error
/// naming the file and what is wrong.
SimCheckpoint ReadSimCheckpoint(const std::string& path);

}  // namespace hbf
