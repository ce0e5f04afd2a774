#pragma once
// What every solver is made of, so that a new solver writes only its own stages: the particles,
// the domain and its wall model, the neighbour grid and lists, the clock, the stage timer, the
// common parameters, and the stages every particle method shares (reset to gravity, the grid
// search, the boundary check, the finiteness guard). Solvers derive from SolverBase<D> and
// implement step() from these plus their own stages (a step context in the sense of Box2D's
// b2StepContext: one object that every stage reads).
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sph/boundary/solid_walls.hpp"
#include "sph/boundary/wall_model.hpp"
#include "sph/kernels/kernel.hpp"
#include "sph/neighbors/compact_neighbor_list.hpp"
#include "sph/neighbors/ghost_neighbor_list.hpp"
#include "sph/neighbors/uniform_grid.hpp"
#include "sph/parallel/parallel_for.hpp"
#include "sph/solvers/density_error.hpp"
#include "sph/solvers/solver.hpp"

namespace sph {

/// The geometry and shared parameters a solver is built from.
template <int D>
struct SolverSetup {
  CommonParams common = CommonParams::defaults(D);
  Domain<D> domain{};
  WallParams walls{};
  Real particleSpacing = 0;  ///< m, the scene's lattice spacing (0: half the support radius)
  /// Static solids (boundary/solid_walls.hpp), sampled into boundary particles of the
  /// particle spacing.
  std::vector<Solid<D>> solids{};
  /// Their prescribed motions (geometry/motion.hpp), one per solid, or none: all static.
  std::vector<Motion<D>> motions{};
  /// m/s: the fastest the emitters' fluid can become, sqrt(v^2 + 2 |g| f) over the emitters, v
  /// the nozzle's speed and f its height above the domain's lowest point (0 without emitters).
  /// An automatic choice made before or while the first layers leave (the WCSPH sound speed)
  /// counts it: the fluid that is still to come.
  Real sourceSpeed = 0;
};

template <int D>
requires SupportedDim<D>
class SolverBase : public Solver<D> {
 public:
  explicit SolverBase(const SolverSetup<D>& setup);

  ParticleSet<D>& particles() override { return particles_; }
  const ParticleSet<D>& particles() const override { return particles_; }
  const Domain<D>& domain() const override { return domainOf(walls_); }
  const CommonParams& common() const override { return common_; }
  double time() const override { return time_; }
  std::uint64_t stepCount() const override { return steps_; }
  void setClock(double t, std::uint64_t steps) override { time_ = t, steps_ = steps; }
  const StageTimer& timings() const override { return timer_; }
  void resetTimings() override { timer_.reset(); }
  double meanNeighbors() const override;
  void normalizeLatticeMass(Real spacing, std::size_t first = 0) override;
  /// Refuses (std::invalid_argument) when decompositionProblem() names one, else attaches (the
  /// decomposition's attach() keeps one copy of every particle).
  void setDecomposition(Decomposition<D>* d) override;
  std::size_t globalParticleCount() const override {
    return decomposition_ ? decomposition_->globalCount() : particles_.size();
  }
  /// The particles this rank computes, the first ones of the set: all of them without a
  /// decomposition; within a decomposed step the owned ones (the ghosts follow).
  std::size_t ownedCount() const { return ghosts_ ? owned_ : particles_.size(); }
  Decomposition<D>* decomposition() const override { return decomposition_; }

