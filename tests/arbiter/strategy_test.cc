#include "arbiter/strategy.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/random.h"

// Counts heap allocations, to check that Decide does not allocate. (The
// pairing malloc/free inside these replacements is correct; GCC cannot see
// that.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
static std::atomic<long> g_allocations{0};
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace hbf {
namespace {

using Status = ProposalStatus;

Eigen::VectorXd Vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(v.size());
  int i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

std::vector<Status> AllUsable(int n) {
  return std::vector<Status>(n, Status::kUsable);
}

ActionMatrix Column(const std::vector<double>& values, double scale = 1.0) {
  ActionMatrix m(values.size(), 1);
  for (size_t i = 0; i < values.size(); ++i) m(i, 0) = values[i] * scale;
  return m;
}

// Sixteen members, one dimension, bounds [-1, 1], three learning steps;
// values in units of 1/64 so that sums are exact. Expected figures come
// from the stage definitions (the paper's §3.1, GRL's
// base/src/policies/multi.cpp; docs/strategies.md) worked through by an
// independent reference; a few are derived by hand in the comments.
const std::vector<double> kStep1 = {-40, -20, -6, -3, -1, 0,  1,   2,
                                    4,   8,   16, 30, 45, 60, -60, 3};
const std::vector<double> kStep2 = {-40, -20, -6, -3, -1, 60, 1,   2,
                                    4,   8,   16, 30, 45, 0,  -60, 3};
const std::vector<double> kStep3 = {-50, -2,  -1, 0,   1,  2,   3,  10,
                                    20,  -30, 35, -45, 55, -58, 62, 5};

struct Expected {
  const char* name;
  std::vector<double> action_x64;        // per step, in units of 1/64
  std::vector<std::vector<int>> active;  // per step, best first
  std::vector<double> moving_average;    // after step 3
};

// Hand checks of step 1:
//  M: sum = 39, mean 39/16 = 2.4375.
//  DC: the data-center loop ends with ids 4 and 5 (-1, 0): -0.5.
//  DCR-B: the survivors 4 and 5 weigh 5.5; the tie goes to id 4: -1.
//  DCR-DC: active 4..7 (-1, 0, 1, 2); mean 0.5, ids 4 and 7 tie, 7 goes;
//    then -1 and 1 tie at mean 0, 6 goes: mean of -1 and 0 = -0.5.
//  M-ED-B: the closest to 2.4375 is id 7 (2): 2.
const Expected kExpected[] = {
    {"DC",
     {-0.5, -0.5, -1.5},
     {{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15},
      {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15},
      {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15}},
     {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}},
    {"DB",
     {1, 1, 1},
     {{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15},
      {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15},
      {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15}},
     {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}},
    {"M",
     {2.4375, 2.4375, 0.4375},
     {{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15},
      {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15},
      {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15}},
     {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}},
    {"DCR-B",
     {-1, -1, 1},
     {{4, 5, 6, 7, 15, 8, 3, 2, 9, 10, 1, 11, 12, 0, 13, 14},
      {4, 6, 7, 15, 8, 3, 2, 13, 5, 9, 10, 1, 11, 12, 0, 14},
      {4, 6, 7, 3, 15, 2, 8, 5, 1, 9, 10, 13, 11, 0, 12, 14}},
     {0.05943190000000001, 0.11016280000000001, 0.1278937, 0.130804,
      0.15735549999999998, 0.1157455, 0.1454452, 0.13353490000000001,
      0.11871429999999999, 0.094983399999999996, 0.092073100000000005,
      0.074252499999999999, 0.059342199999999998, 0.089131600000000005,
      0.038611299999999994, 0.13062460000000001}},
    {"DS-B",
     {1, 1, 3},
     {{6, 7, 5, 15, 4, 8, 3, 2, 9, 10, 0, 1, 11, 12, 13, 14},
      {6, 7, 15, 4, 8, 13, 5, 3, 2, 9, 10, 0, 1, 11, 12, 14},
      {6, 4, 7, 15, 5, 3, 8, 2, 13, 1, 9, 0, 11, 12, 14, 10}},
     {0.029701573909026276, 0.03888062299591747, 0.04623323674697126,
      0.053063893281469307, 0.069957961136000377, 0.06186313765866755,
      0.07652029891118281, 0.065208249980308067, 0.04782380714119483,
      0.029740178020700142, 0.029701000000273606, 0.029701573908887398,
      0.029701000048677942, 0.045781260600843587, 0.029701000048677942,
      0.063530020215681438}},
    {"M-ED-B",
     {2, 2, 3},
     {{7}, {7}, {6}},
     {-0.01487298845386505, -0.0024359651384353634, -0.00034746239185333254,
      -0.00014267622852325438, -5.7607197761535642e-05, -0.0080287391862869251,
      -2.5970295906066892e-05, -0.00022416624927520753, -0.00094604790210723883,
      -0.0024106422624588014, -0.0038011459245681761, -0.0086944200334548947,
      -0.015981526814460755, -0.016280095997810363, -0.028003566456794738,
      -5.2343159675598146e-05}},
    {"DCR-DC",
     {-0.5, 1.5, 0.5},
     {{4, 5, 6, 7}, {4, 6, 7, 15}, {4, 6, 7, 3}},
     {0.05943190000000001, 0.11016280000000001, 0.1278937, 0.130804,
      0.15735549999999998, 0.1157455, 0.1454452, 0.13353490000000001,
      0.11871429999999999, 0.094983399999999996, 0.092073100000000005,
      0.074252499999999999, 0.059342199999999998, 0.089131600000000005,
      0.038611299999999994, 0.13062460000000001}},
    {"DS-DB",
     {1, 2, 3},
     {{6, 7, 5, 15}, {6, 7, 15, 4}, {6, 4, 7, 15}},
     {0.029701573909026276, 0.03888062299591747, 0.04623323674697126,
      0.053063893281469307, 0.069957961136000377, 0.06186313765866755,
      0.07652029891118281, 0.065208249980308067, 0.04782380714119483,
      0.029740178020700142, 0.029701000000273606, 0.029701573908887398,
      0.029701000048677942, 0.045781260600843587, 0.029701000048677942,
      0.063530020215681438}},
    {"M-ED-M",
     {2.5, 2.5, 2.25},
     {{7, 15, 6, 8}, {7, 15, 6, 8}, {6, 15, 4, 3}},
     {-0.01487298845386505, -0.0024359651384353634, -0.00034746239185333254,
      -0.00014267622852325438, -5.7607197761535642e-05, -0.0080287391862869251,
      -2.5970295906066892e-05, -0.00022416624927520753, -0.00094604790210723883,
      -0.0024106422624588014, -0.0038011459245681761, -0.0086944200334548947,
      -0.015981526814460755, -0.016280095997810363, -0.028003566456794738,
      -5.2343159675598146e-05}},
    {"M-ED-DC",
     {1.5, 1.5, 0.5},
     {{7, 15, 6, 8}, {7, 15, 6, 8}, {6, 15, 4, 3}},
     {-0.01487298845386505, -0.0024359651384353634, -0.00034746239185333254,
      -0.00014267622852325438, -5.7607197761535642e-05, -0.0080287391862869251,
      -2.5970295906066892e-05, -0.00022416624927520753, -0.00094604790210723883,
      -0.0024106422624588014, -0.0038011459245681761, -0.0086944200334548947,
      -0.015981526814460755, -0.016280095997810363, -0.028003566456794738,
      -5.2343159675598146e-05}},
    {"M-ED-DB",
     {2, 2, 1},
     {{7, 15, 6, 8}, {7, 15, 6, 8}, {6, 15, 4, 3}},
     {-0.01487298845386505, -0.0024359651384353634, -0.00034746239185333254,
      -0.00014267622852325438, -5.7607197761535642e-05, -0.0080287391862869251,
      -2.5970295906066892e-05, -0.00022416624927520753, -0.00094604790210723883,
      -0.0024106422624588014, -0.0038011459245681761, -0.0086944200334548947,
      -0.015981526814460755, -0.016280095997810363, -0.028003566456794738,
      -5.2343159675598146e-05}},
    {"DC-ED-DC",
     {-0.5, 1.5, -0.5},
     {{4, 5, 6, 3}, {4, 6, 3, 7}, {4, 3, 6, 2}},
     {-0.013247310852050782, -0.0018295422973632813, -0.00014610723876953122,
      -3.5554504394531248e-05, -1.6461242675781251e-05, -0.0088773010864257804,
      -6.026055908203125e-05, -0.00035293731689453123, -0.0012259387817382813,
      -0.0023305413208007815, -0.0045620354614257811, -0.0090940808715820297,
      -0.017751097473144531, -0.016552511047363279, -0.026872305969238279,
      -0.00016206964111328126}},
};

TEST(StrategyTest, TwelveStrategiesOnAHandCheckedSequence) {
  ASSERT_EQ(std::size(kExpected), 12u);
  for (const Expected& e : kExpected) {
    SCOPED_TRACE(e.name);
    Strategy s(StrategyPreset(e.name), 16, Vec({-1.0}), Vec({1.0}));
    const std::vector<double>* steps[] = {&kStep1, &kStep2, &kStep3};
    for (int t = 0; t < 3; ++t) {
      const Decision& d =
          s.Decide(Column(*steps[t], 1.0 / 64), AllUsable(16), false);
      EXPECT_DOUBLE_EQ(d.action[0] * 64, e.action_x64[t]) << "step " << t + 1;
      EXPECT_EQ(d.active, e.active[t]) << "step " << t + 1;
      EXPECT_FALSE(d.safe);
      if (t == 2) {
        for (int i = 0; i < 16; ++i) {
          EXPECT_NEAR(d.moving_average[i], e.moving_average[i],
                      1e-15 + 1e-13 * std::abs(e.moving_average[i]))
              << "member " << i;
        }
      }
    }
    // The percentile cut: 25% of 16 keeps 4; M-ED-B (10%) keeps 1.
    const double p = StrategyPreset(e.name).percentile;
    EXPECT_EQ(e.active[0].size(), p == 0.25 ? 4u : (p == 0.1 ? 1u : 16u));
  }
}

TEST(StrategyTest, MovingAverageAfterSeveralSteps) {
  // Constant proposals, so constant scores s: after t steps from zero,
  // MA = s (1 - (1 - alpha)^t). DCR weights for the tight-pair example:
  // survivors 1 + 0.3 * 3 = 1.9, the first removed 1.3.
  const ActionMatrix a = Column({0.0, 0.25, 0.5, 1.0});  // bounds [-2, 2]
  Strategy dcr(StrategyPreset("DCR-B"), 4, Vec({-2.0}), Vec({2.0}));
  // Mean 0.4375: 1.0 is farthest; then mean 0.25: 0 and 0.5 tie, 2 goes.
  for (int t = 0; t < 5; ++t) dcr.Decide(a, AllUsable(4), false);
  const double f = 1.0 - std::pow(0.99, 5);
  EXPECT_NEAR(dcr.MovingAverage(false)[0], 1.9 * f, 1e-14);
  EXPECT_NEAR(dcr.MovingAverage(false)[1], 1.9 * f, 1e-14);
  EXPECT_NEAR(dcr.MovingAverage(false)[2], 1.6 * f, 1e-14);
  EXPECT_NEAR(dcr.MovingAverage(false)[3], 1.3 * f, 1e-14);

  // ED to the mean 0.4375: s = -(a - 0.4375)^2.
  Strategy ed(StrategyPreset("M-ED-M"), 4, Vec({-2.0}), Vec({2.0}));
  for (int t = 0; t < 7; ++t) ed.Decide(a, AllUsable(4), false);
  const double g = 1.0 - std::pow(0.99, 7);
  const double c = 0.4375;
  for (int i = 0; i < 4; ++i) {
    const double s = -(a(i, 0) - c) * (a(i, 0) - c);
    EXPECT_NEAR(ed.MovingAverage(false)[i], s * g, 1e-14);
  }

  // Density, bounds [-1, 1], r = 0.025: 0 and 0.01 see each other with
  // exp(-0.16); 0.5 is alone (d = 1).
  const ActionMatrix b = Column({0.0, 0.01, 0.5});
  Strategy ds(StrategyPreset("DS-B"), 3, Vec({-1.0}), Vec({1.0}));
  const Decision* d = nullptr;
  for (int t = 0; t < 3; ++t) d = &ds.Decide(b, AllUsable(3), false);
  const double h = 1.0 - std::pow(0.99, 3);
  EXPECT_NEAR(d->moving_average[0], (1 + std::exp(-0.16)) * h, 1e-14);
  EXPECT_NEAR(d->moving_average[1], (1 + std::exp(-0.16)) * h, 1e-14);
  EXPECT_NEAR(d->moving_average[2], 1.0 * h, 1e-14);
  EXPECT_EQ(d->active.front(), 0);  // exact tie with id 1
}

// A member that joins a run late (missing from its first steps) starts from
// the lowest moving average of the members before it, not from 0, which
// with ED scores (all negative) would rank it first at once.
TEST(StrategyTest, AMemberThatJoinsLateStartsFromTheLowestStanding) {
  const ActionMatrix a = Column({0.0, 0.25, 0.5, 1.0});  // bounds [-2, 2]
  Strategy ed(StrategyPreset("M-ED-M"), 4, Vec({-2.0}), Vec({2.0}));
  std::vector<Status> three = AllUsable(4);
  three[3] = Status::kMissing;
  for (int t = 0; t < 5; ++t) {
    EXPECT_TRUE(ed.Decide(a, three, false).joined.empty());
  }
  const Eigen::VectorXd before = ed.MovingAverage(false);
  EXPECT_EQ(before[3], 0);
  const double lowest = before.head(3).minCoeff();
  ASSERT_LT(lowest, 0);
  const Decision& d = ed.Decide(a, AllUsable(4), false);
  EXPECT_EQ(d.joined, (std::vector<int>{3}));
  // Its first step's score is averaged into the lowest standing: it ranks
  // last, it does not lead the active set.
  const double centre = (0.0 + 0.25 + 0.5 + 1.0) / 4;
  const double s3 = -(1.0 - centre) * (1.0 - centre);
  EXPECT_NEAR(d.moving_average[3], 0.01 * s3 + 0.99 * lowest, 1e-15);
  EXPECT_NE(d.active.front(), 3);
  // Once in, it is no newcomer again, also after missing steps.
  EXPECT_TRUE(ed.Decide(a, three, false).joined.empty());
  EXPECT_TRUE(ed.Decide(a, AllUsable(4), false).joined.empty());
  EXPECT_EQ(ed.TookPart(false), (std::vector<char>{1, 1, 1, 1}));
  // The test history has its own newcomers: at its first step all are.
  EXPECT_TRUE(ed.Decide(a, three, true).joined.empty());
  EXPECT_EQ(ed.TookPart(true), (std::vector<char>{1, 1, 1, 0}));
  // A run that starts with every member (the paper's) never sees one.
  Strategy fresh(StrategyPreset("M-ED-M"), 4, Vec({-2.0}), Vec({2.0}));
  EXPECT_TRUE(fresh.Decide(a, AllUsable(4), false).joined.empty());
  EXPECT_EQ(fresh.MovingAverage(false)[3], 0.01 * s3);
  // Restored from a checkpoint, the flags go on; Reset forgets them.
  fresh.SetTookPart(ed.TookPart(false), ed.TookPart(true));
  EXPECT_EQ(fresh.TookPart(true), ed.TookPart(true));
  EXPECT_THROW(fresh.SetTookPart({1, 1}, {1, 1}), std::invalid_argument);
  fresh.Reset();
  EXPECT_EQ(fresh.TookPart(false), (std::vector<char>{0, 0, 0, 0}));
}

TEST(StrategyTest, IdenticalProposalsGiveThatAction) {
  Rng rng(7);
  const Eigen::VectorXd lo = Vec({-1.0, -3.0, 0.0});
  const Eigen::VectorXd hi = Vec({1.0, 3.0, 20.0});
  for (const std::string& name : StrategyPresetNames()) {
    Strategy s(StrategyPreset(name), 16, lo, hi);
    for (int t = 0; t < 5; ++t) {
      ActionMatrix a(16, 3);
      Eigen::VectorXd x(3);
      for (int l = 0; l < 3; ++l) x[l] = rng.Uniform(lo[l], hi[l]);
      for (int i = 0; i < 16; ++i) a.row(i) = x.transpose();
      const Decision& d = s.Decide(a, AllUsable(16), t % 2 == 1);
      for (int l = 0; l < 3; ++l) EXPECT_EQ(d.action[l], x[l]) << name;
    }
  }
}

// Random proposals with some members missing or NaN; checks bounds and the
// per-dimension hull of the usable proposals.
TEST(StrategyTest, ResultInBoundsAndHull) {
  Rng rng(11);
  const Eigen::VectorXd lo = Vec({-1.0, -15.0, -1.0, -1.0, -1.0, -1.0});
  const Eigen::VectorXd hi = Vec({1.0, 15.0, 1.0, 1.0, 1.0, 1.0});
  for (const std::string& name : StrategyPresetNames()) {
    Strategy s(StrategyPreset(name), 16, lo, hi);
    for (int t = 0; t < 60; ++t) {
      ActionMatrix a(16, 6);
      std::vector<Status> st(16, Status::kUsable);
      for (int i = 0; i < 16; ++i) {
        for (int l = 0; l < 6; ++l) a(i, l) = rng.Uniform(lo[l], hi[l]);
        const double u = rng.Uniform();
        if (u < 0.1) st[i] = Status::kMissing;
        if (u > 0.9) a(i, rng.UniformInt(6)) = std::nan("");
      }
      const Decision& d = s.Decide(a, st, rng.Uniform() < 0.3);
      ASSERT_FALSE(d.safe);
      for (int l = 0; l < 6; ++l) {
        double mn = std::numeric_limits<double>::infinity(), mx = -mn;
        for (int i = 0; i < 16; ++i) {
          if (d.received[i] != Status::kUsable) continue;
          mn = std::min(mn, a(i, l));
          mx = std::max(mx, a(i, l));
        }
        EXPECT_GE(d.action[l], mn) << name;
        EXPECT_LE(d.action[l], mx) << name;
        EXPECT_GE(d.action[l], lo[l]);
        EXPECT_LE(d.action[l], hi[l]);
      }
      for (int id : d.active) EXPECT_EQ(d.received[id], Status::kUsable);
    }
  }
}

// Relabelling members changes nothing but tie outcomes. Proposals are a
// noisy cluster (so densities are well above 1 and distinct).
TEST(StrategyTest, PermutingMembersOnlyRelabels) {
  Rng rng(5);
  const int n = 16, k = 2;
  const Eigen::VectorXd lo = Vec({-1.0, -1.0}), hi = Vec({1.0, 1.0});
  std::vector<int> perm(n);
  for (int i = 0; i < n; ++i) perm[i] = i;
  for (int i = n - 1; i > 0; --i)
    std::swap(perm[i], perm[rng.UniformInt(i + 1)]);
  std::vector<ActionMatrix> steps;
  for (int t = 0; t < 20; ++t) {
    ActionMatrix a(n, k);
    for (int i = 0; i < n; ++i) {
      const double spread = i < 5 ? 0.01 : 0.03;  // some members are better
      for (int l = 0; l < k; ++l) a(i, l) = 0.2 + spread * rng.Normal();
    }
    steps.push_back(a);
  }
  for (const std::string& name : StrategyPresetNames()) {
    SCOPED_TRACE(name);
    Strategy s(StrategyPreset(name), n, lo, hi);
    Strategy p(StrategyPreset(name), n, lo, hi);
    for (const ActionMatrix& a : steps) {
      ActionMatrix b(n, k);
      for (int i = 0; i < n; ++i) b.row(perm[i]) = a.row(i);
      const Decision ds = s.Decide(a, AllUsable(n), false);
      const Decision& dp = p.Decide(b, AllUsable(n), false);
      for (int l = 0; l < k; ++l)
        EXPECT_NEAR(ds.action[l], dp.action[l], 1e-12);
      for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(ds.moving_average[i], dp.moving_average[perm[i]], 1e-12);
      }
      ASSERT_EQ(ds.active.size(), dp.active.size());
      std::set<int> mapped, orig(ds.active.begin(), ds.active.end());
      for (size_t j = 0; j < ds.active.size(); ++j)
        mapped.insert(perm[ds.active[j]]);
      EXPECT_EQ(mapped, std::set<int>(dp.active.begin(), dp.active.end()));
      if (StrategyPreset(name).score != ScoreKind::kNone) {
        for (size_t j = 0; j < ds.active.size(); ++j) {
          EXPECT_EQ(perm[ds.active[j]], dp.active[j]);
        }
      }
    }
  }
}

TEST(StrategyTest, TiesGoToTheLowerIdWhateverTheLabels) {
  // Two identical proposals form the densest point; whichever ids carry
  // them, the lower id is best.
  std::vector<double> v = {-0.9, -0.6, -0.3, 0.4, 0.0, 0.3, 0.6, 0.9};
  for (auto [x, y] : {std::pair<int, int>{3, 6}, {6, 3}, {1, 7}, {5, 2}}) {
    std::vector<double> w = v;
    w[x] = w[y] = 0.1;
    Strategy s(StrategyPreset("DS-B"), 8, Vec({-1.0}), Vec({1.0}));
    const Decision& d = s.Decide(Column(w), AllUsable(8), false);
    EXPECT_EQ(d.active[0], std::min(x, y));
    EXPECT_EQ(d.active[1], std::max(x, y));
    EXPECT_EQ(d.action[0], 0.1);
  }
}

TEST(StrategyTest, SeparateLearningAndTestHistories) {
  Strategy s(StrategyPreset("M-ED-M"), 4, Vec({-1.0}), Vec({1.0}));
  const ActionMatrix a = Column({0.0, 0.1, 0.2, 0.9});
  const ActionMatrix b = Column({0.9, 0.1, 0.2, 0.0});
  for (int t = 0; t < 10; ++t) s.Decide(a, AllUsable(4), false);
  const Eigen::VectorXd learning = s.MovingAverage(false);
  EXPECT_TRUE(s.MovingAverage(true).isZero());
  // Test episodes: only the test history moves, starting from zero.
  const Decision& d = s.Decide(b, AllUsable(4), true);
  EXPECT_TRUE(d.test);
  EXPECT_EQ(s.MovingAverage(false), learning);
  const double c = 0.3;  // mean of b
  EXPECT_NEAR(d.moving_average[0], 0.01 * -(0.9 - c) * (0.9 - c), 1e-15);
  EXPECT_NEAR(d.moving_average[3], 0.01 * -(0.0 - c) * (0.0 - c), 1e-15);
  const Eigen::VectorXd test = s.MovingAverage(true);
  // Back to learning (a new episode): continues, not reset.
  s.Decide(a, AllUsable(4), false);
  EXPECT_EQ(s.MovingAverage(true), test);
  EXPECT_NE(s.MovingAverage(false), learning);
  EXPECT_LT(s.MovingAverage(false)[3], learning[3]);
  s.Reset();
  EXPECT_TRUE(s.MovingAverage(false).isZero());
  EXPECT_TRUE(s.MovingAverage(true).isZero());
  s.SetMovingAverages(learning, test);
  EXPECT_EQ(s.MovingAverage(false), learning);
  EXPECT_THROW(s.SetMovingAverages(learning, Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
}

TEST(StrategyTest, InvalidAndAbsentProposalsAreExcluded) {
  Strategy s(StrategyPreset("M-ED-M"), 5, Vec({-1.0}), Vec({1.0}));
  ActionMatrix a = Column({0.1, 0.2, 0.3, 0.0, 0.0});
  for (int t = 0; t < 3; ++t) s.Decide(a, AllUsable(5), false);
  const Eigen::VectorXd before = s.MovingAverage(false);
  a(3, 0) = std::numeric_limits<double>::quiet_NaN();
  a(4, 0) = std::numeric_limits<double>::infinity();
  a(0, 0) = 1e300;  // usable, clipped to 1
  std::vector<Status> st = AllUsable(5);
  st[1] = Status::kMissing;
  a(1, 0) = std::nan("");  // whatever a missing row holds is ignored
  const Decision& d = s.Decide(a, st, false);
  EXPECT_EQ(d.num_usable, 2);
  EXPECT_EQ(d.num_missing, 1);
  EXPECT_EQ(d.num_invalid, 2);
  EXPECT_EQ(d.num_clipped, 1);
  EXPECT_EQ(d.received, (std::vector<Status>{Status::kUsable, Status::kMissing,
                                             Status::kUsable, Status::kInvalid,
                                             Status::kInvalid}));
  // Mean of the usable 1.0 (clipped) and 0.3 is 0.65; k = max(1, 5/4) = 1.
  EXPECT_EQ(d.active.size(), 1u);
  for (int i : {1, 3, 4}) EXPECT_EQ(d.moving_average[i], before[i]);
  EXPECT_NEAR(d.moving_average[0], 0.01 * -(0.35 * 0.35) + 0.99 * before[0],
              1e-15);
  EXPECT_TRUE(std::isfinite(d.action[0]));
  for (int id : d.active) EXPECT_TRUE(id == 0 || id == 2);
  // A caller-flagged invalid row (wrong width) is excluded too.
  st = AllUsable(5);
  st[2] = Status::kInvalid;
  a = Column({0.1, 0.2, 0.3, 0.0, 0.0});
  const Decision& e = s.Decide(a, st, false);
  EXPECT_EQ(e.num_invalid, 1);
  EXPECT_EQ(e.received[2], Status::kInvalid);
}

TEST(StrategyTest, NoUsableProposalGivesTheSafeAction) {
  for (auto [lo, hi, safe] : {std::tuple<double, double, double>{-2, 2, 0},
                              {0.5, 2, 0.5},
                              {-2, -1, -1}}) {
    Strategy s(StrategyPreset("DC-ED-DC"), 3, Vec({lo, -1}), Vec({hi, 1}));
    ActionMatrix a = ActionMatrix::Constant(3, 2, std::nan(""));
    std::vector<Status> st = {Status::kMissing, Status::kUsable,
                              Status::kInvalid};
    const Decision& d = s.Decide(a, st, false);
    EXPECT_TRUE(d.safe);
    EXPECT_EQ(d.action[0], safe);
    EXPECT_EQ(d.action[1], 0.0);
    EXPECT_TRUE(d.active.empty());
    EXPECT_EQ(d.num_invalid, 2);
    EXPECT_EQ(d.num_missing, 1);
    EXPECT_TRUE(d.moving_average.isZero());
  }
}

TEST(StrategyTest, RejectsBadShapesAndBounds) {
  const StrategyConfig c = StrategyPreset("M");
  EXPECT_THROW(Strategy(c, 0, Vec({-1}), Vec({1})), std::invalid_argument);
  EXPECT_THROW(Strategy(c, 65, Vec({-1}), Vec({1})), std::invalid_argument);
  EXPECT_THROW(Strategy(c, 4, Vec({1}), Vec({1})), std::invalid_argument);
  EXPECT_THROW(Strategy(c, 4, Vec({-1, 0}), Vec({1})), std::invalid_argument);
  EXPECT_THROW(Strategy(c, 4, Vec({-INFINITY}), Vec({1})),
               std::invalid_argument);
  StrategyConfig bad = c;
  bad.alpha = 0;
  EXPECT_THROW(Strategy(bad, 4, Vec({-1}), Vec({1})), std::invalid_argument);
  Strategy s(c, 4, Vec({-1}), Vec({1}));
  EXPECT_THROW(s.Decide(ActionMatrix::Zero(3, 1), AllUsable(4), false),
               std::invalid_argument);
  EXPECT_THROW(s.Decide(ActionMatrix::Zero(4, 2), AllUsable(4), false),
               std::invalid_argument);
  EXPECT_THROW(s.Decide(ActionMatrix::Zero(4, 1), AllUsable(3), false),
               std::invalid_argument);
  Strategy one(c, 1, Vec({-1}), Vec({1}));
  EXPECT_EQ(one.Decide(Column({0.25}), AllUsable(1), false).action[0], 0.25);
}

TEST(StrategyTest, DecideDoesNotAllocate) {
  // The counter sees allocations at all.
  const long probe = g_allocations.load();
  void* volatile probe_block = ::operator new(16);
  ::operator delete(probe_block);
  ASSERT_GT(g_allocations.load(), probe);
  Rng rng(3);
  for (const std::string& name : StrategyPresetNames()) {
    for (bool density_centre : {false, true}) {
      StrategyConfig c = StrategyPreset(name);
      if (density_centre && c.score != ScoreKind::kEuclideanDistance) continue;
      if (density_centre) c.center = CenterKind::kDensity;
      Strategy s(c, 16, Eigen::VectorXd::Constant(6, -1.0),
                 Eigen::VectorXd::Constant(6, 1.0));
      ActionMatrix a(16, 6);
      for (int i = 0; i < 16; ++i) {
        for (int l = 0; l < 6; ++l) a(i, l) = rng.Uniform(-1, 1);
      }
      std::vector<Status> st = AllUsable(16);
      st[4] = Status::kMissing;
      s.Decide(a, st, false);
      const long before = g_allocations.load();
      for (int t = 0; t < 10; ++t) s.Decide(a, st, t % 2 == 0);
      EXPECT_EQ(g_allocations.load() - before, 0) << name;
    }
  }
}

}  // namespace
}  // namespace hbf
