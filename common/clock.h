#pragma once

#include <chrono>
#include <cstdint>

namespace hbf {

/// Wall clock in microseconds since the epoch (the utime of messages).
inline int64_t WallMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// Monotonic clock in microseconds, for durations and deadlines.
inline int64_t MonotonicMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace hbf
