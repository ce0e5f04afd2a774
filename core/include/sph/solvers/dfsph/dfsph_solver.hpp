#pragma once
// Divergence-free SPH (Bender & Koschier 2015, "Divergence-Free Smoothed Particle Hydrodynamics",
// SCA; 2017, "Divergence-Free SPH for Incompressible and Viscous Fluids", IEEE TVCG 23(3)).
// Incompressibility is enforced by two pressure solves per step instead of a stiff equation of
// state, so the step is bounded by the particles' motion (CFL), not by a sound speed:
//
//   resetAcceleration -> gridSearch -> densityAndFactors -> divergenceSolve -> viscosity
//   -> timeStep -> predictVelocity -> densitySolve -> moveStep -> checkBoundary
//
// With kappa_i = p_i / rho_i (m^2/s^2) the pressure acceleration is the symmetric
//   a_i = -sum_j m_j (kappa_i / rho_i + kappa_j / rho_j) grad W_ij                    (2017, eq. 7)
// and one Jacobi update chooses kappa_i so that i alone would cancel its own error, with the
// factor
//   alpha_i = rho_i / (|sum_j m_j grad W_ij|^2 + sum_j |m_j grad W_ij|^2)             (2015, eq. 8)
// density solve:    kappa_i = (rho*_i - rho0)_+ alpha_i / dt^2,
//                   rho*_i = rho_i + dt sum_j m_j (v*_i - v*_j).grad W_ij              (2015, eq. 9-12)
// divergence solve: kappa_i = (D rho_i / Dt)_+ alpha_i / dt                            (2015, eq. 13-15)
// then v_i -= dt a_i(kappa), repeated until the mean error is below its tolerance (Jacobi,
// projected so that kappa >= 0: no tension at the free surface); the sum of the kappas of a step,
// halved, starts the next one (warm start, 2017 sec. 4.1) and is the pressure written to the
// frames, p_i = rho_i (kappa_i + psi_i / dt) with psi_i the divergence solve's (its impulse over
// the step).
//
// Walls: the mirror ghosts of the box walls (mirror_walls.hpp), as in the WCSPH solver. A
// ghost is its particle j seen in the wall: it completes the density sums, moves with the
// free-slip image of v_j in the density rate, and carries kappa_j continued hydrostatically to
// the image point (Adami et al. 2012, eq. 27), kappa_g = kappa_j + g.(R x_j - x_j) where that
// step is positive (a floor). kappa enters the pressure force linearly, so the hydrostatic part
// is a fixed acceleration applied with the pressure-free forces, and the solves iterate on the
// kappa_j alone: the operator is the one of a fluid continued symmetrically beyond the wall,
// with no one-sided wall term (a boundary sample pushed by kappa_i alone, Akinci et al. 2012,
// left the resting column 30-80 % off hydrostatic: docs/dfsph.md). Periodic images are fluid
// particles seen across the seam.
//
// Solids (boundary/solid_walls.hpp): their boundary particles, the shell one support radius thick
// on the fluid's lattice, are static samples of a lattice fluid particle's mass (the boundary
// particles of Akinci et al. 2012, Psi_b = m_b) with the pressure of Adami et al. (2012, eq. 27)
// extrapolated from the fluid around them, kappa_b = sum_f kappa_f W_bf / sum_f W_bf + (g - a_b).
// sum_f (x_b - x_f) W_bf / sum_f W_bf (the second part where positive): the pair's force is
// -m_b (kappa_i / rho_i + kappa_b / rho0) grad W_ib, its hydrostatic part a fixed acceleration
// applied with the pressure-free forces as the box ghosts'. A sample enters i's density sum and
// moves with its solid's material in the density rate; i's Jacobi diagonal counts its own kappa
// in the sample's pair once as its own and once with its share of kappa_b (A_ii = S_i.(S_i +
// sum_b W_bi / sum_f W_bf m_b grad W_ib) + sum_j |m_j grad W_ij|^2).
// Every pass writes only particle i, so results are bitwise the same for any thread count.
#include <string>
#include <vector>

#include "sph/solvers/density_error.hpp"
#include "sph/solvers/dfsph/dfsph_params.hpp"
#include "sph/solvers/solver_base.hpp"

namespace sph {

template <int D>
requires SupportedDim<D>
class DfsphSolver final : public SolverBase<D> {
 public:
  using Params = DfsphParams;

  DfsphSolver(const SolverSetup<D>& setup, const DfsphParams& params = {});

  std::string_view name() const override { return "dfsph"; }
  void initialize() override;
  StepInfo step(Real dtCap = std::numeric_limits<Real>::infinity()) override;
  Real speedLimit() const override;
  /// Runs decomposed with every boundary (box walls, periodic axes, solids: docs/mpi.md).
  std::string decompositionProblem() const override { return ""; }
  Real nextTimeStep() const override;
  /// The pressure of hydrostatic rest, p = rho0 |g| (surface - height), as the warm start: the
  /// first density solve starts from it instead of from zero.
  void applyHydrostaticInitialState(Real surface) override;
  Real densityForPressure(Real) const override { return this->common_.restDensity; }
  std::string saveState() const override;
  void restoreState(std::string_view data) override;
  std::vector<Diagnostic> diagnostics() const override;
  void describeParams(ParamVisitor& v) override;
  std::vector<std::string> paramsChanged() override;

