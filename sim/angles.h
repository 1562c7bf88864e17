#pragma once

#include <cmath>

namespace hbf {

/// The angle the GRL rewards penalise: fmod(|theta|, 2 pi), minus 2 pi when
/// above pi. Its magnitude is the distance of `theta` from 0 (upright) on
/// the circle, in [0, pi]; rewards use its square. Radians.
inline double WrappedAngleFromUpright(double theta) {
  double a = std::fmod(std::fabs(theta), 2 * M_PI);
  if (a > M_PI) a -= 2 * M_PI;
  return a;
}

/// The observed angle of the pendulum and cart pole: (theta + pi) mod 2 pi
/// in [0, 2 pi), so pi is upright and 0 hanging down. Radians.
inline double ObservedAngle(double theta) {
  double a = std::fmod(theta + M_PI, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  return a;
}

}  // namespace hbf
