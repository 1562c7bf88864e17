#include "common/boundary_stop.h"

#include "common/signals.h"

namespace hbf {

StopSignals ReadStopSignals() {
  return {StopRequested(), StopRepeated(), FirstStopMicros()};
}

bool SimStopRule::StopNow(const StopSignals& signals,
                          bool can_stop_at_boundary) {
  if (!signals.requested) return false;
  if (!decided_) {
    decided_ = true;
    at_boundary_ = can_stop_at_boundary;
    newly_deferred_ = at_boundary_;
  }
  return !at_boundary_ || signals.repeated;
}

bool FollowSimStopRule::StopNow(const StopSignals& signals, bool sim_stopping,
                                int64_t polled_us) const {
  if (!signals.requested) return false;
  if (signals.repeated) return true;
  if (sim_stopping) return false;
  return polled_us >= signals.first_us + grace_us_;
}

}  // namespace hbf
