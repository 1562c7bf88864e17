#pragma once

#include <string>

#include <Eigen/Core>

#include "sim/environment.h"

namespace hbf {

/// Whether environment `env_name` clips actions to its declared bounds
/// itself. As in GRL, the pendulum task clips its voltage to [-3, 3]; the
/// cart-pole and cart-double-pole tasks do not clip (their policies do), so
/// an out-of-range force drives them as given. The half cheetah clips (MuJoCo
/// would clamp ctrl anyway, and the control cost uses the clipped action).
bool ClipsActions(const std::string& env_name);

/// Checks `action` for `spec` (width action_dim, every entry finite) and
/// returns the action the environment applies (clipped where ClipsActions).
/// Throws std::invalid_argument on a wrong width or a non-finite entry.
Eigen::VectorXd AppliedAction(const EnvSpec& spec,
                              const Eigen::Ref<const Eigen::VectorXd>& action);

/// `action` clamped into the declared bounds of `spec`, dimension by
/// dimension (no checks).
Eigen::VectorXd ClampToBounds(const EnvSpec& spec,
                              const Eigen::Ref<const Eigen::VectorXd>& action);

}  // namespace hbf
