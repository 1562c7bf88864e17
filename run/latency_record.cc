#include "run/latency_record.h"

#include <algorithm>
#include <cmath>

namespace hbf {

namespace {

std::string Micros(int64_t us) {
  if (us < 10'000) return std::to_string(us) + " us";
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f ms", us * 1e-3);
  return text;
}

}  // namespace

int64_t LatencyRecord::Quantile(double q) const {
  if (samples_.empty()) return 0;
  std::vector<int64_t> sorted = samples_;
  const size_t n = sorted.size();
  // Nearest rank: the smallest sample with at least q of them at or below.
  size_t rank = static_cast<size_t>(std::ceil(q * static_cast<double>(n)));
  rank = std::min(n, std::max<size_t>(1, rank));
  std::nth_element(sorted.begin(), sorted.begin() + (rank - 1), sorted.end());
  return sorted[rank - 1];
}

LatencyRecord::Summary LatencyRecord::Summarize() const {
  Summary s;
  s.count = count();
  if (samples_.empty()) return s;
  s.p50_us = Quantile(0.5);
  s.p99_us = Quantile(0.99);
  s.max_us = *std::max_element(samples_.begin(), samples_.end());
  return s;
}

std::string DescribeLatency(const LatencyRecord::Summary& s) {
  if (s.count == 0) return "no samples";
  return "p50 " + Micros(s.p50_us) + ", p99 " + Micros(s.p99_us) + ", max " +
         Micros(s.max_us);
}

}  // namespace hbf
