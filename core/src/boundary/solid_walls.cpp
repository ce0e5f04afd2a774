#include "sph/boundary/solid_walls.hpp"

#include <algorithm>
#include <cmath>

namespace sph {

template <int D>
SolidWalls<D>::SolidWalls(std::vector<Solid<D>> solids, Real dx, Real h, const Domain<D>& domain,
                          std::vector<Motion<D>> motions)
    : solids_(std::move(solids)), dx_(dx), h_(h), motions_(std::move(motions)) {
  for (const auto& m : motions_) moving_ = moving_ || m.moves();
  poses_.resize(solids_.size());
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
  wallVelocity.assign(position.size(), Vec<D>(0));
  wallAcceleration.assign(position.size(), Vec<D>(0));
  if (moving_) restPosition_ = position, restNormal_ = normal;
  if (!position.empty()) grid_.build(position, h, 1);
}

template <int D>
Real SolidWalls<D>::maxWallSpeed() const {
  if (!moving_) return 0;
  std::vector<double> radius(solids_.size(), 0);
  for (std::size_t w = 0; w < restPosition_.size(); ++w) {
    const auto& c = motions_[owner[w]].center;
    double r2 = 0;
    for (int k = 0; k < D; ++k) r2 += (double(restPosition_[w][k]) - c[k]) * (double(restPosition_[w][k]) - c[k]);
    radius[owner[w]] = std::max(radius[owner[w]], std::sqrt(r2));
  }
  double v = 0;
  for (std::size_t s = 0; s < motions_.size(); ++s) v = std::max(v, motions_[s].maxSpeed(radius[s]));
  return static_cast<Real>(v);
}

template <int D>
void SolidWalls<D>::moveTo(double t) {
  posedAt_ = t;
  if (!moving_) return;
  for (std::size_t s = 0; s < solids_.size(); ++s)
    if (s < motions_.size()) poses_[s] = motions_[s].pose(t);
  for (std::size_t w = 0; w < position.size(); ++w) {
    const std::size_t s = owner[w];
    if (!movesAt(s)) continue;
    const auto& p = poses_[s];
    position[w] = Motion<D>::place(p, restPosition_[w]);
    normal[w] = Motion<D>::turn(p, restNormal_[w]);
    wallVelocity[w] = Motion<D>::velocityAt(p, position[w]);
    wallAcceleration[w] = Motion<D>::accelerationAt(p, position[w]);
  }
  if (!position.empty()) grid_.build(position, h_, 1);
}

template <int D>
Vec<D> SolidWalls<D>::referencePoint(std::size_t s) const {
  const Vec<D> c = solids_[s].referencePoint();
  return movesAt(s) ? Motion<D>::place(poses_[s], c) : c;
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
