#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "common/random.h"
#include "learner/ddpg_config.h"

namespace hbf {

/// A learner's exploration noise, in action units, with its own generator.
/// Gaussian: an i.i.d. N(0, sigma^2) draw per dimension and step (what the
/// original ensemble members used). OU: the original single agent's discrete
/// process n <- (1 - theta) n + N(0, sigma^2), reset to 0 at episode start.
/// Clipping to the action bounds is the caller's job.
class ExplorationNoise {
 public:
  ExplorationNoise(NoiseKind kind, int dim, double sigma, double theta,
                   uint64_t seed);

  /// Episode start: the OU state returns to 0.
  void Reset() { state_.setZero(); }

  /// Adds the next noise sample to `action` (one draw per dimension).
  void Apply(Eigen::Ref<Eigen::VectorXd> action);

  NoiseKind kind() const { return kind_; }
  Rng& rng() { return rng_; }
  const Rng& rng() const { return rng_; }
  const Eigen::VectorXd& state() const { return state_; }
  Eigen::VectorXd& mutable_state() { return state_; }

 private:
  NoiseKind kind_;
  double sigma_;
  double theta_;
  Rng rng_;
  Eigen::VectorXd state_;
};

}  // namespace hbf
