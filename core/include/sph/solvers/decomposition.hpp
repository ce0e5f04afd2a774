#pragma once
// The seam between a solver and a domain decomposition (docs/mpi.md). sph::core stays free of
// MPI: a solver only sees this interface; the MPI build implements it with Zoltan
// (sph/mpi/zoltan_decomposition.hpp).
//
// With a decomposition attached, a step runs on this rank's particles (the owned ones) plus
// ghost copies of other ranks' particles near this rank's region:
//
//   exchange()  at the start of the step: owned particles that left the region move to their
//               new owner (every State array travels); then ghosts are appended after the owned
//               particles, with position, velocity, mass and id;
//   refresh()   before a stage that reads a field of the neighbours that this step computed
//               (WCSPH: density and pressure before the forces), with the plan of exchange();
//   the solver drops the ghosts at the end of the step.
//
// Global figures (the time step, maxima, sums, a percentile) go through the reductions below,
// in a fixed order.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "sph/math/vec.hpp"
#include "sph/parallel/exact_sum.hpp"
#include "sph/particles/particle_set.hpp"

namespace sph {

template <int D>
class Decomposition {
 public:
  virtual ~Decomposition() = default;

  /// Called once when the decomposition is attached to a solver whose particle set holds the
  /// same particles on every rank: keeps one copy of each (the first exchange distributes them).
  virtual void attach(ParticleSet<D>& particles) = 0;
  /// The periods of the domain's periodic axes (0 for a walled axis), set by the solver when it
  /// attaches: the halo then counts distances across the seams too (the minimum image), since a
  /// particle near the far side of the domain is seen across the seam (mirror_walls.hpp).
  virtual void setPeriods(const std::array<double, D>& period) = 0;
  /// The halo's depth in support radii (1 unless set): with solids the solver sets 2 when it
  /// attaches, since a solid's boundary particle within h of an owned particle gathers the fluid
  /// within h of itself (its extrapolated pressure and velocity, its load), up to 2 h from the
  /// region.
  virtual void setHaloDepth(double supports) = 0;
  /// Start of a step (the set holds owned particles only): migration, then the ghosts of every
  /// particle of another rank within the halo depth times ghostRadius(h) of this rank's region.
  /// Returns the number of owned particles, which come first in the set.
  virtual std::size_t exchange(ParticleSet<D>& particles, Real h) = 0;
  /// Copies the owners' values of a per-particle array into the ghosts (plan of the last
  /// exchange).
  virtual void refreshBytes(void* data, std::size_t elementSize) = 0;
  template <class T>
  void refresh(std::vector<T>& field) {
    refreshBytes(field.data(), sizeof(T));
  }

  /// For an array over points every rank holds alike (a solid's boundary particles), each value
  /// computed by each rank from the particles it holds (owned and ghosts, the plan of the last
  /// exchange): every rank gets the value of the lowest rank whose region lies within
  /// ghostRadius(h) of the point. That rank holds every particle within h of the point (a halo
  /// of depth 2), so it computed what the serial build computes. A point that no region is that
  /// close to has no particle within h on any rank, and keeps its value. Collective.
  virtual void settleBytes(std::span<const Vec<D>> points, Real h, void* data, std::size_t elementSize) = 0;
  template <class T>
  void settle(std::span<const Vec<D>> points, Real h, std::vector<T>& values) {
    settleBytes(points, h, values.data(), sizeof(T));
  }

  /// On every rank: the particles `indices` of `particles` on every rank (every State array),
  /// sorted by id (the serial build's order with numerics.reorder_interval=0). For what reads a
  /// few particles of the whole set, the same on every rank (the probes).
  virtual ParticleSet<D> allGather(const ParticleSet<D>& particles, std::span<const std::size_t> indices) const = 0;
  /// This process's rank (0: the one that writes, and keeps what the front end adds).
  virtual int rank() const = 0;
  /// Particles on all ranks (after the last exchange, attach or recount).
  virtual std::size_t globalCount() const = 0;
  /// Counts the particles of all ranks again, this rank holding `owned` (collective): after the
  /// front end added or removed particles between steps (emitters, sinks).
  virtual void recount(std::size_t owned) = 0;
  virtual Real maxAll(Real local) const = 0;
  virtual std::uint64_t minAll(std::uint64_t local) const = 0;
  /// Sum over the ranks, added in rank order.
  virtual double sumAll(double local) const = 0;
  /// The same for an exact sum (any order gives the same bits: the serial build's).
  virtual ExactSum sumAll(const ExactSum& local) const = 0;
  /// The k-th smallest (0-based) of the non-negative values of all ranks together (exact).
  virtual Real selectAll(std::span<const Real> values, std::uint64_t k) const = 0;

  /// The ghost radius for support radius h: h widened by 1e-4 h, so that a pair the float
  /// distance test d2 < h2 accepts is never missed by the double-precision region test.
  static double ghostRadius(Real h) { return static_cast<double>(h) * (1.0 + 1e-4); }
};

}  // namespace sph
