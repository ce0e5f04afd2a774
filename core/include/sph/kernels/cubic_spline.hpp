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
#include <type_traits>

#include "sph/kernels/radial_kernel.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace sph {

template <int D>
requires SupportedDim<D>
class CubicSplineKernel : public RadialKernel<CubicSplineKernel<D>, D> {
 public:
  CubicSplineKernel() : CubicSplineKernel(Real(1)) {}
  explicit CubicSplineKernel(Real supportRadius) { this->setSupportRadius(supportRadius); }

  static Real normalisation(Real h) {
    if constexpr (D == 2)
      return Real(40) / (Real(7) * kPi * h * h);
    else
      return Real(8) / (kPi * h * h * h);
  }

  /// W at distance r >= 0.
  Real value(Real r) const {
    const Real q = r * this->invH_;
    if (q >= Real(1)) return 0;
    if (q < Real(0.5)) return this->sigma_ * (Real(1) - Real(6) * q * q + Real(6) * q * q * q);
    const Real t = Real(1) - q;
    return this->sigma_ * Real(2) * t * t * t;
  }

  /// dW/dr at distance r >= 0 (<= 0 everywhere).
  Real derivative(Real r) const {
    const Real q = r * this->invH_;
    if (q >= Real(1)) return 0;
    if (q < Real(0.5)) return this->sigma_ * this->invH_ * (Real(-12) * q + Real(18) * q * q);
    const Real t = Real(1) - q;
    return Real(-6) * this->sigma_ * this->invH_ * t * t;
  }

#if SPH_SSE2_EXACT
  /// value(r) and derivative(r) of four distances at once (float builds): the same operations
  /// in the same order as the scalar functions, both branches evaluated and selected, so each
  /// lane's bits are the scalar result's.
  void valueAndDerivative4(__m128 r, __m128& w, __m128& dw) const requires std::is_same_v<Real, float> {
    const __m128 one = _mm_set1_ps(1), q = _mm_mul_ps(r, _mm_set1_ps(this->invH_));
    const __m128 sigma = _mm_set1_ps(this->sigma_), t = _mm_sub_ps(one, q);
    const __m128 q6q = _mm_mul_ps(_mm_mul_ps(_mm_set1_ps(6), q), q);
    // sigma (1 - 6 q q + 6 q q q) and sigma 2 t t t
    const __m128 wIn = _mm_mul_ps(sigma, _mm_add_ps(_mm_sub_ps(one, q6q), _mm_mul_ps(q6q, q)));
    const __m128 wOut = _mm_mul_ps(_mm_mul_ps(_mm_mul_ps(_mm_set1_ps(this->sigma_ * Real(2)), t), t), t);
    // sigma invH (-12 q + 18 q q) and -6 sigma invH t t
    const __m128 dIn =
        _mm_mul_ps(_mm_set1_ps(this->sigma_ * this->invH_),
                   _mm_add_ps(_mm_mul_ps(_mm_set1_ps(-12), q), _mm_mul_ps(_mm_mul_ps(_mm_set1_ps(18), q), q)));
    const __m128 dOut = _mm_mul_ps(_mm_mul_ps(_mm_set1_ps(Real(-6) * this->sigma_ * this->invH_), t), t);
    const __m128 inner = _mm_cmplt_ps(q, _mm_set1_ps(0.5f)), outside = _mm_cmpge_ps(q, one);
    auto pick = [&](__m128 a, __m128 b) {
      const __m128 v = _mm_or_ps(_mm_and_ps(inner, a), _mm_andnot_ps(inner, b));
      return _mm_andnot_ps(outside, v);  // 0 for q >= 1
    };
    w = pick(wIn, wOut);
    dw = pick(dIn, dOut);
  }
#endif
};

using CubicSplineKernel2D = CubicSplineKernel<2>;
using CubicSplineKernel3D = CubicSplineKernel<3>;

}  // namespace sph
