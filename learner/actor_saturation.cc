#include "learner/actor_saturation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/check.h"

namespace hbf {

ActorSaturation MeasureActorSaturation(const Network& actor,
                                       const Eigen::MatrixXf& states) {
  HBF_CHECK(states.rows() == actor.inputs());
  const int last = actor.num_layers() - 1;
  HBF_CHECK(actor.layer(last).activation() == Activation::kTanh);
  ActorSaturation result;
  result.min_preactivation = std::numeric_limits<float>::infinity();
  result.max_preactivation = -std::numeric_limits<float>::infinity();
  if (states.cols() == 0) {
    result.min_preactivation = result.max_preactivation = 0;
    return result;
  }
  Network::Workspace ws = actor.MakeWorkspace(static_cast<int>(states.cols()));
  actor.Input(&ws) = states;
  actor.Forward(&ws);
  // The output layer's pre-activation z = W x + b, from its input.
  const DenseLayer& out = actor.layer(last);
  const Eigen::MatrixXf z =
      (out.Weights(actor.params()) * ws.x[last]).colwise() +
      out.Biases(actor.params());
  const Eigen::MatrixXf& y = actor.Output(ws);
  result.states = states.cols();
  result.outputs = z.size();
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    const float zi = z.data()[i];
    if (!std::isfinite(zi)) {
      ++result.nonfinite;
      continue;
    }
    result.min_preactivation = std::min(result.min_preactivation, zi);
    result.max_preactivation = std::max(result.max_preactivation, zi);
    if (std::fabs(y.data()[i]) == 1.0f) ++result.pinned;
  }
  if (result.nonfinite == result.outputs) {
    result.min_preactivation = result.max_preactivation = 0;
  }
  return result;
}

}  // namespace hbf
