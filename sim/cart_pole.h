#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "common/random.h"
#include "sim/environment.h"
#include "sim/observation_encoding.h"

namespace hbf {

/// GRL's cart-pole swing-up with end stops (GRL
/// base/src/environments/cart_pole.cpp, docs/environments.md; Barto, Sutton
/// and Anderson 1983 constants). State (x, theta, xdot, thetadot), theta = 0
/// upright; the integrated state also carries the time t. Dynamics
///   temp = (F + m_p l w^2 sin theta) / M,
///   thetaddot = (g sin theta - cos theta temp) / (l (4/3 - m_p cos^2 theta /
///   M)), xddot = temp - m_p l thetaddot cos theta / M,
/// with w = thetadot (correct physics, the default) or w = theta (GRL's
/// indexing bug, reproduced with grl_compat). End stops at |x| = 2.4 m,
/// evaluated inside the derivative: moving outwards beyond a stop, dx/dt
/// and an outward xddot are zeroed (the velocity state keeps its value).
/// RK4 with 5 substeps over 0.05 s, F held constant. As in GRL the force is
/// not clipped by the task (the policies clip to [-15, 15] N). Reward of the
/// next state: -2 x'^2 - 0.1 xdot'^2 - a'^2 - 0.1 thetadot'^2, a' the wrapped
/// angle. Timeout when t > 9.99 s (200 steps); nothing is absorbing. Starts
/// (learning and test alike): x = 0, theta = pi + U[-0.05, 0.05), velocities
/// 0. Observation (x, a, xdot, thetadot), a = (theta + pi) mod 2 pi, bounds
/// [-2.4, 0, -10, -5 pi] to [2.4, 2 pi, 10, 5 pi]; encoding normalises all
/// four and takes sin/cos of a: 5 inputs.
class CartPole final : public SeededEnvironment {
 public:
  /// Integrated state: x (m), theta (rad), xdot (m/s), thetadot (rad/s), t.
  using IntegratedState = Eigen::Matrix<double, 5, 1>;

  static constexpr double kGravity = 9.8;                      // m/s^2
  static constexpr double kCartMass = 1.0;                     // kg
  static constexpr double kPoleMass = 0.1;                     // kg
  static constexpr double kHalfLength = 0.5;                   // l, m
  static constexpr double kTotalMass = kCartMass + kPoleMass;  // M, kg
  static constexpr double kEndStop = 2.4;                      // m
  static constexpr double kMaxForce = 15.0;     // declared |F| bound, N
  static constexpr double kControlStep = 0.05;  // s
  static constexpr int kSubsteps = 5;
  static constexpr double kTimeout = 9.99;  // s
  static constexpr int kMaxSteps = 200;

  /// `grl_compat`: use theta^2 instead of thetadot^2 in the centripetal
  /// term, as the original code did.
  explicit CartPole(bool grl_compat = false);

  /// Time derivative of the integrated state for force `force` (N).
  static IntegratedState Derivative(const IntegratedState& x, double force,
                                    bool grl_compat);

  /// Mechanical energy (J) of the frictionless cart pole, conserved with
  /// F = 0 away from the end stops under the correct dynamics:
  /// M xdot^2 / 2 + m_p l cos(theta) xdot thetadot + (2/3) m_p l^2
  /// thetadot^2 + m_p g l cos(theta). `state` = (x, theta, xdot, thetadot).
  static double Energy(const Eigen::Ref<const Eigen::VectorXd>& state);

  const EnvSpec& Spec() const override { return spec_; }
  void Reset(bool test_episode) override;
  StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& action) override;
  Eigen::VectorXd State() const override { return x_.head<4>(); }
  Eigen::VectorXd Observation() const override;
  Eigen::VectorXd EncodedObservation() const override;
  int EpisodeStep() const override { return step_; }

  /// Starts an episode at `state` = (x, theta, xdot, thetadot), t = 0.
  /// Throws std::invalid_argument on a wrong width or non-finite values.
  void ResetToState(const Eigen::Ref<const Eigen::VectorXd>& state);

  /// Simulated time of the current episode, s.
  double Time() const { return x_[4]; }

 private:
  bool grl_compat_;
  EnvSpec spec_;
  ObservationEncoding encoding_;
  IntegratedState x_ = IntegratedState::Zero();
  int step_ = 0;
  bool started_ = false;
  bool done_ = false;
};

}  // namespace hbf
