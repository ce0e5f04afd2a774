#pragma once
// Weakly compressible SPH (Monaghan 1994, "Simulating free surface flows with SPH"; Becker &
// Teschner 2007, "Weakly compressible SPH for free surface flows"), in the seed's stage order:
//
//   resetAcceleration -> gridSearch -> densityAndPressure -> viscosityAcceleration
//   -> pressureAcceleration -> moveStep -> particleShifting -> checkBoundary
//
// Every stage is one parallel loop that writes only particle i, so results are bitwise the
// same for any number of threads.
#include <string>
#include <vector>

#include "sph/forces/pair_forces.hpp"
#include "sph/solvers/density_error.hpp"
#include "sph/solvers/solver_base.hpp"
#include "sph/solvers/wcsph/wcsph_params.hpp"

namespace sph {

template <int D>
requires SupportedDim<D>
class WcsphSolver final : public SolverBase<D> {
 public:
  using Params = WcsphParams;

  WcsphSolver(const SolverSetup<D>& setup, const WcsphParams& params = {});

  std::string_view name() const override { return "wcsph"; }
  void initialize() override;
  StepInfo step(Real dtCap = std::numeric_limits<Real>::infinity()) override;
  Real speedLimit() const override { return 20 * soundSpeed_; }
  Real nextTimeStep() const override {
    return this->common_.fixedTimeStep > 0 ? this->common_.fixedTimeStep : stableTimeStep();
  }
  void applyHydrostaticInitialState(Real surface) override;
  Real densityForPressure(Real p) const override;
  std::string saveState() const override;
  void restoreState(std::string_view data) override;
  std::vector<Diagnostic> diagnostics() const override;
  void describeParams(ParamVisitor& v) override;
  std::vector<std::string> paramsChanged() override;

  const Params& params() const { return params_; }
  /// Changes the own parameters between steps; re-validated on the next step.
  void setParams(const Params& p);
  /// c0 = sqrt(k), m/s (valid after initialize()).
  Real soundSpeed() const { return soundSpeed_; }
  /// The stiffness in use (resolves the automatic choice; valid after initialize()).
  Real stiffness() const { return stiffness_; }
  /// The adaptive time step the current state allows, s.
  Real stableTimeStep() const;

  // The stages, in order. Public so tests and tools can run them one at a time (with
  // resetAcceleration, gridSearch and checkBoundary of SolverBase).
  void densityAndPressure();
  void viscosityAcceleration();
  void pressureAcceleration();
  /// Both force stages in one pass over the neighbours, bitwise the same as running them one
  /// after the other (step() uses it when params().fuseForceStages).
  void viscosityAndPressureAcceleration();
  Real moveStep(Real dtCap);  ///< returns the dt taken
  /// Moves every particle by its shift (params().shifting; nothing for "none"), evaluated at the
  /// positions after moveStep with this step's neighbour lists; dt the step moveStep took.
  void particleShifting(Real dt);

  Real lastMaxCompression() const { return lastError_.max; }
  /// Runs decomposed with every boundary (box walls, periodic axes, solids: docs/mpi.md).
  std::string decompositionProblem() const override { return ""; }

 private:
  Real pressureOf(Real rho) const;
  template <class K, class W>
  void densityPass(const K& kernel, const W& walls);
  template <class K, class W>
  void densityRatePass(const K& kernel, const W& walls);
  /// The boundary particles' pressure, density and velocity from the fluid around them
  /// (Adami, Hu & Adams 2012), after the fluid's pressure is known.
  template <class K>
  void solidWallPass(const K& kernel);
  template <bool viscous, bool pressure, class K, class W>
  void forcePass(const K& kernel, const W& walls);
  /// Adds the viscous and pressure accelerations boundary particle nb.particleIndex gives fluid
  /// particle i to accV and accP (nb from i: radiusVector = x_i - x_w).
  template <bool viscous, bool pressure, class K>
  void solidPair(const K& kernel, const PairForces<D>& terms, std::size_t i, const NeighborInfo<D>& nb, Vec<D>& accV,
                 Vec<D>& accP) const;
  /// The force of the fluid on every boundary particle and the loads per solid (solidLoads()),
  /// after the force stages, from the same pair terms.
  template <class K>
  void solidLoadPass(const K& kernel);
  template <bool viscous, bool pressure>
  void forceStages();
  template <class K, class W>
  void concentrationGradientPass(const K& kernel, const W& walls);
  template <class K, class W>
  void shiftPass(const K& kernel, const W& walls, Real dt);
  /// Calls f(kernel, walls) with the concrete kernel and wall model, chosen once per stage.
  template <class F>
  void withKernelAndWalls(F&& f) const {
    this->withSolverKernel([&](const auto& k) { withWalls<D>(this->walls_, [&](const auto& w) { f(k, w); }); });
  }
  /// Stores P_i = EOS(rho), 1/rho_i and P_i/rho_i^2 for particle i of density rho.
  void setPressure(std::size_t i, Real rho) {
    this->particles_.pressure[i] = pressureOf(rho);
    invRho_[i] = Real(1) / rho;
    pOverRho2_[i] = this->particles_.pressure[i] * invRho_[i] * invRho_[i];
  }
  /// Density (and mass) ratio of the ghost R x_j to particle j, see mirror_walls.hpp.
  Real ghostFactor(const BoundaryImage<D>& m, const Vec<D>& xj) const;

  Params params_;
  // per-particle arrays registered in the particle set (scratch: recomputed every step)
  std::vector<Real>& pOverRho2_;    // P_i / rho_i^2, filled by densityAndPressure
  std::vector<Real>& invRho_;       // 1 / rho_i, filled by densityAndPressure
  std::vector<Real>& densityRate_;  // d rho_i/dt (continuity density), filled by moveStep
  // filled by particleShifting (when on)
  std::vector<Vec<D>>& gradC_;  // grad C_i, the gradient of the particle concentration
  std::vector<Real>& divR_;     // div r_i, the divergence of position (D inside the fluid)
  std::vector<Vec<D>>& shift_;  // dr_i, the position correction
  bool initialized_ = false;
  Real stiffness_ = 0, soundSpeed_ = 0;
  Real stiffnessParam_ = 0;         // params_.stiffness when stiffness_ was resolved
  DensityError lastError_;          // of the last densityAndPressure
  Real wallVolume_ = 0;             // V_w of a boundary particle, m^D (solidWallPass)
  Real repulsionR0Sq_ = 0;          // r0^2 of the solids' repulsion, m^2 (boundary.solid_repulsion; 0: off)
  Real repulsionD_ = 0;             // its D = 0.01 c0^2, m^2/s^2
  std::vector<Real> selectBuffer_;  // the percentile's selection buffer (not per-particle data)
};

extern template class WcsphSolver<2>;
extern template class WcsphSolver<3>;

}  // namespace sph
