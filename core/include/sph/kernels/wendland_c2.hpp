#pragma once
// Wendland C2 kernel with compact support radius h (Wendland 1995; normalisation and the
// recommendation for SPH from Dehnen & Aly 2012, MNRAS 425, table 1), q = |r|/h in [0, 1):
//
//   W(r, h) = sigma_D (1 - q)^4 (1 + 4q),    sigma_2 = 7 / (pi h^2),  sigma_3 = 21 / (2 pi h^3)
//   dW/dr   = -20 sigma_D / h * q (1 - q)^3
//
// Unlike the cubic spline it has a positive Fourier transform, so particles do not pair up
// (no pairing instability) at large neighbour numbers, and its smoother profile damps the
// pressure noise of weakly compressible runs (Dehnen & Aly 2012; Macia et al. 2011).
#include "sph/math/vec.hpp"

namespace sph {

template <int D>
  requires SupportedDim<D>
class WendlandC2Kernel {
 public:
  static constexpr int kDimension = D;

  WendlandC2Kernel() : WendlandC2Kernel(Real(1)) {}
  explicit WendlandC2Kernel(Real supportRadius) { setSupportRadius(supportRadius); }

  void setSupportRadius(Real h) {
    h_ = h;
    invH_ = Real(1) / h;
    if constexpr (D == 2)
      sigma_ = Real(7) / (kPi * h * h);
    else
      sigma_ = Real(21) / (Real(2) * kPi * h * h * h);
  }
  Real supportRadius() const { return h_; }

  /// W at distance r >= 0.
  Real value(Real r) const {
    const Real q = r * invH_;
    if (q >= Real(1)) return 0;
    const Real t = Real(1) - q, t2 = t * t;
    return sigma_ * t2 * t2 * (Real(1) + Real(4) * q);
  }

  /// dW/dr at distance r >= 0 (<= 0 everywhere).
  Real derivative(Real r) const {
    const Real q = r * invH_;
    if (q >= Real(1)) return 0;
    const Real t = Real(1) - q;
    return Real(-20) * sigma_ * invH_ * q * t * t * t;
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

using WendlandC2Kernel2D = WendlandC2Kernel<2>;
using WendlandC2Kernel3D = WendlandC2Kernel<3>;

}  // namespace sph
