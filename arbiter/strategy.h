#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "arbiter/primitives.h"
#include "arbiter/strategy_config.h"

namespace hbf {

/// What the arbiter knows about one member's proposal for a step. The codes
/// are those of final_action_t.received.
enum class ProposalStatus : int8_t {
  kMissing = 0,  // no proposal (absent, late, silent)
  kUsable = 1,   // a finite proposal of the right width
  kInvalid = 2,  // NaN/inf in it, or the wrong width
};

/// The outcome of one step. All vectors are sized at construction and
/// reused, so reading a Decision never allocates.
struct Decision {
  Eigen::VectorXd action;          // k, finite, inside the bounds
  bool safe = false;               // no usable proposal: the safe action
  bool test = false;               // decided with the test history
  std::vector<int> active;         // active set, best first (empty if safe)
  Eigen::VectorXd moving_average;  // N, the history used, after this step
  Eigen::VectorXd score;           // N, this step's scores (0 if not usable)
  std::vector<ProposalStatus> received;  // N, final status per member
  int num_usable = 0;
  int num_missing = 0;
  int num_invalid = 0;  // NaN/inf or flagged invalid by the caller
  int num_clipped = 0;  // usable proposals clipped into the bounds first
  // Members that took part in this history for the first time after others
  // had (they joined the run late): their moving average started from the
  // lowest of those others' (docs/strategies.md, "Members that join late").
  std::vector<int> joined;
};

/// The history-based ensemble strategy: the five stages of the framework
/// (centre, score, moving average, percentile filter, active-set
/// aggregation) over the N proposals of a step, with two moving averages,
/// one for learning and one for test episodes. The histories are never reset
/// between episodes; Reset() starts a new run.
///
/// Robustness: a member reported missing keeps its moving average and takes
/// no part in the step; a proposal with NaN/inf (or flagged invalid) is
/// treated the same way and counted; usable proposals outside the bounds
/// are clipped into them first (counted). Without any usable proposal the
/// result is the safe action, zero clipped to the bounds. The action is
/// always finite and inside the bounds.
///
/// After construction Decide does not allocate.
class Strategy {
 public:
  /// Validates `config` (ValidateStrategyConfig), 1 <= num_members <= 64,
  /// the bounds (same size k >= 1, finite, min < max in every dimension);
  /// throws std::invalid_argument otherwise. Bounds are in action units.
  Strategy(const StrategyConfig& config, int num_members,
           const Eigen::VectorXd& action_min,
           const Eigen::VectorXd& action_max);

  /// Decides one step. `proposals` is N × k (rows of non-usable members are
  /// ignored, whatever they hold); `status` has N entries, kUsable for
  /// members that sent a proposal of the right width, kMissing or kInvalid
  /// otherwise. `test` picks the history: the test moving average is only
  /// updated (and used) in test episodes, the learning one otherwise.
  /// Throws std::invalid_argument on wrong shapes. The returned reference is
  /// valid until the next call.
  const Decision& Decide(const ActionMatrix& proposals,
                         const std::vector<ProposalStatus>& status, bool test);

  /// Sets both moving averages to zero, as at the start of a run, and
  /// forgets who took part.
  void Reset();

  /// The moving average of learning (test = false) or test episodes, N.
  const Eigen::VectorXd& MovingAverage(bool test) const {
    return test ? test_average_ : learning_average_;
  }

  /// Restores both histories (e.g. from a checkpoint); each must have N
  /// finite entries, else std::invalid_argument.
  void SetMovingAverages(const Eigen::VectorXd& learning,
                         const Eigen::VectorXd& test);

  /// Whether each member took part in the learning (test = false) or test
  /// history so far (had a usable proposal in a step of it), N entries.
  const std::vector<char>& TookPart(bool test) const {
    return test ? test_took_part_ : learning_took_part_;
  }
  /// Restores TookPart() of both histories (N entries each), e.g. from a
  /// checkpoint; std::invalid_argument otherwise.
  void SetTookPart(const std::vector<char>& learning,
                   const std::vector<char>& test);

  /// The safe action: zero clipped to the bounds.
  const Eigen::VectorXd& SafeAction() const { return safe_action_; }

  const StrategyConfig& config() const { return config_; }
  int num_members() const { return num_members_; }
  int action_dim() const { return action_dim_; }
  const Eigen::VectorXd& action_min() const { return action_min_; }
  const Eigen::VectorXd& action_max() const { return action_max_; }

 private:
  void ComputeScores();
  void Aggregate();

  StrategyConfig config_;
  int num_members_;
  int action_dim_;
  Eigen::VectorXd action_min_;
  Eigen::VectorXd action_max_;
  Eigen::VectorXd safe_action_;
  Eigen::VectorXd learning_average_;
  Eigen::VectorXd test_average_;
  std::vector<char> learning_took_part_;
  std::vector<char> test_took_part_;

  // Per-step scratch, sized at construction.
  ActionMatrix actions_;     // usable proposals, clipped, N × k
  ActionMatrix normalised_;  // the same in [-1, 1], N × k
  std::vector<int> usable_;  // ascending ids
  std::vector<int> removal_order_;
  Eigen::VectorXd center_;  // k
  PrimitiveWorkspace workspace_;
  Decision decision_;
};

}  // namespace hbf
