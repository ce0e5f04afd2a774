#pragma once
// The ghosts every particle sees across the box walls and periodic seams (a wall model's images,
// boundary/mirror_walls.hpp), found once per step and replayed by each stage that gathers over
// them. Finding them is a grid query per image of the particle's position; a solver whose stages
// gather over the ghosts several times at the same positions (DFSPH: the density, the factors,
// the viscosity) queries once. The list keeps each image and each neighbour record exactly as the
// query gave them, in the query's order, so a stage that replays it sums the same terms in the
// same order: its results are bitwise those of querying again.
//
// Built in blocks of kBlock particles, each into its own buffers (as CompactNeighborList), so
// building is parallel and gives the same list for any number of threads.
#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "sph/boundary/mirror_walls.hpp"
#include "sph/neighbors/neighbor_info.hpp"
#include "sph/neighbors/uniform_grid.hpp"
#include "sph/parallel/parallel_for.hpp"

namespace sph {

/// The ghosts a particle at x sees: for each image of x that `walls` gives (in forEachImage's
/// order), onImage(image), then onGhost(image, j, nb) for every particle j the grid finds within
/// h of the image point (in the grid's order), nb its record from there. SolverBase::forEachGhost
/// and GhostNeighborList::build both walk the ghosts with it, so a list replays what a query gives.
template <int D, class W, class I, class G>
void forEachGhostOf(const W& walls, const UniformGrid<D>& grid, std::span<const Vec<D>> positions, const Vec<D>& x,
                    Real h, I&& onImage, G&& onGhost) {
  walls.forEachImage(x, h, [&](const BoundaryImage<D>& m) {
    onImage(m);
    grid.forEachNeighbor(m.image(x), positions, [&](const NeighborInfo<D>& nb) {
      onGhost(m, static_cast<std::size_t>(nb.particleIndex), nb);
    });
  });
}

template <int D>
class GhostNeighborList {
 public:
  /// Few particles of a block see ghosts (those within h of a wall or seam, sorted by cell), so
  /// blocks are small enough that the threads' shares of them even out.
  static constexpr std::size_t kBlock = 256;

  /// Lists, for each of the first n particles, the ghosts within h that `walls` gives, in the
  /// order of forEachGhostOf.
  template <class W>
  void build(const W& walls, const UniformGrid<D>& grid, std::span<const Vec<D>> x, std::size_t n, Real h) {
    const std::size_t blocks = (n + kBlock - 1) / kBlock;
    if (blocks_.size() < blocks) blocks_.resize(blocks);
    entryEnd_.resize(n);
    parallelFor(
        blocks,
        [&](std::size_t b) {
          Block& block = blocks_[b];
          block.images.clear();
          block.entries.clear();
          const std::size_t last = std::min(n, (b + 1) * kBlock);
          for (std::size_t i = b * kBlock; i < last; ++i) {
            forEachGhostOf<D>(
                walls, grid, x, x[i], h, [&](const BoundaryImage<D>& m) { block.images.push_back(m); },
                [&](const BoundaryImage<D>&, std::size_t, const NeighborInfo<D>& nb) {
                  block.entries.push_back({nb, static_cast<std::uint32_t>(block.images.size() - 1)});
                });
            entryEnd_[i] = static_cast<std::uint32_t>(block.entries.size());
          }
        },
        2);
  }

  /// Calls f(image, j, nb) for every ghost of particle i, in the order of the query: particle j
  /// seen through `image`, nb its neighbour record from the image point (as
  /// SolverBase::forEachGhost gives them).
  template <class F>
  void forEachOf(std::size_t i, F&& f) const {
    const Block& block = blocks_[i / kBlock];
    const std::uint32_t begin = (i % kBlock == 0) ? 0 : entryEnd_[i - 1];
    for (std::uint32_t e = begin; e < entryEnd_[i]; ++e) {
      const Entry& g = block.entries[e];
      f(block.images[g.image], static_cast<std::size_t>(g.nb.particleIndex), g.nb);
    }
  }

  /// Ghost records of particle i.
  std::size_t countOf(std::size_t i) const { return entryEnd_[i] - ((i % kBlock == 0) ? 0 : entryEnd_[i - 1]); }

 private:
  struct Entry {
    NeighborInfo<D> nb;
    std::uint32_t image;  ///< index into its block's images
  };
  struct Block {
    std::vector<BoundaryImage<D>> images;
    std::vector<Entry> entries;
  };
  std::vector<Block> blocks_;
  std::vector<std::uint32_t> entryEnd_;  // end of particle i's entries within its block
};

}  // namespace sph
