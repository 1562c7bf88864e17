#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "learner/network.h"

namespace hbf {

/// How much of an actor's output sits exactly on the bounds of its tanh.
/// In float32 tanh(z) is exactly -1 or +1 once |z| exceeds about 8 (Eigen's
/// float tanh, which hbf uses, from 7.999 on), and its gradient
/// 1 - tanh(z)^2, computed from the output as TensorFlow 1's TanhGrad does,
/// is then exactly 0: at such a state no critic can move the actor. An actor
/// pinned at every state it meets never learns again (docs/learner.md, "The
/// frozen actor").
struct ActorSaturation {
  int64_t states = 0;           // states measured
  int64_t outputs = 0;          // (state, action dimension) pairs measured
  int64_t pinned = 0;           // of them with the output exactly -1 or +1
  int64_t nonfinite = 0;        // of them with a non-finite pre-activation
  float min_preactivation = 0;  // over the finite ones
  float max_preactivation = 0;

  double PinnedShare() const {
    return outputs > 0 ? static_cast<double>(pinned) / outputs : 0;
  }
  /// Every output measured is pinned: the actor gets no gradient at all.
  bool Frozen() const { return outputs > 0 && pinned == outputs; }
};

/// Measures `actor` (the DDPG actor: tanh output layer) at the encoded
/// observations in the columns of `states`.
ActorSaturation MeasureActorSaturation(const Network& actor,
                                       const Eigen::MatrixXf& states);

}  // namespace hbf
