#include "learner/dense_layer.h"

#include <cmath>

#include "common/check.h"

namespace hbf {

DenseLayer::DenseLayer(int inputs, int units, Activation activation, int offset)
    : inputs_(inputs), units_(units), activation_(activation), offset_(offset) {
  HBF_CHECK(inputs > 0 && units > 0 && offset >= 0);
}

void DenseLayer::InitGlorot(Eigen::VectorXf* params, Rng* rng) const {
  HBF_CHECK(params->size() >= offset_ + parameter_count());
  const double limit = std::sqrt(6.0 / (inputs_ + units_));
  auto weights = Weights(params);
  for (int j = 0; j < inputs_; ++j) {
    for (int i = 0; i < units_; ++i) {
      weights(i, j) = static_cast<float>(rng->Uniform(-limit, limit));
    }
  }
  Biases(params).setZero();
}

void DenseLayer::Forward(const Eigen::VectorXf& params,
                         const Eigen::Ref<const Eigen::MatrixXf>& x,
                         Eigen::Ref<Eigen::MatrixXf> y) const {
  // Bias first, then accumulate the product: saves the zero fill that
  // `y = W x` does before its GEMM, and a second pass for the bias.
  y.colwise() = Biases(params);
  y.noalias() += Weights(params) * x;
  ApplyActivation(activation_, y);
}

void DenseLayer::ParameterGradients(const Eigen::Ref<const Eigen::MatrixXf>& x,
                                    const Eigen::Ref<const Eigen::MatrixXf>& dz,
                                    Eigen::VectorXf* grads) const {
  Weights(grads).noalias() = dz * x.transpose();
  Biases(grads) = dz.rowwise().sum();
}

void DenseLayer::InputGradients(const Eigen::VectorXf& params,
                                const Eigen::Ref<const Eigen::MatrixXf>& dz,
                                int first, int count,
                                Eigen::Ref<Eigen::MatrixXf> dx) const {
  dx.noalias() = Weights(params).middleCols(first, count).transpose() * dz;
}

}  // namespace hbf
