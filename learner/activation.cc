#include "learner/activation.h"

#include <cmath>
#include <stdexcept>

namespace hbf {

const std::vector<std::string>& ActivationNames() {
  static const std::vector<std::string> kNames = {
      "relu", "softmax", "tanh", "sigmoid", "elu", "linear"};
  return kNames;
}

Activation ParseActivation(const std::string& name) {
  static const Activation kValues[] = {Activation::kRelu, Activation::kSoftmax,
                                       Activation::kTanh, Activation::kSigmoid,
                                       Activation::kElu,  Activation::kLinear};
  const auto& names = ActivationNames();
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return kValues[i];
  }
  throw std::invalid_argument(
      "unknown activation '" + name +
      "' (accepted: relu, softmax, tanh, sigmoid, elu, linear)");
}

std::string ActivationName(Activation activation) {
  switch (activation) {
    case Activation::kRelu:
      return "relu";
    case Activation::kSoftmax:
      return "softmax";
    case Activation::kTanh:
      return "tanh";
    case Activation::kSigmoid:
      return "sigmoid";
    case Activation::kElu:
      return "elu";
    case Activation::kLinear:
      return "linear";
  }
  return "linear";
}

void ApplyActivation(Activation activation, Eigen::Ref<Eigen::MatrixXf> z) {
  switch (activation) {
    case Activation::kRelu:
      z = z.cwiseMax(0.0f);
      return;
    case Activation::kTanh:
      z = z.array().tanh();
      return;
    case Activation::kSigmoid:
      z = (1.0f + (-z.array()).exp()).inverse();
      return;
    case Activation::kElu:
      z = (z.array() > 0.0f).select(z, z.array().exp() - 1.0f);
      return;
    case Activation::kSoftmax:
      // Shift by the column maximum so that exp cannot overflow.
      for (Eigen::Index j = 0; j < z.cols(); ++j) {
        auto column = z.col(j);
        const float max = column.maxCoeff();
        column = (column.array() - max).exp();
        column /= column.sum();
      }
      return;
    case Activation::kLinear:
      return;
  }
}

void ActivationBackward(Activation activation,
                        const Eigen::Ref<const Eigen::MatrixXf>& y,
                        Eigen::Ref<Eigen::MatrixXf> grad) {
  switch (activation) {
    case Activation::kRelu:
      grad = (y.array() > 0.0f).select(grad, 0.0f);
      return;
    case Activation::kTanh:
      grad.array() *= 1.0f - y.array().square();
      return;
    case Activation::kSigmoid:
      grad.array() *= y.array() * (1.0f - y.array());
      return;
    case Activation::kElu:
      // For z <= 0, y = exp(z) - 1 and dy/dz = exp(z) = y + 1.
      grad = (y.array() > 0.0f).select(grad, grad.array() * (y.array() + 1.0f));
      return;
    case Activation::kSoftmax:
      // dL/dz_i = y_i (dL/dy_i - sum_k y_k dL/dy_k), per column.
      for (Eigen::Index j = 0; j < y.cols(); ++j) {
        const float dot = y.col(j).dot(grad.col(j));
        grad.col(j).array() = y.col(j).array() * (grad.col(j).array() - dot);
      }
      return;
    case Activation::kLinear:
      return;
  }
}

}  // namespace hbf
