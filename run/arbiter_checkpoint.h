#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hbf {

/// The arbiter's counts over the whole run (arbiter_summary.txt, its
/// status message), which a resumed run goes on from.
struct ArbiterTotals {
  int64_t steps_decided = 0;
  int64_t missing = 0;  // member-steps
  int64_t invalid = 0;  // proposals with NaN/inf or the wrong width
  int64_t safe_actions = 0;
  int64_t learning_steps = 0;         // decided in learning episodes
  std::vector<int64_t> active_steps;  // N, learning steps in the set
  std::vector<int64_t> late;          // N, proposals after the decision
};

/// hbf-arbiter's part of a whole-run checkpoint set (run/resume_set.h):
/// the strategy's two histories and the run's counters, between two
/// episodes (no step is pending then).
struct ArbiterCheckpoint {
  int64_t run_id = 0;
  int64_t set = 0;
  int64_t next_step = 0;                 // the first step after the set
  Eigen::VectorXd learning_average;      // N, the learning history
  Eigen::VectorXd test_average;          // N, the test history
  std::vector<char> learning_took_part;  // N, Strategy::TookPart(false)
  std::vector<char> test_took_part;      // N, Strategy::TookPart(true)
  ArbiterTotals totals;
};

/// The framed bytes of arbiter.set_S.state.
std::string EncodeArbiterCheckpoint(const ArbiterCheckpoint& state);
/// Reads and checks arbiter.set_S.state at `path` for a run of
/// `num_members`; throws std::runtime_error naming the file and the fault.
ArbiterCheckpoint ReadArbiterCheckpoint(const std::string& path,
                                        int num_members);

}  // namespace hbf
