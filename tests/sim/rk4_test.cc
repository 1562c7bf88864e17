#include "sim/rk4.h"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "sim/cart_double_pole.h"

namespace hbf {
namespace {

using DoublePoleState = CartDoublePole::IntegratedState;

// State at t = 1 s of the undriven double pole released from a tilt,
// integrated with `substeps` RK4 steps.
DoublePoleState DoublePoleAfterOneSecond(int substeps) {
  DoublePoleState x0 = DoublePoleState::Zero();
  x0[1] = 0.3;
  x0[2] = -0.2;
  return Rk4Integrate(
      [](const DoublePoleState& x) { return CartDoublePole::Derivative(x, 0); },
      x0, 1.0, substeps);
}

// Fourth order: halving h divides the global error by about 2^4 = 16. The
// band [10, 22] leaves room for the higher-order terms at h = 0.01 s but
// rejects a second-order (4) or third-order (8) method, or a fifth (32).
TEST(Rk4Test, ConvergesWithFourthOrderOnTheDoublePole) {
  const DoublePoleState reference = DoublePoleAfterOneSecond(20000);
  const double error_h = (DoublePoleAfterOneSecond(100) - reference).norm();
  const double error_h2 = (DoublePoleAfterOneSecond(200) - reference).norm();
  ASSERT_GT(error_h2, 0);
  const double ratio = error_h / error_h2;
  EXPECT_GE(ratio, 10.0) << "error(h) " << error_h << " error(h/2) "
                         << error_h2;
  EXPECT_LE(ratio, 22.0) << "error(h) " << error_h << " error(h/2) "
                         << error_h2;
}

TEST(Rk4Test, ConvergesWithFourthOrderOnAnOscillator) {
  // x'' = -w^2 x from (1, 0): exact solution cos(w t).
  using V = Eigen::Vector2d;
  const double w = 5.0;
  auto f = [w](const V& x) { return V(x[1], -w * w * x[0]); };
  const double exact = std::cos(w * 1.0);
  const double e1 = std::fabs(Rk4Integrate(f, V(1, 0), 1.0, 50)[0] - exact);
  const double e2 = std::fabs(Rk4Integrate(f, V(1, 0), 1.0, 100)[0] - exact);
  EXPECT_GE(e1 / e2, 10.0);
  EXPECT_LE(e1 / e2, 22.0);
}

TEST(Rk4Test, ZeroOrderHoldIsExactForConstantAcceleration) {
  // x'' = u held constant: RK4 integrates polynomials of degree <= 4
  // exactly, so x(T) = u T^2 / 2 whatever the substep count.
  using V = Eigen::Vector3d;  // x, xdot, t
  const double u = 2.5;
  auto f = [u](const V& x) { return V(x[1], u, 1.0); };
  for (int substeps : {1, 5, 7}) {
    const V x = Rk4Integrate(f, V(0, 0, 0), 0.05, substeps);
    EXPECT_NEAR(x[0], u * 0.05 * 0.05 / 2, 1e-16);
    EXPECT_NEAR(x[1], u * 0.05, 1e-15);
    EXPECT_NEAR(x[2], 0.05, 1e-16);
  }
}

TEST(Rk4Test, WorksWithDynamicVectors) {
  using V = Eigen::VectorXd;
  auto f = [](const V& x) { return V(-x); };
  const V x = Rk4Integrate(f, V(V::Ones(3)), 1.0, 100);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(x[i], std::exp(-1.0), 1e-10);
}

}  // namespace
}  // namespace hbf
