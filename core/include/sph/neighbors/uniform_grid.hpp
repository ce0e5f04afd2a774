#pragma once
// Uniform-grid neighbour search (seed "Grid-based Spatial Partitioning").
//
// Cell size h, cell index c = floor(r / h) (seed eq. 9). The grid is rebuilt from scratch by a
// counting sort: cell key per particle -> counts -> prefix sum (cellStart) -> scatter
// (cellEntries); there are no per-cell containers. Within a cell, particles are listed in
// increasing index order, so every query visits neighbours in a fixed order.
//
// The grid covers the bounding box of the particles, so nothing is ever dropped. When that box
// would need too many cells (a particle flung far away), the covered range is shrunk around the
// median and outlying particles are clamped into the border cells. Clamping is monotone and
// moves a coordinate by no more than it moves its neighbour, so two particles closer than h
// still lie in adjacent (clamped) cells: the result stays exact, only slower for the outliers.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "sph/math/vec.hpp"
#include "sph/neighbors/neighbor_info.hpp"

namespace sph {

template <int D>
  requires SupportedDim<D>
class UniformGrid {
 public:
  /// Offsets of the 3^D cells around (and including) a cell.
  static constexpr int kNeighborCells = D == 2 ? 9 : 27;

  /// Sorts `positions` into cells of size h. h must be > 0 and positions finite.
  void build(std::span<const Vec<D>> positions, Real h);

  Real cellSize() const { return h_; }
  std::size_t particleCount() const { return cellOf_.size(); }
  std::size_t cellCount() const { return cellStart_.empty() ? 0 : cellStart_.size() - 1; }
  IVec<D> gridMin() const { return min_; }
  IVec<D> gridDims() const { return dims_; }

  /// Integer cell coordinate floor(x / h), clamped into the covered range.
  IVec<D> cellCoord(const Vec<D>& x) const;
  /// Linear key of a (clamped) cell coordinate.
  std::uint32_t cellKey(const IVec<D>& c) const;

  /// Particle indices sorted by cell (a permutation of [0, n)).
  std::span<const std::uint32_t> sortedIndices() const { return entries_; }
  /// [cellStart[k], cellStart[k+1]) indexes sortedIndices() for cell k.
  std::span<const std::uint32_t> cellStart() const { return cellStart_; }
  /// Cell key of each particle (by particle index).
  std::span<const std::uint32_t> cellOfParticle() const { return cellOf_; }

  /// Calls f(NeighborInfo) for every particle j with |x - x_j| < h, including x itself when x
  /// is a particle position. `positions` must be the array the grid was built from.
  template <class F>
  void forEachNeighbor(const Vec<D>& x, std::span<const Vec<D>> positions, F&& f) const {
    const Real h2 = h_ * h_;
    forEachCandidate(x, [&](std::uint32_t j) {
      const Vec<D> r = x - positions[j];
      const Real d2 = dot<D>(r, r);
      if (d2 < h2) f(NeighborInfo<D>{static_cast<int>(j), std::sqrt(d2), d2, r});
    });
  }

  /// Calls f(j) for every particle j in the 3^D cells around x's cell (a superset of the
  /// neighbours). Cells are keyed x-fastest, so the three cells of a row along x are one
  /// contiguous run of sortedIndices(): 3^(D-1) runs per query instead of 3^D cells.
  template <class F>
  void forEachCandidate(const Vec<D>& x, F&& f) const {
    forEachCandidateRun(x, [&](std::uint32_t begin, std::uint32_t end) {
      for (std::uint32_t s = begin; s < end; ++s) f(entries_[s]);
    });
  }

  /// Calls f(begin, end) for each run [begin, end) of sortedIndices() that forEachCandidate
  /// visits (3^(D-1) runs at most).
  template <class F>
  void forEachCandidateRun(const Vec<D>& x, F&& f) const {
    const IVec<D> c = cellCoord(x);
    const int x0 = c[0] > 0 ? c[0] - 1 : 0;
    const int x1 = c[0] + 1 < dims_[0] ? c[0] + 1 : dims_[0] - 1;
    constexpr int kRows = D == 2 ? 3 : 9;
    for (int row = 0; row < kRows; ++row) {
      IVec<D> nc = c;
      nc[1] = c[1] + row % 3 - 1;
      if (nc[1] < 0 || nc[1] >= dims_[1]) continue;
      if constexpr (D == 3) {
        nc[2] = c[2] + row / 3 - 1;
        if (nc[2] < 0 || nc[2] >= dims_[2]) continue;
      }
      nc[0] = x0;
      const std::uint32_t first = linearKey(nc);
      const std::uint32_t begin = cellStart_[first], end = cellStart_[first + static_cast<std::uint32_t>(x1 - x0) + 1];
      if (begin < end) f(begin, end);
    }
  }

  /// Tells the grid that the caller has permuted its particles into sortedIndices() order
  /// (new index k = old sortedIndices()[k]): the grid then describes the new order without a
  /// rebuild (every cell's run now holds consecutive indices).
  void markReordered();
  /// True after markReordered(): sortedIndices()[s] == s.
  bool identityOrder() const { return identity_; }

  /// Upper bound on cells the grid may allocate for n particles.
  static std::size_t maxCells(std::size_t n);

  std::size_t memoryBytes() const {
    return (cellStart_.capacity() + entries_.capacity() + cellOf_.capacity()) * sizeof(std::uint32_t);
  }

 private:
  std::uint32_t linearKey(const IVec<D>& c) const {
    // c is relative to min_ here (0 <= c < dims_)
    std::uint32_t key = static_cast<std::uint32_t>(c[D - 1]);
    for (int k = D - 2; k >= 0; --k) key = key * static_cast<std::uint32_t>(dims_[k]) + static_cast<std::uint32_t>(c[k]);
    return key;
  }

  Real h_ = 0;
  double invH_ = 0;
  bool identity_ = false;
  IVec<D> min_{0};   // absolute cell coordinate of the first covered cell
  IVec<D> dims_{0};  // covered cells per axis
  std::vector<std::uint32_t> cellStart_;
  std::vector<std::uint32_t> entries_;
  std::vector<std::uint32_t> cellOf_;
};

/// Oracle for tests: every j with |x - x_j| < h, by checking all particles.
template <int D>
std::vector<NeighborInfo<D>> bruteForceNeighbors(const Vec<D>& x, std::span<const Vec<D>> positions, Real h);

/// Compact (CSR) neighbour lists: neighbours of i are entries[offsets[i] .. offsets[i+1]).
template <int D>
struct NeighborList {
  std::vector<std::uint32_t> offsets;
  std::vector<NeighborInfo<D>> entries;

  void build(const UniformGrid<D>& grid, std::span<const Vec<D>> positions);
  std::span<const NeighborInfo<D>> of(std::size_t i) const {
    return {entries.data() + offsets[i], entries.data() + offsets[i + 1]};
  }
};

extern template class UniformGrid<2>;
extern template class UniformGrid<3>;
extern template struct NeighborList<2>;
extern template struct NeighborList<3>;

}  // namespace sph
