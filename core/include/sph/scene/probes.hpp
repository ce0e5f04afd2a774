#pragma once
// Measuring a run at fixed points, as an experiment's sensors do: pressure at a point, water
// height along a vertical line (a wave gauge), and the surge front of a dam break. They read
// only the particle arrays (positions, masses, densities, pressures), so they work with any
// solver and never touch its neighbour grid; each call is O(N).
//
// Pressure probe: the Shepard-normalised SPH interpolation of the particles' pressure at x,
//   p(x) = sum_j p_j V_j W(x - x_j) / sum_j V_j W(x - x_j),  V_j = m_j / rho_j,
// (Monaghan 1992; the usual "pressure sensor" of SPH codes, e.g. DualSPHysics' MeasureTool). On a
// wall the mirror ghosts carry the same pressures as their real particles (box_boundary.hpp), so
// the real particles alone give the wall value. With no particle within h it is 0 (dry sensor).
//
// Water height: the colour function c(y) = sum_j V_j W(x - x_j) along the vertical line through
// the gauge, scanned downwards in steps of dx/4; the height is the highest y where c reaches 1/2
// (the top surface, as a gauge sees it), measured from the bed. 0 when the line is dry.
// Wetted height: the length of that line where c >= 1/2 (on the same points, crossings
// interpolated linearly), what a wire gauge reads (its conductance grows with the wire's wetted
// length): a sheet in the air above the water adds its thickness, not its height. On a column
// of water with nothing above it the two are the same.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "sph/kernels/kernel.hpp"
#include "sph/particles/particle_set.hpp"

namespace sph {

/// A gauge's two readings, m: the top of the highest water on its line and the line's wetted
/// length (see above); both 0 on a dry line.
struct GaugeReadings {
  double top = 0, wetted = 0;
};

namespace detail {

template <int D, class K>
double probePressure(const ParticleSet<D>& P, const Vec<D>& x, const K& W) {
  const Real h = W.supportRadius();
  double num = 0, den = 0;
  const double h2 = double(h) * double(h);
  for (std::size_t j = 0; j < P.size(); ++j) {
    double d2 = 0;
    for (int k = 0; k < D; ++k) {
      const double d = double(x[k]) - double(P.position[j][k]);
      d2 += d * d;
    }
    if (d2 >= h2) continue;
    const double w = double(W.value(static_cast<Real>(std::sqrt(d2)))) * double(P.mass[j]) / double(P.density[j]);
    num += w * double(P.pressure[j]);
    den += w;
  }
  return den > 0 ? num / den : 0.0;
}

// The particles within h of a gauge's vertical line (horizontally) and the colour function on it.
template <int D, class K>
struct GaugeLine {
  const ParticleSet<D>& P;
  const Vec<D>& x;
  const K& W;
  double h2;
  std::vector<std::size_t> near;
  double top = -std::numeric_limits<double>::infinity();  ///< the highest of them

