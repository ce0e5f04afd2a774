#pragma once
// The simulation box: reflective walls (seed eq. 8) plus mirror ghost particles.
//
// Reflection alone leaves particles near a wall with half a kernel of neighbours: their density
// sums fall short of rho0, and the fluid piles up against the wall until it is compressed enough
// to balance. Instead, each wall within h of a particle is treated as a mirror: the fluid is
// continued beyond it by the mirror images of the real particles (ghost particles; Libersky et
// al. 1993, Randles & Libersky 1996, Colagrossi & Landrini 2003). A ghost j' of particle j has
// j's mass, velocity with the wall-normal component reversed (free slip), and j's pressure
// continued hydrostatically to the image point, P_j' = P_j + rho_j g.(x_j' - x_j) (Adami, Hu &
// Adams 2012, eq. 27), so a resting column feels the pressure gradient continue through the
// wall. Near an edge or corner, images across every combination of the nearby walls are used,
// so the fluid sees a full neighbourhood there too.
//
// Ghosts are never stored: because a reflection R is an isometry, |x_i - R x_j| = |R x_i - x_j|,
// so the ghosts around particle i are found by querying the neighbour grid at R x_i.
#include <array>

#include "sph/math/vec.hpp"

namespace sph {

/// An axis-aligned box of walls.
template <int D>
struct BoxBoundaryParams {
  Vec<D> min{0};           ///< m, lower corner of the fluid domain
  Vec<D> max{1};           ///< m, upper corner
  Real restitution = 0.5;  ///< [0, 1], share of the normal speed kept when a particle is reflected
  bool ghostWalls = true;  ///< walls act as mirrors for density and forces (see above)
};

/// One reflection across a set of walls (at most one per axis).
template <int D>
struct Mirror {
  Vec<D> sign{1};  ///< -1 on reflected axes, +1 elsewhere: the linear part of R
  Vec<D> wall{0};  ///< wall coordinate on reflected axes
  /// R x: the image of a point.
  Vec<D> image(const Vec<D>& x) const {
    Vec<D> r = x;
    for (int k = 0; k < D; ++k)
      if (sign[k] < 0) r[k] = 2 * wall[k] - x[k];
    return r;
  }
  /// R applied to a vector (velocities, radius vectors).
  Vec<D> linear(const Vec<D>& v) const { return sign * v; }
};

template <int D>
class BoxBoundary {
 public:
  BoxBoundary() = default;
  explicit BoxBoundary(const BoxBoundaryParams<D>& p) : params_(p) {}

  const BoxBoundaryParams<D>& params() const { return params_; }

  /// Calls f(mirror) for every non-empty combination of the walls closer than h to x (nothing
  /// when ghost walls are off or x is farther than h from every wall). Per axis only the nearer
  /// wall counts, so the box must be at least 2h wide.
  template <class F>
  void forEachMirror(const Vec<D>& x, Real h, F&& f) const {
    if (!params_.ghostWalls) return;
    std::array<int, D> axes{};
    std::array<Real, D> walls{};
    int count = 0;
    for (int k = 0; k < D; ++k) {
      const Real dLo = x[k] - params_.min[k], dHi = params_.max[k] - x[k];
      if (dLo < h && dLo <= dHi) {
        axes[count] = k, walls[count++] = params_.min[k];
      } else if (dHi < h) {
        axes[count] = k, walls[count++] = params_.max[k];
      }
    }
    for (int subset = 1; subset < (1 << count); ++subset) {
      Mirror<D> m;
      for (int b = 0; b < count; ++b)
        if (subset & (1 << b)) {
          m.sign[axes[b]] = -1;
          m.wall[axes[b]] = walls[b];
        }
      f(m);
    }
  }

  /// Puts a particle that left the box back on the wall and reverses its outward normal
  /// velocity, scaled by the restitution (seed eq. 8). Returns true if it was outside.
  bool reflect(Vec<D>& x, Vec<D>& v) const {
    bool hit = false;
    const Real e = params_.restitution;
    for (int k = 0; k < D; ++k) {
      if (x[k] < params_.min[k]) {
        x[k] = params_.min[k];
        if (v[k] < 0) v[k] = -e * v[k];
        hit = true;
      } else if (x[k] > params_.max[k]) {
        x[k] = params_.max[k];
        if (v[k] > 0) v[k] = -e * v[k];
        hit = true;
      }
    }
    return hit;
  }

  bool contains(const Vec<D>& x) const {
    for (int k = 0; k < D; ++k)
      if (!(x[k] >= params_.min[k] && x[k] <= params_.max[k])) return false;
    return true;
  }

 private:
  BoxBoundaryParams<D> params_{};
};

}  // namespace sph
