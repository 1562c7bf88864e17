#include "sim/env_factory.h"

#include <stdexcept>

#include "sim/cart_double_pole.h"
#include "sim/cart_pole.h"
#include "sim/half_cheetah.h"
#include "sim/mujoco_model.h"
#include "sim/pendulum.h"

namespace hbf {

const std::vector<std::string>& EnvironmentNames() {
  static const std::vector<std::string> names = {
      "pendulum", "cart_pole", "cart_double_pole", "half_cheetah"};
  return names;
}

std::unique_ptr<Environment> MakeEnvironment(const std::string& name,
                                             const EnvOptions& options) {
  if (name == "pendulum") return std::make_unique<Pendulum>();
  if (name == "cart_pole") {
    return std::make_unique<CartPole>(options.grl_compat);
  }
  if (name == "cart_double_pole") {
    return std::make_unique<CartDoublePole>(options.grl_compat);
  }
  if (name == "half_cheetah") {
    return std::make_unique<HalfCheetah>(MujocoModel::LoadXml(
        ResolveHalfCheetahModelPath(options.half_cheetah_model)));
  }
  std::string accepted;
  for (const std::string& n : EnvironmentNames()) {
    accepted += (accepted.empty() ? "" : ", ") + n;
  }
  throw std::invalid_argument("unknown environment '" + name +
                              "' (accepted: " + accepted + ")");
}

}  // namespace hbf
