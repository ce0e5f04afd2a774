#include "sph/boundary/box_boundary.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sph {

template <int D>
void WallIntegralTable<D>::build(const CubicSplineKernel<D>& kernel, Real spacing, int samples) {
  if (!(spacing > 0)) throw std::invalid_argument("WallIntegralTable: spacing must be > 0");
  h_ = kernel.supportRadius();
  const double h = h_, dx = spacing;
  // P(x): W integrated over the plane at distance x (2D: a line, 3D: a disc of radius
  // sqrt(h^2 - x^2)), by composite Simpson in the in-plane radius.
  auto plane = [&](double x) {
    if (x >= h) return 0.0;
    const double rmax = std::sqrt(h * h - x * x);
    const int m = 400;  // even
    const double dr = rmax / m;
    double s = 0;
    for (int k = 0; k <= m; ++k) {
      const double rho = k * dr;
      double f = kernel.value(static_cast<Real>(std::sqrt(x * x + rho * rho)));
      if constexpr (D == 3) f *= 2.0 * 3.14159265358979323846 * rho;
      const double w = (k == 0 || k == m) ? 1.0 : (k % 2 ? 4.0 : 2.0);
      s += w * f;
    }
    s *= dr / 3.0;
    return D == 2 ? 2.0 * s : s;  // 2D: both halves of the line
  };
  // V(d) = sum_k dx P(d + (k + 1/2) dx), sampled at d_m = m h / samples.
  std::vector<double> v(samples + 1);
  for (int m = 0; m <= samples; ++m) {
    const double d = m * h / samples;
    double s = 0;
    for (int k = 0; d + (k + 0.5) * dx < h; ++k) s += dx * plane(d + (k + 0.5) * dx);
    v[m] = s;
  }
  volume_.assign(samples + 1, 0);
  slab_.assign(samples + 1, 0);
  const double dd = h / samples;
  for (int m = 0; m <= samples; ++m) {
    volume_[m] = static_cast<Real>(v[m]);
    // S = -dV/dd by differences (one-sided at the ends)
    const int a = std::max(0, m - 1), b = std::min(samples, m + 1);
    slab_[m] = static_cast<Real>(std::max(0.0, -(v[b] - v[a]) / ((b - a) * dd)));
  }
}

template <int D>
Real WallIntegralTable<D>::lookup(const std::vector<Real>& t, Real d) const {
  if (d >= h_ || t.empty()) return 0;
  const Real u = std::max(Real(0), d) / h_ * static_cast<Real>(t.size() - 1);
  const std::size_t k = static_cast<std::size_t>(u);
  if (k + 1 >= t.size()) return t.back();
  const Real f = u - static_cast<Real>(k);
  return t[k] + f * (t[k + 1] - t[k]);
}

template class WallIntegralTable<2>;
template class WallIntegralTable<3>;

}  // namespace sph
