#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hbf {

/// What a plant declares of itself when it joins (plant_spec_t,
/// docs/plants.md).
struct PlantDescription {
  std::string name;            // letters, digits, '_', '-', '.'
  double control_step_s = 0;   // plant time per control step, s
  int max_episode_steps = 0;   // time limit, control steps
  Eigen::VectorXd action_min;  // action bounds, action units
  Eigen::VectorXd action_max;
  int state_dim = 0;  // raw state width
  // The observation: raw, with declared bounds and sin/cos flags that
  // hbf-sim encodes as it does its own environments' (docs/
  // environments.md, "Observation encoding"); or already encoded, when the
  // plant gives the networks' input itself.
  bool already_encoded = false;
  int observation_dim = 0;
  Eigen::VectorXd observation_min;  // raw only
  Eigen::VectorXd observation_max;  // raw only
  std::vector<bool> sin_cos;        // raw only; empty = none
};

/// What the plant is after a reset or a step.
struct PlantOutput {
  Eigen::VectorXd observation;  // width observation_dim
  Eigen::VectorXd state;        // width state_dim, SI units
  double reward = 0;            // of the step (not read after a reset)
  bool absorbing = false;       // failure: terminal, no bootstrap
  bool timeout = false;         // the time limit ended the episode
};

/// A plant written in C++: implement this and hand it to PlantServer
/// (plant/plant_server.h), which speaks the protocol. The same three calls
/// serve lockstep runs (a step when commanded) and real-time runs (a step
/// at every tick of the server's clock).
class Plant {
 public:
  virtual ~Plant() = default;
  virtual PlantDescription Describe() const = 0;
  /// The run seed, once per run before its first reset: seeds the start
  /// distribution.
  virtual void Seed(int64_t seed) = 0;
  /// Starts an episode (the test start distribution when `test`).
  virtual PlantOutput Reset(bool test) = 0;
  /// One control step with `action` (width action_dim, finite, inside the
  /// declared bounds).
  virtual PlantOutput Step(const Eigen::VectorXd& action) = 0;
};

}  // namespace hbf
