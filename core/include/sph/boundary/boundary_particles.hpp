#pragma once
// Static boundary particles (Akinci et al. 2012, "Versatile rigid-fluid coupling for
// incompressible SPH", ACM TOG 31(4)): the walls as a frozen layer of particles, as thick as the
// kernel support, whose contribution to a fluid particle's density and pressure gradient is
// that of fluid at rest. The iterative solvers (DFSPH, PBF) use them instead of the mirror
// ghosts: a pressure solve needs walls that do not move with the fluid it is correcting (a
// mirror image moves with its source, so the solve's diagonal would be wrong at the walls and
// its Jacobi iterations unstable there).
//
// For the domain's box, the samples fill the shell outside every wall face (not the periodic
// axes) on the lattice of the fluid (spacing dx from the domain's corner, so that at rest they
// sit exactly where the mirror images of a wall-aligned block are), edges and corners included.
// Each has the mass of a lattice fluid particle, rho0 dx^D over the kernel's lattice sum, so a
// particle next to a wall sums to rest density. Along periodic axes the samples wrap like the
// fluid: a particle near a seam sees the samples across it.
#include <cmath>
#include <span>
#include <vector>

#include "sph/boundary/domain.hpp"
#include "sph/boundary/mirror_walls.hpp"
#include "sph/neighbors/uniform_grid.hpp"

namespace sph {

template <int D>
class BoundaryParticles {
 public:
  /// Samples of the shell one support radius h thick outside the walls of `domain` (not its
  /// periodic axes), spacing dx, each of mass `mass`.
  void sampleBox(const Domain<D>& domain, Real dx, Real h, Real mass);

  std::size_t size() const { return position_.size(); }
  const std::vector<Vec<D>>& positions() const { return position_; }
  Real mass() const { return mass_; }

  /// Calls f(rvec, distance) for every sample within h of x (r = x - x_b, periodic images of the
  /// samples across the seams included). `walls` gives the seams (its pure translations).
  template <class W, class F>
  void forEachNeighbor(const W& walls, const Vec<D>& x, Real h, F&& f) const {
    if (position_.empty()) return;
    const std::span<const Vec<D>> pos = position_;
    grid_.forEachNeighbor(x, pos, [&](const NeighborInfo<D>& nb) { f(nb.radiusVector, nb.distance); });
    if (!periodic_) return;
    walls.forEachImage(x, h, [&](const BoundaryImage<D>& m) {
      if (m.reflects) return;  // only the translations across the seams
      grid_.forEachNeighbor(m.image(x), pos, [&](const NeighborInfo<D>& nb) { f(nb.radiusVector, nb.distance); });
    });
  }

 private:
  std::vector<Vec<D>> position_;
  UniformGrid<D> grid_;
  Real mass_ = 0;
  bool periodic_ = false;
};

extern template class BoundaryParticles<2>;
extern template class BoundaryParticles<3>;

}  // namespace sph
