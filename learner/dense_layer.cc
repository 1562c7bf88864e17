#include "learner/dense_layer.h"

#include <cmath>

#include "common/check.h"
#include "learner/gemm.h"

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
  HBF_CHECK(x.rows() == inputs_ && y.rows() == units_ && y.cols() == x.cols());
  Gemm(units_, static_cast<int>(x.cols()), inputs_, params.data() + offset_,
       units_, /*trans_a=*/false, x.data(), static_cast<int>(x.outerStride()),
       /*trans_b=*/false, y.data(), static_cast<int>(y.outerStride()),
       /*accumulate=*/true);
  ApplyActivation(activation_, y);
}

void DenseLayer::ParameterGradients(const Eigen::Ref<const Eigen::MatrixXf>& x,
                                    const Eigen::Ref<const Eigen::MatrixXf>& dz,
                                    Eigen::VectorXf* grads) const {
  HBF_CHECK(x.rows() == inputs_ && dz.rows() == units_ &&
            dz.cols() == x.cols());
  Gemm(units_, inputs_, static_cast<int>(x.cols()), dz.data(),
       static_cast<int>(dz.outerStride()), /*trans_a=*/false, x.data(),
       static_cast<int>(x.outerStride()), /*trans_b=*/true,
       grads->data() + offset_, units_, /*accumulate=*/false);
  Biases(grads) = dz.rowwise().sum();
}

void DenseLayer::InputGradients(const Eigen::VectorXf& params,
                                const Eigen::Ref<const Eigen::MatrixXf>& dz,
                                int first, int count,
                                Eigen::Ref<Eigen::MatrixXf> dx) const {
  HBF_CHECK(first >= 0 && count >= 0 && first + count <= inputs_);
  HBF_CHECK(dz.rows() == units_ && dx.rows() == count &&
            dx.cols() == dz.cols());
  Gemm(count, static_cast<int>(dz.cols()), units_,
       params.data() + offset_ + static_cast<long>(first) * units_, units_,
       /*trans_a=*/true, dz.data(), static_cast<int>(dz.outerStride()),
       /*trans_b=*/false, dx.data(), static_cast<int>(dx.outerStride()),
       /*accumulate=*/false);
}

}  // namespace hbf
