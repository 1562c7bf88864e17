#include "sim/cart_pole.h"

#include <cmath>

#include "sim/action_limits.h"
#include "sim/angles.h"
#include "sim/rk4.h"
#include "sim/state_input.h"

namespace hbf {
namespace {

ObservationEncoding MakeEncoding() {
  Eigen::VectorXd min(4), max(4);
  min << -CartPole::kEndStop, 0, -10, -5 * M_PI;
  max << CartPole::kEndStop, 2 * M_PI, 10, 5 * M_PI;
  return ObservationEncoding(min, max, {false, true, false, false});
}

}  // namespace

CartPole::CartPole(bool grl_compat)
    : grl_compat_(grl_compat), encoding_(MakeEncoding()) {
  spec_.name = "cart_pole";
  spec_.state_dim = 4;
  spec_.observation_dim = 4;
  spec_.encoded_dim = encoding_.EncodedDim();
  spec_.action_dim = 1;
  spec_.action_min = Eigen::VectorXd::Constant(1, -kMaxForce);
  spec_.action_max = Eigen::VectorXd::Constant(1, kMaxForce);
  spec_.observation_min = encoding_.Min();
  spec_.observation_max = encoding_.Max();
  spec_.max_episode_steps = kMaxSteps;
  spec_.control_step_s = kControlStep;
}

CartPole::IntegratedState CartPole::Derivative(const IntegratedState& x,
                                               double force, bool grl_compat) {
  const double pos = x[0];
  const double theta = x[1];
  const double xdot = x[2];
  const double thetadot = x[3];
  // GRL read the "angular velocity" from state index 1 (theta) once the end
  // stops were added; grl_compat reproduces that.
  const double w = grl_compat ? theta : thetadot;
  const double s = std::sin(theta);
  const double c = std::cos(theta);
  const double pole_ml = kPoleMass * kHalfLength;
  const double temp = (force + pole_ml * w * w * s) / kTotalMass;
  const double thetaddot =
      (kGravity * s - c * temp) /
      (kHalfLength * (4.0 / 3.0 - kPoleMass * c * c / kTotalMass));
  double xddot = temp - pole_ml * thetaddot * c / kTotalMass;
  double dpos = xdot;
  if (pos > kEndStop && xdot > 0) {
    dpos = 0;
    if (xddot > 0) xddot = 0;
  } else if (pos < -kEndStop && xdot < 0) {
    dpos = 0;
    if (xddot < 0) xddot = 0;
  }
  IntegratedState d;
  d << dpos, thetadot, xddot, thetaddot, 1.0;
  return d;
}

double CartPole::Energy(const Eigen::Ref<const Eigen::VectorXd>& state) {
  const double theta = state[1];
  const double xdot = state[2];
  const double thetadot = state[3];
  const double ml = kPoleMass * kHalfLength;
  return 0.5 * kTotalMass * xdot * xdot +
         ml * std::cos(theta) * xdot * thetadot +
         2.0 / 3.0 * ml * kHalfLength * thetadot * thetadot +
         ml * kGravity * std::cos(theta);
}

void CartPole::Reset(bool /*test_episode*/) {
  // GRL applies the same randomisation to learning and test episodes.
  x_ = IntegratedState::Zero();
  x_[1] = M_PI + (rng_.Uniform() * 0.1 - 0.05);
  step_ = 0;
  started_ = true;
  done_ = false;
}

void CartPole::ResetToState(const Eigen::Ref<const Eigen::VectorXd>& state) {
  CheckStateInput(spec_.name, state, spec_.state_dim);
  x_ << state, 0.0;
  step_ = 0;
  started_ = true;
  done_ = false;
}

StepResult CartPole::Step(const Eigen::Ref<const Eigen::VectorXd>& action) {
  CheckEpisodeInProgress(spec_.name, started_, done_);
  const double force = AppliedAction(spec_, action)[0];
  const bool compat = grl_compat_;
  x_ = Rk4Integrate(
      [force, compat](const IntegratedState& s) {
        return Derivative(s, force, compat);
      },
      x_, kControlStep, kSubsteps);
  ++step_;

  StepResult result;
  const double a = WrappedAngleFromUpright(x_[1]);
  result.reward =
      -2 * x_[0] * x_[0] - 0.1 * x_[2] * x_[2] - a * a - 0.1 * x_[3] * x_[3];
  result.timeout = x_[4] > kTimeout;
  done_ = result.timeout;
  return result;
}

Eigen::VectorXd CartPole::Observation() const {
  Eigen::VectorXd obs(4);
  obs << x_[0], ObservedAngle(x_[1]), x_[2], x_[3];
  return obs;
}

Eigen::VectorXd CartPole::EncodedObservation() const {
  return encoding_.Encode(Observation());
}

}  // namespace hbf
