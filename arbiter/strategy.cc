#include "arbiter/strategy.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/check.h"

namespace hbf {
namespace {

constexpr int kMaxMembers = 64;

}  // namespace

Strategy::Strategy(const StrategyConfig& config, int num_members,
                   const Eigen::VectorXd& action_min,
                   const Eigen::VectorXd& action_max)
    : config_(config),
      num_members_(num_members),
      action_dim_(static_cast<int>(action_min.size())),
      action_min_(action_min),
      action_max_(action_max),
      workspace_(
          num_members > 0 ? num_members : 1,
          action_min.size() > 0 ? static_cast<int>(action_min.size()) : 1) {
  ValidateStrategyConfig(config_);
  if (num_members < 1 || num_members > kMaxMembers) {
    throw std::invalid_argument("ensemble size " + std::to_string(num_members) +
                                " is outside 1 .. 64");
  }
  if (action_min.size() < 1 || action_min.size() != action_max.size()) {
    throw std::invalid_argument(
        "action bounds: min has " + std::to_string(action_min.size()) +
        " entries and max " + std::to_string(action_max.size()) +
        "; both need the same width k >= 1");
  }
  for (int l = 0; l < action_dim_; ++l) {
    if (!std::isfinite(action_min[l]) || !std::isfinite(action_max[l]) ||
        !(action_min[l] < action_max[l])) {
      throw std::invalid_argument(
          "action bounds: dimension " + std::to_string(l) + " has min " +
          std::to_string(action_min[l]) + " and max " +
          std::to_string(action_max[l]) + "; need finite min < max");
    }
  }
  safe_action_ = Eigen::VectorXd::Zero(action_dim_);
  for (int l = 0; l < action_dim_; ++l) {
    safe_action_[l] = std::min(std::max(0.0, action_min_[l]), action_max_[l]);
  }
  learning_average_ = Eigen::VectorXd::Zero(num_members_);
  test_average_ = Eigen::VectorXd::Zero(num_members_);
  learning_took_part_.assign(num_members_, 0);
  test_took_part_.assign(num_members_, 0);
  actions_ = ActionMatrix::Zero(num_members_, action_dim_);
  normalised_ = ActionMatrix::Zero(num_members_, action_dim_);
  usable_.reserve(num_members_);
  removal_order_.reserve(num_members_);
  center_ = Eigen::VectorXd::Zero(action_dim_);
  decision_.action = safe_action_;
  decision_.active.reserve(num_members_);
  decision_.joined.reserve(num_members_);
  decision_.moving_average = Eigen::VectorXd::Zero(num_members_);
  decision_.score = Eigen::VectorXd::Zero(num_members_);
  decision_.received.assign(num_members_, ProposalStatus::kMissing);
}

void Strategy::Reset() {
  learning_average_.setZero();
  test_average_.setZero();
  learning_took_part_.assign(num_members_, 0);
  test_took_part_.assign(num_members_, 0);
}

void Strategy::SetTookPart(const std::vector<char>& learning,
                           const std::vector<char>& test) {
  if (static_cast<int>(learning.size()) != num_members_ ||
      static_cast<int>(test.size()) != num_members_) {
    throw std::invalid_argument("took part: need " +
                                std::to_string(num_members_) +
                                " entries for both histories");
  }
  learning_took_part_ = learning;
  test_took_part_ = test;
}

void Strategy::SetMovingAverages(const Eigen::VectorXd& learning,
                                 const Eigen::VectorXd& test) {
  if (learning.size() != num_members_ || test.size() != num_members_ ||
      !learning.allFinite() || !test.allFinite()) {
    throw std::invalid_argument(
        "moving averages: need " + std::to_string(num_members_) +
        " finite entries for both the learning and the test history");
  }
  learning_average_ = learning;
  test_average_ = test;
}

const Decision& Strategy::Decide(const ActionMatrix& proposals,
                                 const std::vector<ProposalStatus>& status,
                                 bool test) {
  if (proposals.rows() != num_members_ || proposals.cols() != action_dim_ ||
      static_cast<int>(status.size()) != num_members_) {
    throw std::invalid_argument(
        "Decide: proposals are " + std::to_string(proposals.rows()) + " x " +
        std::to_string(proposals.cols()) + " with " +
        std::to_string(status.size()) + " status entries; expected " +
        std::to_string(num_members_) + " x " + std::to_string(action_dim_));
  }
  Decision& d = decision_;
  d.test = test;
  d.safe = false;
  d.active.clear();
  d.joined.clear();
  d.score.setZero();
  d.num_usable = d.num_missing = d.num_invalid = d.num_clipped = 0;
  usable_.clear();

  // Admission: finite rows only, clipped into the bounds.
  for (int i = 0; i < num_members_; ++i) {
    ProposalStatus s = status[i];
    if (s == ProposalStatus::kUsable) {
      bool finite = true;
      for (int l = 0; l < action_dim_; ++l) {
        if (!std::isfinite(proposals(i, l))) finite = false;
      }
      if (!finite) s = ProposalStatus::kInvalid;
    } else if (s != ProposalStatus::kMissing) {
      s = ProposalStatus::kInvalid;
    }
    d.received[i] = s;
    if (s == ProposalStatus::kMissing) {
      ++d.num_missing;
      continue;
    }
    if (s == ProposalStatus::kInvalid) {
      ++d.num_invalid;
      continue;
    }
    bool clipped = false;
    for (int l = 0; l < action_dim_; ++l) {
      double a = proposals(i, l);
      if (a < action_min_[l]) {
        a = action_min_[l];
        clipped = true;
      } else if (a > action_max_[l]) {
        a = action_max_[l];
        clipped = true;
      }
      actions_(i, l) = a;
    }
    if (clipped) ++d.num_clipped;
    usable_.push_back(i);
  }
  d.num_usable = static_cast<int>(usable_.size());

  Eigen::VectorXd& history = test ? test_average_ : learning_average_;
  if (usable_.empty()) {
    d.safe = true;
    d.action = safe_action_;
    d.moving_average = history;
    return d;
  }

  // A member that takes part for the first time after others have (it
  // joined the run late) starts from the lowest moving average of those,
  // the worst standing there is: from 0 it would rank first with scores
  // that are negative (ed) before it has shown anything.
  std::vector<char>& took_part = test ? test_took_part_ : learning_took_part_;
  bool started = false;
  double lowest = 0;
  for (int i = 0; i < num_members_; ++i) {
    if (!took_part[i]) continue;
    lowest = started ? std::min(lowest, history[i]) : history[i];
    started = true;
  }
  for (int i : usable_) {
    if (took_part[i]) continue;
    took_part[i] = 1;
    if (started) {
      history[i] = lowest;
      d.joined.push_back(i);
    }
  }
  ComputeScores();
  UpdateMovingAverage(d.score, usable_, config_.alpha, history);
  const int count =
      ActiveSetSize(num_members_, d.num_usable, config_.percentile);
  SelectActive(history, usable_, count, &d.active);
  Aggregate();

  // The aggregate is a selection or convex combination of clipped finite
  // rows; the clip and the check only guard against rounding.
  bool finite = true;
  for (int l = 0; l < action_dim_; ++l) {
    double a = d.action[l];
    if (!std::isfinite(a)) finite = false;
    d.action[l] = std::min(std::max(a, action_min_[l]), action_max_[l]);
  }
  if (!finite) {
    d.safe = true;
    d.action = safe_action_;
  }
  d.moving_average = history;
  return d;
}

void Strategy::ComputeScores() {
  Decision& d = decision_;
  const bool needs_normalised =
      config_.score == ScoreKind::kDensity ||
      (config_.score == ScoreKind::kEuclideanDistance &&
       config_.center == CenterKind::kDensity) ||
      config_.select == SelectKind::kDensity;
  if (needs_normalised) {
    NormaliseActions(actions_, usable_, action_min_, action_max_, &normalised_);
  }
  switch (config_.score) {
    case ScoreKind::kNone:
      break;
    case ScoreKind::kEuclideanDistance: {
      switch (config_.center) {
        case CenterKind::kMean:
          MeanAction(actions_, usable_, center_);
          break;
        case CenterKind::kDataCenter:
          DataCenter(actions_, usable_, &workspace_, center_);
          break;
        case CenterKind::kDensity:
          center_ = actions_
                        .row(DensityCenter(normalised_, usable_, config_.radius,
                                           &workspace_))
                        .transpose();
          break;
        case CenterKind::kNone:
          HBF_CHECK(false);  // ruled out by validation
      }
      SquaredDistanceScores(actions_, usable_, center_, d.score);
      break;
    }
    case ScoreKind::kDensity:
      Densities(normalised_, usable_, config_.radius, d.score);
      break;
    case ScoreKind::kDataCenterRanking:
      DataCenterRankingWeights(actions_, usable_, config_.dcr_delta,
                               num_members_, &workspace_, &removal_order_,
                               d.score);
      break;
  }
}

void Strategy::Aggregate() {
  Decision& d = decision_;
  switch (config_.select) {
    case SelectKind::kBest:
      d.action = actions_.row(d.active.front()).transpose();
      break;
    case SelectKind::kMean:
      MeanAction(actions_, d.active, d.action);
      break;
    case SelectKind::kDataCenter:
      DataCenter(actions_, d.active, &workspace_, d.action);
      break;
    case SelectKind::kDensity:
      d.action = actions_
                     .row(DensityCenter(normalised_, d.active, config_.radius,
                                        &workspace_))
                     .transpose();
      break;
  }
}

}  // namespace hbf
