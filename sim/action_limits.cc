#include "sim/action_limits.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hbf {

bool ClipsActions(const std::string& env_name) {
  return env_name == "pendulum" || env_name == "half_cheetah";
}

Eigen::VectorXd AppliedAction(const EnvSpec& spec,
                              const Eigen::Ref<const Eigen::VectorXd>& action) {
  if (action.size() != spec.action_dim) {
    throw std::invalid_argument(
        spec.name + ": action has " + std::to_string(action.size()) +
        " entries, expected " + std::to_string(spec.action_dim));
  }
  for (Eigen::Index i = 0; i < action.size(); ++i) {
    if (!std::isfinite(action[i])) {
      throw std::invalid_argument(spec.name + ": action entry " +
                                  std::to_string(i) + " is not finite");
    }
  }
  if (!ClipsActions(spec.name)) return action;
  // A plain loop: GCC 12 warns falsely about Eigen's vectorised min/max.
  Eigen::VectorXd clipped = action;
  for (Eigen::Index i = 0; i < clipped.size(); ++i) {
    clipped[i] =
        std::min(std::max(clipped[i], spec.action_min[i]), spec.action_max[i]);
  }
  return clipped;
}

Eigen::VectorXd ClampToBounds(const EnvSpec& spec,
                              const Eigen::Ref<const Eigen::VectorXd>& action) {
  // A plain loop: GCC 12 warns falsely about Eigen's vectorised min/max.
  Eigen::VectorXd clamped = action;
  for (Eigen::Index i = 0; i < clamped.size(); ++i) {
    clamped[i] =
        std::min(std::max(clamped[i], spec.action_min[i]), spec.action_max[i]);
  }
  return clamped;
}

}  // namespace hbf
