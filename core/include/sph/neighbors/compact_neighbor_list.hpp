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
#include <type_traits>
#include <vector>

#include "sph/neighbors/uniform_grid.hpp"
#include "sph/parallel/parallel_for.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace sph {

namespace detail {

/// Appends to out[size...] every j in [s0, s1) with |xi - x_j|^2 < h2 and j != i, in increasing
/// j, and returns the new size: the filter of a candidate run of consecutive indices. Writes up
/// to 3 entries past the returned size (room for them is the caller's).
template <int D>
std::size_t appendRun(const Vec<D>& xi, std::span<const Vec<D>> x, std::uint32_t s0, std::uint32_t s1, Real h2,
                      std::size_t i, std::uint32_t* out, std::size_t size) {
  std::uint32_t j = s0;
#if defined(__SSE2__)
  if constexpr (std::is_same_v<Real, float>) {
    // Four candidates at a time: the same float operations in the same order as the scalar
    // loop below, (dx dx + dy dy) + dz dz (glm::dot), so the same pairs; then the lanes that
    // pass are written in order through a table of lane offsets.
    static constexpr std::int32_t kLanes[16][4] = {
        {0, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {2, 0, 0, 0}, {0, 2, 0, 0}, {1, 2, 0, 0}, {0, 1, 2, 0},
        {3, 0, 0, 0}, {0, 3, 0, 0}, {1, 3, 0, 0}, {0, 1, 3, 0}, {2, 3, 0, 0}, {0, 2, 3, 0}, {1, 2, 3, 0}, {0, 1, 2, 3}};
    static constexpr std::uint8_t kCount[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
    const float* p = reinterpret_cast<const float*>(x.data());
    const std::size_t n = x.size();
    const __m128 h2v = _mm_set1_ps(h2), cx = _mm_set1_ps(xi[0]), cy = _mm_set1_ps(xi[1]);
    [[maybe_unused]] const __m128 cz = _mm_set1_ps(xi[D == 3 ? 2 : 0]);
    for (; j < s1 && j + 4 <= n; j += 4) {
      const float* q = p + static_cast<std::size_t>(D) * j;
      __m128 X, Y, d2;
      if constexpr (D == 3) {
        const __m128 a = _mm_loadu_ps(q), b = _mm_loadu_ps(q + 4), c = _mm_loadu_ps(q + 8);
        // a = x0 y0 z0 x1, b = y1 z1 x2 y2, c = z2 x3 y3 z3
        X = _mm_shuffle_ps(a, _mm_shuffle_ps(b, c, _MM_SHUFFLE(1, 1, 2, 2)), _MM_SHUFFLE(2, 0, 3, 0));
        Y = _mm_shuffle_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(0, 0, 1, 1)), _mm_shuffle_ps(b, c, _MM_SHUFFLE(2, 2, 3, 3)),
                           _MM_SHUFFLE(2, 0, 2, 0));
        const __m128 Z = _mm_shuffle_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 1, 2, 2)),
                                        _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 0, 0)), _MM_SHUFFLE(2, 0, 2, 0));
        const __m128 rx = _mm_sub_ps(cx, X), ry = _mm_sub_ps(cy, Y), rz = _mm_sub_ps(cz, Z);
        d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(rx, rx), _mm_mul_ps(ry, ry)), _mm_mul_ps(rz, rz));
      } else {
        const __m128 a = _mm_loadu_ps(q), b = _mm_loadu_ps(q + 4);  // x0 y0 x1 y1, x2 y2 x3 y3
        X = _mm_shuffle_ps(a, b, _MM_SHUFFLE(2, 0, 2, 0));
        Y = _mm_shuffle_ps(a, b, _MM_SHUFFLE(3, 1, 3, 1));
        const __m128 rx = _mm_sub_ps(cx, X), ry = _mm_sub_ps(cy, Y);
        d2 = _mm_add_ps(_mm_mul_ps(rx, rx), _mm_mul_ps(ry, ry));
      }
      unsigned m = static_cast<unsigned>(_mm_movemask_ps(_mm_cmplt_ps(d2, h2v)));
      const std::uint32_t left = s1 - j;
      if (left < 4) m &= (1u << left) - 1;  // lanes past the run
      const std::size_t self = i - j;       // wraps for i < j: never < 4
      if (self < 4) m &= ~(1u << self);
      const __m128i lanes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(kLanes[m]));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out + size),
                       _mm_add_epi32(lanes, _mm_set1_epi32(static_cast<int>(j))));
      size += kCount[m];
    }
  }
#endif
  for (; j < s1; ++j) {
    const Vec<D> r = xi - x[j];
    out[size] = j;
    size += (dot<D>(r, r) < h2) & (j != i);
  }
  return size;
}

}  // namespace detail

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
