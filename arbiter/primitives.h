#pragma once

#include <vector>

#include <Eigen/Core>

namespace hbf {

/// The proposals of one step, one row per member (N × k), in action units.
/// Row-major so that one member's action is contiguous.
using ActionMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Scratch memory for the primitives, sized once for N members and k action
/// dimensions, so that no primitive allocates per call.
struct PrimitiveWorkspace {
  PrimitiveWorkspace(int num_members, int action_dim);

  std::vector<int> remaining;  // Members still in a data-center loop.
  Eigen::VectorXd mean;        // k
  Eigen::VectorXd values;      // N, indexed by member id.
};

// The primitives below work on the subset `ids` of the rows of an N × k
// matrix (the members that take part: the usable ones, or the active set).
// Ids must be distinct and in 0 .. N-1; their order only changes the order
// of floating-point sums, never a tie outcome. Results indexed "by member
// id" are written at the member's row index of an N-vector and left
// untouched for members not in `ids`.

/// Writes the mean of the rows `ids` (non-empty) to `out` (size k),
/// clamped per dimension into the rows' [min, max] (rounding cannot step
/// outside it; the mean of identical rows is exactly that row).
void MeanAction(const ActionMatrix& actions, const std::vector<int>& ids,
                Eigen::Ref<Eigen::VectorXd> out);

/// Data center: starting from the rows `ids` (non-empty), repeatedly removes
/// the member farthest (squared Euclidean distance) from the mean of those
/// still present, until two remain; writes their mean to `out` (size k).
/// With one or two members it writes their mean. Among exact ties the member
/// with the HIGHER id is removed, so the lower id survives. When
/// `removal_order` is not null it receives the removed ids, first removed
/// first (capacity should be reserved by the caller to stay allocation-free).
void DataCenter(const ActionMatrix& actions, const std::vector<int>& ids,
                PrimitiveWorkspace* workspace, Eigen::Ref<Eigen::VectorXd> out,
                std::vector<int>* removal_order = nullptr);

/// Maps the rows `ids` to [-1, 1] per dimension with the action bounds:
/// n = -1 + 2 (a - min) / (max - min). `normalised` must be N × k; rows not
/// in `ids` are left untouched. Requires min < max in every dimension.
void NormaliseActions(const ActionMatrix& actions, const std::vector<int>& ids,
                      const Eigen::VectorXd& action_min,
                      const Eigen::VectorXd& action_max,
                      ActionMatrix* normalised);

/// Kernel densities among the rows `ids` of already normalised actions:
/// d_i = sum over j in ids (j = i included) of exp(-|n_i - n_j|^2 / r^2),
/// so every d_i >= 1. Written by member id into `density` (size N).
void Densities(const ActionMatrix& normalised, const std::vector<int>& ids,
               double radius, Eigen::Ref<Eigen::VectorXd> density);

/// The id in `ids` (non-empty) with the largest value (indexed by member
/// id); among exact ties the lowest id wins.
int ArgMaxLowestId(const Eigen::Ref<const Eigen::VectorXd>& values,
                   const std::vector<int>& ids);

/// The density centre of the rows `ids`: the member with the highest density
/// among them (lowest id among exact ties). Uses workspace->values.
int DensityCenter(const ActionMatrix& normalised, const std::vector<int>& ids,
                  double radius, PrimitiveWorkspace* workspace);

/// ED scores: s_i = -|a_i - c|^2 (squared distance in action units) for the
/// rows `ids`, written by member id into `scores` (size N).
void SquaredDistanceScores(const ActionMatrix& actions,
                           const std::vector<int>& ids,
                           const Eigen::Ref<const Eigen::VectorXd>& center,
                           Eigen::Ref<Eigen::VectorXd> scores);

/// Data-center ranking (DCR) weights for the rows `ids`: runs the data-center
/// removal loop; every member starts with 1 + delta (N - 1), N =
/// `num_members` (the ensemble size), and after each removal iteration every
/// member removed so far (the one just removed included) loses delta. With
/// M = |ids| there are max(0, M - 2) iterations; the member removed at
/// iteration t (1-based) ends with 1 + delta (N - 1) - delta (M - 1 - t),
/// the two survivors with 1 + delta (N - 1). With all N members present this
/// is 1 + delta t, as in GRL. Written by member id into `weights` (size N).
/// `removal_order` is scratch (capacity N reserved by the caller).
void DataCenterRankingWeights(const ActionMatrix& actions,
                              const std::vector<int>& ids, double delta,
                              int num_members, PrimitiveWorkspace* workspace,
                              std::vector<int>* removal_order,
                              Eigen::Ref<Eigen::VectorXd> weights);

/// MA_i <- alpha s_i + (1 - alpha) MA_i for the members `ids` only; the
/// other entries keep their value.
void UpdateMovingAverage(const Eigen::Ref<const Eigen::VectorXd>& scores,
                         const std::vector<int>& ids, double alpha,
                         Eigen::Ref<Eigen::VectorXd> moving_average);

/// The size of the active set: k = max(1, floor(N p)) with N the ensemble
/// size, at most the number of usable members (0 when none is usable). A
/// relative 1e-9 slack absorbs rounding in N p (e.g. 0.29 * 100).
int ActiveSetSize(int num_members, int num_usable, double percentile);

/// Percentile filter: writes to `active` the `count` members of `ids` with
/// the highest moving average, best first; ties go to the lower id.
/// `active` should have capacity N reserved to stay allocation-free.
void SelectActive(const Eigen::Ref<const Eigen::VectorXd>& moving_average,
                  const std::vector<int>& ids, int count,
                  std::vector<int>* active);

}  // namespace hbf
