#include "sph/geometry/solid.hpp"

#include <array>

#include "checks.hpp"
#include "sph/parallel/parallel_for.hpp"

namespace sph {

using namespace geometry_detail;

template <int D>
Solid<D>::Solid(std::shared_ptr<const Shape<D>> shape, const Placement<D>& placement, Interior interior)
    : shape_(std::move(shape)),
      placement_(placement),
      T_(placement),
      interior_(interior),
      sign_(interior == Interior::Solid ? Real(1) : Real(-1)) {
  if (!shape_) throw GeometryError("", "a solid needs a shape");
}

template <int D>
Aabb<D> Solid<D>::bounds() const {
  if (interior_ == Interior::Fluid) return Aabb<D>::everything();
  return shape_->placedBounds(T_);
}

template <int D>
Real Solid<D>::volume() const {
  if (interior_ == Interior::Fluid) return std::numeric_limits<Real>::infinity();
  return enclosedVolume();
}

template <int D>
Real Solid<D>::enclosedVolume() const {
  return cellVolume<D>(T_.scale()) * shape_->volume();
}

template <int D>
std::vector<Vec<D>> Solid<D>::sampleShell(Real thickness, const Lattice<D>& lattice, const Aabb<D>& region) const {
  requirePositive(thickness, "thickness");
  return sample(lattice, region, -thickness, kShellSkin * lattice.spacing);
}

template <int D>
std::vector<Vec<D>> Solid<D>::sampleShell(Real thickness, const Lattice<D>& lattice) const {
  return sampleShell(thickness, lattice, bounds());
}

template <int D>
Vec<D> Solid<D>::ontoLayer(const Vec<D>& x, Real spacing) const {
  const Real layer = std::max(Real(0), std::floor(-distance(x) / spacing + kShellSkin));
  const Real target = -(layer + Real(0.5)) * spacing, tol = Real(1e-4) * spacing;
  // along a lattice axis only: a face across the lattice's planes at an angle, or curved, would
  // get the points of a slab one spacing thick in bunches on one layer and gaps on the next
  auto alongAxis = [](const Vec<D>& n) {
    int big = 0;
    for (int k = 0; k < D; ++k) big += std::abs(n[k]) > Real(1) - Real(1e-6);
    return big == 1;
  };
  Vec<D> y = x;
  for (int it = 0; it < 8; ++it) {
    const Real off = distance(y) - target;
    if (!(std::abs(off) > tol)) return y;
    const Vec<D> n = normal(y);
    if (!alongAxis(n)) return x;
    y -= off * n;
  }
  return x;
}

template <int D>
std::vector<Vec<D>> Solid<D>::fillLattice(const Lattice<D>& lattice, const Aabb<D>& region) const {
  return sample(lattice, region, -std::numeric_limits<Real>::infinity(), 0);
}

template <int D>
std::vector<Vec<D>> Solid<D>::fillLattice(const Lattice<D>& lattice) const {
  return fillLattice(lattice, bounds());
}

template <int D>
std::vector<Vec<D>> Solid<D>::sample(const Lattice<D>& lattice, const Aabb<D>& region, Real lo, Real hi) const {
  requirePositive(lattice.spacing, "spacing");
  requireFinite(lattice.origin, "origin");
  Aabb<D> material = bounds();  // grown by the skin: the shell reaches hi beyond the surface
  if (hi > 0 && material.bounded())
    for (int k = 0; k < D; ++k) material.min[k] -= hi, material.max[k] += hi;
  const Aabb<D> box = region.intersect(material);
  if (box.empty()) return {};
  if (!box.bounded())
    throw GeometryError("region", "the material of this " + std::string(shape_->kind()) +
                                      " is unbounded: sample it within a bounded region (e.g. the domain)");

  // lattice indices i with region.min <= origin + (i + 1/2) dx <= region.max, per axis
  const double dx = lattice.spacing;
  std::array<std::int64_t, D> first{}, count{};
  double total = 1;
  for (int k = 0; k < D; ++k) {
    const double a = std::ceil((double(box.min[k]) - lattice.origin[k]) / dx - 0.5);
    const double b = std::floor((double(box.max[k]) - lattice.origin[k]) / dx - 0.5);
    if (b < a) return {};
    first[k] = static_cast<std::int64_t>(a);
    count[k] = static_cast<std::int64_t>(b - a) + 1;
    total *= double(count[k]);
  }
  if (total > 4e9)
    throw GeometryError("spacing", formatNumber(dx) + " gives " + formatNumber(total) +
                                       " lattice points over the region, more than 4e9");

  // Blocks of up to B^D points: where |distance| at a block's centre exceeds L times its
  // half-diagonal (L the field's Lipschitz bound), every point of the block is on the same side
  // (|d(x) - d(c)| <= L |x - c|), so the block is skipped or taken whole without evaluating it.
  constexpr std::int64_t B = 8;
  std::array<std::int64_t, D> blocks{};
  std::size_t nBlocks = 1;
  for (int k = 0; k < D; ++k) {
    blocks[k] = (count[k] + B - 1) / B;
    nBlocks *= static_cast<std::size_t>(blocks[k]);
  }
  auto point = [&](const std::array<std::int64_t, D>& i) {
    Vec<D> x;
    for (int k = 0; k < D; ++k) x[k] = static_cast<Real>(lattice.origin[k] + (double(i[k]) + 0.5) * dx);
    return x;
  };
  const Real L = shape_->lipschitz();
  // rounding of the points and the field, and twice the field's own error (at c and at x)
  const Real slack = Real(1e-4) * lattice.spacing + 2 * T_.scale() * shape_->errorBound();
  const bool fill = std::isinf(lo);
  std::vector<std::vector<Vec<D>>> found(nBlocks);
  parallelFor(
      nBlocks,
      [&](std::size_t b) {
        std::array<std::int64_t, D> lo0{}, n{};  // first index and extent of this block
        std::size_t rest = b;
        for (int k = 0; k < D; ++k) {
          const auto bk = static_cast<std::int64_t>(rest % static_cast<std::size_t>(blocks[k]));
          rest /= static_cast<std::size_t>(blocks[k]);
          lo0[k] = first[k] + bk * B;
          n[k] = std::min(B, count[k] - bk * B);
        }
        std::array<std::int64_t, D> hi0{};
        for (int k = 0; k < D; ++k) hi0[k] = lo0[k] + n[k] - 1;
        const Vec<D> a = point(lo0), z = point(hi0);
        const Vec<D> c = (a + z) * Real(0.5);
        const Real reach = L * glm::length(z - a) * Real(0.5) + slack;
        const Real dc = distance(c);
        if (dc > hi + reach) return;               // all in the fluid
        if (!fill && dc < lo - reach) return;      // all deeper than the shell
        const bool all = fill && dc < hi - reach;  // all in the material
        auto& out = found[b];
        std::array<std::int64_t, D> i = lo0;
        while (true) {
          const Vec<D> x = point(i);
          if (all) {
            out.push_back(x);
          } else {
            const Real d = distance(x);
            if (d < hi && d >= lo) out.push_back(x);
          }
          int k = 0;
          for (; k < D; ++k) {
            if (++i[k] <= hi0[k]) break;
            i[k] = lo0[k];
          }
          if (k == D) break;
        }
      },
      2);
  std::size_t n = 0;
  for (const auto& f : found) n += f.size();
  std::vector<Vec<D>> points;
  points.reserve(n);
  for (const auto& f : found) points.insert(points.end(), f.begin(), f.end());
  return points;
}

template class Solid<2>;
template class Solid<3>;

}  // namespace sph
