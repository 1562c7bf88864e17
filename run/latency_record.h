#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hbf {

/// Samples of one latency (microseconds) and their order statistics: what
/// a real-time run reports per episode and for the whole run (p50, p99,
/// max). Percentiles are exact (nearest rank over every sample kept).
class LatencyRecord {
 public:
  struct Summary {
    int64_t count = 0;
    int64_t p50_us = 0;
    int64_t p99_us = 0;
    int64_t max_us = 0;
  };

  void Add(int64_t us) { samples_.push_back(us); }
  void Clear() { samples_.clear(); }
  int64_t count() const { return static_cast<int64_t>(samples_.size()); }

  /// The sample at quantile `q` in [0, 1] by nearest rank; 0 when empty.
  int64_t Quantile(double q) const;
  Summary Summarize() const;

 private:
  std::vector<int64_t> samples_;
};

/// "p50 12 us, p99 480 us, max 1.2 ms" (or "no samples").
std::string DescribeLatency(const LatencyRecord::Summary& s);

}  // namespace hbf
