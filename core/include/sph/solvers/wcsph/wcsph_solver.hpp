#pragma once
// Weakly compressible SPH (Monaghan 1994, "Simulating free surface flows with SPH"; Becker &
// Teschner 2007, "Weakly compressible SPH for free surface flows"), in the seed's stage order:
//
//   resetAcceleration -> gridSearch -> densityAndPressure -> viscosityAcceleration
//   -> pressureAcceleration -> moveStep -> checkBoundary
//
// Every stage is one parallel loop that writes only particle i, so results are bitwise the
// same for any number of threads.
#include <string>
#include <vector>

#include "sph/boundary/box_boundary.hpp"
#include "sph/kernels/kernel.hpp"
#include "sph/neighbors/compact_neighbor_list.hpp"
#include "sph/neighbors/uniform_grid.hpp"
#include "sph/solvers/solver.hpp"

namespace sph {

enum class EquationOfState {
  Linear,  ///< P = k (rho - rho0)                      (seed eq. 4)
  Tait,    ///< P = B ((rho/rho0)^gamma - 1), B = rho0 k / gamma   (Monaghan 1994; Becker & Teschner 2007)
};

/// How particles get their density.
enum class DensityMethod {
  Summation,   ///< rho_i = sum_j m_j W_ij every step (seed eq. 3)
  Continuity,  ///< d rho_i/dt = sum_j m_j (v_i - v_j).grad W_ij, integrated (Monaghan 1992),
               ///< optionally with the delta-SPH diffusion term (densityDiffusion)
};

/// Parameters of the WCSPH solver. In both equations of state the stiffness k = c0^2 is the
/// slope dP/drho at rest density, so c0 = sqrt(k) is the numerical speed of sound.
template <int D>
struct WcsphParams {
  Real restDensity = 1000;     ///< rho0, kg/m^3
  Real supportRadius = 0;      ///< h, m: kernel support and grid cell size (usually 2 x spacing)
  KernelType kernel = KernelType::CubicSpline;
  DensityMethod density = DensityMethod::Summation;
  Real densityDiffusion = 0;   ///< delta of the delta-SPH term (0.1 is usual; continuity only)
  Real backgroundPressure = 0; ///< p_b, Pa, added to the equation of state (keeps P > 0 where
                               ///< the flow has suction: against the tensile instability)
  EquationOfState equationOfState = EquationOfState::Linear;
  Real stiffness = 0;          ///< k, m^2/s^2 (= c0^2). 0: chosen at initialize() so that
                               ///< c0 = 10 sqrt(2 |g| H), H the fluid's height (Mach ~0.1, ~1 % compression)
  Real taitExponent = 7;       ///< gamma, for the Tait equation
  bool clampNegativePressure = true;  ///< P = max(P, 0): no tension at free surfaces
  Real viscosity = 1e-6;       ///< nu, m^2/s, kinematic viscosity (water: 1e-6)
  Real alpha = 0.02;           ///< Monaghan artificial viscosity, linear coefficient (seed eq. 11)
  Real beta = 0;               ///< Monaghan artificial viscosity, quadratic coefficient
  Real epsilon = 0.01;         ///< eps in mu_ij's denominator |r|^2 + eps h^2
  Vec<D> gravity = defaultGravity();  ///< m/s^2
  Real cflFactor = 0.4;        ///< lambda in dt = lambda h / (c0 + max|v|)
  Real fixedTimeStep = 0;      ///< s; > 0 replaces the adaptive step
  Real maxTimeStep = 0.005;    ///< s; the adaptive step never exceeds it
  int gridSubdivision = 1;     ///< grid cells per h along an axis (1: the seed's cells of size h;
                               ///< 2: half as wide: half the candidates, but more rows per query)
  int reorderInterval = 1;     ///< steps between sorts of the particles by cell (0: never)
  bool checkFinite = true;     ///< blow-up guard: stop with DivergenceError on NaN/infinity
  bool fuseForceStages = true; ///< run viscosity and pressure in one neighbour pass (same result)

  static Vec<D> defaultGravity() {
    Vec<D> g(0);
    g[D - 1] = Real(-9.81);
    return g;
  }

  /// Every problem with these values, one line each, naming the field.
  std::vector<std::string> validate() const;
};

template <int D>
  requires SupportedDim<D>
class WcsphSolver final : public Solver<D> {
 public:
  using Params = WcsphParams<D>;

  WcsphSolver(const Params& params, const BoxBoundaryParams<D>& box);

  std::string_view name() const override { return "wcsph"; }
  void initialize() override;
  StepInfo step(Real dtCap = std::numeric_limits<Real>::infinity()) override;

  ParticleSet<D>& particles() override { return particles_; }
  const ParticleSet<D>& particles() const override { return particles_; }
  const BoxBoundary<D>& boundary() const override { return boundary_; }
  double time() const override { return time_; }
  std::uint64_t stepCount() const override { return steps_; }
  const StageTimer& timings() const override { return timer_; }
  Real restDensity() const override { return params_.restDensity; }

