#include "arbiter/primitives.h"

#include <algorithm>
#include <cmath>

#include "common/check.h"

namespace hbf {
namespace {

double SquaredDistance(const double* a, const double* b, int k) {
  double sum = 0.0;
  for (int l = 0; l < k; ++l) {
    const double d = a[l] - b[l];
    sum += d * d;
  }
  return sum;
}

// The data-center removal loop shared by DataCenter and the DCR weights.
void RunDataCenter(const ActionMatrix& actions, const std::vector<int>& ids,
                   PrimitiveWorkspace* workspace,
                   Eigen::Ref<Eigen::VectorXd> out,
                   std::vector<int>* removal_order) {
  HBF_CHECK(!ids.empty());
  HBF_CHECK(out.size() == actions.cols());
  const int k = static_cast<int>(actions.cols());
  std::vector<int>& remaining = workspace->remaining;
  remaining.assign(ids.begin(), ids.end());
  if (removal_order != nullptr) removal_order->clear();
  Eigen::VectorXd& mean = workspace->mean;
  while (true) {
    MeanAction(actions, remaining, mean);
    if (remaining.size() <= 2) break;
    int farthest_pos = -1;
    double farthest = -1.0;
    for (int pos = 0; pos < static_cast<int>(remaining.size()); ++pos) {
      const int id = remaining[pos];
      const double d = SquaredDistance(actions.row(id).data(), mean.data(), k);
      // Exact ties: remove the higher id, so the lower id survives.
      if (d > farthest || (d == farthest && id > remaining[farthest_pos])) {
        farthest = d;
        farthest_pos = pos;
      }
    }
    HBF_CHECK(farthest_pos >= 0);
    if (removal_order != nullptr) {
      removal_order->push_back(remaining[farthest_pos]);
    }
    // Keep the order of the others so that sums stay in the caller's order.
    remaining.erase(remaining.begin() + farthest_pos);
  }
  out = mean;
}

}  // namespace

PrimitiveWorkspace::PrimitiveWorkspace(int num_members, int action_dim)
    : mean(Eigen::VectorXd::Zero(action_dim)),
      values(Eigen::VectorXd::Zero(num_members)) {
  remaining.reserve(num_members);
}

void MeanAction(const ActionMatrix& actions, const std::vector<int>& ids,
                Eigen::Ref<Eigen::VectorXd> out) {
  HBF_CHECK(!ids.empty());
  HBF_CHECK(out.size() == actions.cols());
  const int k = static_cast<int>(actions.cols());
  const double inv = 1.0 / static_cast<double>(ids.size());
  for (int l = 0; l < k; ++l) {
    double sum = 0.0;
    double lo = actions(ids[0], l);
    double hi = lo;
    for (int id : ids) {
      const double x = actions(id, l);
      sum += x;
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    // Rounding can step outside the rows' range; the mean of identical rows
    // is then exactly that row.
    out[l] = std::min(std::max(sum * inv, lo), hi);
  }
}

void DataCenter(const ActionMatrix& actions, const std::vector<int>& ids,
                PrimitiveWorkspace* workspace, Eigen::Ref<Eigen::VectorXd> out,
                std::vector<int>* removal_order) {
  RunDataCenter(actions, ids, workspace, out, removal_order);
}

void NormaliseActions(const ActionMatrix& actions, const std::vector<int>& ids,
                      const Eigen::VectorXd& action_min,
                      const Eigen::VectorXd& action_max,
                      ActionMatrix* normalised) {
  const int k = static_cast<int>(actions.cols());
  HBF_CHECK(action_min.size() == k && action_max.size() == k);
  HBF_CHECK(normalised->rows() == actions.rows() && normalised->cols() == k);
  for (int id : ids) {
    for (int l = 0; l < k; ++l) {
      const double width = action_max[l] - action_min[l];
      (*normalised)(id, l) =
          -1.0 + 2.0 * (actions(id, l) - action_min[l]) / width;
    }
  }
}

void Densities(const ActionMatrix& normalised, const std::vector<int>& ids,
               double radius, Eigen::Ref<Eigen::VectorXd> density) {
  HBF_CHECK(radius > 0.0);
  HBF_CHECK(density.size() == normalised.rows());
  const int k = static_cast<int>(normalised.cols());
  const double inv_r2 = 1.0 / (radius * radius);
  for (int i : ids) {
    const double* ni = normalised.row(i).data();
    double sum = 0.0;
    for (int j : ids) {
      sum +=
          std::exp(-SquaredDistance(ni, normalised.row(j).data(), k) * inv_r2);
    }
    density[i] = sum;
  }
}

int ArgMaxLowestId(const Eigen::Ref<const Eigen::VectorXd>& values,
                   const std::vector<int>& ids) {
  HBF_CHECK(!ids.empty());
  int best = ids[0];
  for (int id : ids) {
    if (values[id] > values[best] ||
        (values[id] == values[best] && id < best)) {
      best = id;
    }
  }
  return best;
}

int DensityCenter(const ActionMatrix& normalised, const std::vector<int>& ids,
                  double radius, PrimitiveWorkspace* workspace) {
  Densities(normalised, ids, radius, workspace->values);
  return ArgMaxLowestId(workspace->values, ids);
}

void SquaredDistanceScores(const ActionMatrix& actions,
                           const std::vector<int>& ids,
                           const Eigen::Ref<const Eigen::VectorXd>& center,
                           Eigen::Ref<Eigen::VectorXd> scores) {
  const int k = static_cast<int>(actions.cols());
  HBF_CHECK(center.size() == k);
  HBF_CHECK(scores.size() == actions.rows());
  for (int id : ids) {
    scores[id] = -SquaredDistance(actions.row(id).data(), center.data(), k);
  }
}

void DataCenterRankingWeights(const ActionMatrix& actions,
                              const std::vector<int>& ids, double delta,
                              int num_members, PrimitiveWorkspace* workspace,
                              std::vector<int>* removal_order,
                              Eigen::Ref<Eigen::VectorXd> weights) {
  HBF_CHECK(removal_order != nullptr);
  HBF_CHECK(weights.size() == actions.rows());
  HBF_CHECK(static_cast<int>(ids.size()) <= num_members);
  RunDataCenter(actions, ids, workspace, workspace->mean, removal_order);
  const double start = 1.0 + delta * static_cast<double>(num_members - 1);
  for (int id : ids) weights[id] = start;
  // The member removed at iteration t (1-based) of M - 2 loses delta at
  // iterations t .. M - 2.
  const int iterations = static_cast<int>(removal_order->size());
  for (int t = 1; t <= iterations; ++t) {
    const int id = (*removal_order)[t - 1];
    weights[id] = start - delta * static_cast<double>(iterations - t + 1);
  }
}

void UpdateMovingAverage(const Eigen::Ref<const Eigen::VectorXd>& scores,
                         const std::vector<int>& ids, double alpha,
                         Eigen::Ref<Eigen::VectorXd> moving_average) {
  HBF_CHECK(scores.size() == moving_average.size());
  for (int id : ids) {
    moving_average[id] =
        alpha * scores[id] + (1.0 - alpha) * moving_average[id];
  }
}

int ActiveSetSize(int num_members, int num_usable, double percentile) {
  HBF_CHECK(num_usable >= 0 && num_usable <= num_members);
  if (num_usable == 0) return 0;
  const double exact = static_cast<double>(num_members) * percentile;
  int count = static_cast<int>(std::floor(exact * (1.0 + 1e-9)));
  if (count < 1) count = 1;
  if (count > num_usable) count = num_usable;
  return count;
}

void SelectActive(const Eigen::Ref<const Eigen::VectorXd>& moving_average,
                  const std::vector<int>& ids, int count,
                  std::vector<int>* active) {
  HBF_CHECK(count >= 0 && count <= static_cast<int>(ids.size()));
  active->assign(ids.begin(), ids.end());
  // Insertion sort by (MA descending, id ascending): N <= 64, no allocation.
  auto before = [&moving_average](int a, int b) {
    if (moving_average[a] != moving_average[b]) {
      return moving_average[a] > moving_average[b];
    }
    return a < b;
  };
  std::vector<int>& v = *active;
  for (size_t i = 1; i < v.size(); ++i) {
    const int x = v[i];
    size_t j = i;
    while (j > 0 && before(x, v[j - 1])) {
      v[j] = v[j - 1];
      --j;
    }
    v[j] = x;
  }
  v.resize(count);
}

}  // namespace hbf
