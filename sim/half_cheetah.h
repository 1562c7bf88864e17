#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "common/random.h"
#include "sim/environment.h"
#include "sim/mujoco_model.h"
#include "sim/observation_encoding.h"

namespace hbf {

/// Gym's HalfCheetah-v2 task on MuJoCo 2.2 through its C API, with hbf's
/// own model (sim/models/half_cheetah.xml; nq = nv = 9, nu = 6, 14 kg).
/// One step: ctrl = the action clipped to [-1, 1], then 5 mj_step calls of
/// 0.01 s (dt = 0.05 s). Reward = (x' - x) / dt - 0.1 |a|^2 with `a` the
/// CLIPPED action (gym charges the action as passed in; the two agree for
/// in-range actions, which is all the ensemble ever sends). Observation
/// (17): qpos[1..8] (rootz, rooty, 6 joint angles) then qvel[0..8]. Raw
/// state (18): qpos then qvel. Reset as gym: mj_resetData, qpos = qpos0 +
/// U(-0.1, 0.1) and qvel = 0.1 N(0, 1) for all 9 entries, then mj_forward.
/// Test episodes use the same start distribution. Timeout after 1000 steps,
/// never absorbing. Encoding: normalisation only, with GRL's bounds obs[0]
/// in [0, 1], obs[1..7] in [-3.14, 3.14], obs[8..9] in [-1, 1], obs[10..16]
/// in [-10, 10] (GRL cfg/half_cheetah/env_half_cheetah.yaml).
class HalfCheetah final : public SeededEnvironment {
 public:
  static constexpr int kFrameSkip = 5;
  static constexpr int kMaxSteps = 1000;
  static constexpr double kControlCostWeight = 0.1;
  static constexpr double kResetPositionNoise = 0.1;  // half-width, uniform
  static constexpr double kResetVelocityNoise = 0.1;  // std of the normal

  /// Uses `model`, which may be shared with other environments. Throws
  /// std::runtime_error when the model does not have the half cheetah's
  /// dimensions (nq = nv = 9, nu = 6).
  explicit HalfCheetah(std::shared_ptr<const MujocoModel> model);

  const EnvSpec& Spec() const override { return spec_; }
  void Reset(bool test_episode) override;
  StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& action) override;
  Eigen::VectorXd State() const override;
  Eigen::VectorXd Observation() const override;
  Eigen::VectorXd EncodedObservation() const override;
  int EpisodeStep() const override { return step_; }

  /// Starts an episode at `state` = (qpos, qvel) (width 18), without noise,
  /// then mj_forward. Throws std::invalid_argument on a wrong width or
  /// non-finite values.
  void ResetToState(const Eigen::Ref<const Eigen::VectorXd>& state);

  /// The shared model.
  const MujocoModel& Model() const { return *model_; }

  /// Simulated time of the current episode, s.
  double Time() const { return data_.get()->time; }

  /// Control steps in which MuJoCo found bad numbers in qpos, qvel or qacc
  /// (it then resets its data itself), since construction.
  int64_t NumericWarnings() const { return numeric_warnings_; }

 private:
  int BadNumberWarnings() const;

  std::shared_ptr<const MujocoModel> model_;
  MujocoData data_;
  EnvSpec spec_;
  ObservationEncoding encoding_;
  double dt_;  // control step, s
  int step_ = 0;
  bool started_ = false;
  bool done_ = false;
  int64_t numeric_warnings_ = 0;
};

/// The half-cheetah model file to use: `explicit_path` when not empty;
/// otherwise $HBF_MODEL_DIR/half_cheetah.xml when that environment variable
/// is set; otherwise the copy the build placed in its models/ folder.
std::string ResolveHalfCheetahModelPath(const std::string& explicit_path);

}  // namespace hbf
