#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "common/random.h"
#include "sim/environment.h"
#include "sim/observation_encoding.h"

namespace hbf {

/// GRL's DC-motor pendulum swing-up (GRL base/src/environments/pendulum.cpp,
/// docs/environments.md). State (theta,
/// thetadot), theta = 0 upright, pi hanging; the integrated state also
/// carries the time t. Dynamics
///   J thetaddot = m g l sin(theta) - b thetadot - (K^2/R) thetadot + (K/R) u,
/// RK4 with 5 substeps over a 0.03 s control step, u held constant. The
/// voltage u is clipped to [-3, 3] V. Reward of the next state and the
/// applied voltage: -5 a'^2 - 0.1 thetadot'^2 - u^2, with a' the next angle
/// wrapped to (-pi, pi], times (t' - t) / 0.03 as GRL does (1 up to
/// rounding). The episode ends with a timeout when t > 2.99 s, i.e. after
/// 100 steps; nothing is absorbing. Learning starts: theta uniform in
/// [pi, 3 pi); test starts: theta = pi. Observation (a, thetadot) with
/// a = (theta + pi) mod 2 pi, bounds [0, 2 pi] x [-12 pi, 12 pi]; encoding
/// (sin, cos) of the normalised a, then the normalised velocity: 3 inputs.
class Pendulum final : public SeededEnvironment {
 public:
  /// Integrated state: theta (rad), thetadot (rad/s), t (s).
  using IntegratedState = Eigen::Matrix<double, 3, 1>;

  static constexpr double kInertia = 0.000191;       // J, kg m^2
  static constexpr double kMass = 0.055;             // m, kg
  static constexpr double kGravity = 9.81;           // g, m/s^2
  static constexpr double kLength = 0.042;           // l, m
  static constexpr double kDamping = 0.000003;       // b, N m s / rad
  static constexpr double kTorqueConstant = 0.0536;  // K, N m / A
  static constexpr double kResistance = 9.5;         // R, ohm
  static constexpr double kMaxVoltage = 3.0;         // |u| limit, V
  static constexpr double kControlStep = 0.03;       // s
  static constexpr int kSubsteps = 5;
  static constexpr double kTimeout = 2.99;  // s
  static constexpr int kMaxSteps = 100;

  Pendulum();

  /// Time derivative of the integrated state for voltage `u` (V).
  static IntegratedState Derivative(const IntegratedState& x, double u);

  const EnvSpec& Spec() const override { return spec_; }
  void Reset(bool test_episode) override;
  StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& action) override;
  Eigen::VectorXd State() const override { return x_.head<2>(); }
  Eigen::VectorXd Observation() const override;
  Eigen::VectorXd EncodedObservation() const override;
  int EpisodeStep() const override { return step_; }

  /// Starts an episode at `state` = (theta, thetadot), t = 0 (tests and
  /// checks against other implementations). Throws std::invalid_argument on
  /// a wrong width or non-finite values.
  void ResetToState(const Eigen::Ref<const Eigen::VectorXd>& state);

  /// Simulated time of the current episode, s.
  double Time() const { return x_[2]; }

 private:
  EnvSpec spec_;
  ObservationEncoding encoding_;
  IntegratedState x_ = IntegratedState::Zero();
  int step_ = 0;
  bool started_ = false;
  bool done_ = false;
};

}  // namespace hbf
