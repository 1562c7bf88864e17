#include "sim/cart_double_pole.h"

#include <cmath>

#include <Eigen/Dense>

#include "sim/action_limits.h"
#include "sim/rk4.h"
#include "sim/state_input.h"

namespace hbf {
namespace {

ObservationEncoding MakeEncoding(bool grl_compat) {
  Eigen::VectorXd max(6);
  max << CartDoublePole::kEndStop, CartDoublePole::kMaxAngle,
      CartDoublePole::kMaxAngle, 5, 5, 5;
  std::vector<bool> sin_cos(6, false);
  if (grl_compat) sin_cos = {true, false, false, true, false, false};
  return ObservationEncoding(-max, max, sin_cos);
}

Eigen::Matrix3d MassMatrix(double theta1, double theta2) {
  using P = CartDoublePole;
  const double c1 = std::cos(theta1);
  const double c2 = std::cos(theta2);
  const double c12 = std::cos(theta1 - theta2);
  Eigen::Matrix3d m;
  m << P::kH1, P::kH2 * c1, P::kH3 * c2,  //
      P::kH2 * c1, P::kH4, P::kH5 * c12,  //
      P::kH3 * c2, P::kH5 * c12, P::kH6;
  return m;
}

}  // namespace

CartDoublePole::CartDoublePole(bool grl_compat)
    : encoding_(MakeEncoding(grl_compat)) {
  spec_.name = "cart_double_pole";
  spec_.state_dim = 6;
  spec_.observation_dim = 6;
  spec_.encoded_dim = encoding_.EncodedDim();
  spec_.action_dim = 1;
  spec_.action_min = Eigen::VectorXd::Constant(1, -kMaxForce);
  spec_.action_max = Eigen::VectorXd::Constant(1, kMaxForce);
  spec_.observation_min = encoding_.Min();
  spec_.observation_max = encoding_.Max();
  spec_.max_episode_steps = kMaxSteps;
  spec_.control_step_s = kControlStep;
}

CartDoublePole::IntegratedState CartDoublePole::Derivative(
    const IntegratedState& x, double force) {
  const double pos = x[0];
  const double theta1 = x[1];
  const double theta2 = x[2];
  const Eigen::Vector3d qdot = x.segment<3>(3);
  const double s1 = std::sin(theta1);
  const double s2 = std::sin(theta2);
  const double s12 = std::sin(theta1 - theta2);
  Eigen::Matrix3d c;
  c << 0, -kH2 * qdot[1] * s1, -kH3 * qdot[2] * s2,  //
      0, 0, kH5 * qdot[2] * s12,                     //
      0, -kH5 * qdot[1] * s12, 0;
  const Eigen::Vector3d g(0, -kH7 * s1, -kH8 * s2);
  const Eigen::Vector3d u(force, 0, 0);
  // Eigen inverts a 3x3 matrix by cofactors, an explicit inverse as in GRL.
  Eigen::Vector3d qddot =
      MassMatrix(theta1, theta2).inverse() * (u - c * qdot - g);
  double dpos = qdot[0];
  if (pos > kEndStop && qdot[0] > 0) {
    dpos = 0;
    if (qddot[0] > 0) qddot[0] = 0;
  } else if (pos < -kEndStop && qdot[0] < 0) {
    dpos = 0;
    if (qddot[0] < 0) qddot[0] = 0;
  }
  IntegratedState d;
  d << dpos, qdot[1], qdot[2], qddot, 1.0;
  return d;
}

double CartDoublePole::Energy(const Eigen::Ref<const Eigen::VectorXd>& state) {
  const Eigen::Vector3d qdot = state.segment<3>(3);
  return 0.5 * qdot.dot(MassMatrix(state[1], state[2]) * qdot) +
         kH7 * std::cos(state[1]) + kH8 * std::cos(state[2]);
}

void CartDoublePole::Reset(bool /*test_episode*/) {
  // GRL uses the same start distribution for learning and test episodes.
  x_ = IntegratedState::Zero();
  x_[1] = rng_.Uniform() * 0.01 - 0.005;
  step_ = 0;
  started_ = true;
  done_ = false;
}

void CartDoublePole::ResetToState(
    const Eigen::Ref<const Eigen::VectorXd>& state) {
  CheckStateInput(spec_.name, state, spec_.state_dim);
  x_ << state, 0.0;
  step_ = 0;
  started_ = true;
  done_ = false;
}

StepResult CartDoublePole::Step(
    const Eigen::Ref<const Eigen::VectorXd>& action) {
  CheckEpisodeInProgress(spec_.name, started_, done_);
  const double force = AppliedAction(spec_, action)[0];
  const IntegratedState next = Rk4Integrate(
      [force](const IntegratedState& s) { return Derivative(s, force); }, x_,
      kControlStep, kSubsteps);

  StepResult result;
  const bool failed = std::fabs(next[0]) > kEndStop ||
                      std::fabs(next[1]) > kMaxAngle ||
                      std::fabs(next[2]) > kMaxAngle;
  // The reward reads the pre-step state, as GRL's balancing task does.
  result.reward = failed ? 0.0
                         : kRewardOffset - std::fabs(x_[0]) - std::fabs(x_[1]) -
                               std::fabs(x_[2]);
  x_ = next;
  ++step_;
  // A failure takes precedence over a simultaneous timeout: the transition
  // is absorbing either way.
  result.absorbing = failed;
  result.timeout = !failed && x_[6] > kTimeout;
  done_ = result.absorbing || result.timeout;
  return result;
}

Eigen::VectorXd CartDoublePole::EncodedObservation() const {
  return encoding_.Encode(Observation());
}

}  // namespace hbf