  const WallModel<D>& walls() const { return walls_; }
  /// The static solids and their boundary particles (empty without solids).
  const SolidWalls<D>& solidWalls() const { return solidWalls_; }
  /// Times checkBoundary() found a particle inside a solid and pushed it back to its surface,
  /// over the run (0 in a good run: the boundary particles keep the fluid out).
  std::uint64_t solidPushbacks() const { return solidPushbacks_; }
  std::vector<SolidLoad> solidLoads() const override { return solidLoads_; }
  const WallParams& wallParams() const { return wallParams_; }
  const UniformGrid<D>& grid() const { return grid_; }
  /// Neighbours of every particle, rebuilt by gridSearch().
  const CompactNeighborList<D>& neighbors() const { return neighbors_; }
  KernelType kernelType() const { return common_.kernel; }
  /// gravity as a vector of this dimension, m/s^2
  const Vec<D>& gravity() const { return gravity_; }
  /// m, the scene's particle spacing
  Real particleSpacing() const { return spacing_; }
  /// m/s, SolverSetup::sourceSpeed: the fastest the emitters' fluid can become (0 without)
  Real sourceSpeed() const { return sourceSpeed_; }

  // Stages every solver shares. Public so tests and tools can run them one at a time.
  /// a_i = g
  void resetAcceleration();
  /// Counting-sorts the particles into the grid, every reorder_interval steps reorders them by
  /// cell, and lists every particle's neighbours once for the stages that follow.
  void gridSearch();
  /// The cells the neighbour grid may allocate beyond its particles' budget: the domain's
  /// (UniformGrid::domainCells).
  std::size_t gridBudget() const;
  /// Keeps every particle inside the domain (the wall model's enforce()) and out of the solids
  /// (SolidWalls::enforce, counted in solidPushbacks()).
  void checkBoundary();