  const Params& params() const { return params_; }
  /// Changes parameters between steps (the viewer edits them live); re-validated on next step.
  void setParams(const Params& p);
  KernelType kernelType() const { return params_.kernel; }
  const UniformGrid<D>& grid() const { return grid_; }
  /// Neighbours of every particle, rebuilt by gridSearch().
  const CompactNeighborList<D>& neighbors() const { return neighbors_; }
  /// c0 = sqrt(k), m/s (valid after initialize()).
  Real soundSpeed() const { return soundSpeed_; }
  /// The stiffness in use (resolves the automatic choice; valid after initialize()).
  Real stiffness() const { return stiffness_; }
  /// Divides the mass of particles [first, size()) by latticeDensitySum(kernel, spacing), so that
  /// a particle inside a block made on a lattice of this spacing sums to exactly rho0 at the start.
  void normalizeLatticeMass(Real spacing, std::size_t first = 0);
  /// Density at which the equation of state gives (gauge) pressure p, without the background
  /// pressure: the inverse of the EOS, kg/m^3.
  Real densityForPressure(Real p) const;
  /// Starts the fluid at hydrostatic rest: scales each particle's mass by rho(P)/rho0 with
  /// P = rho0 |g| (surface - height), so density summation gives the compressed density the
  /// equation of state needs to hold the weight above, and the column does not ring with the
  /// acoustic wave a release from uniform density would start (with the continuity density the
  /// density itself is set to that value). `surface` is the free surface's
  /// height along -g (m). Calls initialize().
  void applyHydrostaticInitialState(Real surface);
  /// The adaptive time step the current state allows, s.
  Real stableTimeStep() const;
  /// For checkpoints: restores the clock.
  void setClock(double time, std::uint64_t steps) { time_ = time, steps_ = steps; }

  // The stages, in order. Public so tests and tools can run them one at a time.
  void resetAcceleration();
  void gridSearch();
  void densityAndPressure();
  void viscosityAcceleration();
  void pressureAcceleration();
  /// Both force stages in one pass over the neighbours, bitwise the same as running them one
  /// after the other (step() uses it when params().fuseForceStages).
  void viscosityAndPressureAcceleration();
  Real moveStep(Real dtCap);  ///< returns the dt taken
  void checkBoundary();

  Real lastMaxCompression() const { return lastMaxCompression_; }

 private:
  void checkFinite(std::size_t stage, const char* field, const std::vector<Real>* s,
                   const std::vector<Vec<D>>* v) const;
  Real pressureOf(Real rho) const;
  template <class K>
  void densityPass(const K& kernel);
  template <class K>
  void densityRatePass(const K& kernel);
  template <bool viscous, bool pressure, class K>
  void forcePass(const K& kernel);
  template <bool viscous, bool pressure>
  void forceStages();
  /// Calls f(kernel) with the kernel of params(): type and support radius.
  template <class F>
  void withSolverKernel(F&& f) const {
    withKernel<D>(params_.kernel, params_.supportRadius, f);
  }
  /// Stores P_i = EOS(rho), 1/rho_i and P_i/rho_i^2 for particle i of density rho.
  void setPressure(std::size_t i, Real rho) {
    particles_.pressure[i] = pressureOf(rho);
    invRho_[i] = Real(1) / rho;
    pOverRho2_[i] = particles_.pressure[i] * invRho_[i] * invRho_[i];
  }
  /// Calls f(image, j, nb) for every ghost within h of x: particle j seen across the boundary
  /// through `image`, nb the neighbour record of j from the query point image.image(x).
  template <class F>
  void forEachGhost(const Vec<D>& x, F&& f) const {
    const std::span<const Vec<D>> positions = particles_.position;
    boundary_.forEachImage(x, params_.supportRadius, [&](const BoundaryImage<D>& m) {
      grid_.forEachNeighbor(m.image(x), positions,
                            [&](const NeighborInfo<D>& nb) { f(m, static_cast<std::size_t>(nb.particleIndex), nb); });
    });
  }
  /// Density (and mass) ratio of the ghost R x_j to particle j, see box_boundary.hpp.
  Real ghostFactor(const BoundaryImage<D>& m, const Vec<D>& xj) const;

  Params params_;
  BoxBoundary<D> boundary_;
  ParticleSet<D> particles_;
  UniformGrid<D> grid_;
  CompactNeighborList<D> neighbors_;
  StageTimer timer_;
  std::vector<Real> pOverRho2_;  // P_i / rho_i^2, filled by densityAndPressure
  std::vector<Real> invRho_;     // 1 / rho_i, filled by densityAndPressure
  std::vector<Real> densityRate_;  // d rho_i/dt (continuity density), filled by moveStep
  bool initialized_ = false;
  Real stiffness_ = 0, soundSpeed_ = 0;
  Real lastMaxCompression_ = 0;
  double time_ = 0;
  std::uint64_t steps_ = 0;
};

extern template class WcsphSolver<2>;
extern template class WcsphSolver<3>;
extern template struct WcsphParams<2>;
extern template struct WcsphParams<3>;

}  // namespace sph
