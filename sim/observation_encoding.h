#pragma once

#include <vector>

#include <Eigen/Core>

namespace hbf {

/// The observation preprocessing the networks see (GRL's normalizing
/// projector with signed = 0, then its geometric projector with
/// normalized = 1): every dimension d is first mapped to
///   n_d = (o_d - min_d) / (max_d - min_d)
/// (no clipping, so out-of-bound values leave [0, 1]); then every flagged
/// dimension is replaced, in place, by the pair (sin 2 pi n_d, cos 2 pi n_d).
/// The encoded width is the raw width plus the number of flagged dimensions.
class ObservationEncoding {
 public:
  /// `min`, `max`: declared observation bounds (max > min per dimension);
  /// `sin_cos`: one flag per dimension (empty = no flags). Throws
  /// std::invalid_argument on inconsistent sizes or bounds.
  ObservationEncoding(Eigen::VectorXd min, Eigen::VectorXd max,
                      std::vector<bool> sin_cos);

  int InputDim() const { return static_cast<int>(min_.size()); }
  int EncodedDim() const { return encoded_dim_; }
  const Eigen::VectorXd& Min() const { return min_; }
  const Eigen::VectorXd& Max() const { return max_; }
  const std::vector<bool>& SinCosFlags() const { return sin_cos_; }

  /// Encodes one raw observation of width InputDim().
  Eigen::VectorXd Encode(const Eigen::Ref<const Eigen::VectorXd>& obs) const;

 private:
  Eigen::VectorXd min_;
  Eigen::VectorXd max_;
  std::vector<bool> sin_cos_;
  int encoded_dim_ = 0;
};

}  // namespace hbf