  const Params& params() const { return params_; }

  // The stages (with resetAcceleration, gridSearch and checkBoundary of SolverBase).
  /// rho_i by summation (ghosts included), 1/rho_i, the factors alpha_i and the pairs'
  /// m_j grad W_ij.
  void densityAndFactors();
  /// Makes D rho/Dt vanish with the current velocities; returns the iterations taken. Right after
  /// densityAndFactors (as step() calls it) it starts from the density rate that pass found.
  int divergenceSolve(Real dt);
  /// a_i += the viscous acceleration (the WCSPH solver's Morris term, PairForces) and the walls' fixed
  /// hydrostatic part of the ghost pressure, in one pass over neighbours and ghosts.
  void viscosity();
  /// The CFL step of the current velocities and accelerations, s.
  Real timeStep(Real dtCap) const;
  /// Makes the predicted density rest density; returns the iterations taken. A `target` >= 0
  /// continues the last density solve to that mean predicted compression (solve()).
  int densitySolve(Real dt, Real target = -1);

 private:
  template <class F>
  void withKernelAndWalls(F&& f) const {
    this->withSolverKernel([&](const auto& k) { withWalls<D>(this->walls_, [&](const auto& w) { f(k, w); }); });
  }
  /// Lists the ghosts once a step (listGhosts, for the density and viscosity passes); ghostBegin_:
  /// where each particle's ghosts (those at a distance > 0) start in ghostPairs_.
  template <class W>
  void countGhosts(const W& walls);
  template <class K>
  void densityPass(const K& kernel);
  /// alpha_i = rho_i / A_ii with the exact diagonal of the solves' operator for the particles
  /// that see wall ghosts (a ghost's kappa and velocity follow its particle's).
  template <class K>
  void wallFactors(const K& kernel);
  template <class K>
  void viscosityPass(const K& kernel);
  /// rate_i = sum_j m_j (v_i - v_j).grad W_ij over neighbours and ghosts (a wall's ghost moving
  /// with the mirrored velocity): D rho_i/Dt, kg/m^3/s.
  void densityRatePass();
  /// v_i -= dt a_i(kappa) over neighbours and ghosts (a ghost with its particle's kappa) and the
  /// solids' samples (each with the fluid's kappa extrapolated to it, sampleKappaPass).
  void pressurePass(std::vector<Real>& kappa, Real dt);
  /// The load of the step on each solid sample, N (SolidWalls::force): the reaction to the
  /// pressure force of both solves (kappa + psi / dt, the fluid's own and the sample's
  /// extrapolated with its hydrostatic part) and to the no-slip viscous terms, gathered over the
  /// fluid around the sample.
  template <class K>
  void solidLoadPass(const K& kernel, Real dt);
  /// Each solid sample's Shepard weight and the hydrostatic part of its kappa_b, once a step.
  template <class K>
  void sampleWeightPass(const K& kernel);
  /// Each solid sample's kappa_b of the fluid's `kappa`, for a pressure pass.
  template <class K>
  void sampleKappaPass(const K& kernel, const std::vector<Real>& kappa);
  /// The Jacobi iterations of one solve; `density` true for the density solve. A `target` >= 0
  /// continues the density solve where it stopped, until its mean predicted compression is at
  /// most `target`.
  int solve(bool density, Real dt, Real target = -1);
  /// The mean compression max(rho / rho0 - 1, 0) over all particles at the positions the move
  /// of a step dt gives them (x + dt v, the solids' samples with their material), summed over
  /// this step's neighbour, ghost and sample lists: what densityAndFactors will measure next.
  template <class K>
  Real movedCompression(const K& kernel, Real dt);

