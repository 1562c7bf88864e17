#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hbf {

/// hbf-arbiter's part of a whole-run checkpoint set (run/resume_set.h):
/// the strategy's two histories and the run's counters, between two
/// episodes (no step is pending then).
struct ArbiterCheckpoint {
  int64_t run_id = 0;
  int64_t set = 0;
  int64_t next_step = 0;             // the first step after the set
  Eigen::VectorXd learning_average;  // N, the learning history
  Eigen::VectorXd test_average;      // N, the test history
  int64_t steps_decided = 0;
  int64_t missing = 0;
  int64_t invalid = 0;
  int64_t safe_actions = 0;
  int64_t run_learning_steps = 0;
  std::vector<int64_t> run_active_steps;  // N
  std::vector<int64_t> late;              // N
};

/// The framed bytes of arbiter.set_S.state.
std::string EncodeArbiterCheckpoint(const ArbiterCheckpoint& state);
/// Reads and checks arbiter.set_S.state at `path` for a run of
/// `num_members`; throws std::runtime_error naming the file and the fault.
ArbiterCheckpoint ReadArbiterCheckpoint(const std::string& path,
                                        int num_members);

}  // namespace hbf
