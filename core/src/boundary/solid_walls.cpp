#include "sph/boundary/solid_walls.hpp"

namespace sph {

template <int D>
SolidWalls<D>::SolidWalls(std::vector<Solid<D>> solids, Real dx, Real h, const Domain<D>& domain)
    : solids_(std::move(solids)), dx_(dx) {
  if (solids_.empty()) return;
  const Lattice<D> lattice{dx, domain.min};
  const Aabb<D> region = Aabb<D>::of(domain.min, domain.max);
  for (std::size_t s = 0; s < solids_.size(); ++s) {
    const auto shell = solids_[s].sampleShell(h, lattice, region);
    perSolid_.push_back(shell.size());
    for (const auto& x : shell) {
      position.push_back(x);
      normal.push_back(solids_[s].normal(x));
      owner.push_back(static_cast<std::uint32_t>(s));
    }
  }
  pressure.assign(position.size(), 0);
  density.assign(position.size(), 0);
  velocity.assign(position.size(), Vec<D>(0));
  if (!position.empty()) grid_.build(position, h, 1);
}

template class SolidWalls<2>;
template class SolidWalls<3>;

}  // namespace sph