  Params params_;
  // per-particle arrays registered in the particle set
  std::vector<Real>& kappa_;   // state: sum of the density solve's kappa of the last step (warm start), m^2/s^2
  std::vector<Real>& kappaV_;  // state: the same for the divergence solve
  std::vector<Real>& factor_;  // scratch: alpha_i
  std::vector<Real>& count_;   // scratch: neighbours within h (fluid and ghosts)
  // m_j grad W_ij = m_j W'(r_ij) / r_ij (x_i - x_j) of every neighbour pair, per block of the
  // neighbour list (found once a step in densityAndFactors, read by every iteration of both
  // solves: the positions do not move within the solves). With pair_cache vectors (auto: up to
  // kAutoVectorPairs pairs) the vector: 12 bytes a pair, and a pass reads no neighbour position;
  // the solves 16-25 % faster in the 3D bench at 55,000 particles, 9 % at 1 M
  // (docs/performance.md). The same bits as the factor's: the product is the one it forms.
  std::vector<std::vector<Vec<D>>> pairGrad_;
  // W'(r_ij) r_ij (= (x_i - x_j).grad W_ij) of the same pairs, for the viscosity pass
  std::vector<std::vector<Real>> pairRg_;
  // or, with pair_cache factors (and auto for large runs), m_j W'(r_ij) / r_ij alone: 4 bytes a
  // pair, multiplied by x_i - x_j again at each read, and the viscosity pass finds W' again
  std::vector<std::vector<Real>> pairFactor_;
  bool pairVectors_ = false;  // which of the two the last density pass kept
  /// Calls f(pairs) where pairs(range) gives, for the particle whose neighbours lie at `range`,
  /// grad(k, x_i, x_j): m_j grad W_ij of its k-th neighbour j as the density pass kept it.
  template <class F>
  void withPairGradients(F&& f) const {
    using PairRange = typename CompactNeighborList<D>::Range;
    if (pairVectors_) {
      f([this](const PairRange& r) {
        const Vec<D>* g = pairGrad_[r.block].data() + r.begin;
        return [g](std::size_t k, const Vec<D>&, const Vec<D>&) { return g[k]; };
      });
    } else {
      f([this](const PairRange& r) {
        const Real* c = pairFactor_[r.block].data() + r.begin;
        return [c](std::size_t k, const Vec<D>& xi, const Vec<D>& xj) { return c[k] * (xi - xj); };
      });
    }
  }
  // The same for the ghosts (the wall images and periodic images within h): found once a step by
  // densityAndFactors, in forEachGhost's order, read by the density-rate and pressure passes
  struct GhostPair {
    std::uint32_t source;  // the particle imaged
    Vec<D> sign;           // BoundaryImage::sign: the ghost moves with sign * v_source
    Vec<D> g;              // m_source grad W between i and the ghost, in i's frame
  };
  std::vector<std::uint32_t> ghostBegin_;  // per particle, n + 1 offsets into ghostPairs_
  std::vector<GhostPair> ghostPairs_;
  // The same for the solids' samples within h (at a distance > 0), in their grid's order
  struct SamplePair {
    std::uint32_t sample;  // index into SolidWalls' boundary particles
    Vec<D> g;              // m_b grad W between i and the sample
    Real share;            // W_ib / sum_f W_bf: kappa_i's share of the sample's kappa_b
  };
  std::vector<std::uint32_t> sampleBegin_;  // per particle, n + 1 offsets into samplePairs_
  std::vector<SamplePair> samplePairs_;
  Real sampleMass_ = 0;                    // m_b of a solid's boundary particle, kg (a lattice particle's)
  std::vector<Real> sampleShepard_;        // per solid boundary particle: 1 / sum_f W_bf (0 with no fluid near)
  std::vector<Real> sampleHydrostatic_;    // per solid boundary particle: the fixed part of kappa_b, m^2/s^2
  std::vector<Real> sampleKappa_;          // per solid boundary particle: the fluid's part of kappa_b (a pass's)
  std::vector<Vec<D>> solidViscousForce_;  // per solid boundary particle: the viscous reaction of the step, N
  std::vector<Real> kappaOverRho_;         // pressurePass's kappa_i / rho_i (not per-particle state)
  std::vector<Vec<D>> movedPosition_;      // movedCompression's x + dt v (not per-particle state)
  Real fullCount_ = 0;                     // 0.6 x the neighbours of a lattice site inside the fluid
  std::vector<Real>& invRho_;              // scratch: 1 / rho_i
  std::vector<Real>& rate_;                // scratch: D rho_i/Dt of the current velocities
  std::vector<Real>& step_;                // scratch: kappa of the current iteration
  std::vector<Real> selectBuffer_;         // the percentile's selection buffer (not per-particle data)
  bool initialized_ = false;
  /// rate_ holds the density rate of the velocities densityAndFactors saw (the divergence solve's
  /// first; cleared by the first solve after it)
  bool rateFresh_ = false;
  Real lastDt_ = 0;              // s, the previous nominal step (the divergence solve's dt)
  Real lastStepDt_ = 0;          // s, the previous step as taken (the warm start's scale)
  Real errorShare_ = 1;          // dt / nominal dt of this step (< 1 when the caller shortened it)
  IterationScale scale_;         // time_step "iterations"
  DensityError lastError_;       // of the density field at densityAndFactors
  Real lastPredictedError_ = 0;  // mean predicted compression at the end of the last density solve
  Real predictionGap_ = 0;       // this step's measured mean compression less the last prediction
  // counters over the run (checkpointed in saveState)
  std::uint64_t densityIterations_ = 0, divergenceIterations_ = 0, solves_ = 0;
  std::uint64_t unconvergedDensity_ = 0, unconvergedDivergence_ = 0, rejectedSteps_ = 0;
  // a step's velocities and warm start before its density solve (to take it again, shorter)
  std::vector<Vec<D>> savedVelocity_;
  std::vector<Real> savedKappa_;
  int lastDensityIterations_ = 0, lastDivergenceIterations_ = 0;
  std::size_t stageIds_[10] = {};
};

extern template class DfsphSolver<2>;
extern template class DfsphSolver<3>;

}  // namespace sph
