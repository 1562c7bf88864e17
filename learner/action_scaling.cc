#include "learner/action_scaling.h"

#include <algorithm>
#include <cmath>

namespace hbf {

bool ScaleToAction(const Eigen::VectorXf& y, const Eigen::VectorXd& action_min,
                   const Eigen::VectorXd& action_max, ExplorationNoise* noise,
                   Eigen::VectorXd* action) {
  const Eigen::Index k = action_min.size();
  action->resize(k);
  bool finite = true;
  for (Eigen::Index i = 0; i < k; ++i) {
    const double lo = action_min[i];
    const double hi = action_max[i];
    double yi = static_cast<double>(y[i]);
    if (!std::isfinite(yi)) {
      finite = false;
      yi = 0.0;
    }
    (*action)[i] = lo + (yi + 1.0) * 0.5 * (hi - lo);
  }
  if (noise != nullptr) noise->Apply(*action);
  for (Eigen::Index i = 0; i < k; ++i) {
    double& a = (*action)[i];
    if (!std::isfinite(a)) a = 0.5 * (action_min[i] + action_max[i]);
    a = std::min(std::max(a, action_min[i]), action_max[i]);
  }
  return finite;
}

}  // namespace hbf