  GaugeLine(const ParticleSet<D>& particles, const Vec<D>& foot, const K& kernel)
      : P(particles), x(foot), W(kernel), h2(double(kernel.supportRadius()) * double(kernel.supportRadius())) {
    for (std::size_t j = 0; j < P.size(); ++j) {
      double d2 = 0;
      for (int k = 0; k < D - 1; ++k) {
        const double d = double(x[k]) - double(P.position[j][k]);
        d2 += d * d;
      }
      if (d2 < h2) {
        near.push_back(j);
        top = std::max(top, double(P.position[j][D - 1]));
      }
    }
  }
  double colour(double y) const {
    double c = 0;
    for (std::size_t j : near) {
      double d2 = 0;
      for (int k = 0; k < D - 1; ++k) {
        const double d = double(x[k]) - double(P.position[j][k]);
        d2 += d * d;
      }
      const double dy = y - double(P.position[j][D - 1]);
      d2 += dy * dy;
      if (d2 < h2) c += double(W.value(static_cast<Real>(std::sqrt(d2)))) * double(P.mass[j]) / double(P.density[j]);
    }
    return c;
  }
};

// Both readings scan the line downwards from a support radius above the highest particle, in
// steps of dx/4, to a quarter of a support radius above the bed: on the bed itself c is about
// 1/2 (half the kernel lies below it). A lone droplet has c <= m W(0) / rho < 1/2 and is not
// counted. The top is the first crossing; the wetted length sums the wet parts of every step
// (and the quarter radius under the scan when its end is wet). `topOnly`: stop at the first
// crossing (the wetted length is then not found).
template <int D, class K>
GaugeReadings gaugeReadings(const ParticleSet<D>& P, const Vec<D>& x, Real dx, const K& W, bool topOnly) {
  GaugeReadings out;
  const GaugeLine<D, K> line(P, x, W);
  if (line.near.empty()) return out;
  const double h = double(W.supportRadius()), bed = x[D - 1];
  const double step = double(dx) / 4;
  const double stop = bed + h / 4;
  double y = line.top + h;
  double cPrev = line.colour(y);
  double wet = 0;
  bool crossed = false;
  while (y > stop) {
    const double next = std::max(stop, y - step);
    const double cy = line.colour(next);
    // the part of [next, y] where c >= 1/2, c linear in between
    if (cy >= 0.5) {
      const double f = cy > cPrev ? (cy - 0.5) / (cy - cPrev) : 0.0;
      if (!crossed) {
        out.top = next + f * (y - next) - bed;  // the highest crossing: the top surface
        crossed = true;
        if (topOnly) return out;
      }
      wet += cPrev >= 0.5 ? y - next : f * (y - next);
    } else if (cPrev >= 0.5) {
      wet += (cPrev - 0.5) / (cPrev - cy) * (y - next);
    }
    y = next, cPrev = cy;
  }
  if (crossed) out.wetted = cPrev >= 0.5 ? wet + (stop - bed) : wet;
  return out;
}

template <int D, class K>
double probeWaterHeight(const ParticleSet<D>& P, const Vec<D>& x, Real dx, const K& W) {
  return gaugeReadings<D>(P, x, dx, W, true).top;
}

template <int D, class K>
double probeWettedHeight(const ParticleSet<D>& P, const Vec<D>& x, Real dx, const K& W) {
  return gaugeReadings<D>(P, x, dx, W, false).wetted;
}

}  // namespace detail

/// p at point x, Pa (see above). h: kernel support radius, m; kernel: the run's kernel.
template <int D>
double probePressure(const ParticleSet<D>& P, const Vec<D>& x, Real h, KernelType kernel = KernelType::CubicSpline) {
  return withKernel<D>(kernel, h, [&](const auto& W) { return detail::probePressure<D>(P, x, W); });
}

/// Water height over the bed at the vertical line through `x` (its last coordinate is the bed
/// height), m. h: support radius, dx: particle spacing, both m; kernel: the run's kernel.
template <int D>
double probeWaterHeight(const ParticleSet<D>& P, const Vec<D>& x, Real h, Real dx,
                        KernelType kernel = KernelType::CubicSpline) {
  return withKernel<D>(kernel, h, [&](const auto& W) { return detail::probeWaterHeight<D>(P, x, dx, W); });
}

/// Wetted height at the vertical line through `x`: the length of the line (from the bed up) where
/// the colour function reaches 1/2, m (see above). The same arguments as probeWaterHeight.
template <int D>
double probeWettedHeight(const ParticleSet<D>& P, const Vec<D>& x, Real h, Real dx,
                         KernelType kernel = KernelType::CubicSpline) {
  return withKernel<D>(kernel, h, [&](const auto& W) { return detail::probeWettedHeight<D>(P, x, dx, W); });
}

/// Both readings of the gauge at `x` from one scan of its line (the same values as
/// probeWaterHeight and probeWettedHeight). The same arguments.
template <int D>
GaugeReadings probeGauge(const ParticleSet<D>& P, const Vec<D>& x, Real h, Real dx,
                         KernelType kernel = KernelType::CubicSpline) {
  return withKernel<D>(kernel, h, [&](const auto& W) { return detail::gaugeReadings<D>(P, x, dx, W, false); });
}

/// The surge front of a dam break flowing along +axis 0 on a bed at height `bed`: the largest
/// x of a particle within h of the bed that has at least `minNeighbours` other particles
/// within h (the validation data's definition: the furthest particle on the bed that still
/// has neighbours, not a lone splash droplet), m. -infinity if there is none.
template <int D>
double surgeFront(const ParticleSet<D>& P, Real h, double bed, int minNeighbours = 3) {
  const double h2 = double(h) * double(h);
  std::vector<std::size_t> band;  // candidates for neighbours: within 2h of the bed
  for (std::size_t j = 0; j < P.size(); ++j)
    if (double(P.position[j][D - 1]) - bed < 2 * double(h)) band.push_back(j);
  // visit from the furthest particle back: the first with enough neighbours is the front
  std::sort(band.begin(), band.end(), [&](std::size_t a, std::size_t b) {
    return P.position[a][0] > P.position[b][0] || (P.position[a][0] == P.position[b][0] && a < b);
  });
  for (std::size_t i : band) {
    if (double(P.position[i][D - 1]) - bed >= double(h)) continue;
    int n = 0;
    for (std::size_t j : band) {
      if (j == i) continue;
      double d2 = 0;
      for (int k = 0; k < D; ++k) {
        const double d = double(P.position[i][k]) - double(P.position[j][k]);
        d2 += d * d;
      }
      if (d2 < h2 && ++n >= minNeighbours) return P.position[i][0];
    }
  }
  return -std::numeric_limits<double>::infinity();
}

}  // namespace sph
