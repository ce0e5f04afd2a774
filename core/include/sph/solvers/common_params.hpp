#pragma once
// What every solver shares: the fluid's rest density, the kernel and its support, gravity, the
// limits of the time step, the neighbour grid and the blow-up guard. A solver's own parameters
// (WCSPH's equation of state, DFSPH's tolerances) are a separate struct in its folder.
#include <array>
#include <string>
#include <vector>

#include "sph/kernels/kernel.hpp"
#include "sph/math/vec.hpp"
#include "sph/params/param.hpp"

namespace sph {

inline constexpr Choice kKernelChoices[] = {{"cubic_spline", static_cast<int>(KernelType::CubicSpline)},
                                            {"wendland_c2", static_cast<int>(KernelType::WendlandC2)}};

struct CommonParams {
  Real restDensity = 1000;  ///< rho0, kg/m^3 (from /fluids/*/rest_density: one fluid)
  KernelType kernel = KernelType::CubicSpline;
  Real supportRadius = 0;                   ///< h, m: kernel support and neighbour-grid cell size (usually 2 x spacing)
  std::array<Real, 3> gravity = {0, 0, 0};  ///< m/s^2, first D components (see defaultGravity)
  Real cflFactor = 0.4;                     ///< lambda of the solver's CFL condition
  Real fixedTimeStep = 0;                   ///< s; > 0 replaces the adaptive step
  Real maxTimeStep = 0.005;                 ///< s; the adaptive step never exceeds it
  int gridSubdivision = 1;                  ///< grid cells per h along an axis (1: the seed's cells of size h)
  int reorderInterval = 1;                  ///< steps between sorts of the particles by cell (0: never)
  bool checkFinite = true;                  ///< blow-up guard: stop with DivergenceError on NaN/infinity
  /// MPI build only (docs/mpi.md): repartition when max/mean of the ranks' particle counts
  /// exceeds it at a neighbour search (0: never). Not physics: no solver reads it, and
  /// checkpoints leave it out of the scene they compare.
  Real rebalanceImbalance = 0;

  /// g = -9.81 m/s^2 along the last axis (y in 2D, z in 3D).
  static std::array<Real, 3> defaultGravity(int dimension) {
    std::array<Real, 3> g{0, 0, 0};
    g[static_cast<std::size_t>(dimension - 1)] = Real(-9.81);
    return g;
  }
  /// Defaults for a scene of this dimension (gravity along its last axis).
  static CommonParams defaults(int dimension) {
    CommonParams p;
    p.gravity = defaultGravity(dimension);
    return p;
  }
  template <int D>
  Vec<D> gravityVec() const {
    Vec<D> g;
    for (int k = 0; k < D; ++k) g[k] = gravity[static_cast<std::size_t>(k)];
    return g;
  }

  void describe(ParamVisitor& v) {
    v.enumeration({"type",
                   "",
                   "the SPH kernel: cubic spline (Monaghan & Lattanzio 1985, the seed's) or Wendland C2 "
                   "(Wendland 1995; Dehnen & Aly 2012)",
                   {},
                   "kernel"},
                  kernel, kKernelChoices);
    v.real({"support_radius", "m", "h: kernel support and neighbour-grid cell size", Range::positive(), "kernel", false,
            "(and > /particle_spacing, at most 50 x it)", "2 x `particle_spacing`"},
           supportRadius);
    v.vector({"gravity", "m/s²", "body acceleration", Range::any(), ".", true, {}, "-9.81 along the last axis"},
             gravity);
    v.real({"cfl_factor", "", "lambda of the solver's CFL condition (WCSPH: dt = lambda h / (c0 + max|v|))",
            Range::leftOpen(0, 1), "time", true},
           cflFactor);
    v.real({"fixed_dt", "s", "> 0: constant step instead of the adaptive one", Range::atLeast(0), "time", false,
            "(0: adaptive)"},
           fixedTimeStep);
    v.real({"max_dt", "s", "the adaptive step never exceeds it", Range::positive(), "time"}, maxTimeStep);
    v.integer({"grid_subdivision", "",
               "neighbour-grid cells per support radius along an axis (1: cells of size h, "
               "the seed's)",
               Range::closed(1, 4), "numerics"},
              gridSubdivision);
    v.integer({"reorder_interval", "steps",
               "steps between sorts of the particles by grid cell, for memory locality "
               "(0: never)",
               Range::atLeast(0), "numerics"},
              reorderInterval);
    v.boolean({"check_finite", "", "stop with DivergenceError (exit code 3) on NaN or infinity", {}, "numerics"},
              checkFinite);
    v.real({"rebalance_imbalance", "",
            "MPI build (docs/mpi.md): partition again (RCB) and migrate when the largest rank's particle count "
            "exceeds this times the mean at a neighbour search; the serial build ignores it",
            Range::atLeast(0), "numerics", false, "(0: never; 1: whenever the largest count is above the mean)"},
           rebalanceImbalance);
  }

  /// Every problem, "key: must be ..., got ..." (a safety net for code that builds solvers
  /// without a scene; the scene reader reports the same rules with JSON paths).
  std::vector<std::string> validate(int dimension) const {
    CommonParams copy = *this;
    auto out = rangeProblems(copy, dimension);
    if (!(std::isfinite(restDensity) && restDensity > 0))
      out.push_back("rest_density: must be > 0, got " + formatNumber(restDensity));
    return out;
  }
};

}  // namespace sph
