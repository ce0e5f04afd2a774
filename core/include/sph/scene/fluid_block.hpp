#pragma once
// Filling regions with fluid particles on a regular lattice.
#include <cmath>
#include <cstddef>
#include <vector>

#include "sph/geometry/solid.hpp"
#include "sph/math/vec.hpp"
#include "sph/particles/particle_set.hpp"

namespace sph {

/// Fills the box [lo, hi] with particles at lo + (k + 1/2) spacing along each axis, so each
/// particle stands for one spacing^D cell of the box and the block's faces lie half a spacing
/// outside the outermost particles. Mass = rho0 spacing^D. Returns the number added.
/// Calls f(x) for the lattice points of addFluidBox, in its order; returns their number.
template <int D, class F>
std::size_t forEachBoxPoint(const Vec<D>& lo, const Vec<D>& hi, Real spacing, F&& f) {
  IVec<D> count;
  std::size_t total = 1;
  for (int k = 0; k < D; ++k) {
    // A tiny tolerance so that a length of exactly n spacings gives n particles.
    count[k] = static_cast<int>(std::floor((hi[k] - lo[k]) / spacing + Real(1e-4)));
    if (count[k] <= 0) return 0;
    total *= static_cast<std::size_t>(count[k]);
  }
  IVec<D> idx(0);
  for (std::size_t n = 0; n < total; ++n) {
    std::size_t rest = n;
    for (int k = 0; k < D; ++k) {
      idx[k] = static_cast<int>(rest % static_cast<std::size_t>(count[k]));
      rest /= static_cast<std::size_t>(count[k]);
    }
    Vec<D> x;
    for (int k = 0; k < D; ++k) x[k] = lo[k] + (static_cast<Real>(idx[k]) + Real(0.5)) * spacing;
    f(x);
  }
  return total;
}

/// f(x) adding a particle at x of a block's lattice: mass rho0 spacing^D, density rho0.
template <int D>
auto particleAdder(ParticleSet<D>& set, Real spacing, Real restDensity, const Vec<D>& velocity) {
  return [&set, velocity, restDensity, mass = restDensity * cellVolume<D>(spacing)](const Vec<D>& x) {
    ParticleInit<D> p;
    p.position = x;
    p.velocity = velocity;
    p.mass = mass;
    p.density = restDensity;
    set.add(p);
  };
}

template <int D>
std::size_t addFluidBox(ParticleSet<D>& set, const Vec<D>& lo, const Vec<D>& hi, Real spacing, Real restDensity,
                        const Vec<D>& velocity = Vec<D>(0)) {
  std::size_t total = 1;
  for (int k = 0; k < D; ++k) {
    const int c = static_cast<int>(std::floor((hi[k] - lo[k]) / spacing + Real(1e-4)));
    if (c <= 0) return 0;
    total *= static_cast<std::size_t>(c);
  }
  set.reserve(set.size() + total);
  return forEachBoxPoint<D>(lo, hi, spacing, particleAdder<D>(set, spacing, restDensity, velocity));
}

/// Calls f(x) for the lattice points x = center + k spacing (k integer per axis) with
/// |x - center| <= radius: a sphere (a disc in 2D) of fluid, each point standing for one
/// spacing^D cell.
template <int D, class F>
void forEachSpherePoint(const Vec<D>& center, Real radius, Real spacing, F&& f) {
  const int n = static_cast<int>(std::floor(radius / spacing + Real(1e-4)));
  if (n < 0) return;
  const int side = 2 * n + 1;
  std::size_t total = 1;
  for (int k = 0; k < D; ++k) total *= static_cast<std::size_t>(side);
  const Real r2 = radius * radius * (1 + Real(1e-5));
  for (std::size_t m = 0; m < total; ++m) {
    std::size_t rest = m;
    Vec<D> off;
    for (int k = 0; k < D; ++k) {
      off[k] = static_cast<Real>(static_cast<int>(rest % static_cast<std::size_t>(side)) - n) * spacing;
      rest /= static_cast<std::size_t>(side);
    }
    if (lengthSquared<D>(off) <= r2) f(center + off);
  }
}

/// Fills a sphere (disc in 2D) with particles on the lattice of forEachSpherePoint.
/// Mass = rho0 spacing^D. Returns the number added.
template <int D>
std::size_t addFluidSphere(ParticleSet<D>& set, const Vec<D>& center, Real radius, Real spacing, Real restDensity,
                           const Vec<D>& velocity = Vec<D>(0)) {
  const auto add = particleAdder<D>(set, spacing, restDensity, velocity);
  std::size_t added = 0;
  forEachSpherePoint<D>(center, radius, spacing, [&](const Vec<D>& x) { add(x), ++added; });
  return added;
}

/// Calls f(x) for the points x = origin + (k + 1/2) spacing (k integer per axis) inside `shape`
/// (distance < 0, its material), in Solid::fillLattice's fixed order: a fluid block shaped by a
/// polygon or a mesh, each point standing for one spacing^D cell. Returns their number; calls
/// nothing for an unbounded shape. With the domain's min as origin, a polygon or mesh box on the
/// lattice's faces gives the points of the box block with its corners.
template <int D, class F>
std::size_t forEachSolidPoint(const Solid<D>& shape, const Vec<D>& origin, Real spacing, F&& f) {
  if (!shape.bounded()) return 0;
  const std::vector<Vec<D>> points = shape.fillLattice(Lattice<D>{spacing, origin});
  for (const Vec<D>& x : points) f(x);
  return points.size();
}

/// Fills the inside of `shape` with particles on the lattice of forEachSolidPoint. Mass = rho0
/// spacing^D. Returns the number added.
template <int D>
std::size_t addFluidSolid(ParticleSet<D>& set, const Solid<D>& shape, const Vec<D>& origin, Real spacing,
                          Real restDensity, const Vec<D>& velocity = Vec<D>(0)) {
  return forEachSolidPoint<D>(shape, origin, spacing, particleAdder<D>(set, spacing, restDensity, velocity));
}

/// The offsets of one emitted layer: lattice points of spacing dx on the nozzle, a segment of
/// half-length `radius` (2D) or a disc of that radius (3D) normal to the unit vector `dir`,
/// centred on the nozzle. Empty when the nozzle is narrower than one spacing.
template <int D>
std::vector<Vec<D>> nozzleLattice(const Vec<D>& dir, Real radius, Real spacing) {
  std::vector<Vec<D>> out;
  const int m = static_cast<int>(std::floor(2 * radius / spacing + Real(1e-4)));
  if (m <= 0) return out;
  auto coord = [&](int j) { return (static_cast<Real>(j) - Real(m - 1) / 2) * spacing; };
  if constexpr (D == 2) {
    const Vec<2> t(-dir[1], dir[0]);
    for (int j = 0; j < m; ++j) out.push_back(coord(j) * t);
  } else {
    // an orthonormal basis (u, v) of the plane normal to dir
    const Vec<3> a = std::abs(dir[0]) < Real(0.9) ? Vec<3>(1, 0, 0) : Vec<3>(0, 1, 0);
    const Vec<3> u = glm::normalize(glm::cross(dir, a));
    const Vec<3> v = glm::cross(dir, u);
    const Real r2 = radius * radius * (1 + Real(1e-5));
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j)
        if (coord(i) * coord(i) + coord(j) * coord(j) <= r2) out.push_back(coord(i) * u + coord(j) * v);
  }
  return out;
}

}  // namespace sph
