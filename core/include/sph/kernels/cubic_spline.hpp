#pragma once
// Cubic spline kernel with compact support radius h (Monaghan & Lattanzio 1985, written
// with q = |r|/h in [0, 1) as in the seed's eq. (1)-(2) and in SPlisHSPlasH).
//
//   W(r, h) = sigma_D * { 1 - 6q^2 + 6q^3      0   <= q < 0.5
//                       { 2 (1 - q)^3          0.5 <= q < 1
//                       { 0                    q >= 1
//   sigma_2 = 40 / (7 pi h^2),  sigma_3 = 8 / (pi h^3).
//
// Gradient: grad W = dW/dr * r/|r| with dW/dr = sigma_D/h * (-12q + 18q^2) or -6 sigma_D/h (1-q)^2.
// (The seed's eq. (2) drops the 1/h of the outer branch; the form here is the derivative of (1).)
#include <cmath>

#include "sph/math/vec.hpp"

namespace sph {

template <int D>
  requires SupportedDim<D>
class CubicSplineKernel {
 public:
  static constexpr int kDimension = D;

  CubicSplineKernel() : CubicSplineKernel(Real(1)) {}
  explicit CubicSplineKernel(Real supportRadius) { setSupportRadius(supportRadius); }

  void setSupportRadius(Real h) {
    h_ = h;
    invH_ = Real(1) / h;
    if constexpr (D == 2)
      sigma_ = Real(40) / (Real(7) * kPi * h * h);
    else
      sigma_ = Real(8) / (kPi * h * h * h);
  }
  Real supportRadius() const { return h_; }

  /// W at distance r >= 0.
  Real value(Real r) const {
    const Real q = r * invH_;
    if (q >= Real(1)) return 0;
    if (q < Real(0.5)) return sigma_ * (Real(1) - Real(6) * q * q + Real(6) * q * q * q);
    const Real t = Real(1) - q;
    return sigma_ * Real(2) * t * t * t;
  }

  /// dW/dr at distance r >= 0 (<= 0 everywhere).
  Real derivative(Real r) const {
    const Real q = r * invH_;
    if (q >= Real(1)) return 0;
    if (q < Real(0.5)) return sigma_ * invH_ * (Real(-12) * q + Real(18) * q * q);
    const Real t = Real(1) - q;
    return Real(-6) * sigma_ * invH_ * t * t;
  }

  /// grad_i W(x_i - x_j) for radius vector r = x_i - x_j of length dist (0 gives 0).
  Vec<D> gradient(const Vec<D>& r, Real dist) const {
    if (dist <= Real(0)) return Vec<D>(0);
    return r * (derivative(dist) / dist);
  }

  /// W(0): a particle's contribution to its own density sum.
  Real selfValue() const { return sigma_; }

 private:
  Real h_ = 1, invH_ = 1, sigma_ = 0;
};

using CubicSplineKernel2D = CubicSplineKernel<2>;
using CubicSplineKernel3D = CubicSplineKernel<3>;

}  // namespace sph
