#include "sph/boundary/solid_walls.hpp"

namespace sph {

template <int D>
SolidWalls<D>::SolidWalls(std::vector<Solid<D>> solids, Real dx, Real h, const Domain<D>& domain)
    : solids_(std::move(solids)), dx_(dx) {
  if (solids_.empty()) return;
  const Lattice<D> lattice{dx, domain.min};
  Aabb<D> region = Aabb<D>::of(domain.min, domain.max);
  for (int k = 0; k < D; ++k) region.min[k] -= h, region.max[k] += h;  // see the header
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
  force.assign(position.size(), Vec<D>(0));
  if (!position.empty()) grid_.build(position, h, 1);
}

template <int D>
Vec<D> SolidWalls<D>::referencePoint(std::size_t s) const {
  const Aabb<D> b = solids_[s].surfaceBounds();
  return b.bounded() ? b.center() : solids_[s].placement().translation;
}

template <int D>
std::vector<SolidLoad> SolidWalls<D>::loads() const {
  std::vector<SolidLoad> out(solids_.size());
  std::vector<Vec<D>> ref(solids_.size());
  for (std::size_t s = 0; s < solids_.size(); ++s) ref[s] = referencePoint(s);
  for (std::size_t w = 0; w < position.size(); ++w) {
    SolidLoad& L = out[owner[w]];
    const Vec<D> f = force[w];
    const Vec<D> r = position[w] - ref[owner[w]];
    for (int k = 0; k < D; ++k) L.force[k] += double(f[k]);
    if constexpr (D == 2) {
      L.torque[2] += double(r[0]) * double(f[1]) - double(r[1]) * double(f[0]);
    } else {
      for (int k = 0; k < 3; ++k) {
        const int a = (k + 1) % 3, b = (k + 2) % 3;
        L.torque[k] += double(r[a]) * double(f[b]) - double(r[b]) * double(f[a]);
      }
    }
  }
  return out;
}

template class SolidWalls<2>;
template class SolidWalls<3>;

}  // namespace sph
