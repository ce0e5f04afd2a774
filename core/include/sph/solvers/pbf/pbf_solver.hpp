#pragma once
// Position-based fluids (Macklin & Mueller 2013, "Position Based Fluids", ACM TOG 32(4), their
// algorithm 1): incompressibility as a density constraint per particle on the predicted
// positions, solved by a few Jacobi-style position corrections per step instead of a stiff
// equation of state, so the step is bounded by the particles' motion (CFL), not by a sound speed:
//
//   resetAcceleration -> predictPositions -> gridSearch -> (densityAndLambda -> positionCorrection)
//   x iterations -> densityAndLambda -> updateVelocity -> vorticityConfinement -> viscosity
//   -> checkBoundary
//
// With rho_i the SPH density of the predicted positions (the wall samples b included with their
// masses, Akinci et al. 2012) and C_i = max(rho_i / rho0 - 1, 0) (only compression is corrected,
// as is usual at a free surface):
//   lambda_i = -C_i / (sum_k |grad_k C_i|^2 + epsilon)                                   (eq. 11)
//   grad_i C_i = 1/rho0 (sum_j m_j grad W_ij + sum_b m_b grad W_ib),  grad_j C_i = -m_j grad W_ij / rho0
//   dx_i = 1/rho0 (sum_j (lambda_i + lambda_j + s_corr) m_j grad W_ij + lambda_i sum_b m_b grad W_ib)  (eq. 12, 14)
//   s_corr = -k (W(r) / W(delta_q h))^n                                                    (eq. 13)
// until the mean of C_i is below the tolerance (at least min_iterations, at most
// max_iterations corrections); then v_i = (x*_i - x_i) / dt, vorticity confinement
// (Fedkiw, Stam & Jensen 2001; eq. 15-16) and XSPH smoothing (Monaghan 1989; eq. 17). The
// masses m_j enter where Macklin & Mueller take unit masses. The pressure written to the frames is
// the one whose symmetric SPH gradient would make the same displacement within the step,
// p_i = -rho0 sum_iterations lambda_i / dt^2 (compare dx_i above with -dt^2 grad p_i / rho0).
// Solids (issue 12): their boundary particles (SolidWalls' shell) are samples b like the box's,
// of a lattice particle's mass (0 beyond a walled face of the domain, where the box's samples
// are the wall), moved to the pose of the step's end before the prediction when the solid
// moves; collide() keeps the predicted and corrected positions out of the solids' material, and
// the load on a solid is the reaction to its samples' share of the corrections, m_i dx_i / dt^2
// (summed over the iterations), plus the no-slip viscous terms' reaction.
// Every pass writes only particle i (or boundary particle w), so results are bitwise the same for
// any thread count.
#include <string>
#include <vector>

#include "sph/boundary/boundary_particles.hpp"
#include "sph/solvers/density_error.hpp"
#include "sph/solvers/pbf/pbf_params.hpp"
#include "sph/solvers/solver_base.hpp"

namespace sph {

template <int D>
requires SupportedDim<D>
class PbfSolver final : public SolverBase<D> {
 public:
  using Params = PbfParams;

  PbfSolver(const SolverSetup<D>& setup, const PbfParams& params = {});

  std::string_view name() const override { return "pbf"; }
  void initialize() override;
  StepInfo step(Real dtCap = std::numeric_limits<Real>::infinity()) override;
  Real speedLimit() const override;
  /// Runs decomposed with every boundary (box walls, periodic axes, solids: docs/mpi.md).
  std::string decompositionProblem() const override { return ""; }
  /// With solids 2.5 support radii: a sample's load gathers the fluid around it at the positions
  /// each constraint iteration corrected, which have moved from the predicted ones the halo was
  /// chosen for (at most 0.25 h measured; docs/mpi.md, "Solids").
  double solidHaloDepth() const override { return 2.5; }
  Real nextTimeStep() const override { return timeStep(std::numeric_limits<Real>::infinity()); }
  /// Nothing to do: the constraint holds the fluid at rest density (calls initialize()).
  void applyHydrostaticInitialState(Real surface) override;
  Real densityForPressure(Real) const override { return this->common_.restDensity; }
  std::string saveState() const override;
  void restoreState(std::string_view data) override;
  std::vector<Diagnostic> diagnostics() const override;
  void describeParams(ParamVisitor& v) override;
  std::vector<std::string> paramsChanged() override;

