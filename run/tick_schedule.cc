#include "run/tick_schedule.h"

#include <algorithm>

#include "common/check.h"

namespace hbf {

TickSchedule::TickSchedule(int64_t period_us, int64_t deadline_us)
    : period_us_(period_us), deadline_us_(deadline_us) {
  HBF_CHECK(period_us_ > 0 && deadline_us_ > 0 && deadline_us_ < period_us_);
}

void TickSchedule::Start(int64_t origin_us) {
  origin_us_ = origin_us;
  next_index_ = 0;
  last_due_us_ = origin_us;
  fired_ = 0;
  skipped_ = 0;
}

void TickSchedule::Restart(int64_t origin_us) {
  origin_us_ = origin_us;
  next_index_ = 0;
  last_due_us_ = origin_us;
}

int64_t TickSchedule::NextDue(int64_t now_us) {
  const int64_t due = origin_us_ + next_index_ * period_us_;
  if (now_us - due > period_us_) {
    // Whole periods missed: go on at the grid point just before now (so the
    // tick fires at once, less than a period late).
    const int64_t missed = (now_us - due) / period_us_;
    next_index_ += missed;
    skipped_ += missed;
  }
  return origin_us_ + next_index_ * period_us_;
}

int64_t TickSchedule::Fire(int64_t now_us) {
  last_due_us_ = NextDue(now_us);
  next_index_++;
  fired_++;
  return std::max<int64_t>(0, now_us - last_due_us_);
}

}  // namespace hbf
