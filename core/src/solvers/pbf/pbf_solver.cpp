#include "sph/solvers/pbf/pbf_solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "sph/forces/pair_forces.hpp"
#include "sph/parallel/parallel_for.hpp"

namespace sph {

namespace {

enum Stage : std::size_t {
  kReset,
  kPredict,
  kGrid,
  kLambda,
  kCorrection,
  kVelocity,
  kVorticity,
  kViscosity,
  kBoundary,
};
const char* const kStageNames[] = {"resetAcceleration",    "predictPositions",   "gridSearch",
                                   "densityAndLambda",     "positionCorrection", "updateVelocity",
                                   "vorticityConfinement", "viscosity",          "checkBoundary"};

/// What saveState() writes: the solver's state that is not a particle field.
struct SavedState {
  Real scale, lastDt;
  std::uint64_t iterations, solves, unconverged;
};

/// The z component of a x b in 2D, the cross product in 3D (stored in a Vec<D>: in 2D in [0]).
template <int D>
Vec<D> curl(const Vec<D>& a, const Vec<D>& b) {
  if constexpr (D == 2) {
    return Vec<D>(a[0] * b[1] - a[1] * b[0], 0);
  } else {
    return glm::cross(a, b);
  }
}

}  // namespace

template <int D>
requires SupportedDim<D> PbfSolver<D>::PbfSolver(const SolverSetup<D>& setup, const PbfParams& params)
    : SolverBase<D>(setup),
      params_(params),
      lambda_(this->particles_.addScalarField("pbf_lambda", FieldRole::Scratch)),
      lambdaSum_(this->particles_.addScalarField("pbf_lambda_sum", FieldRole::Scratch)),
      residual_(this->particles_.addScalarField("pbf_start_compression", FieldRole::Scratch)),
      predicted_(this->particles_.addVectorField("pbf_predicted_position", FieldRole::Scratch)),
      correction_(this->particles_.addVectorField("pbf_correction", FieldRole::Scratch)),
      vorticity_(this->particles_.addVectorField("pbf_vorticity", FieldRole::Scratch)),
      velocityBuffer_(this->particles_.addVectorField("pbf_smoothed_velocity", FieldRole::Scratch)) {
  for (std::size_t k = 0; k < std::size(kStageNames); ++k) stageIds_[k] = this->timer_.add(kStageNames[k]);
}

template <int D>
requires SupportedDim<D>
void PbfSolver<D>::describeParams(ParamVisitor& v) {
  v.setDimension(D);
  this->describeCommon(v);
  params_.describe(v);
}

template <int D>
requires SupportedDim<D> std::vector<std::string> PbfSolver<D>::paramsChanged() {
  std::vector<std::string> problems = this->paramProblems(params_);
  if (!problems.empty()) return problems;
  this->commonChanged();
  initialized_ = false;
  return {};
}

template <int D>
requires SupportedDim<D>
void PbfSolver<D>::initialize() {
  this->throwIfSetupProblems(params_);
  const Real dx = this->spacing_, h = this->common_.supportRadius, rho0 = this->common_.restDensity;
  const Real latticeMass = this->latticeParticleMass();
  // the walls as static boundary particles of the fluid's lattice (with mirror walls; reflecting
  // walls have none and only the clamp to the domain holds the fluid)
  if (std::holds_alternative<MirrorWalls<D>>(this->walls_))
    boundary_.sampleBox(this->domain(), dx, h, latticeMass);
  else
    boundary_ = BoundaryParticles<D>();
  latticeMass_ = latticeMass;
  solidMasses();
  periodic_ = this->domain().anyPeriodic();
  // sum_k |grad_k C_i|^2 at a site of a full lattice: the scale of epsilon and s_corr (the sum of
  // the gradients vanishes there by symmetry, only the neighbours' squares remain)
  const int reach = static_cast<int>(std::ceil(h / dx));
  double sumSq = 0;
  this->withSolverKernel([&](const auto& Wk) {
    IVec<D> c(-reach);
    while (true) {
      Vec<D> r;
      for (int k = 0; k < D; ++k) r[k] = static_cast<Real>(c[k]) * dx;
      const Real d = glm::length(r);
      if (d > 0 && d < h) {
        const Real g = latticeMass * Wk.derivative(d) / rho0;
        sumSq += static_cast<double>(g) * g;
      }
      int k = 0;
      while (k < D && ++c[k] > reach) c[k] = -reach, ++k;
      if (k == D) break;
    }
  });
  latticeDenominator_ = static_cast<Real>(sumSq);
  if (!(latticeDenominator_ > 0))
    throw SetupError("", "invalid pbf setup:\n  kernel.support_radius: must exceed /particle_spacing, got " +
                             formatNumber(h) + " <= " + formatNumber(dx));
  initialized_ = true;
}

template <int D>
requires SupportedDim<D>
void PbfSolver<D>::solidMasses() {
  // The solids' boundary particles (SolidWalls: the shell one support radius thick, on the
  // fluid's lattice) are static samples of a lattice fluid particle's mass: a particle next to a
  // solid's wall sums to rest density with its fluid neighbours, as next to the box's samples.
  // (Akinci's Psi_b = rho0 / sum_b' W_bb' is for a single layer of samples; in a full shell it
  // would make the inner layer's samples heavier than fluid.) Beyond a walled face of the domain
  // the box's own samples are the wall: a solid's samples there (its shell reaches h beyond the
  // domain, for the WCSPH solver's mirror walls) would count the wall twice, and get mass 0. (With
  // them, a paddle standing on the floor doubled the floor's density under its foot and flung
  // the water next to it up to the domain's top within 0.1 s.)
  const auto& Wl = this->solidWalls_;
  const Domain<D>& dom = this->domain();
  const bool boxSamples = boundary_.size() > 0;
  solidMass_.resize(Wl.size());
  for (std::size_t w = 0; w < Wl.size(); ++w)
    solidMass_[w] = boxSamples && !dom.withinWalls(Wl.position[w]) ? Real(0) : latticeMass_;
}

template <int D>
requires SupportedDim<D> Real PbfSolver<D>::speedLimit()
const {
  // a particle this fast would need a step below min_dt: flung out by a blow-up
  return this->common_.cflFactor * this->spacing_ / params_.step.minTimeStep;
}

template <int D>
requires SupportedDim<D>
void PbfSolver<D>::applyHydrostaticInitialState(Real) {
  initialize();
}

template <int D>
requires SupportedDim<D> std::string PbfSolver<D>::saveState()
const {
  const SavedState s{scale_.scale, lastDt_, iterations_, solves_, unconverged_};
  std::string out(sizeof s, '\0');
  std::memcpy(out.data(), &s, sizeof s);
  return out + this->saveSolidState();
}

template <int D>
requires SupportedDim<D>
void PbfSolver<D>::restoreState(std::string_view data) {
  SavedState s;
  if (data.size() != sizeof s + this->solidStateSize())
    throw std::invalid_argument("pbf state: expected " + std::to_string(sizeof s + this->solidStateSize()) + " bytes");
  std::memcpy(&s, data.data(), sizeof s);
  this->restoreSolidState(data.substr(sizeof s));
  if (!(std::isfinite(s.scale) && s.scale > 0 && std::isfinite(s.lastDt) && s.lastDt >= 0))
    throw std::invalid_argument("pbf state: not finite");
  scale_.scale = s.scale;
  lastDt_ = s.lastDt;
  iterations_ = s.iterations, solves_ = s.solves, unconverged_ = s.unconverged;
  initialized_ = false;
}

template <int D>
requires SupportedDim<D> std::vector<Diagnostic> PbfSolver<D>::diagnostics()
const {
  std::vector<Diagnostic> d = {
      {"mean_iterations", meanIterations(), "", "constraint iterations per step, mean over the run", true},
      {"last_iterations", static_cast<double>(lastIterations_), "", "constraint iterations of the last step", true},
      {"unconverged_steps", static_cast<double>(unconverged_), "",
       "steps whose iterations stopped at max_iterations above max_density_error", true},
      {"solve_density_error_pct", 100.0 * lastSolveError_, "%",
       "mean corrected compression at the end of the last step's iterations", true},
      {"time_step", lastDt_, "s", "the last step", true}};
  this->appendSolidDiagnostics(d);
  return d;
}

// --- the passes ------------------------------------------------------------------------------

template <int D>
requires SupportedDim<D>
template <class W, class F>
void PbfSolver<D>::forEachFluidNeighbor(const W& walls, std::size_t i, F&& f) const {
  const auto& x = this->particles_.position;
  const Vec<D> xi = x[i];
  for (const std::uint32_t j : this->neighbors_.of(i)) {
    const Vec<D> r = xi - x[j];
    f(static_cast<std::size_t>(j), r, glm::length(r));
  }
  if (periodic_)
    this->forEachGhost(walls, xi, [&](const BoundaryImage<D>& m, std::size_t j, const NeighborInfo<D>& nb) {
      if (!m.reflects) f(j, m.linear(nb.radiusVector), nb.distance);  // the walls are boundary samples
    });
}

template <int D>
requires SupportedDim<D>
void PbfSolver<D>::collide(Vec<D>& x) const {
  const Domain<D>& dom = this->domain();
  dom.clampToWalls(x);
  // the solids as collision constraints (Macklin & Mueller 2013, algorithm 1, line 10): a
  // position inside a solid's material goes to its surface. The samples hold the fluid off the
  // walls only where it is compressed; at the free surface a particle on a sloping wall has less
  // than rest density and gravity alone would carry it into the wall (117 safety-net pushbacks in
  // 1 s of the diamond container's column without this, 0 with it: pbf_test.cpp).
  if (this->solidWalls_.empty()) return;
  // (a thousandth of the spacing outside, so that rounding does not leave it inside; twice, for
  // a point pushed out of one solid into another or by the box back into the first)
  Vec<D> v(0);
  const Real margin = Real(1e-3) * this->spacing_;
  for (int pass = 0; pass < 2 && this->solidWalls_.enforce(x, v, 0, margin); ++pass) dom.clampToWalls(x);
}

template <int D>
requires SupportedDim<D> Real PbfSolver<D>::densityAndLambda() {
  withKernelAndWalls([&](const auto& k, const auto& w) { densityPass(k, w); });
  auto& P = this->particles_;
  this->checkFinite(kStageNames[kLambda], "density", &P.density, nullptr);
  if (auto* d = this->decomposition_) d->refresh(lambda_);  // the correction reads the neighbours'
  const std::size_t n = this->ownedCount(), everyone = this->globalParticleCount();
  if (everyone == 0) return 0;
  // lambda_i = -C_i / denominator: the corrected compression is C_i = -lambda_i x denominator;
  // summed again from the density to stay independent of the denominator's rounding, exactly
  // (exact_sum.hpp: every rank, and the serial build, end the solve after the same iteration)
  const Real rho0 = this->common_.restDensity, keep = Real(1) - errorShare_;
  const ExactSum local = parallelSum<ExactSum>(n, [&](std::size_t i) {
    return ExactSum::of(static_cast<double>(std::max(P.density[i] / rho0 - Real(1) - keep * residual_[i], Real(0))));
  });
  const auto* d = this->decomposition_;
  return static_cast<Real>((d ? d->sumAll(local) : local).value() / static_cast<double>(everyone));
}

template <int D>
requires SupportedDim<D>
template <class K, class W>
void PbfSolver<D>::densityPass(const K& Wk, const W& walls) {
  auto& P = this->particles_;
  const Real h = this->common_.supportRadius, rho0 = this->common_.restDensity, invRho0 = Real(1) / rho0;
  const Real mb = boundary_.mass(), eps = params_.relaxation * latticeDenominator_;
  const Real keep = Real(1) - errorShare_;
  parallelFor(this->ownedCount(), [&](std::size_t i) {
    Real rho = P.mass[i] * Wk.selfValue();
    Vec<D> gradI(0);  // rho0 grad_i C_i
    Real sumSq = 0;   // rho0^2 sum_j |grad_j C_i|^2
    forEachFluidNeighbor(walls, i, [&](std::size_t j, const Vec<D>& r, Real d) {
      rho += P.mass[j] * Wk.value(d);
      if (!(d > 0)) return;
      const Vec<D> g = (P.mass[j] * Wk.derivative(d) / d) * r;
      gradI += g;
      sumSq += dot<D>(g, g);
    });
    // the walls: static samples of mass m_b (Akinci et al. 2012, their Psi_b = rho0 V_b)
    boundary_.forEachNeighbor(walls, P.position[i], h, [&](const Vec<D>& r, Real d) {
      rho += mb * Wk.value(d);
      if (d > 0) gradI += (mb * Wk.derivative(d) / d) * r;
    });
    // the solids' samples, the same way (empty without solids)
    this->solidWalls_.forEachNeighbor(P.position[i], [&](const NeighborInfo<D>& nb) {
      const Real ms = solidMass_[static_cast<std::size_t>(nb.particleIndex)];
      rho += ms * Wk.value(nb.distance);
      if (nb.distance > 0) gradI += (ms * Wk.derivative(nb.distance) / nb.distance) * nb.radiusVector;
    });
    P.density[i] = rho;
    // eq. 1 and 11 of Macklin & Mueller (2013), only compression corrected; a step shortened by
    // the caller corrects only its share of the compression it started with (see step())
    const Real C = std::max(rho * invRho0 - Real(1) - keep * residual_[i], Real(0));
    const Real denom = (dot<D>(gradI, gradI) + sumSq) * invRho0 * invRho0;
    lambda_[i] = -C / (denom + eps);
  });
}

template <int D>
requires SupportedDim<D>
void PbfSolver<D>::positionCorrection() {
  withKernelAndWalls([&](const auto& k, const auto& w) { correctionPass(k, w); });
  auto& P = this->particles_;
  parallelFor(this->ownedCount(), [&](std::size_t i) {
    P.position[i] += correction_[i];
    collide(P.position[i]);
    lambdaSum_[i] += lambda_[i];
  });
  this->checkFinite(kStageNames[kCorrection], "position", nullptr, &P.position);
  if (auto* d = this->decomposition_) d->refresh(P.position);  // the next iteration's neighbours
}

template <int D>
requires SupportedDim<D>
template <class K, class W>
void PbfSolver<D>::correctionPass(const K& Wk, const W& walls) {
  auto& P = this->particles_;
  const Real h = this->common_.supportRadius, invRho0 = Real(1) / this->common_.restDensity;
  const Real mb = boundary_.mass();
  // s_corr = -k (W(r) / W(delta_q h))^n, k in units of lambda of a compression k (eq. 13)
  const Real k = params_.artificialPressure / latticeDenominator_;
  const Real wq = Wk.value(params_.artificialPressureDistance * h);
  const int nExp = params_.artificialPressureExponent;
  const bool sCorr = k > 0 && wq > 0;
  parallelFor(this->ownedCount(), [&](std::size_t i) {
    const Real li = lambda_[i];
    Vec<D> dx(0);
    forEachFluidNeighbor(walls, i, [&](std::size_t j, const Vec<D>& r, Real d) {
      if (!(d > 0)) return;  // coincident particles: grad W(0) = 0
      Real s = li + lambda_[j];
      if (sCorr) {
        Real ratio = Wk.value(d) / wq, pw = 1;
        for (int e = 0; e < nExp; ++e) pw *= ratio;
        s -= k * pw;
      }
      dx += (s * P.mass[j] * Wk.derivative(d) / d) * r;
    });
    // the walls do not move: only particle i's own lambda pushes it off them (eq. 12 with the
    // samples' share of grad_i C_i)
    boundary_.forEachNeighbor(walls, P.position[i], h, [&](const Vec<D>& r, Real d) {
      if (d > 0) dx += (li * mb * Wk.derivative(d) / d) * r;
    });
    this->solidWalls_.forEachNeighbor(P.position[i], [&](const NeighborInfo<D>& nb) {
      const Real ms = solidMass_[static_cast<std::size_t>(nb.particleIndex)];
      if (nb.distance > 0) dx += (li * ms * Wk.derivative(nb.distance) / nb.distance) * nb.radiusVector;
    });
    correction_[i] = dx * invRho0;
  });
  if (this->solidWalls_.empty()) return;
  // What the fluid exerts on each solid's sample w: the reaction to the displacements w gives the
  // fluid particles f within h of it in this iteration, m_f dx_{f <- w} / dt^2, a gather over the
  // fluid around w at the positions the pass above saw; summed over the iterations here and
  // divided by dt^2 in step() (the neighbour grid is the predicted positions': a particle that
  // crosses into a cell beyond the sample's stencil within the iterations is missed, as pairs
  // that meet within them are missed by the fluid's neighbour list)
  auto& Wl = this->solidWalls_;
  parallelFor(Wl.size(), [&](std::size_t w) {
    Vec<D> F(0);
    const Real ms = solidMass_[w];
    this->forEachFluidAround(Wl.position[w], [&](std::size_t f, const NeighborInfo<D>& nb) {
      // nb.radiusVector = x_w - x_f; the displacement of f is along x_f - x_w
      F += (P.mass[f] * lambda_[f] * ms * invRho0 * Wk.derivative(nb.distance) / nb.distance) * nb.radiusVector;
    });
    Wl.force[w] += F;
  });
}

template <int D>
requires SupportedDim<D>
void PbfSolver<D>::vorticityConfinement(Real dt) {
  if (!(params_.vorticity > 0)) return;
  withKernelAndWalls([&](const auto& k, const auto& w) { vorticityPass(k, w, dt); });
  this->checkFinite(kStageNames[kVorticity], "velocity", nullptr, &this->particles_.velocity);
}

template <int D>
requires SupportedDim<D>
template <class K, class W>
void PbfSolver<D>::vorticityPass(const K& Wk, const W& walls, Real dt) {
  auto& P = this->particles_;
  // omega_i = sum_j V_j (v_i - v_j) x grad_i W_ij, the SPH curl (Macklin & Mueller 2013, eq. 15)
  parallelFor(this->ownedCount(), [&](std::size_t i) {
    const Vec<D> vi = P.velocity[i];
    Vec<D> w(0);
    forEachFluidNeighbor(walls, i, [&](std::size_t j, const Vec<D>& r, Real d) {
      if (!(d > 0)) return;
      const Real Vj = P.mass[j] / P.density[j];
      w += curl<D>(vi - P.velocity[j], (Vj * Wk.derivative(d) / d) * r);
    });
    vorticity_[i] = w;
  });
  if (auto* d = this->decomposition_) d->refresh(vorticity_);
  // eta_i = grad |omega|_i = sum_j V_j (|omega_j| - |omega_i|) grad_i W_ij, N = eta / |eta|,
  // a_i = epsilon (N x omega_i) (Fedkiw et al. 2001, eq. 9-11; Macklin & Mueller 2013, eq. 16)
  const Real eps = params_.vorticity;
  parallelFor(this->ownedCount(), [&](std::size_t i) {
    const Vec<D> wi = vorticity_[i];
    const Real wiAbs = glm::length(wi);
    Vec<D> eta(0);
    forEachFluidNeighbor(walls, i, [&](std::size_t j, const Vec<D>& r, Real d) {
      if (!(d > 0)) return;
      const Real Vj = P.mass[j] / P.density[j];
      eta += (Vj * (glm::length(vorticity_[j]) - wiAbs) * Wk.derivative(d) / d) * r;
    });
    const Real len = glm::length(eta);
    Vec<D> a(0);
    if (len > 0) {
      const Vec<D> N = eta / len;
      if constexpr (D == 2)
        a = Vec<D>(N[1] * wi[0], -N[0] * wi[0]);  // N x (omega e_z)
      else
        a = glm::cross(N, wi);
    }
    velocityBuffer_[i] = P.velocity[i] + (dt * eps) * a;
  });
  std::copy_n(velocityBuffer_.begin(), this->ownedCount(), P.velocity.begin());
  if (auto* d = this->decomposition_) d->refresh(P.velocity);
}

template <int D>
requires SupportedDim<D>
void PbfSolver<D>::viscosity(Real dt) {
  if (!(params_.xsph > 0) && !(params_.viscosity > 0)) return;
  withKernelAndWalls([&](const auto& k, const auto& w) { viscosityPass(k, w, dt); });
  this->checkFinite(kStageNames[kViscosity], "velocity", nullptr, &this->particles_.velocity);
}

template <int D>
requires SupportedDim<D>
template <class K, class W>
void PbfSolver<D>::viscosityPass(const K& Wk, const W& walls, Real dt) {
  auto& P = this->particles_;
  const Real h = this->common_.supportRadius, c = params_.xsph;
  // the WCSPH solver's Morris viscosity, without artificial viscosity (alpha = 0)
  const auto terms = PairForces<D>::make(h, params_.viscosity, 0, 0, Real(0.01), 0);
  const bool viscous = params_.viscosity > 0;
  const bool noSlip = this->wallParams_.slip == WallSlip::NoSlip;
  const Real mb = boundary_.mass();
  const auto& Wl = this->solidWalls_;
  const auto sampleMass = [&](std::size_t w) { return solidMass_[w]; };
  parallelFor(this->ownedCount(), [&](std::size_t i) {
    const Vec<D> vi = P.velocity[i];
    const Real rhoi = P.density[i], invRhoi = Real(1) / rhoi;
    Vec<D> smooth(0), acc(0);
    forEachFluidNeighbor(walls, i, [&](std::size_t j, const Vec<D>& r, Real d) {
      const Vec<D> vj = P.velocity[j];
      const Real rhoj = P.density[j];
      // XSPH (Monaghan 1989; Macklin & Mueller 2013, eq. 17): v_i += c sum_j m_j / rho_ij (v_j - v_i) W_ij,
      // rho_ij the mean density of the pair
      smooth += (Real(2) * P.mass[j] / (rhoi + rhoj) * Wk.value(d)) * (vj - vi);
      if (viscous && d > 0) {
        const Real dW = Wk.derivative(d);
        acc += terms.viscosity(vi, rhoi, invRhoi, P.mass[j], rhoj, Real(1) / rhoj, r, d * d, vj, r * (dW / d), dW * d);
      }
    });
    // the walls (at rest) take part only when they are no-slip
    if (viscous && noSlip)
      boundary_.forEachNeighbor(walls, P.position[i], h, [&](const Vec<D>& r, Real d) {
        if (!(d > 0)) return;
        const Real dW = Wk.derivative(d);
        acc += terms.viscosity(vi, rhoi, invRhoi, mb, rhoi, invRhoi, r, d * d, Vec<D>(0), r * (dW / d), dW * d);
      });
    // the solids' samples likewise, moving with their material (0 for static solids)
    if (viscous && noSlip) this->addSolidViscosity(Wk, terms, P.position[i], vi, rhoi, invRhoi, sampleMass, acc);
    velocityBuffer_[i] = vi + c * smooth + dt * acc;
  });
  if (viscous && noSlip && !Wl.empty()) this->solidViscousReaction(Wk, terms, sampleMass, solidViscousForce_);
  std::copy_n(velocityBuffer_.begin(), this->ownedCount(), P.velocity.begin());
}

// --- the step --------------------------------------------------------------------------------

template <int D>
requires SupportedDim<D> Real PbfSolver<D>::timeStep(Real dtCap)
const {
  if (this->common_.fixedTimeStep > 0) return std::min(this->common_.fixedTimeStep, dtCap);
  // the moving solids' samples count as particles: a paddle sets the pace before the fluid moves
  const Real vmax = std::max(this->maxSpeed(), this->solidWalls_.maxWallSpeed());
  const Real dx = this->spacing_;
  Real dt = cflTimeStep(this->common_.cflFactor, dx, vmax, params_.step.minTimeStep, this->common_.maxTimeStep) *
            scale_.scale;
  // the force bound with the pressure-free acceleration before the solve (gravity; the viscosity
  // is applied to the velocities after it), and the explicit viscosity's diffusion bound
  // 0.125 hs^2 / nu (Morris et al. 1997)
  const Real g = glm::length(this->gravity_);
  if (g > 0) dt = std::min(dt, params_.step.forceFactor * std::sqrt(dx / g));
  const Real hs = this->common_.supportRadius / 2;
  if (params_.viscosity > 0) dt = std::min(dt, Real(0.125) * hs * hs / params_.viscosity);
  dt = std::max(dt, params_.step.minTimeStep);
  return std::min(dt, dtCap);
}

template <int D>
requires SupportedDim<D>
void PbfSolver<D>::predictPositions(Real dt) {
  auto& P = this->particles_;
  // v*_i = v_i + dt a_i, x*_i = x_i + dt v*_i; a particle the walls would not let through stops on
  // them, its velocity such that x*_i = x_i + dt v*_i still holds
  parallelFor(this->ownedCount(), [&](std::size_t i) {
    Vec<D> v = P.velocity[i] + dt * P.acceleration[i];
    Vec<D> x = P.position[i] + dt * v;
    const Vec<D> free = x;
    collide(x);
    if (x != free) v = (x - P.position[i]) / dt;
    P.velocity[i] = v;
    P.position[i] = x;
  });
  this->checkFinite(kStageNames[kPredict], "position", nullptr, &P.position);
}

template <int D>
requires SupportedDim<D>
void PbfSolver<D>::updateVelocity(Real dt) {
  auto& P = this->particles_;
  // v_i = (x_i^{n+1} - x_i^n) / dt = v*_i + (x_i^{n+1} - x*_i) / dt (Macklin & Mueller 2013,
  // algorithm 1, line 21), and the pressure that would make the step's correction
  const Real f = -this->common_.restDensity / (dt * dt);
  parallelFor(this->ownedCount(), [&](std::size_t i) {
    P.velocity[i] += (P.position[i] - predicted_[i]) / dt;
    P.pressure[i] = f * lambdaSum_[i];
  });
  this->checkFinite(kStageNames[kVelocity], "velocity", nullptr, &P.velocity);
  if (auto* d = this->decomposition_) d->refresh(P.velocity);  // the vorticity and viscosity passes
}

template <int D>
requires SupportedDim<D> StepInfo PbfSolver<D>::step(Real dtCap) {
  if (!initialized_) initialize();
  if (!(dtCap > 0)) throw std::invalid_argument("step: dtCap must be > 0");
  StageClock clock(this->timer_);
  auto& P = this->particles_;
  this->checkFinite(kStageNames[kReset], "position", nullptr, &P.position);
  this->checkFinite(kStageNames[kReset], "velocity", nullptr, &P.velocity);
  this->resetAcceleration();
  clock.lap(stageIds_[kReset]);
  // A step shortened by the caller (to land on a frame time) corrects only its share of the
  // compression the fluid starts it with (from the last step's density): undoing all of it
  // within a tiny step would take huge velocities.
  const Real nominal = timeStep(std::numeric_limits<Real>::infinity());
  const Real dt = std::min(nominal, dtCap);
  errorShare_ = dt / nominal;
  // moving solids to the pose of the step's end: the predicted positions collide with them there,
  // the constraints hold the fluid off them there (and the safety net meets them there)
  auto& Wl = this->solidWalls_;
  if (Wl.moving()) Wl.moveTo(this->time_ + dt), solidMasses();
  Wl.force.assign(Wl.size(), Vec<D>(0));
  solidViscousForce_.assign(Wl.size(), Vec<D>(0));
  predictPositions(dt);
  clock.lap(stageIds_[kPredict]);
  this->gridSearch();  // on the predicted positions; every State field follows a reordering
  const Real rho0 = this->common_.restDensity;
  parallelFor(this->ownedCount(), [&](std::size_t i) {
    predicted_[i] = P.position[i];
    lambdaSum_[i] = 0;
    residual_[i] = std::max(P.density[i] / rho0 - Real(1), Real(0));
  });
  clock.lap(stageIds_[kGrid]);
  const Real tolerance = params_.maxDensityError / 100;
  int it = 0;
  Real error = 0;
  while (true) {
    error = densityAndLambda();
    clock.lap(stageIds_[kLambda]);
    if (it >= params_.minIterations && error <= tolerance) break;
    if (it >= params_.maxIterations) {
      ++unconverged_;
      break;
    }
    positionCorrection();
    clock.lap(stageIds_[kCorrection]);
    ++it;
  }
  lastError_ = this->measureDensityError(selectBuffer_);
  if (auto* d = this->decomposition_) d->refresh(P.density);  // the vorticity and viscosity passes read it
  updateVelocity(dt);
  clock.lap(stageIds_[kVelocity]);
  vorticityConfinement(dt);
  clock.lap(stageIds_[kVorticity]);
  viscosity(dt);
  clock.lap(stageIds_[kViscosity]);
  if (!Wl.empty()) {
    // the constraint's reaction summed over the iterations is m dx; as a force, over dt^2
    const Real invDt2 = Real(1) / (dt * dt);
    for (std::size_t w = 0; w < Wl.size(); ++w) Wl.force[w] = invDt2 * Wl.force[w] + solidViscousForce_[w];
    this->collectSolidLoads();
  }
  this->checkBoundary();
  clock.lap(stageIds_[kBoundary]);
  iterations_ += static_cast<std::uint64_t>(it);
  ++solves_;
  lastIterations_ = it;
  lastSolveError_ = error;
  scale_.update(params_.step, it);
  lastDt_ = dt;
  this->time_ += dt;
  ++this->steps_;
  StepInfo info;
  info.dt = dt;
  info.maxCompression = lastError_.max;
  info.meanCompression = lastError_.mean;
  info.p99Compression = lastError_.p99;
  info.maxSpeed = this->maxSpeed();
  this->dropGhosts();
  return info;
}

template class PbfSolver<2>;
template class PbfSolver<3>;

}  // namespace sph