  const Params& params() const { return params_; }
  /// Constraint iterations of the last step, and over the run.
  int lastIterations() const { return lastIterations_; }
  std::uint64_t unconvergedSteps() const { return unconverged_; }
  double meanIterations() const {
    return solves_ ? static_cast<double>(iterations_) / static_cast<double>(solves_) : 0.0;
  }

  // The stages (with resetAcceleration, gridSearch and checkBoundary of SolverBase).
  /// The CFL step of the current velocities, s.
  Real timeStep(Real dtCap) const;
  /// v*_i = v_i + dt a_i, x*_i = x_i + dt v*_i (kept inside the walls).
  void predictPositions(Real dt);
  /// rho_i, C_i and lambda_i of the current (predicted) positions; returns the mean of the
  /// corrected compression, the convergence measure.
  Real densityAndLambda();
  /// x*_i += dx_i.
  void positionCorrection();
  /// v_i = v*_i + (x*_i - x*_i(predicted)) / dt, the pressure of the step.
  void updateVelocity(Real dt);
  /// v_i += dt epsilon (N x omega_i) (when vorticity > 0).
  void vorticityConfinement(Real dt);
  /// XSPH smoothing and the Morris viscosity, v_i += c sum ... + dt nu lap(v)_i.
  void viscosity(Real dt);

 private:
  template <class F>
  void withKernelAndWalls(F&& f) const {
    this->withSolverKernel([&](const auto& k) { withWalls<D>(this->walls_, [&](const auto& w) { f(k, w); }); });
  }
  /// Calls f(j, r, d) for every fluid neighbour of particle i, the periodic images across the
  /// seams included (r = x_i - x_j, d = |r|).
  template <class W, class F>
  void forEachFluidNeighbor(const W& walls, std::size_t i, F&& f) const;
  template <class K, class W>
  void densityPass(const K& kernel, const W& walls);
  template <class K, class W>
  void correctionPass(const K& kernel, const W& walls);
  template <class K, class W>
  void vorticityPass(const K& kernel, const W& walls, Real dt);
  template <class K, class W>
  void viscosityPass(const K& kernel, const W& walls, Real dt);
  /// The masses of the solids' boundary particles where they are now, into solidMass_.
  void solidMasses();
  /// Keeps x inside the walled axes of the domain (the periodic axes wrap at checkBoundary) and
  /// out of the solids (moved to the surface of one it is inside).
  void collide(Vec<D>& x) const;

  Params params_;
  // per-particle arrays registered in the particle set (scratch: recomputed every step, after
  // the grid search's reordering)
  std::vector<Real>& lambda_;              // lambda_i of the current iteration, m^2
  std::vector<Real>& lambdaSum_;           // sum of lambda_i over the step's iterations, m^2
  std::vector<Real>& residual_;            // max(rho/rho0 - 1, 0) at the start of the step (see step())
  std::vector<Vec<D>>& predicted_;         // x*_i as predicted, before the corrections, m
  std::vector<Vec<D>>& correction_;        // dx_i of the current iteration, m
  std::vector<Vec<D>>& vorticity_;         // omega_i (2D: its z component in [0]), 1/s
  std::vector<Vec<D>>& velocityBuffer_;    // the smoothed velocities before they replace v, m/s
  std::vector<Real> selectBuffer_;         // the percentile's selection buffer (not per-particle data)
  BoundaryParticles<D> boundary_;          // the walls, sampled at initialize()
  Real latticeMass_ = 0;                   // mass of a lattice fluid particle, kg
  std::vector<Real> solidMass_;            // per solid boundary particle, kg (solidMasses())
  std::vector<Vec<D>> solidViscousForce_;  // per solid boundary particle: the viscous reaction of the step, N
  bool initialized_ = false;
  bool periodic_ = false;
  Real latticeDenominator_ = 0;  // sum_k |grad_k C_i|^2 inside a full lattice, 1/m^2
  Real errorShare_ = 1;          // dt / nominal dt of this step (< 1 when the caller shortened it)
  IterationScale scale_;         // time_step "iterations"
  DensityError lastError_;       // of the density at the end of the last step's iterations
  Real lastDt_ = 0;              // s, the last step taken
  Real lastSolveError_ = 0;      // the convergence measure at the end of the last step
  // counters over the run (checkpointed in saveState)
  std::uint64_t iterations_ = 0, solves_ = 0, unconverged_ = 0;
  int lastIterations_ = 0;
  std::size_t stageIds_[10] = {};
};

extern template class PbfSolver<2>;
extern template class PbfSolver<3>;

}  // namespace sph
