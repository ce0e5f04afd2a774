#pragma once
// Domain decomposition over MPI with Trilinos Zoltan (target sph::mpi, only in the SPH_MPI
// build; docs/mpi.md). Recursive coordinate bisection (RCB) of the particles gives every rank a
// box; Zoltan_Migrate moves the particles that leave a box with every State array of the set
// (ParticleSet::forEachField: the built-in arrays and the ones solvers registered); the halo is
// every particle of another rank within Decomposition::ghostRadius(h) (twice that with solids) of
// the bounding box of a rank's owned particles (an exact point-box distance; Zoltan's own boxes are not used for it,
// see region()), sent with a Zoltan communication plan built once per exchange and reused by
// every refresh of the step.
//
// Ownership after the first partition: the cut tree is kept (KEEP_CUTS) and each step a
// particle belongs to the box Zoltan_LB_Point_Assign gives for its position (a particle exactly
// on a cut goes to the lower side, boxes being closed the other side sees it as a ghost).
// requestRepartition() runs RCB again at the next exchange; so does an exchange that finds the
// ranks' particle counts out of balance (setRebalanceImbalance()).
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "sph/solvers/decomposition.hpp"

namespace sph::mpi {

/// MPI (MPI_THREAD_FUNNELED: only the main thread calls MPI) and Zoltan for the life of the
/// object; MPI_Finalize at the end.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
};

/// An axis-aligned region (the unused axes of 2D are [0, 0]); +-DBL_MAX on open sides.
struct Box {
  std::array<double, 3> lo{}, hi{};
  /// Squared distance from x (D coordinates) to the box, 0 inside; along an axis with a
  /// period > 0 the shortest over x and its images x +- period (the minimum image).
  template <int D>
  double distance2(const Vec<D>& x, const std::array<double, D>& period = {}) const {
    double s = 0;
    for (int k = 0; k < D; ++k) {
      const auto K = static_cast<std::size_t>(k);
      auto along = [&](double v) { return v < lo[K] ? lo[K] - v : v > hi[K] ? v - hi[K] : 0.0; };
      const double v = static_cast<double>(x[k]);
      double d = along(v);
      if (period[K] > 0) d = std::min({d, along(v - period[K]), along(v + period[K])});
      s += d * d;
    }
    return s;
  }
};

template <int D>
class ZoltanDecomposition final : public Decomposition<D> {
 public:
  explicit ZoltanDecomposition(MPI_Comm comm = MPI_COMM_WORLD);
  ~ZoltanDecomposition() override;
  ZoltanDecomposition(const ZoltanDecomposition&) = delete;
  ZoltanDecomposition& operator=(const ZoltanDecomposition&) = delete;

  void attach(ParticleSet<D>& particles) override;
  void setPeriods(const std::array<double, D>& period) override { period_ = period; }
  void setHaloDepth(double supports) override { haloDepth_ = supports; }
  std::size_t exchange(ParticleSet<D>& particles, Real h) override;
  void refreshBytes(void* data, std::size_t elementSize) override;
  void settleBytes(std::span<const Vec<D>> points, Real h, void* data, std::size_t elementSize) override;
  std::size_t globalCount() const override { return global_; }
  void recount(std::size_t owned) override;
  Real maxAll(Real local) const override;
  std::uint64_t minAll(std::uint64_t local) const override;
  double sumAll(double local) const override;
  ExactSum sumAll(const ExactSum& local) const override;
  Real selectAll(std::span<const Real> values, std::uint64_t k) const override;

  int rank() const override { return rank_; }
  int size() const { return size_; }
  MPI_Comm comm() const { return comm_; }
  /// The region of rank r in the last exchange: the bounding box of its owned particles (empty,
  /// lo > hi, for a rank without any); the ghosts of r are the particles of the other ranks
  /// within the ghost radius of it. Everything with one rank or before the first exchange.
  Box region(int r) const;
  /// The box of part r of Zoltan's cut tree (Zoltan_RCB_Box; open sides +-DBL_MAX): where
  /// Point_Assign puts a position. Everything with one rank or before the first partition.
  Box cutBox(int r) const;
  /// The set now holds this rank's share of the particles, whatever it is (a resumed
  /// checkpoint): counts them over the ranks and partitions again at the next exchange. Returns
  /// the count over all ranks. Collective.
  std::size_t adopt(ParticleSet<D>& particles);
  /// Partition again (RCB, reusing the previous cuts as a start) at the next exchange.
  void requestRepartition() { repartition_ = true; }
  /// Rebalancing: an exchange partitions again (and migrates) when, after its migration under the
  /// kept cuts, the largest rank's count of owned particles is more than `imbalance` times the
  /// mean (0: never; 1: whenever the largest count is above the mean).
  void setRebalanceImbalance(double imbalance) { rebalanceImbalance_ = imbalance; }
  /// Partitions made for an imbalance so far (the same on every rank).
  std::uint64_t rebalances() const { return rebalances_; }
  /// Owned particles and ghosts of the last exchange on this rank; particles this rank sent
  /// away in it (migration; the first partition, which hands out rank 0's particles, is not
  /// counted).
  std::size_t ownedCount() const { return owned_; }
  std::size_t ghostCount() const { return ghosts_; }
  std::size_t exportedCount() const { return exported_; }
  /// Particles this rank sent away in all exchanges so far.
  std::uint64_t exportedTotal() const { return exportedTotal_; }

  /// Every particle of every rank (the whole set, ghosts not counted: `particles` must hold
  /// owned particles only, as between steps) on `root`, sorted by id, in a copy of `particles`
  /// (the same registered arrays); other ranks get an empty copy. Collective. The State arrays
  /// travel, and of the scratch arrays those named in `scratch` (a frame's output.fields; other
  /// names are ignored): between steps they hold the last step's values of the owned particles.
  ParticleSet<D> gather(const ParticleSet<D>& particles, int root = 0, std::span<const std::string> scratch = {}) const;
  ParticleSet<D> allGather(const ParticleSet<D>& particles, std::span<const std::size_t> indices) const override;

  struct Impl;  // Zoltan callbacks and plans (zoltan_decomposition.cpp)

 private:
  /// The particles `indices` of every rank on `root`, or on every rank for root < 0, sorted by id,
  /// with the scratch arrays named in `scratch` (gather()).
  ParticleSet<D> collect(const ParticleSet<D>& particles, std::span<const std::size_t> indices, int root,
                         std::span<const std::string> scratch = {}) const;
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  std::size_t global_ = 0, owned_ = 0, ghosts_ = 0, exported_ = 0;
  std::array<double, D> period_{};  // per axis: the period of a periodic axis, 0 for a walled one
  double haloDepth_ = 1;            // the halo's depth in ghost radii (setHaloDepth)
  std::uint64_t exportedTotal_ = 0;
  std::uint64_t rebalances_ = 0;
  double rebalanceImbalance_ = 0;
  bool repartition_ = true;
  std::unique_ptr<Impl> impl_;
};

extern template class ZoltanDecomposition<2>;
extern template class ZoltanDecomposition<3>;

}  // namespace sph::mpi
