#include "plant/plant_spec.h"

#include <algorithm>
#include <vector>

#include "run/plant_session.h"

namespace hbf {

std::vector<double> ToWire(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

Eigen::VectorXd FromWire(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(),
                                           static_cast<Eigen::Index>(v.size()));
}

plant_spec_t ToPlantSpec(const PlantDescription& plant) {
  plant_spec_t spec{};
  spec.protocol_version = kPlantProtocolVersion;
  spec.name = plant.name;
  spec.control_step_s = plant.control_step_s;
  spec.max_episode_steps = plant.max_episode_steps;
  spec.action_dim = static_cast<int32_t>(plant.action_min.size());
  spec.action_min = ToWire(plant.action_min);
  spec.action_max = ToWire(plant.action_max);
  spec.action_max.resize(spec.action_min.size(), 0.0);
  spec.state_dim = plant.state_dim;
  spec.encoding = plant.already_encoded ? plant_spec_t::ALREADY_ENCODED
                                        : plant_spec_t::ENCODE_RAW;
  spec.observation_dim = plant.observation_dim;
  const size_t n = static_cast<size_t>(std::max(0, plant.observation_dim));
  if (plant.already_encoded) {
    // Not used for encoded observations; the unit box keeps them valid.
    spec.observation_min.assign(n, 0.0);
    spec.observation_max.assign(n, 1.0);
  } else {
    spec.observation_min = ToWire(plant.observation_min);
    spec.observation_max = ToWire(plant.observation_max);
  }
  spec.observation_min.resize(n, 0.0);
  spec.observation_max.resize(n, 0.0);
  spec.sin_cos.assign(plant.sin_cos.begin(), plant.sin_cos.end());
  spec.sin_cos.resize(n, false);
  return spec;
}

EnvSpec PlantEnvSpec(const plant_spec_t& spec) {
  EnvSpec env;
  env.name = spec.name;
  env.state_dim = spec.state_dim;
  env.observation_dim = spec.observation_dim;
  env.encoded_dim = spec.observation_dim;
  if (spec.encoding == plant_spec_t::ENCODE_RAW) {
    for (bool flag : spec.sin_cos) env.encoded_dim += flag ? 1 : 0;
  }
  env.action_dim = spec.action_dim;
  env.action_min = FromWire(spec.action_min);
  env.action_max = FromWire(spec.action_max);
  env.observation_min = FromWire(spec.observation_min);
  env.observation_max = FromWire(spec.observation_max);
  env.max_episode_steps = spec.max_episode_steps;
  env.control_step_s = spec.control_step_s;
  return env;
}

std::optional<ObservationEncoding> PlantObservationEncoding(
    const plant_spec_t& spec) {
  if (spec.encoding != plant_spec_t::ENCODE_RAW) return std::nullopt;
  return ObservationEncoding(
      FromWire(spec.observation_min), FromWire(spec.observation_max),
      std::vector<bool>(spec.sin_cos.begin(), spec.sin_cos.end()));
}

}  // namespace hbf
