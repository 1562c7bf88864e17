#include "learner/dense_layer.h"

#include <cmath>

#include <gtest/gtest.h>

#include "common/random.h"

namespace hbf {
namespace {

// L = sum(c .* y) in double, for finite differences.
double Loss(const DenseLayer& layer, const Eigen::VectorXf& params,
            const Eigen::MatrixXf& x, const Eigen::MatrixXf& c) {
  Eigen::MatrixXf y(layer.units(), x.cols());
  layer.Forward(params, x, y);
  return (y.cast<double>().array() * c.cast<double>().array()).sum();
}

class DenseLayerGradientTest : public ::testing::TestWithParam<Activation> {};

TEST_P(DenseLayerGradientTest, MatchesFiniteDifferences) {
  const Activation activation = GetParam();
  const int inputs = 5, units = 4, batch = 3;
  const DenseLayer layer(inputs, units, activation, /*offset=*/7);
  Rng rng(42);
  Eigen::VectorXf params(7 + layer.parameter_count() + 3);
  for (int i = 0; i < params.size(); ++i) {
    params[i] = static_cast<float>(rng.Uniform(-1, 1));
  }
  Eigen::MatrixXf x(inputs, batch), c(units, batch);
  for (int i = 0; i < x.size(); ++i) x(i) = float(rng.Uniform(-1, 1));
  for (int i = 0; i < c.size(); ++i) c(i) = float(rng.Uniform(-1, 1));

  Eigen::MatrixXf y(units, batch);
  layer.Forward(params, x, y);
  Eigen::MatrixXf dz = c;
  layer.ActivationBackward(y, dz);
  Eigen::VectorXf grads = Eigen::VectorXf::Zero(params.size());
  layer.ParameterGradients(x, dz, &grads);
  Eigen::MatrixXf dx(inputs, batch);
  layer.InputGradients(params, dz, 0, inputs, dx);
  Eigen::MatrixXf dx_part(2, batch);
  layer.InputGradients(params, dz, 3, 2, dx_part);
  EXPECT_TRUE(dx_part.isApprox(dx.bottomRows(2)));

  const float h = 1e-3f;
  for (int k = 7; k < 7 + layer.parameter_count(); ++k) {
    Eigen::VectorXf plus = params, minus = params;
    plus[k] += h;
    minus[k] -= h;
    const double fd = (Loss(layer, plus, x, c) - Loss(layer, minus, x, c)) /
                      (double(plus[k]) - double(minus[k]));
    EXPECT_NEAR(grads[k], fd, 2e-3 + 2e-3 * std::abs(fd)) << "param " << k;
  }
  // Parameters outside the layer are not touched.
  EXPECT_EQ(grads.head(7).squaredNorm(), 0);
  for (int k = 0; k < x.size(); ++k) {
    Eigen::MatrixXf plus = x, minus = x;
    plus(k) += h;
    minus(k) -= h;
    const double fd =
        (Loss(layer, params, plus, c) - Loss(layer, params, minus, c)) /
        (double(plus(k)) - double(minus(k)));
    EXPECT_NEAR(dx(k), fd, 2e-3 + 2e-3 * std::abs(fd)) << "input " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllActivations, DenseLayerGradientTest,
    ::testing::Values(Activation::kRelu, Activation::kSoftmax,
                      Activation::kTanh, Activation::kSigmoid, Activation::kElu,
                      Activation::kLinear),
    [](const ::testing::TestParamInfo<Activation>& param_info) {
      return ActivationName(param_info.param);
    });

TEST(DenseLayerTest, GlorotInit) {
  const DenseLayer layer(300, 100, Activation::kRelu, 0);
  Eigen::VectorXf params =
      Eigen::VectorXf::Constant(layer.parameter_count(), 5);
  Rng rng(1);
  layer.InitGlorot(&params, &rng);
  const double limit = std::sqrt(6.0 / 400.0);
  const auto w = layer.Weights(params);
  EXPECT_LE(w.maxCoeff(), limit);
  EXPECT_GE(w.minCoeff(), -limit);
  // Uniform on +-limit has variance limit^2 / 3.
  const double var = w.cast<double>().squaredNorm() / w.size();
  EXPECT_NEAR(var, limit * limit / 3, 0.05 * limit * limit / 3);
  EXPECT_EQ(layer.Biases(params).squaredNorm(), 0);
}

// Layers wide enough for the AVX-512 kernel (learner/gemm.h), with the
// output written into the top rows of a taller buffer as Network does:
// forward, parameter and partial input gradients against double
// references computed independently of Gemm.
TEST(DenseLayerTest, WideLayerMatchesReference) {
  const int inputs = 45, units = 70, batch = 19;
  const DenseLayer layer(inputs, units, Activation::kRelu, /*offset=*/5);
  Rng rng(3);
  Eigen::VectorXf params(5 + layer.parameter_count());
  for (int i = 0; i < params.size(); ++i) {
    params[i] = static_cast<float>(rng.Uniform(-1, 1));
  }
  Eigen::MatrixXf x(inputs + 2, batch);  // 2 extra rows below, unused
  for (int i = 0; i < x.size(); ++i) x(i) = float(rng.Uniform(-1, 1));
  const auto x_top = x.topRows(inputs);
  Eigen::MatrixXf out = Eigen::MatrixXf::Constant(units + 3, batch, 7.0f);
  layer.Forward(params, x_top, out.topRows(units));
  const Eigen::MatrixXd w = layer.Weights(params).cast<double>();
  const Eigen::VectorXd b = layer.Biases(params).cast<double>();
  Eigen::MatrixXd z = w * x_top.cast<double>();
  z.colwise() += b;
  const Eigen::MatrixXd y = z.cwiseMax(0.0);
  EXPECT_LT((out.topRows(units).cast<double>() - y).cwiseAbs().maxCoeff(),
            1e-5);
  EXPECT_TRUE((out.bottomRows(3).array() == 7.0f).all());

  Eigen::MatrixXf dz(units, batch);
  for (int i = 0; i < dz.size(); ++i) dz(i) = float(rng.Uniform(-1, 1));
  Eigen::VectorXf grads = Eigen::VectorXf::Zero(params.size());
  layer.ParameterGradients(x_top, dz, &grads);
  const Eigen::MatrixXd dw =
      dz.cast<double>() * x_top.cast<double>().transpose();
  EXPECT_LT((layer.Weights(grads).cast<double>() - dw).cwiseAbs().maxCoeff(),
            1e-5);
  EXPECT_LT(
      (layer.Biases(grads).cast<double>() - dz.cast<double>().rowwise().sum())
          .cwiseAbs()
          .maxCoeff(),
      1e-5);

  Eigen::MatrixXf dx = Eigen::MatrixXf::Constant(inputs + 1, batch, 7.0f);
  layer.InputGradients(params, dz, 4, 30, dx.middleRows(1, 30));
  const Eigen::MatrixXd dx_ref =
      w.middleCols(4, 30).transpose() * dz.cast<double>();
  EXPECT_LT(
      (dx.middleRows(1, 30).cast<double>() - dx_ref).cwiseAbs().maxCoeff(),
      1e-5);
  EXPECT_TRUE((dx.row(0).array() == 7.0f).all());
  EXPECT_TRUE((dx.bottomRows(inputs - 30).array() == 7.0f).all());
}

}  // namespace
}  // namespace hbf
