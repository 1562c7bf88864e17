#include "run/step_exchange.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace hbf {

StepExchange::StepExchange(Eigen::VectorXd action_min,
                           Eigen::VectorXd action_max, Timing timing)
    : action_min_(std::move(action_min)),
      action_max_(std::move(action_max)),
      timing_(timing),
      arbiter_(timing.peer_timeout_us) {}

void StepExchange::Sent(const step_t& msg, int64_t now_us) {
  awaited_step_ = msg.needs_action ? msg.step : -1;
  arrived_ = false;
  last_step_ = msg;
  last_sent_us_ = now_us;
}

bool StepExchange::OnAction(const final_action_t& msg, int64_t now_us) {
  arbiter_.Heard(now_us);
  if (msg.step != awaited_step_ || arrived_) {
    const auto late = std::find(expired_.begin(), expired_.end(), msg.step);
    if (late != expired_.end()) {
      expired_.erase(late);  // a second copy is stale
      late_actions_++;
    } else {
      stale_actions_++;
    }
    return false;
  }
  action_ = msg;
  arrived_ = true;
  return true;
}

StepExchange::Wait StepExchange::Poll(int64_t now_us) {
  if (arrived_) return Wait::kArrived;
  if (awaited_step_ < 0) return Wait::kKeepWaiting;
  // A lost arbiter ends the wait; resending to it would not help.
  if (arbiter_.Lost(now_us)) return Wait::kArbiterLost;
  if (now_us - last_sent_us_ >= timing_.resend_us) {
    // The step, a proposal or the action may have been lost: say it again
    // (the arbiter repeats a decided action, learners their proposal).
    last_sent_us_ = now_us;
    resent_steps_++;
    return Wait::kResend;
  }
  return Wait::kKeepWaiting;
}

void StepExchange::Expire() {
  if (awaited_step_ < 0 || arrived_) return;
  constexpr size_t kRemembered = 64;
  expired_.push_back(awaited_step_);
  if (expired_.size() > kRemembered) expired_.pop_front();
  expired_steps_++;
  awaited_step_ = -1;
}

StepExchange::Applied StepExchange::Apply(Eigen::VectorXd* action) {
  const int k = static_cast<int>(action_min_.size());
  action->resize(k);
  bool good =
      action_.action_dim == k && static_cast<int>(action_.action.size()) == k;
  for (int i = 0; good && i < k; ++i) good = std::isfinite(action_.action[i]);
  if (!good) {
    // The arbiter guarantees finite actions of the right width; if one is
    // not, count it and apply the safe action rather than pass it on.
    bad_actions_++;
    *action =
        Eigen::VectorXd::Zero(k).cwiseMax(action_min_).cwiseMin(action_max_);
    return Applied::kBad;
  }
  for (int i = 0; i < k; ++i) {
    (*action)[i] = std::clamp(static_cast<double>(action_.action[i]),
                              action_min_[i], action_max_[i]);
  }
  return Applied::kGood;
}

}  // namespace hbf
