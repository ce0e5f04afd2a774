#pragma once
// One density-error measure for every solver, so that runs can be compared: per step, over the
// particles, the compression e_i = max(rho_i / rho0 - 1, 0) (a particle at the free surface,
// whose sum falls short of rho0, counts as 0), its mean, its 99th percentile and its maximum.
// The maximum alone is dominated by one particle squeezed into a corner at an impact; the mean
// and the 99th percentile describe the fluid.
#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "sph/math/vec.hpp"
#include "sph/parallel/exact_sum.hpp"
#include "sph/parallel/parallel_for.hpp"

namespace sph {

struct DensityError {
  Real mean = 0;  ///< mean over the particles of max(rho/rho0 - 1, 0)
  Real p99 = 0;   ///< its 99th percentile (nearest rank)
  Real max = 0;   ///< its maximum
};

/// The sum of the compressions in `e` (scratch of densityError), in any order the same bits
/// (exact_sum.hpp): the mean of a decomposed run (docs/mpi.md) is the serial build's.
inline ExactSum compressionSum(std::span<const Real> e) {
  return parallelSum<ExactSum>(e.size(), [&](std::size_t i) { return ExactSum::of(static_cast<double>(e[i])); });
}

/// The measure of `density` against rest density rho0; `scratch` is reused between calls.
/// Deterministic for any thread count and order (exact sum, exact max, a selection).
inline DensityError densityError(std::span<const Real> density, Real rho0, std::vector<Real>& scratch) {
  DensityError e;
  const std::size_t n = density.size();
  if (n == 0) return e;
  e.max = parallelMax<Real>(n, 0, [&](std::size_t i) { return (density[i] - rho0) / rho0; });
  scratch.resize(n);
  parallelFor(n, [&](std::size_t i) { scratch[i] = std::max((density[i] - rho0) / rho0, Real(0)); });
  e.mean = static_cast<Real>(compressionSum(scratch).value() / static_cast<double>(n));
  // nearest rank: the smallest value with at least 99 % of the particles at or below it
  const std::size_t rank = std::min(n - 1, static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n))) - 1);
  std::nth_element(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(rank), scratch.end());
  e.p99 = scratch[rank];
  return e;
}

}  // namespace sph
