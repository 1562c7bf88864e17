#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "common/random.h"
#include "sim/environment.h"
#include "sim/observation_encoding.h"

namespace hbf {

/// GRL's cart double pole, balancing task (GRL
/// base/src/environments/cart_double_pole.cpp, docs/environments.md; Zhong
/// and Rock's formulation). State (x, theta1, theta2, xdot, theta1dot,
/// theta2dot), both angles absolute from vertical, 0 upright; the integrated
/// state also carries the time t. With q = (x, theta1, theta2):
///   M(q) qddot = (F, 0, 0) - C(q, qdot) qdot - G(q),
///   M = [[h1, h2 c1, h3 c2], [h2 c1, h4, h5 c12], [h3 c2, h5 c12, h6]],
///   C = [[0, -h2 th1' s1, -h3 th2' s2], [0, 0, h5 th2' s12],
///        [0, -h5 th1' s12, 0]],
///   G = (0, -h7 s1, -h8 s2),
/// with the constants h1..h8 below (derived as GRL derives them, including
/// its J = m L^2 / 3 about the pole end plus m l^2). End stops at |x| = 2.4 m
/// as in the cart pole. RK4 with 5 substeps over 0.05 s, F held constant,
/// not clipped by the task (GRL's policies clip to [-20, 20] N).
/// Failure (absorbing, reward 0): |x'| > 2.4 or |theta1'| > 0.7 or
/// |theta2'| > 0.7 on the next state. Otherwise the reward is
/// 6.2 - |x| - |theta1| - |theta2| of the pre-step state. Timeout when
/// t > 4.99 s (at most 100 steps). Starts (learning and test alike): theta1
/// uniform in [-0.005, 0.005), everything else 0. Observation: the state,
/// bounds [-2.4, -0.7, -0.7, -5, -5, -5] to [2.4, 0.7, 0.7, 5, 5, 5].
/// Encoding: the 6 dimensions normalised to [0, 1] (6 inputs; the angles
/// never leave +-0.7 during an episode, so they need no sin/cos). With
/// grl_compat the original quirk is reproduced: sin/cos of the normalised
/// cart position and cart velocity (8 inputs).
class CartDoublePole final : public SeededEnvironment {
 public:
  /// Integrated state: x, theta1, theta2 (m, rad, rad), their rates, t (s).
  using IntegratedState = Eigen::Matrix<double, 7, 1>;

  static constexpr double kGravity = 9.82;  // m/s^2
  static constexpr double kCartMass = 0.5;  // kg
  static constexpr double kMass1 = 0.5;     // kg
  static constexpr double kMass2 = 0.5;     // kg
  static constexpr double kCom1 = 0.3;      // l1, m
  static constexpr double kCom2 = 0.3;      // l2, m
  static constexpr double kLength1 = 0.6;   // L1, m
  static constexpr double kLength2 = 0.6;   // L2, m
  static constexpr double kInertia1 = kMass1 * kLength1 * kLength1 / 3;  // J1
  static constexpr double kInertia2 = kMass2 * kLength2 * kLength2 / 3;  // J2
  static constexpr double kH1 = kCartMass + kMass1 + kMass2;
  static constexpr double kH2 = kMass1 * kCom1 + kMass2 * kLength1;
  static constexpr double kH3 = kMass2 * kCom2;
  static constexpr double kH4 =
      kMass1 * kCom1 * kCom1 + kMass2 * kLength1 * kLength1 + kInertia1;
  static constexpr double kH5 = kMass2 * kCom2 * kLength1;
  static constexpr double kH6 = kMass2 * kCom2 * kCom2 + kInertia2;
  static constexpr double kH7 = (kMass1 * kCom1 + kMass2 * kLength1) * kGravity;
  static constexpr double kH8 = kMass2 * kCom2 * kGravity;
  static constexpr double kEndStop = 2.4;    // m
  static constexpr double kMaxAngle = 0.7;   // failure bound, rad
  static constexpr double kMaxForce = 20.0;  // declared |F| bound, N
  static constexpr double kRewardOffset = 6.2;
  static constexpr double kControlStep = 0.05;  // s
  static constexpr int kSubsteps = 5;
  static constexpr double kTimeout = 4.99;  // s
  static constexpr int kMaxSteps = 100;

  /// `grl_compat`: encode the cart position and velocity with sin/cos (the
  /// original configuration's flags) instead of plain normalisation.
  explicit CartDoublePole(bool grl_compat = false);

  /// Time derivative of the integrated state for force `force` (N).
  static IntegratedState Derivative(const IntegratedState& x, double force);

  /// Energy of the model, qdot' M(q) qdot / 2 + h7 cos theta1 + h8 cos
  /// theta2 (J); conserved with F = 0 away from the end stops.
  static double Energy(const Eigen::Ref<const Eigen::VectorXd>& state);

  const EnvSpec& Spec() const override { return spec_; }
  void Reset(bool test_episode) override;
  StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& action) override;
  Eigen::VectorXd State() const override { return x_.head<6>(); }
  Eigen::VectorXd Observation() const override { return x_.head<6>(); }
  Eigen::VectorXd EncodedObservation() const override;
  int EpisodeStep() const override { return step_; }

  /// Starts an episode at `state` (width 6), t = 0. Throws
  /// std::invalid_argument on a wrong width or non-finite values.
  void ResetToState(const Eigen::Ref<const Eigen::VectorXd>& state);

  /// Simulated time of the current episode, s.
  double Time() const { return x_[6]; }

 private:
  EnvSpec spec_;
  ObservationEncoding encoding_;
  IntegratedState x_ = IntegratedState::Zero();
  int step_ = 0;
  bool started_ = false;
  bool done_ = false;
};

}  // namespace hbf
