#include "sim/half_cheetah.h"

#include <cstdlib>
#include <stdexcept>
#include <utility>

#include "sim/action_limits.h"
#include "sim/state_input.h"

#ifndef HBF_DEFAULT_MODEL_DIR
#error "HBF_DEFAULT_MODEL_DIR must be defined by the build"
#endif

namespace hbf {
namespace {

constexpr int kNq = 9;
constexpr int kNu = 6;

ObservationEncoding MakeEncoding() {
  Eigen::VectorXd min(17), max(17);
  min << 0, Eigen::VectorXd::Constant(7, -3.14),
      Eigen::VectorXd::Constant(2, -1), Eigen::VectorXd::Constant(7, -10);
  max << 1, Eigen::VectorXd::Constant(7, 3.14), Eigen::VectorXd::Constant(2, 1),
      Eigen::VectorXd::Constant(7, 10);
  return ObservationEncoding(min, max, {});
}

const MujocoModel& CheckedModel(const std::shared_ptr<const MujocoModel>& m) {
  if (!m) throw std::invalid_argument("half_cheetah: no model given");
  if ((*m)->nq != kNq || (*m)->nv != kNq || (*m)->nu != kNu) {
    throw std::runtime_error("half_cheetah: model '" + m->Path() +
                             "' has nq = " + std::to_string((*m)->nq) +
                             ", nv = " + std::to_string((*m)->nv) + ", nu = " +
                             std::to_string((*m)->nu) + "; expected 9, 9, 6");
  }
  return *m;
}

}  // namespace

HalfCheetah::HalfCheetah(std::shared_ptr<const MujocoModel> model)
    : model_((CheckedModel(model), std::move(model))),
      data_(model_),
      encoding_(MakeEncoding()),
      dt_((*model_)->opt.timestep * kFrameSkip) {
  const mjModel* m = model_->get();
  spec_.name = "half_cheetah";
  spec_.state_dim = 2 * kNq;
  spec_.observation_dim = 17;
  spec_.encoded_dim = encoding_.EncodedDim();
  spec_.action_dim = kNu;
  spec_.action_min.resize(kNu);
  spec_.action_max.resize(kNu);
  for (int i = 0; i < kNu; ++i) {
    // The model declares ctrllimited motors with ctrlrange [-1, 1].
    spec_.action_min[i] =
        m->actuator_ctrllimited[i] ? m->actuator_ctrlrange[2 * i] : -1.0;
    spec_.action_max[i] =
        m->actuator_ctrllimited[i] ? m->actuator_ctrlrange[2 * i + 1] : 1.0;
  }
  spec_.observation_min = encoding_.Min();
  spec_.observation_max = encoding_.Max();
  spec_.max_episode_steps = kMaxSteps;
  spec_.control_step_s = dt_;
}

void HalfCheetah::Reset(bool /*test_episode*/) {
  const mjModel* m = model_->get();
  mjData* d = data_.get();
  mj_resetData(m, d);
  for (int i = 0; i < m->nq; ++i) {
    d->qpos[i] =
        m->qpos0[i] + rng_.Uniform(-kResetPositionNoise, kResetPositionNoise);
  }
  for (int i = 0; i < m->nv; ++i) {
    d->qvel[i] = kResetVelocityNoise * rng_.Normal();
  }
  mj_forward(m, d);
  step_ = 0;
  started_ = true;
  done_ = false;
}

void HalfCheetah::ResetToState(const Eigen::Ref<const Eigen::VectorXd>& state) {
  CheckStateInput(spec_.name, state, spec_.state_dim);
  const mjModel* m = model_->get();
  mjData* d = data_.get();
  mj_resetData(m, d);
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = state[i];
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = state[m->nq + i];
  mj_forward(m, d);
  step_ = 0;
  started_ = true;
  done_ = false;
}

int HalfCheetah::BadNumberWarnings() const {
  const mjData* d = data_.get();
  return d->warning[mjWARN_BADQPOS].number + d->warning[mjWARN_BADQVEL].number +
         d->warning[mjWARN_BADQACC].number;
}

StepResult HalfCheetah::Step(const Eigen::Ref<const Eigen::VectorXd>& action) {
  CheckEpisodeInProgress(spec_.name, started_, done_);
  const Eigen::VectorXd a = AppliedAction(spec_, action);
  const mjModel* m = model_->get();
  mjData* d = data_.get();
  for (int i = 0; i < kNu; ++i) d->ctrl[i] = a[i];
  const double x_before = d->qpos[0];
  const int warnings_before = BadNumberWarnings();
  for (int k = 0; k < kFrameSkip; ++k) mj_step(m, d);
  if (BadNumberWarnings() != warnings_before) ++numeric_warnings_;
  const double x_after = d->qpos[0];

  StepResult result;
  // Sum in index order (no vectorised reduction): same bits on any CPU.
  double control_cost = 0;
  for (int i = 0; i < kNu; ++i) control_cost += a[i] * a[i];
  result.reward =
      (x_after - x_before) / dt_ - kControlCostWeight * control_cost;
  ++step_;
  result.timeout = step_ >= kMaxSteps;
  done_ = result.timeout;
  return result;
}

Eigen::VectorXd HalfCheetah::State() const {
  const mjData* d = data_.get();
  Eigen::VectorXd s(2 * kNq);
  for (int i = 0; i < kNq; ++i) {
    s[i] = d->qpos[i];
    s[kNq + i] = d->qvel[i];
  }
  return s;
}

Eigen::VectorXd HalfCheetah::Observation() const {
  const mjData* d = data_.get();
  Eigen::VectorXd obs(17);
  for (int i = 1; i < kNq; ++i) obs[i - 1] = d->qpos[i];
  for (int i = 0; i < kNq; ++i) obs[kNq - 1 + i] = d->qvel[i];
  return obs;
}

Eigen::VectorXd HalfCheetah::EncodedObservation() const {
  return encoding_.Encode(Observation());
}

std::string ResolveHalfCheetahModelPath(const std::string& explicit_path) {
  if (!explicit_path.empty()) return explicit_path;
  const char* dir = std::getenv("HBF_MODEL_DIR");
  if (dir != nullptr && dir[0] != '\0') {
    return std::string(dir) + "/half_cheetah.xml";
  }
  return std::string(HBF_DEFAULT_MODEL_DIR) + "/half_cheetah.xml";
}

}  // namespace hbf
