#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sim/environment.h"

namespace hbf {

/// Options shared by all environments.
struct EnvOptions {
  // Reproduce the original GRL code's quirks: the cart pole's centripetal
  // term uses theta^2 instead of thetadot^2, and the double pole encodes the
  // cart position and velocity with sin/cos instead of the angles.
  bool grl_compat = false;
  // MJCF file of the half cheetah; empty = the model shipped in sim/models.
  std::string half_cheetah_model;
};

/// Names accepted by MakeEnvironment, in documentation order.
const std::vector<std::string>& EnvironmentNames();

/// Builds the environment called `name`. Throws std::invalid_argument with a
/// message naming the accepted values for an unknown name, and
/// std::runtime_error when a model file cannot be loaded.
std::unique_ptr<Environment> MakeEnvironment(const std::string& name,
                                             const EnvOptions& options);

}  // namespace hbf
