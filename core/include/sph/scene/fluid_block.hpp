#pragma once
// Filling regions with fluid particles on a regular lattice.
#include <cstddef>

#include "sph/math/vec.hpp"
#include "sph/particles/particle_set.hpp"

namespace sph {

/// Fills the box [lo, hi] with particles at lo + (k + 1/2) spacing along each axis, so each
/// particle stands for one spacing^D cell of the box and the block's faces lie half a spacing
/// outside the outermost particles. Mass = rho0 spacing^D. Returns the number added.
template <int D>
std::size_t addFluidBox(ParticleSet<D>& set, const Vec<D>& lo, const Vec<D>& hi, Real spacing, Real restDensity,
                        const Vec<D>& velocity = Vec<D>(0)) {
  IVec<D> count;
  std::size_t total = 1;
  for (int k = 0; k < D; ++k) {
    // A tiny tolerance so that a length of exactly n spacings gives n particles.
    count[k] = static_cast<int>(std::floor((hi[k] - lo[k]) / spacing + Real(1e-4)));
    if (count[k] <= 0) return 0;
    total *= static_cast<std::size_t>(count[k]);
  }
  set.reserve(set.size() + total);
  const Real mass = restDensity * cellVolume<D>(spacing);
  IVec<D> idx(0);
  for (std::size_t n = 0; n < total; ++n) {
    std::size_t rest = n;
    for (int k = 0; k < D; ++k) {
      idx[k] = static_cast<int>(rest % static_cast<std::size_t>(count[k]));
      rest /= static_cast<std::size_t>(count[k]);
    }
    ParticleInit<D> p;
    for (int k = 0; k < D; ++k) p.position[k] = lo[k] + (static_cast<Real>(idx[k]) + Real(0.5)) * spacing;
    p.velocity = velocity;
    p.mass = mass;
    p.density = restDensity;
    set.add(p);
  }
  return total;
}

}  // namespace sph
