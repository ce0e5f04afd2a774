#pragma once
// The simulation box: reflective walls (seed eq. 8) plus a continuous wall model.
//
// Reflection alone leaves particles near a wall with half a kernel of neighbours, so their
// density sum falls short of rho0 and the fluid piles up against the wall until it is
// compressed enough to balance. The wall model instead treats the space beyond each wall as
// rest-density fluid and adds its integral analytically, as the density maps of Koschier &
// Bender (2017, "Density maps for improved SPH boundary handling") do for arbitrary walls; for
// a plane the map depends only on the distance d to the wall:
//
//   V(d) = sum_k dx * P(d + (k + 1/2) dx)                        (dimensionless)
//   rho_i += rho0 * V(d_i)                                        (density, seed eq. 3)
//   a_i   += 2 rho0 P_i / rho_i^2 * S(d_i) * n                    (pressure, seed eq. 6)
//
// where P(x) is the kernel integrated over the plane at distance x, S(d) = -dV/dd, and n the
// wall's inward normal. V is the half-space integral of W taken with the midpoint rule in the
// wall-normal direction at the particle spacing dx, i.e. the wall is filled with the lattice
// planes a resting fluid would continue with (mirror layers), integrated exactly within each
// plane. With h = 2 dx the exact half-space integral would overshoot by 3.5 % at the first
// layer (the lattice sum is not the integral at this resolution); the midpoint form gives rest
// density there to 0.1 %. The pressure term is eq. 6 with the wall's pressure mirrored from the particle
// (P_b = P_i, rho_b = rho_i; Akinci et al. 2012 use the same mirroring). Each wall is treated
// on its own; within h of an edge or corner the overlapping region is counted once per wall.
#include <array>
#include <vector>

#include "sph/kernels/cubic_spline.hpp"
#include "sph/math/vec.hpp"

namespace sph {

/// An axis-aligned box of walls.
template <int D>
struct BoxBoundaryParams {
  Vec<D> min{0};           ///< m, lower corner of the fluid domain
  Vec<D> max{1};           ///< m, upper corner
  Real restitution = 0.5;  ///< [0, 1], share of the normal speed kept when a particle is reflected
  bool wallDensity = true; ///< add the walls' density and pressure integrals (see above)
};

/// Tabulated V(d) and S(d) of one kernel, d in [0, h].
template <int D>
class WallIntegralTable {
 public:
  /// Tables for this kernel and a particle spacing dx (> 0).
  void build(const CubicSplineKernel<D>& kernel, Real spacing, int samples = 512);
  /// V(d): wall volume fraction seen by a particle at distance d (about 0.5 at d = 0, 0 for d >= h).
  Real volume(Real d) const { return lookup(volume_, d); }
  /// S(d) = -dV/dd >= 0, in 1/m.
  Real slab(Real d) const { return lookup(slab_, d); }

 private:
  Real lookup(const std::vector<Real>& t, Real d) const;
  Real h_ = 1;
  std::vector<Real> volume_, slab_;
};

template <int D>
class BoxBoundary {
 public:
  BoxBoundary() = default;
  explicit BoxBoundary(const BoxBoundaryParams<D>& p) : params_(p) {}

  const BoxBoundaryParams<D>& params() const { return params_; }
  BoxBoundaryParams<D>& params() { return params_; }

  /// Builds the wall tables for this kernel and particle spacing.
  void prepare(const CubicSplineKernel<D>& kernel, Real spacing) {
    h_ = kernel.supportRadius();
    table_.build(kernel, spacing);
  }

  /// Sum of V over the walls closer than h to x (0 when the wall model is off).
  Real wallVolume(const Vec<D>& x) const {
    if (!params_.wallDensity) return 0;
    Real v = 0;
    for (int k = 0; k < D; ++k) {
      v += table_.volume(std::max(Real(0), x[k] - params_.min[k]));
      v += table_.volume(std::max(Real(0), params_.max[k] - x[k]));
    }
    return v;
  }

  /// Sum over the walls of S(d) * n (inward normals), in 1/m.
  Vec<D> wallSlabNormal(const Vec<D>& x) const {
    Vec<D> g(0);
    if (!params_.wallDensity) return g;
    for (int k = 0; k < D; ++k) {
      g[k] += table_.slab(std::max(Real(0), x[k] - params_.min[k]));
      g[k] -= table_.slab(std::max(Real(0), params_.max[k] - x[k]));
    }
    return g;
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
  Real h_ = 0;
  WallIntegralTable<D> table_;
};

extern template class WallIntegralTable<2>;
extern template class WallIntegralTable<3>;

}  // namespace sph
