#pragma once

#include <Eigen/Core>

#include "learner/exploration_noise.h"

namespace hbf {

/// The proposal for an actor output `y` (normalised to [-1, 1]): rescaled
/// to the bounds, plus `noise` when it is not null, clipped to the bounds.
/// A non-finite output is replaced by the centre of the bounds before the
/// noise; returns false when that happened (the caller counts it).
/// `action` is resized to the action width.
bool ScaleToAction(const Eigen::VectorXf& y, const Eigen::VectorXd& action_min,
                   const Eigen::VectorXd& action_max, ExplorationNoise* noise,
                   Eigen::VectorXd* action);

}  // namespace hbf