 protected:
  /// Calls f(kernel) with the kernel of the common parameters: type and support radius.
  template <class F>
  decltype(auto) withSolverKernel(F&& f) const {
    return withKernel<D>(common_.kernel, common_.supportRadius, std::forward<F>(f));
  }
  /// Calls f(image, j, nb) for every ghost within h of x that wall model W gives: particle j
  /// seen across the boundary through `image`, nb the neighbour record of j from the query point
  /// image.image(x).
  template <class W, class F>
  void forEachGhost(const W& walls, const Vec<D>& x, F&& f) const {
    forEachGhostOf<D>(
        walls, grid_, particles_.position, x, common_.supportRadius, [](const BoundaryImage<D>&) {}, f);
  }
  /// Lists the owned particles' ghosts at the current positions (GhostNeighborList), for a solver
  /// whose stages gather over them several times before the particles move: forEachListedGhost.
  template <class W>
  void listGhosts(const W& walls) {
    ghostList_.build(walls, grid_, particles_.position, ownedCount(), common_.supportRadius);
  }
  /// forEachGhost(walls, x_i, f) for owned particle i at the positions of the last listGhosts():
  /// the same calls, with the same values, in the same order.
  template <class F>
  void forEachListedGhost(std::size_t i, F&& f) const {
    ghostList_.forEachOf(i, std::forward<F>(f));
  }
  /// Throws DivergenceError naming `stage` and `field` if a value of s (or v) is not finite
  /// (when the common check_finite is on).
  void checkFinite(const char* stage, const char* field, const std::vector<Real>* s,
                   const std::vector<Vec<D>>* v) const;
  /// The problems of the common parameters, the walls and the particles (finite, positive
  /// mass), "key: ..." each: what initialize() checks first.
  std::vector<std::string> setupProblems() const;
  /// Throws SetupError listing `problems` (if any) under a heading naming the solver.
  void throwIfProblems(const std::vector<std::string>& problems) const;
  /// The problems of the common parameters and of a solver's own `params` (each key against its
  /// range, then the rules between keys, "key: ..." each): what paramsChanged() reports.
  template <class P>
  std::vector<std::string> paramProblems(const P& params) const {
    std::vector<std::string> problems = common_.validate(D);
    P copy = params;
    for (auto& s : rangeProblems(copy, D)) problems.push_back(std::move(s));
    for (auto& s : params.crossProblems(common_)) problems.push_back(std::move(s));
    return problems;
  }
  /// What initialize() checks first for a solver with its own `params`: a rule between its keys
  /// throws SetupError with that key's path (the runner reports it there), then
  /// setupProblems() and the keys' ranges are thrown together by throwIfProblems().
  template <class P>
  void throwIfSetupProblems(const P& params) const {
    std::vector<std::string> problems = setupProblems();
    P copy = params;
    for (auto& s : rangeProblems(copy, D)) problems.push_back(std::move(s));
    for (const auto& s : params.crossProblems(common_)) {
      const auto colon = s.find(": ");
      throw SetupError(s.substr(0, colon), colon == std::string::npos ? s : s.substr(colon + 2));
    }
    throwIfProblems(problems);
  }
  /// Calls f(j, nb) for every fluid particle j within h of x at a distance > 0 (nb.radiusVector =
  /// x - x_j): the gather over the fluid around a solid's boundary particle, from the grid of the
  /// last gridSearch().
  template <class F>
  void forEachFluidAround(const Vec<D>& x, F&& f) const {
    const std::span<const Vec<D>> pos = particles_.position;
    grid_.forEachNeighbor(x, pos, [&](const NeighborInfo<D>& nb) {
      if (!(nb.distance > 0)) return;
      f(static_cast<std::size_t>(nb.particleIndex), nb);
    });
  }
  /// acc += the no-slip viscous terms of fluid particle i (at x, velocity v, density rho) from the
  /// solids' samples within h, each of mass mass(w) and i's density, moving with its material (0
  /// for static solids): `terms` is PairForces' Morris viscosity, Wk the kernel. Added into acc in
  /// the samples' grid order, so a solver's sum stays in one order.
  template <class K, class T, class M>
  void addSolidViscosity(const K& Wk, const T& terms, const Vec<D>& x, const Vec<D>& v, Real rho, Real invRho, M&& mass,
                         Vec<D>& acc) const {
    solidWalls_.forEachNeighbor(x, [&](const NeighborInfo<D>& nb) {
      if (!(nb.distance > 0)) return;
      const auto w = static_cast<std::size_t>(nb.particleIndex);
      const Real d = nb.distance, dW = Wk.derivative(d);
      const Vec<D>& r = nb.radiusVector;
      acc += terms.viscosity(v, rho, invRho, mass(w), rho, invRho, r, d * d, solidWalls_.wallVelocity[w], r * (dW / d),
                             dW * d);
    });
  }
  /// The reaction on each solid sample w to the terms of addSolidViscosity (N, into out[w]): a
  /// gather over the fluid around w with the fluid's current velocities and densities.
  template <class K, class T, class M>
  void solidViscousReaction(const K& Wk, const T& terms, M&& mass, std::vector<Vec<D>>& out) const {
    const auto& P = particles_;
    const auto& Wl = solidWalls_;
    out.resize(Wl.size());
    parallelFor(Wl.size(), [&](std::size_t w) {
      Vec<D> F(0);
      const Real ms = mass(w);
      forEachFluidAround(Wl.position[w], [&](std::size_t f, const NeighborInfo<D>& nb) {
        const Real d = nb.distance, dW = Wk.derivative(d);
        const Vec<D> r = -nb.radiusVector;  // x_f - x_w
        const Real rhof = P.density[f], invRhof = Real(1) / rhof;
        F -= P.mass[f] * terms.viscosity(P.velocity[f], rhof, invRhof, ms, rhof, invRhof, r, d * d, Wl.wallVelocity[w],
                                         r * (dW / d), dW * d);
      });
      out[w] = F;
    });
  }
  /// The solids' part of a solver's saved state: the safety net's counter (nothing without solids,
  /// so the state of a scene without them is as before).
  std::string saveSolidState() const {
    if (solidWalls_.empty()) return {};
    const std::uint64_t n = solidPushbacks_;
    return std::string(reinterpret_cast<const char*>(&n), sizeof n);
  }
  std::size_t solidStateSize() const { return solidWalls_.empty() ? 0 : sizeof(std::uint64_t); }
  /// Restores what saveSolidState() wrote (`data` of solidStateSize() bytes, checked by the caller).
  void restoreSolidState(std::string_view data) {
    if (solidWalls_.empty()) return;
    std::uint64_t n = 0;
    std::memcpy(&n, data.data(), sizeof n);
    solidPushbacks_ = n;
  }
  /// The solids' diagnostics of a solver with a wall model for them (nothing without solids).
  void appendSolidDiagnostics(std::vector<Diagnostic>& d) const {
    if (solidWalls_.empty()) return;
    d.push_back({"boundary_particles", static_cast<double>(solidWalls_.size()), "",
                 "boundary particles of the solids (their shells, one support radius thick)"});
    d.push_back({"solid_pushbacks", static_cast<double>(solidPushbacks_), "",
                 "times a particle was found inside a solid and pushed back to its surface (0 in a good run)", true});
  }
  /// The mass of a fluid particle on the scene's lattice that sums to rest density there,
  /// rho0 dx^D / sum_j W(x_j) (kg): a solid's boundary particle's in the PBF and DFSPH solvers.
  Real latticeParticleMass() const {
    return common_.restDensity * cellVolume<D>(spacing_) /
           latticeDensitySum<D>(common_.kernel, common_.supportRadius, spacing_);
  }
  /// Applies changed common and wall parameters (after describeParams).
  void commonChanged();
  /// Visits the common parameters (sections kernel, time, numerics, the top-level gravity).
  void describeCommon(ParamVisitor& v) { common_.describe(v); }
  /// Largest |v| over the particles, m/s (over all ranks).
  Real maxSpeed() const;
  /// Largest f(i) over the owned particles (0 for none), then over all ranks; f >= 0.
  template <class F>
  Real maxOverParticles(F&& f) const {
    const Real local = parallelMax<Real>(ownedCount(), 0, f);
    return decomposition_ ? decomposition_->maxAll(local) : local;
  }
  /// The density-error measure (density_error.hpp) of the owned particles' density, over all
  /// ranks when decomposed: the exact maximum, percentile and (exact_sum.hpp) mean, the same
  /// bits as the serial build's. `scratch` is reused between calls.
  DensityError measureDensityError(std::vector<Real>& scratch) const;
  /// The halo's depth in support radii with solids (Decomposition::setHaloDepth): 2, since a
  /// boundary particle within h of an owned particle gathers the fluid within h of itself, with
  /// the positions of the exchange. A solver whose gathers see positions that move within the
  /// step (PBF's iterations) adds room for that.
  virtual double solidHaloDepth() const { return 2; }
  /// After a solver has filled the boundary particles' force (and pressure and density): when
  /// decomposed, every rank takes each boundary particle's values from a rank that holds all the
  /// fluid within h of it (Decomposition::settle); then the loads per solid, solidLoads().
  void collectSolidLoads();
  /// End of a decomposed step: drops the ghosts (nothing without a decomposition).
  void dropGhosts() {
    if (!ghosts_) return;
    particles_.resize(owned_);
    ghosts_ = false;
  }

  CommonParams common_;
  WallParams wallParams_;
  WallModel<D> walls_;
  SolidWalls<D> solidWalls_;
  std::uint64_t solidPushbacks_ = 0;
  std::vector<SolidLoad> solidLoads_;  ///< of the last step, filled by a solver with a solid wall model
  Vec<D> gravity_{0};
  Real spacing_ = 0;
  Real sourceSpeed_ = 0;
  ParticleSet<D> particles_;
  UniformGrid<D> grid_;
  CompactNeighborList<D> neighbors_;
  GhostNeighborList<D> ghostList_;  ///< filled by listGhosts(), for the solvers that use it
  StageTimer timer_;
  double time_ = 0;
  std::uint64_t steps_ = 0;
  Decomposition<D>* decomposition_ = nullptr;
  std::size_t owned_ = 0;  ///< owned particles in a decomposed step
  bool ghosts_ = false;    ///< between exchange() and dropGhosts(): ghosts follow the owned particles
};

extern template class SolverBase<2>;
extern template class SolverBase<3>;

}  // namespace sph
