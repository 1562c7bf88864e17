#include "sim/pendulum.h"

#include <cmath>

#include "sim/action_limits.h"
#include "sim/angles.h"
#include "sim/rk4.h"
#include "sim/state_input.h"

namespace hbf {
namespace {

EnvSpec MakeSpec(const ObservationEncoding& encoding) {
  EnvSpec spec;
  spec.name = "pendulum";
  spec.state_dim = 2;
  spec.observation_dim = 2;
  spec.encoded_dim = encoding.EncodedDim();
  spec.action_dim = 1;
  spec.action_min = Eigen::VectorXd::Constant(1, -Pendulum::kMaxVoltage);
  spec.action_max = Eigen::VectorXd::Constant(1, Pendulum::kMaxVoltage);
  spec.observation_min = encoding.Min();
  spec.observation_max = encoding.Max();
  spec.max_episode_steps = Pendulum::kMaxSteps;
  spec.control_step_s = Pendulum::kControlStep;
  return spec;
}

ObservationEncoding MakeEncoding() {
  // Bounds a in [0, 2 pi], thetadot in [-12 pi, 12 pi]; sin/cos of a.
  return ObservationEncoding(Eigen::Vector2d(0, -12 * M_PI),
                             Eigen::Vector2d(2 * M_PI, 12 * M_PI),
                             {true, false});
}

}  // namespace

Pendulum::Pendulum() : encoding_(MakeEncoding()) {
  spec_ = MakeSpec(encoding_);
}

Pendulum::IntegratedState Pendulum::Derivative(const IntegratedState& x,
                                               double u) {
  const double theta = x[0];
  const double thetadot = x[1];
  const double thetaddot =
      (kMass * kGravity * kLength * std::sin(theta) - kDamping * thetadot -
       kTorqueConstant * kTorqueConstant / kResistance * thetadot +
       kTorqueConstant / kResistance * u) /
      kInertia;
  return IntegratedState(thetadot, thetaddot, 1.0);
}

void Pendulum::Reset(bool test_episode) {
  // GRL: theta0 = pi + randomization * [not test] * U[0,1) * 2 pi, with
  // randomization = 1. The draw is made for test episodes too, so that the
  // generator advances identically whatever the episode kind.
  const double r = rng_.Uniform();
  x_ = IntegratedState(M_PI + (test_episode ? 0.0 : r * 2 * M_PI), 0.0, 0.0);
  step_ = 0;
  started_ = true;
  done_ = false;
}

void Pendulum::ResetToState(const Eigen::Ref<const Eigen::VectorXd>& state) {
  CheckStateInput(spec_.name, state, spec_.state_dim);
  x_ = IntegratedState(state[0], state[1], 0.0);
  step_ = 0;
  started_ = true;
  done_ = false;
}

StepResult Pendulum::Step(const Eigen::Ref<const Eigen::VectorXd>& action) {
  CheckEpisodeInProgress(spec_.name, started_, done_);
  const double u = AppliedAction(spec_, action)[0];
  const IntegratedState next =
      Rk4Integrate([u](const IntegratedState& s) { return Derivative(s, u); },
                   x_, kControlStep, kSubsteps);

  StepResult result;
  const double a = WrappedAngleFromUpright(next[0]);
  result.reward = -5 * a * a - 0.1 * next[1] * next[1] - u * u;
  // GRL rescales by the elapsed model time over the nominal control step;
  // the factor is 1 up to rounding.
  result.reward *= (next[2] - x_[2]) / kControlStep;
  x_ = next;
  ++step_;
  result.timeout = x_[2] > kTimeout;
  done_ = result.timeout;
  return result;
}

Eigen::VectorXd Pendulum::Observation() const {
  return Eigen::Vector2d(ObservedAngle(x_[0]), x_[1]);
}

Eigen::VectorXd Pendulum::EncodedObservation() const {
  return encoding_.Encode(Observation());
}

}  // namespace hbf
