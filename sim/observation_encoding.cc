#include "sim/observation_encoding.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace hbf {

ObservationEncoding::ObservationEncoding(Eigen::VectorXd min,
                                         Eigen::VectorXd max,
                                         std::vector<bool> sin_cos)
    : min_(std::move(min)), max_(std::move(max)), sin_cos_(std::move(sin_cos)) {
  if (min_.size() != max_.size()) {
    throw std::invalid_argument(
        "ObservationEncoding: min and max bounds differ in size");
  }
  if (sin_cos_.empty()) sin_cos_.assign(min_.size(), false);
  if (static_cast<Eigen::Index>(sin_cos_.size()) != min_.size()) {
    throw std::invalid_argument(
        "ObservationEncoding: one sin/cos flag per dimension expected");
  }
  encoded_dim_ = static_cast<int>(min_.size());
  for (Eigen::Index d = 0; d < min_.size(); ++d) {
    if (!(max_[d] > min_[d])) {
      throw std::invalid_argument(
          "ObservationEncoding: bound max <= min in "
          "dimension " +
          std::to_string(d));
    }
    if (sin_cos_[d]) ++encoded_dim_;
  }
}

Eigen::VectorXd ObservationEncoding::Encode(
    const Eigen::Ref<const Eigen::VectorXd>& obs) const {
  if (obs.size() != min_.size()) {
    throw std::invalid_argument(
        "ObservationEncoding: observation has " + std::to_string(obs.size()) +
        " dimensions, expected " + std::to_string(min_.size()));
  }
  Eigen::VectorXd out(encoded_dim_);
  int j = 0;
  for (Eigen::Index d = 0; d < obs.size(); ++d) {
    const double n = (obs[d] - min_[d]) / (max_[d] - min_[d]);
    if (sin_cos_[d]) {
      out[j++] = std::sin(2 * M_PI * n);
      out[j++] = std::cos(2 * M_PI * n);
    } else {
      out[j++] = n;
    }
  }
  return out;
}

}  // namespace hbf
