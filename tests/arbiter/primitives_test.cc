#include "arbiter/primitives.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace hbf {
namespace {

ActionMatrix Rows(const std::vector<std::vector<double>>& rows) {
  ActionMatrix m(rows.size(), rows[0].size());
  for (size_t i = 0; i < rows.size(); ++i) {
    for (size_t l = 0; l < rows[i].size(); ++l) m(i, l) = rows[i][l];
  }
  return m;
}

std::vector<int> Iota(int n) {
  std::vector<int> ids(n);
  for (int i = 0; i < n; ++i) ids[i] = i;
  return ids;
}

TEST(PrimitivesTest, MeanOfSubset) {
  const ActionMatrix a = Rows({{0.0, 2.0}, {1.0, 4.0}, {5.0, -3.0}});
  Eigen::VectorXd out(2);
  MeanAction(a, {0, 1, 2}, out);
  EXPECT_DOUBLE_EQ(out[0], 2.0);
  EXPECT_DOUBLE_EQ(out[1], 1.0);
  MeanAction(a, {2, 0}, out);
  EXPECT_DOUBLE_EQ(out[0], 2.5);
  EXPECT_DOUBLE_EQ(out[1], -0.5);
}

TEST(PrimitivesTest, DataCenterOfThreePoints) {
  // Mean 2; squared distances 4, 1, 9: drop 5 (id 2); mean of 0 and 1.
  const ActionMatrix a = Rows({{0.0}, {1.0}, {5.0}});
  PrimitiveWorkspace ws(3, 1);
  Eigen::VectorXd out(1);
  std::vector<int> order;
  DataCenter(a, Iota(3), &ws, out, &order);
  EXPECT_DOUBLE_EQ(out[0], 0.5);
  EXPECT_EQ(order, (std::vector<int>{2}));
}

TEST(PrimitivesTest, DataCenterOfFourPointsBreaksTiesTowardsLowerId) {
  // Mean (1.25, 1.25): distances 3.125, 1.625, 1.625, 15.125 -> drop id 3.
  // Mean (1/3, 1/3): distances 2/9, 5/9, 5/9: ids 1 and 2 tie exactly, the
  // higher id (2) goes. Result: mean of (0,0) and (1,0).
  const ActionMatrix a = Rows({{0, 0}, {1, 0}, {0, 1}, {4, 4}});
  PrimitiveWorkspace ws(4, 2);
  Eigen::VectorXd out(2);
  std::vector<int> order;
  DataCenter(a, Iota(4), &ws, out, &order);
  EXPECT_EQ(order, (std::vector<int>{3, 2}));
  EXPECT_DOUBLE_EQ(out[0], 0.5);
  EXPECT_DOUBLE_EQ(out[1], 0.0);
  // Swapping the tied members swaps the survivor: the lower id survives.
  const ActionMatrix b = Rows({{0, 0}, {0, 1}, {1, 0}, {4, 4}});
  DataCenter(b, Iota(4), &ws, out, &order);
  EXPECT_EQ(order, (std::vector<int>{3, 2}));
  EXPECT_DOUBLE_EQ(out[0], 0.0);
  EXPECT_DOUBLE_EQ(out[1], 0.5);
}

TEST(PrimitivesTest, DataCenterOfSixteenPointsFindsTheTightPair) {
  // Fourteen outliers at +-100 .. +-700 and a pair at 0.1, 0.3. The mean
  // starts at 0.025, so -700 (id 0) is farthest; the pair is never the
  // farthest while an outlier remains. DC = 0.2, the mean is 0.025.
  std::vector<std::vector<double>> rows;
  for (int j = 7; j >= 1; --j) rows.push_back({-100.0 * j});
  for (int j = 1; j <= 7; ++j) rows.push_back({100.0 * j});
  rows.push_back({0.1});
  rows.push_back({0.3});
  const ActionMatrix a = Rows(rows);
  PrimitiveWorkspace ws(16, 1);
  Eigen::VectorXd out(1);
  std::vector<int> order;
  DataCenter(a, Iota(16), &ws, out, &order);
  EXPECT_DOUBLE_EQ(out[0], (0.1 + 0.3) / 2);
  ASSERT_EQ(order.size(), 14u);
  EXPECT_EQ(order[0], 0);   // -700
  EXPECT_EQ(order[1], 13);  // then +700 (mean 700.4 / 15 = 46.7)
  for (int id : order) EXPECT_LT(id, 14);
  MeanAction(a, Iota(16), out);
  EXPECT_DOUBLE_EQ(out[0], 0.025);
}

TEST(PrimitivesTest, DataCenterOfOneOrTwo) {
  const ActionMatrix a = Rows({{1.0}, {2.0}});
  PrimitiveWorkspace ws(2, 1);
  Eigen::VectorXd out(1);
  DataCenter(a, {1}, &ws, out);
  EXPECT_DOUBLE_EQ(out[0], 2.0);
  DataCenter(a, {0, 1}, &ws, out);
  EXPECT_DOUBLE_EQ(out[0], 1.5);
}

TEST(PrimitivesTest, DensityOfClusteredPoints) {
  // Bounds [-3, 3]: normalised n = a / 3 -> 0, 0.01, 0.5. With r = 0.025:
  // d0 = d1 = 1 + exp(-(0.01 / 0.025)^2) = 1 + exp(-0.16); the far point has
  // only itself (exp(-384) is negligible).
  const ActionMatrix a = Rows({{0.0}, {0.03}, {1.5}});
  ActionMatrix n(3, 1);
  NormaliseActions(a, Iota(3), Eigen::VectorXd::Constant(1, -3.0),
                   Eigen::VectorXd::Constant(1, 3.0), &n);
  EXPECT_NEAR(n(1, 0), 0.01, 1e-15);
  EXPECT_NEAR(n(2, 0), 0.5, 1e-15);
  Eigen::VectorXd d(3);
  Densities(n, Iota(3), 0.025, d);
  EXPECT_NEAR(d[0], 1.0 + std::exp(-0.16), 1e-12);
  EXPECT_NEAR(d[0], 1.8521437889662113, 1e-12);
  EXPECT_NEAR(d[1], 1.8521437889662113, 1e-12);
  EXPECT_NEAR(d[2], 1.0, 1e-12);
  // d0 and d1 tie exactly: the lower id is the density centre.
  EXPECT_EQ(d[0], d[1]);
  PrimitiveWorkspace ws(3, 1);
  EXPECT_EQ(DensityCenter(n, Iota(3), 0.025, &ws), 0);
  EXPECT_EQ(DensityCenter(n, {2, 1}, 0.025, &ws), 1);
}

TEST(PrimitivesTest, DensityInTwoDimensions) {
  // |(0.01, 0.01)|^2 / r^2 = 0.0002 / 0.000625 = 0.32.
  const ActionMatrix n = Rows({{0.0, 0.0}, {0.01, 0.01}, {0.0, 0.02}});
  Eigen::VectorXd d(3);
  Densities(n, Iota(3), 0.025, d);
  const double e01 = std::exp(-0.32);  // ids 0,1 and ids 1,2
  const double e02 = std::exp(-0.64);  // |(0, 0.02)|^2 / r^2
  EXPECT_NEAR(d[0], 1 + e01 + e02, 1e-12);
  EXPECT_NEAR(d[1], 1 + 2 * e01, 1e-12);
  EXPECT_NEAR(d[2], 1 + e01 + e02, 1e-12);
  PrimitiveWorkspace ws(3, 2);
  EXPECT_EQ(DensityCenter(n, Iota(3), 0.025, &ws), 1);
}

TEST(PrimitivesTest, DensityOfSpreadPointsIsOneAndTiesGoLow) {
  const ActionMatrix n = Rows({{-0.5}, {0.0}, {0.5}});
  Eigen::VectorXd d(3);
  Densities(n, Iota(3), 0.025, d);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(d[i], 1.0, 1e-15);
  PrimitiveWorkspace ws(3, 1);
  EXPECT_EQ(DensityCenter(n, {2, 1, 0}, 0.025, &ws), 0);
  EXPECT_EQ(DensityCenter(n, {2, 1}, 0.025, &ws), 1);
}

TEST(PrimitivesTest, SquaredDistanceScores) {
  const ActionMatrix a = Rows({{0, 0}, {1, 2}, {3, 1}});
  Eigen::VectorXd c(2);
  c << 1, 1;
  Eigen::VectorXd s = Eigen::VectorXd::Constant(3, 99.0);
  SquaredDistanceScores(a, {0, 2}, c, s);
  EXPECT_DOUBLE_EQ(s[0], -2.0);
  EXPECT_DOUBLE_EQ(s[1], 99.0);  // not in ids: untouched
  EXPECT_DOUBLE_EQ(s[2], -4.0);
}

TEST(PrimitivesTest, DataCenterRankingWeightsAllPresent) {
  // The four points above, N = 4, delta 0.3: start 1.9; removal order 3, 2.
  // id 3 (iteration 1) loses 0.3 twice, id 2 (iteration 2) once.
  const ActionMatrix a = Rows({{0, 0}, {1, 0}, {0, 1}, {4, 4}});
  PrimitiveWorkspace ws(4, 2);
  std::vector<int> order;
  order.reserve(4);
  Eigen::VectorXd w(4);
  DataCenterRankingWeights(a, Iota(4), 0.3, 4, &ws, &order, w);
  EXPECT_NEAR(w[0], 1.9, 1e-12);
  EXPECT_NEAR(w[1], 1.9, 1e-12);
  EXPECT_NEAR(w[2], 1.6, 1e-12);
  EXPECT_NEAR(w[3], 1.3, 1e-12);
}

TEST(PrimitivesTest, DataCenterRankingWeightsSixteen) {
  // GRL: 1.3 for the first removed, 5.2 for the last, 5.5 for survivors.
  std::vector<std::vector<double>> rows;
  for (int j = 7; j >= 1; --j) rows.push_back({-100.0 * j});
  for (int j = 1; j <= 7; ++j) rows.push_back({100.0 * j});
  rows.push_back({0.1});
  rows.push_back({0.3});
  const ActionMatrix a = Rows(rows);
  PrimitiveWorkspace ws(16, 1);
  std::vector<int> order;
  order.reserve(16);
  Eigen::VectorXd w(16);
  DataCenterRankingWeights(a, Iota(16), 0.3, 16, &ws, &order, w);
  ASSERT_EQ(order.size(), 14u);
  for (int t = 1; t <= 14; ++t) {
    EXPECT_NEAR(w[order[t - 1]], 1.0 + 0.3 * t, 1e-12) << "iteration " << t;
  }
  EXPECT_NEAR(w[0], 1.3, 1e-12);
  EXPECT_NEAR(w[14], 5.5, 1e-12);
  EXPECT_NEAR(w[15], 5.5, 1e-12);
}

TEST(PrimitivesTest, DataCenterRankingWeightsWithMissingMembers) {
  // Four of sixteen members present: all start at 5.5, two iterations.
  const ActionMatrix a = Rows({{0, 0}, {1, 0}, {0, 1}, {4, 4}, {9, 9}});
  PrimitiveWorkspace ws(16, 2);
  std::vector<int> order;
  order.reserve(16);
  Eigen::VectorXd w = Eigen::VectorXd::Constant(5, -1.0);
  DataCenterRankingWeights(a, {0, 1, 2, 3}, 0.3, 16, &ws, &order, w);
  EXPECT_NEAR(w[0], 5.5, 1e-12);
  EXPECT_NEAR(w[1], 5.5, 1e-12);
  EXPECT_NEAR(w[2], 5.2, 1e-12);
  EXPECT_NEAR(w[3], 4.9, 1e-12);
  EXPECT_EQ(w[4], -1.0);
}

TEST(PrimitivesTest, MovingAverageOnlyForGivenMembers) {
  Eigen::VectorXd ma(3), s(3);
  ma << 1.0, 2.0, 3.0;
  s << 10.0, 20.0, 30.0;
  UpdateMovingAverage(s, {0, 2}, 0.01, ma);
  EXPECT_DOUBLE_EQ(ma[0], 0.01 * 10 + 0.99 * 1);
  EXPECT_DOUBLE_EQ(ma[1], 2.0);
  EXPECT_DOUBLE_EQ(ma[2], 0.01 * 30 + 0.99 * 3);
}

TEST(PrimitivesTest, ActiveSetSize) {
  EXPECT_EQ(ActiveSetSize(16, 16, 0.25), 4);
  EXPECT_EQ(ActiveSetSize(16, 16, 0.1), 1);
  EXPECT_EQ(ActiveSetSize(16, 16, 0.5), 8);
  EXPECT_EQ(ActiveSetSize(16, 16, 0.75), 12);
  EXPECT_EQ(ActiveSetSize(16, 16, 1.0), 16);
  EXPECT_EQ(ActiveSetSize(16, 3, 0.25), 3);  // fewer usable than k
  EXPECT_EQ(ActiveSetSize(16, 0, 0.25), 0);
  EXPECT_EQ(ActiveSetSize(10, 10, 0.05), 1);     // max(1, .)
  EXPECT_EQ(ActiveSetSize(100, 100, 0.29), 29);  // 28.999999999999996
  EXPECT_EQ(ActiveSetSize(1, 1, 0.25), 1);
}

TEST(PrimitivesTest, SelectActiveSortsByAverageThenLowerId) {
  Eigen::VectorXd ma(6);
  ma << 0.5, 0.7, 0.7, 0.1, 0.7, 0.9;
  std::vector<int> active;
  active.reserve(6);
  SelectActive(ma, {0, 1, 2, 3, 4}, 3, &active);
  EXPECT_EQ(active, (std::vector<int>{1, 2, 4}));
  SelectActive(ma, {4, 3, 2, 0}, 2, &active);
  EXPECT_EQ(active, (std::vector<int>{2, 4}));
  SelectActive(ma, {0, 1, 2, 3, 4, 5}, 6, &active);
  EXPECT_EQ(active, (std::vector<int>{5, 1, 2, 4, 0, 3}));
}

}  // namespace
}  // namespace hbf
