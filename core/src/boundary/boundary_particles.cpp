#include "sph/boundary/boundary_particles.hpp"

#include <cmath>

namespace sph {

template <int D>
void BoundaryParticles<D>::sampleBox(const Domain<D>& domain, Real dx, Real h, Real mass) {
  position_.clear();
  mass_ = mass;
  periodic_ = domain.anyPeriodic();
  // lattice indices from the domain's corner: sample k sits at min + (k + 1/2) dx, k in
  // [-layers, cells + layers) on walled axes, [0, cells) on periodic axes
  const int layers = static_cast<int>(std::ceil(h / dx - Real(1e-4)));
  IVec<D> lo, hi;
  bool anyWall = false;
  for (int k = 0; k < D; ++k) {
    const int cells = static_cast<int>(std::floor(domain.length(k) / dx + Real(1e-4)));
    lo[k] = domain.periodic[k] ? 0 : -layers;
    hi[k] = domain.periodic[k] ? cells : cells + layers;
    anyWall = anyWall || !domain.periodic[k];
  }
  if (!anyWall || layers <= 0) {
    grid_ = UniformGrid<D>();
    return;
  }
  IVec<D> c = lo;
  while (true) {
    Vec<D> x;
    bool outside = false;
    for (int k = 0; k < D; ++k) {
      x[k] = domain.min[k] + (static_cast<Real>(c[k]) + Real(0.5)) * dx;
      outside = outside || x[k] < domain.min[k] || x[k] > domain.max[k];
    }
    if (outside) position_.push_back(x);
    int k = 0;
    while (k < D && ++c[k] >= hi[k]) c[k] = lo[k], ++k;
    if (k == D) break;
  }
  grid_.build(position_, h);
}

template class BoundaryParticles<2>;
template class BoundaryParticles<3>;

}  // namespace sph
