#pragma once
// Neighbour indices of every particle, found once per step from the grid and reused by every
// stage (density, viscosity, pressure), so the 3^D-cell candidate scan and its distance test
// run once instead of once per stage. Only indices are stored (4 bytes a neighbour, the particle
// itself excluded); stages recompute r_ij from the positions, which is cheaper than loading a
// stored NeighborInfo (24 bytes in 3D).
//
// The list is built in blocks of kBlock particles, each block into its own buffer, so building
// is parallel, allocation-free once the buffers have grown, and gives the same lists for any
// number of threads.
#include <algorithm>
#include <array>
#include <cassert>
#include <cstdint>
#include <span>
#include <vector>

#include "sph/neighbors/uniform_grid.hpp"
#include "sph/parallel/parallel_for.hpp"

namespace sph {

template <int D>
class CompactNeighborList {
 public:
  static constexpr std::size_t kBlock = 2048;

  /// Lists, for every particle i, the j != i with |x_i - x_j| < h (h = the grid's cell size);
  /// with `count`, only for the first `count` particles (the owned ones of a decomposed run: the
  /// ghosts after them are neighbours, but need no list of their own).
  void build(const UniformGrid<D>& grid, std::span<const Vec<D>> x, std::size_t count = SIZE_MAX) {
    const std::size_t n = std::min(count, x.size());
    const std::size_t blocks = (n + kBlock - 1) / kBlock;
    if (blocks_.size() < blocks) blocks_.resize(blocks);
    sizes_.resize(blocks);
    used_ = blocks;
    end_.resize(n);
    const Real h2 = grid.cellSize() * grid.cellSize();
    parallelFor(
        blocks,
        [&](std::size_t b) {
          std::vector<std::uint32_t>& buf = blocks_[b];
          const std::size_t last = std::min(n, (b + 1) * kBlock);
          const auto sorted = grid.sortedIndices();
          std::size_t size = 0;
          for (std::size_t i = b * kBlock; i < last; ++i) {
            const Vec<D> xi = x[i];
            // The candidate runs once; room for every candidate, then a branch-free filter.
            std::uint32_t runs[2 * UniformGrid<D>::kMaxRuns];
            int nRuns = 0;
            std::size_t candidates = 0;
            grid.forEachCandidateRun(xi, [&](std::uint32_t s0, std::uint32_t s1) {
              assert(nRuns < UniformGrid<D>::kMaxRuns);
              runs[2 * nRuns] = s0;
              runs[2 * nRuns + 1] = s1;
              ++nRuns;
              candidates += s1 - s0;
            });
            auto forEachRun = [&](auto&& g) {
              for (int r = 0; r < nRuns; ++r) g(runs[2 * r], runs[2 * r + 1]);
            };
            // (+ 3: appendRun writes up to 3 entries past what it keeps)
            if (buf.size() < size + candidates + 3) buf.resize(size + candidates + candidates / 2 + (last - i) * 32);
            std::uint32_t* out = buf.data();
            if (grid.identityOrder()) {
              // particles sorted by cell: a run is a contiguous index range
              forEachRun([&](std::uint32_t s0, std::uint32_t s1) {
                size = detail::appendRun<D>(xi, x, s0, s1, h2, i, out, size);
              });
            } else {
              forEachRun([&](std::uint32_t s0, std::uint32_t s1) {
                for (std::uint32_t s = s0; s < s1; ++s) {
                  const std::uint32_t j = sorted[s];
                  const Vec<D> r = xi - x[j];
                  out[size] = j;
                  size += (dot<D>(r, r) < h2) & (j != i);
                }
              });
            }
            end_[i] = static_cast<std::uint32_t>(size);
          }
          sizes_[b] = size;
        },
        2);
  }

  /// Neighbour indices of particle i.
  std::span<const std::uint32_t> of(std::size_t i) const {
    const std::size_t b = i / kBlock;
    const std::uint32_t begin = (i % kBlock == 0) ? 0 : end_[i - 1];
    return {blocks_[b].data() + begin, blocks_[b].data() + end_[i]};
  }

  /// Where particle i's neighbours lie: entries [begin, end) of block buffer `block`. A solver
  /// that keeps data per pair (a kernel gradient reused by its iterations) stores it alongside,
  /// in per-block arrays of blockSize(b) entries.
  struct Range {
    std::size_t block;
    std::uint32_t begin, end;
  };
  Range rangeOf(std::size_t i) const { return {i / kBlock, (i % kBlock == 0) ? 0u : end_[i - 1], end_[i]}; }
  std::size_t blockCount() const { return used_; }
  std::size_t blockSize(std::size_t b) const { return sizes_[b]; }

  std::size_t totalNeighbors() const {
    std::size_t t = 0;
    for (std::size_t b = 0; b < used_; ++b) t += sizes_[b];
    return t;
  }
  std::size_t memoryBytes() const {
    std::size_t t = end_.capacity() * sizeof(std::uint32_t);
    for (const auto& b : blocks_) t += b.capacity() * sizeof(std::uint32_t);
    return t;
  }

 private:
  std::vector<std::vector<std::uint32_t>> blocks_;
  std::vector<std::uint32_t> end_;  // end of particle i's run within its block buffer
  std::vector<std::size_t> sizes_;  // entries in use per block buffer
  std::size_t used_ = 0;
};

}  // namespace sph
