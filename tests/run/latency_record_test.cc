#include "run/latency_record.h"

#include <gtest/gtest.h>

namespace hbf {
namespace {

TEST(LatencyRecordTest, PercentilesAreNearestRankOverEverySample) {
  LatencyRecord r;
  for (int i = 100; i >= 1; --i) r.Add(i * 10);  // 10 .. 1000, any order
  const LatencyRecord::Summary s = r.Summarize();
  EXPECT_EQ(s.count, 100);
  EXPECT_EQ(s.p50_us, 500);
  EXPECT_EQ(s.p99_us, 990);
  EXPECT_EQ(s.max_us, 1000);
  EXPECT_EQ(r.Quantile(0), 10);
  EXPECT_EQ(r.Quantile(1), 1000);
}

TEST(LatencyRecordTest, OneOutlierInAHundredIsTheMaxNotTheP99) {
  LatencyRecord r;
  for (int i = 0; i < 99; ++i) r.Add(100);
  r.Add(50'000);
  EXPECT_EQ(r.Summarize().p99_us, 100);
  EXPECT_EQ(r.Summarize().max_us, 50'000);
  r.Add(50'000);  // two in 101: now above the 99th percentile
  EXPECT_EQ(r.Summarize().p99_us, 50'000);
}

TEST(LatencyRecordTest, EmptyIsZeroAndSaysSo) {
  LatencyRecord r;
  EXPECT_EQ(r.Summarize().count, 0);
  EXPECT_EQ(r.Quantile(0.99), 0);
  EXPECT_EQ(DescribeLatency(r.Summarize()), "no samples");
  r.Add(12);
  r.Add(12'500);
  EXPECT_EQ(DescribeLatency(r.Summarize()),
            "p50 12 us, p99 12.5 ms, max 12.5 ms");
}

}  // namespace
}  // namespace hbf
