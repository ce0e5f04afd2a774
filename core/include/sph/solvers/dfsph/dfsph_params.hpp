#pragma once
// The DFSPH solver's own parameters (the scene's `dfsph` section).
#include <cstddef>
#include <string>
#include <vector>

#include "sph/params/param.hpp"
#include "sph/solvers/common_params.hpp"
#include "sph/solvers/iterative_time_step.hpp"

namespace sph {

/// What the DFSPH solves keep per neighbour pair (the results are the same bits either way).
enum class PairCache {
  Auto,     ///< vectors up to kAutoVectorPairs pairs, factors beyond
  Vectors,  ///< m_j grad W_ij and r.grad W: 16 bytes a pair (3D), no neighbour position read again
  Factors,  ///< m_j W'(r)/r: 4 bytes a pair, times x_i - x_j again at each read
};
inline constexpr Choice kPairCacheChoices[] = {{"auto", static_cast<int>(PairCache::Auto)},
                                               {"vectors", static_cast<int>(PairCache::Vectors)},
                                               {"factors", static_cast<int>(PairCache::Factors)}};
/// pair_cache "auto" keeps vectors up to this many neighbour pairs (64 MB of them in 3D, about
/// 140,000 particles): measured on the 2-core machine (docs/performance.md), the vectors make a
/// step 16 % faster at 55,000 particles (1.5 M pairs) and 9 % at 1 M, for 1.8 x the memory.
inline constexpr std::size_t kAutoVectorPairs = 4'000'000;

struct DfsphParams {
  Real viscosity = 1e-6;           ///< nu, m^2/s (the Morris et al. 1997 Laplacian of the WCSPH solver)
  Real maxDensityError = 0.05f;    ///< %, the mean predicted compression the density solve stops at
  Real maxDivergenceError = 0.1f;  ///< %, the mean compression per step the divergence solve stops at
  int minIterations = 2;
  int maxIterations = 100;
  int minDivergenceIterations = 1;
  int maxDivergenceIterations = 100;
  bool divergenceSolver = true;  ///< make the velocity field divergence-free every step
  bool warmStart = true;         ///< start each solve from the previous step's pressure
  PairCache pairCache = PairCache::Auto;
  IterativeStepParams step;

  void describe(ParamVisitor& v) {
    v.real({"viscosity", "m²/s", "kinematic viscosity nu (water 1e-6), the Laplacian of Morris, Fox & Zhu (1997)",
            Range::atLeast(0), "", true},
           viscosity);
    v.real({"max_density_error", "%",
            "the density solve iterates until the mean predicted compression max(rho*/rho0 "
            "- 1, 0) is at most this",
            Range::positive(), "", true},
           maxDensityError);
    v.real({"max_divergence_error", "%",
            "the divergence solve iterates until the mean compression the velocity field "
            "would cause in one step, max(d rho/dt, 0) dt / rho0, is at most this",
            Range::positive(), "", true},
           maxDivergenceError);
    v.integer({"min_iterations", "", "density solve: fewest iterations per step", Range::atLeast(1)}, minIterations);
    v.integer({"max_iterations", "",
               "density solve: most iterations per step (a step that stops there is counted "
               "as not converged)",
               Range::atLeast(1)},
              maxIterations);
    v.integer({"min_divergence_iterations", "", "divergence solve: fewest iterations per step", Range::atLeast(0)},
              minDivergenceIterations);
    v.integer({"max_divergence_iterations", "", "divergence solve: most iterations per step", Range::atLeast(1)},
              maxDivergenceIterations);
    v.boolean({"divergence_solver", "",
               "correct the velocity divergence every step (Bender & Koschier 2015): "
               "allows large steps"},
              divergenceSolver);
    v.boolean({"warm_start", "", "start each solve from the pressure of the previous step"}, warmStart);
    v.enumeration({"pair_cache", "",
                   "what the solves keep per neighbour pair: vectors (m_j grad W_ij and r.grad W, 16 "
                   "bytes a pair in 3D; faster), factors (m_j W'/r, 4 bytes a pair); auto: vectors up to "
                   "4 million pairs (about 140,000 particles in 3D), factors beyond. The same results "
                   "either way"},
                  pairCache, kPairCacheChoices);
    step.describe(v);
  }

  std::vector<std::string> crossProblems(const CommonParams& common) const {
    std::vector<std::string> e = step.crossProblems(common.maxTimeStep);
    if (minIterations > maxIterations)
      e.push_back("min_iterations: must be <= max_iterations (" + std::to_string(maxIterations) + "), got " +
                  std::to_string(minIterations));
    if (minDivergenceIterations > maxDivergenceIterations)
      e.push_back("min_divergence_iterations: must be <= max_divergence_iterations (" +
                  std::to_string(maxDivergenceIterations) + "), got " + std::to_string(minDivergenceIterations));
    return e;
  }
};

}  // namespace sph
