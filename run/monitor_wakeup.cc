#include "run/monitor_wakeup.h"

#include "common/check.h"

namespace hbf {

MonitorWakeup::MonitorWakeup(int64_t poll_us, int64_t margin_us)
    : poll_us_(poll_us), margin_us_(margin_us) {
  HBF_CHECK(poll_us > 0);
  HBF_CHECK(margin_us >= 0);
}

bool MonitorWakeup::Check(bool monitor_ran, int64_t now_us,
                          int64_t next_tick_us) {
  if (monitor_ran) {
    sampling_ = true;
    return false;
  }
  if (!sampling_) return false;
  sampling_ = false;
  if (next_tick_us - now_us < margin_us_) {
    too_late_++;
    return false;
  }
  wakeups_++;
  return true;
}

}  // namespace hbf
