#pragma once

namespace hbf {

/// Integrates dx/dt = f(x) over `duration` seconds with `substeps` classic
/// fourth-order Runge-Kutta steps of size h = duration / substeps, as GRL's
/// `model/dynamical` does:
///   k1 = h f(x), k2 = h f(x + k1/2), k3 = h f(x + k2/2), k4 = h f(x + k3),
///   x <- x + (k1 + 2 k2 + 2 k3 + k4) / 6.
/// Zero-order hold: the caller binds the actuation into `f`, so it stays
/// constant over the whole interval. `Vector` is any Eigen vector type
/// (fixed-size types avoid allocation); `f` maps a Vector to a Vector.
template <typename Vector, typename Derivative>
Vector Rk4Integrate(const Derivative& f, const Vector& x0, double duration,
                    int substeps) {
  const double h = duration / substeps;
  Vector x = x0;
  for (int i = 0; i < substeps; ++i) {
    const Vector k1 = h * f(x);
    const Vector k2 = h * f(Vector(x + k1 / 2));
    const Vector k3 = h * f(Vector(x + k2 / 2));
    const Vector k4 = h * f(Vector(x + k3));
    x += (k1 + 2 * k2 + 2 * k3 + k4) / 6;
  }
  return x;
}

}  // namespace hbf
