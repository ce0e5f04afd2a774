#include "sph/solvers/wcsph/wcsph_solver.hpp"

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
  kGrid,
  kDensity,
  kViscosity,
  kPressure,
  kMove,
  kBoundary,
  kFused,
  kShift,
};
const char* const kStageNames[] = {
    "resetAcceleration",    "gridSearch", "densityAndPressure", "viscosityAcceleration",
    "pressureAcceleration", "moveStep",   "checkBoundary",      "viscosityAndPressureAcceleration",
    "particleShifting"};

}  // namespace

template <int D>
requires SupportedDim<D> WcsphSolver<D>::WcsphSolver(const SolverSetup<D>& setup, const WcsphParams& params)
    : SolverBase<D>(setup),
      params_(params),
      pOverRho2_(this->particles_.addScalarField("p_over_rho2", FieldRole::Scratch)),
      invRho_(this->particles_.addScalarField("inv_density", FieldRole::Scratch)),
      densityRate_(this->particles_.addScalarField("density_rate", FieldRole::Scratch)),
      gradC_(this->particles_.addVectorField("concentration_gradient", FieldRole::Scratch)),
      divR_(this->particles_.addScalarField("position_divergence", FieldRole::Scratch)),
      shift_(this->particles_.addVectorField("shift", FieldRole::Scratch)) {
  for (const char* n : kStageNames) this->timer_.add(n);
}

template <int D>
requires SupportedDim<D>
void WcsphSolver<D>::setParams(const Params& p) {
  const bool stiffnessChanged = p.stiffness != params_.stiffness;
  params_ = p;
  if (stiffnessChanged) stiffness_ = 0;
  initialized_ = false;
}

template <int D>
requires SupportedDim<D>
void WcsphSolver<D>::describeParams(ParamVisitor& v) {
  v.setDimension(D);
  this->describeCommon(v);
  params_.describe(v);
}

template <int D>
requires SupportedDim<D> std::vector<std::string> WcsphSolver<D>::paramsChanged() {
  std::vector<std::string> problems = this->common_.validate(D);
  for (auto& s : params_.validate()) problems.push_back(std::move(s));
  if (!problems.empty()) return problems;
  this->commonChanged();
  // an edited stiffness (or the return to automatic) is resolved again; other edits keep it
  if (params_.stiffness != stiffnessParam_) stiffness_ = 0;
  initialized_ = false;
  return {};
}

template <int D>
requires SupportedDim<D>
void WcsphSolver<D>::initialize() {
  std::vector<std::string> problems = this->setupProblems();
  for (auto& s : params_.validate()) problems.push_back(std::move(s));
  this->throwIfProblems(problems);

  const auto& P = this->particles_;
  const Real h = this->common_.supportRadius;
  // V_w of a solid's boundary particle: the volume of a lattice particle, as the fluid's
  // (solidWallPass); fixed until the kernel or the spacing change, which initialize again
  if (!this->solidWalls_.empty()) {
    const Real dx = this->solidWalls_.spacing();
    wallVolume_ = cellVolume<D>(dx) / latticeDensitySum<D>(this->common_.kernel, h, dx);
    const Real r0 = this->wallParams_.solidRepulsion * dx;
    repulsionR0Sq_ = r0 * r0;
  }
  if (params_.stiffness > 0) {
    stiffness_ = params_.stiffness;
  } else if (stiffness_ <= 0) {
    // c0 = 10 sqrt(2 |g| H) keeps the Mach number near 0.1 for flows driven by a fall of
    // height H (Monaghan 1994), i.e. density variations of about 1 %. The emitters' fluid counts
    // with the speed it can reach, falling from its nozzle to the floor (sourceSpeed): the first
    // layers, which is all this sees of it, are barely in flight.
    const Real g = glm::length(this->gravity_);
    Real height = 0;
    if (g > 0) {
      const Vec<D> up = -this->gravity_ / g;
      // over all ranks when decomposed (an empty rank contributes -1e30); with emitters this runs
      // at the first step, after the first layers (Simulation::emit recounts them)
      if (this->globalParticleCount() > 0) {
        auto all = [&](Real v) { return this->decomposition_ ? this->decomposition_->maxAll(v) : v; };
        const Real hi =
            all(parallelMax<Real>(P.size(), -1e30f, [&](std::size_t i) { return dot<D>(P.position[i], up); }));
        const Real lo =
            -all(parallelMax<Real>(P.size(), -1e30f, [&](std::size_t i) { return -dot<D>(P.position[i], up); }));
        height = hi - lo + h / 2;
      } else if (this->sourceSpeed() <= 0) {
        // no fluid yet and none announced: the fall the domain allows
        const Domain<D>& dom = this->domain();
        height = std::abs(dot<D>(dom.max - dom.min, up));
      }
    }
    const Real vmax = std::sqrt(this->maxOverParticles([&](std::size_t i) { return lengthSquared<D>(P.velocity[i]); }));
    // moving solids count with the largest speed of their material over the run (motion.hpp)
    // (each with what it is, for the message when it overflows)
    const std::pair<Real, const char*> bounds[] = {
        {Real(10) * std::sqrt(Real(2) * g * height), "10 sqrt(2 |g| H), H the fluid's height (gravity too large?)"},
        {Real(10) * vmax, "10 x the fastest fluid particle's speed (an initial velocity too large?)"},
        {Real(10) * this->solidWalls_.maxWallSpeed(),
         "10 x the fastest moving solid's wall speed (a motion too fast?)"},
        {Real(10) * this->sourceSpeed(), "10 x the emitters' speed at the floor (an emitter too fast?)"}};
    const auto& [c0, what] = *std::max_element(std::begin(bounds), std::end(bounds),
                                               [](const auto& a, const auto& b) { return a.first < b.first; });
    if (!(c0 > 0))
      throw SetupError("stiffness",
                       "cannot be chosen automatically without gravity or moving fluid; set it (k = c0², m²/s²)");
    if (!std::isfinite(c0 * c0))
      throw SetupError("stiffness", "the automatic choice c0 = " + std::string(what) + " = " + formatNumber(c0) +
                                        " m/s overflows; set it");
    stiffness_ = c0 * c0;
  }
  soundSpeed_ = std::sqrt(stiffness_);
  repulsionD_ = Real(0.01) * stiffness_;  // (0.1 c0)^2: 2 |g| H with the automatic c0
  stiffnessParam_ = params_.stiffness;
  initialized_ = true;
}

template <int D>
requires SupportedDim<D> Real WcsphSolver<D>::pressureOf(Real rho)
const {
  const Real rho0 = this->common_.restDensity;
  Real p;
  if (params_.equationOfState == EquationOfState::Linear) {
    p = stiffness_ * (rho - rho0);  // seed eq. 4
  } else {
    const Real gamma = params_.taitExponent;
    const Real B = rho0 * stiffness_ / gamma;
    p = B * (std::pow(rho / rho0, gamma) - Real(1));
  }
  p += params_.backgroundPressure;
  return params_.clampNegativePressure ? std::max(p, Real(0)) : p;
}

template <int D>
requires SupportedDim<D> Real WcsphSolver<D>::ghostFactor(const BoundaryImage<D>& m, const Vec<D>& xj)
const {
  // rho_ghost / rho_j = 1 + dp / (k rho_j) with dp = rho_j g.(R x_j - x_j): the hydrostatic
  // pressure step to the image point, through the linearised equation of state.
  // Only the reflection counts: a periodic copy has j's own pressure.
  if (!m.reflects) return Real(1);
  return Real(1) + dot<D>(this->gravity_, m.reflected(xj) - xj) / stiffness_;
}

template <int D>
requires SupportedDim<D> Real WcsphSolver<D>::densityForPressure(Real p)
const {
  const Real rho0 = this->common_.restDensity;
  if (params_.equationOfState == EquationOfState::Linear) return rho0 + p / stiffness_;
  const Real gamma = params_.taitExponent;
  const Real B = rho0 * stiffness_ / gamma;
  return rho0 * std::pow(Real(1) + p / B, Real(1) / gamma);
}

template <int D>
requires SupportedDim<D>
void WcsphSolver<D>::applyHydrostaticInitialState(Real surface) {
  initialize();
  const Real g = glm::length(this->gravity_);
  if (!(g > 0)) return;
  const Vec<D> up = -this->gravity_ / g;
  const Real rho0 = this->common_.restDensity;
  auto& P = this->particles_;
  const bool continuity = params_.density == DensityMethod::Continuity;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const Real depth = std::max(Real(0), surface - dot<D>(P.position[i], up));
    const Real rho = densityForPressure(rho0 * g * depth);
    P.mass[i] *= rho / rho0;
    if (continuity) P.density[i] = rho;
  }
}

template <int D>
requires SupportedDim<D> std::string WcsphSolver<D>::saveState()
const {
  // the resolved stiffness: an automatic choice depends on the state it was made in
  std::string s(sizeof(Real), '\0');
  std::memcpy(s.data(), &stiffness_, sizeof(Real));
  return s + this->saveSolidState();
}

template <int D>
requires SupportedDim<D>
void WcsphSolver<D>::restoreState(std::string_view data) {
  Real k = 0;
  const std::size_t want = sizeof(Real) + this->solidStateSize();
  if (data.size() != want) throw std::invalid_argument("wcsph state: expected " + std::to_string(want) + " bytes");
  std::memcpy(&k, data.data(), sizeof(Real));
  this->restoreSolidState(data.substr(sizeof(Real)));
  if (!(std::isfinite(k) && k >= 0)) throw std::invalid_argument("wcsph state: stiffness not finite");
  stiffness_ = k;
  initialized_ = false;
}

template <int D>
requires SupportedDim<D> std::vector<Diagnostic> WcsphSolver<D>::diagnostics()
const {
  std::vector<Diagnostic> d = {
      {"sound_speed", soundSpeed_, "m/s", "c0 = sqrt(k), the numerical speed of sound"},
      {"stiffness", stiffness_, "m²/s²", std::string("k in use") + (params_.stiffness > 0 ? "" : " (automatic)")}};
  this->appendSolidDiagnostics(d);
  return d;
}

template <int D>
requires SupportedDim<D>
void WcsphSolver<D>::densityAndPressure() {
  withKernelAndWalls([&](const auto& k, const auto& w) { densityPass(k, w); });
  auto& P = this->particles_;
  lastError_ = this->measureDensityError(selectBuffer_);
  this->checkFinite(kStageNames[kDensity], "density", &P.density, nullptr);
  this->checkFinite(kStageNames[kDensity], "pressure", &P.pressure, nullptr);
  if (auto* d = this->decomposition_) {
    // the forces read the neighbours' density and pressure: the ghosts get their owners' values,
    // and 1/rho and P/rho^2 from them as setPressure() computes them
    d->refresh(P.density);
    d->refresh(P.pressure);
    for (std::size_t g = this->ownedCount(); g < P.size(); ++g) {
      invRho_[g] = Real(1) / P.density[g];
      pOverRho2_[g] = P.pressure[g] * invRho_[g] * invRho_[g];
    }
  }
  // the solids' boundary particles extrapolate the fluid's pressure around them (the ghosts'
  // too, when decomposed: refreshed above)
  if (!this->solidWalls_.empty()) this->withSolverKernel([&](const auto& k) { solidWallPass(k); });
}

template <int D>
requires SupportedDim<D>
template <class K, class W>
void WcsphSolver<D>::densityPass(const K& Wk, const W& walls) {
  auto& P = this->particles_;
  const std::size_t n = this->ownedCount();
  const std::span<const Vec<D>> x = P.position;
  const auto& nbrs = this->neighbors_;
  const bool solids = !this->solidWalls_.empty();
  if (params_.density == DensityMethod::Summation) {
    parallelFor(n, [&](std::size_t i) {
      // seed eq. 3, the particle itself included
      Real rho = P.mass[i] * Wk.selfValue();
      const Vec<D> xi = x[i];
      for (const std::uint32_t j : nbrs.of(i)) rho += P.mass[j] * Wk.value(glm::length(xi - x[j]));
      // ghosts beyond the walls: |x_i - R x_j| = |R x_i - x_j|
      this->forEachGhost(walls, xi, [&](const BoundaryImage<D>& m, std::size_t j, const NeighborInfo<D>& nb) {
        rho += P.mass[j] * ghostFactor(m, x[j]) * Wk.value(nb.distance);
      });
      // boundary particles of solids, counted with particle i's own mass: Adami et al.'s
      // (2012, eq. 21) number density rho_i = m_i sum_j W_ij over fluid and wall particles,
      // times the hydrostatic factor 1 + g.(x_w - x_i)/k of the wall's depth below i, as the
      // mirror ghosts carry it (ghostFactor): without it a column's bottom row sums short and the
      // column rings about twice as loud (solid_wall_test.cpp)
      if (solids)
        this->solidWalls_.forEachNeighbor(xi, [&](const NeighborInfo<D>& nb) {
          rho += P.mass[i] * (Real(1) - dot<D>(this->gravity_, nb.radiusVector) / stiffness_) * Wk.value(nb.distance);
        });
      P.density[i] = rho;
      setPressure(i, rho);
    });
    return;
  }
  // Continuity density: the density is state, integrated by moveStep; here only the pressure.
  parallelFor(n, [&](std::size_t i) { setPressure(i, P.density[i]); });
}

template <int D>
requires SupportedDim<D>
template <class K>
void WcsphSolver<D>::solidWallPass(const K& Wk) {
  // Adami, Hu & Adams 2012 (J. Comput. Phys. 231, 7057-7075), for each boundary particle w over
  // the fluid particles f within h of it, r_wf = x_w - x_f:
  //   p_w = (sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf) / sum_f W_wf        (eq. 27)
  //   v~_w = sum_f v_f W_wf / sum_f W_wf                                               (eq. 22)
  // static walls: a_w = 0, v_w = 0; moving solids: the material's own (SolidWalls::moveTo). The viscous terms see 2 v_w
  // - v~_w = -v~_w for no slip (eq. 23); for free slip v~_w with its normal component reversed (the mirror walls'
  // free-slip image, mirror_walls.hpp: no shear, and an approaching particle still meets the wall). The density follows
  // from p_w through the equation of state (eq. 28), the mass is rho_w V_w with V_w the volume of a lattice particle,
  // dx^D / (dx^D sum_lattice W), as the fluid's.
  auto& Wl = this->solidWalls_;
  const auto& P = this->particles_;
  const std::span<const Vec<D>> x = P.position;
  const Real rho0 = this->common_.restDensity;
  const bool noSlip = this->wallParams_.slip == WallSlip::NoSlip, clamp = params_.clampNegativePressure;
  const Real pb = params_.backgroundPressure;
  // the lowest gauge pressure the inverse equation of state takes (Tait: 1 + p/B > 0)
  const Real pMin = -Real(0.5) * rho0 * stiffness_ /
                    (params_.equationOfState == EquationOfState::Tait ? params_.taitExponent : Real(1));
  const Vec<D> g = this->gravity_;
  const bool moving = Wl.moving();
  parallelFor(Wl.size(), [&](std::size_t w) {
    const Vec<D> xw = Wl.position[w];
    Real sumW = 0, sumPW = 0;
    Vec<D> sumRhoRW(0), sumVW(0);
    this->grid_.forEachNeighbor(xw, x, [&](const NeighborInfo<D>& nb) {
      const auto f = static_cast<std::size_t>(nb.particleIndex);
      const Real W = Wk.value(nb.distance);
      sumW += W;
      sumPW += P.pressure[f] * W;
      sumRhoRW += (P.density[f] * W) * nb.radiusVector;  // radiusVector = x_w - x_f
      sumVW += W * P.velocity[f];
    });
    Real p = pb;
    Vec<D> vt(0);
    if (sumW > 0) {
      p = (sumPW + dot<D>(g - Wl.wallAcceleration[w], sumRhoRW)) / sumW;
      vt = sumVW / sumW;
    }
    if (clamp) p = std::max(p, Real(0));
    Wl.pressure[w] = p;
    Wl.density[w] = densityForPressure(std::max(p - pb, pMin));
    const Vec<D> n = Wl.normal[w];
    if (!moving) {
      Wl.velocity[w] = noSlip ? -vt : vt - (2 * dot<D>(vt, n)) * n;
    } else {
      // relative to the wall's own velocity v_w: 2 v_w - v~, or v~ - v_w reflected, plus v_w
      const Vec<D> vw = Wl.wallVelocity[w], rel = vt - vw;
      Wl.velocity[w] = noSlip ? Real(2) * vw - vt : vw + rel - (2 * dot<D>(rel, n)) * n;
    }
  });
}

template <int D>
requires SupportedDim<D>
template <class K, class W>
void WcsphSolver<D>::densityRatePass(const K& Wk, const W& walls) {
  // d rho_i/dt = sum_j m_j (v_i - v_j).grad_i W_ij                       (Monaghan 1992, eq. 3.7)
  //            + delta hs c0 sum_j (m_j/rho_j) psi_ij.grad_i W_ij          (delta-SPH)
  // with psi_ij = 2 (rho_j - rho_i - rho^H_ji) (x_j - x_i)/|x_ij|^2: the diffusion term of
  // Molteni & Colagrossi (2009, eq. 9) and Antuono et al. (2010), less the density difference
  // rho^H_ji = rho0 g.(x_j - x_i)/c0^2 that hydrostatic equilibrium needs, so the term does not
  // diffuse the hydrostatic stratification away (Antuono et al. 2012, Comput. Phys. Commun. 183;
  // Fourtakis et al. 2019). hs = h/2 is the smoothing length.
  auto& P = this->particles_;
  const std::size_t n = this->ownedCount();
  const std::span<const Vec<D>> x = P.position;
  const Real h = this->common_.supportRadius;
  const auto& nbrs = this->neighbors_;
  const Real rho0 = this->common_.restDensity;
  const Real diffusion = params_.densityDiffusion * (h / 2) * soundSpeed_;
  // rho^H_ji = -gH.r_ij; along a periodic axis gravity is a body force with no hydrostatic
  // pressure gradient
  Vec<D> gH = this->gravity_ * (rho0 / stiffness_);
  for (int k = 0; k < D; ++k)
    if (this->domain().periodic[k]) gH[k] = 0;
  const bool solids = !this->solidWalls_.empty();
  parallelFor(n, [&](std::size_t i) {
    const Vec<D> xi = x[i], vi = P.velocity[i];
    const Real rhoi = P.density[i];
    Real rate = 0, diff = 0;
    auto pair = [&](const Vec<D>& r, Real d2, Real mj, Real rhoj, const Vec<D>& vj, const Vec<D>& gradW) {
      rate += mj * dot<D>(vi - vj, gradW);
      if (diffusion > 0) diff += (mj / rhoj) * Real(2) * (rhoj - rhoi + dot<D>(gH, r)) * -dot<D>(r, gradW) / d2;
    };
    for (const std::uint32_t j : nbrs.of(i)) {
      const Vec<D> r = xi - x[j];
      const Real d2 = dot<D>(r, r);
      if (d2 <= 0) continue;
      pair(r, d2, P.mass[j], P.density[j], P.velocity[j], Wk.gradient(r, std::sqrt(d2)));
    }
    this->forEachGhost(walls, xi, [&](const BoundaryImage<D>& m, std::size_t j, const NeighborInfo<D>& nb) {
      if (nb.distance <= 0) return;
      const Real f = ghostFactor(m, x[j]);
      const Vec<D> r = m.linear(nb.radiusVector);
      // the wall moves with the fluid's normal velocity mirrored: the free-slip image
      pair(r, nb.distanceSquared, P.mass[j] * f, P.density[j] * f, m.linear(P.velocity[j]),
           Wk.gradient(r, nb.distance));
    });
    // boundary particles of solids: m_w (v_i - v_w).grad W with the wall's own velocity, 0 for
    // static solids (Adami et al. 2012, eq. 9); they take no part in the diffusion term
    if (solids)
      this->solidWalls_.forEachNeighbor(xi, [&](const NeighborInfo<D>& nb) {
        if (nb.distance <= 0) return;
        const auto w = static_cast<std::size_t>(nb.particleIndex);
        const auto& Wl = this->solidWalls_;
        rate +=
            Wl.density[w] * wallVolume_ * dot<D>(vi - Wl.wallVelocity[w], Wk.gradient(nb.radiusVector, nb.distance));
      });
    densityRate_[i] = rate + diffusion * diff;
  });
}

template <int D>
requires SupportedDim<D>
void WcsphSolver<D>::viscosityAcceleration() {
  forceStages<true, false>();
  this->checkFinite(kStageNames[kViscosity], "acceleration", nullptr, &this->particles_.acceleration);
}

template <int D>
requires SupportedDim<D>
void WcsphSolver<D>::pressureAcceleration() {
  forceStages<false, true>();
  this->checkFinite(kStageNames[kPressure], "acceleration", nullptr, &this->particles_.acceleration);
  if (!this->solidWalls_.empty()) this->withSolverKernel([&](const auto& k) { solidLoadPass(k); });
}

template <int D>
requires SupportedDim<D>
template <bool viscous, bool pressure>
void WcsphSolver<D>::forceStages() {
  withKernelAndWalls([&](const auto& k, const auto& w) { forcePass<viscous, pressure>(k, w); });
}

template <int D>
requires SupportedDim<D>
template <bool viscous, bool pressure, class K, class W>
void WcsphSolver<D>::forcePass(const K& Wk, const W& walls) {
  auto& P = this->particles_;
  const std::span<const Vec<D>> x = P.position;
  const auto& nbrs = this->neighbors_;
  const Real h = this->common_.supportRadius;
  const auto terms =
      PairForces<D>::make(h, params_.viscosity, params_.alpha, params_.beta, params_.epsilon, soundSpeed_);
  const bool clamp = params_.clampNegativePressure;
  const bool solids = !this->solidWalls_.empty();
  parallelFor(this->ownedCount(), [&](std::size_t i) {
    Vec<D> accV(0), accP(0);
    const Vec<D> xi = x[i], vi = P.velocity[i];
    const Real rhoi = P.density[i], pi = pOverRho2_[i], invRhoi = invRho_[i];
    for (const std::uint32_t j : nbrs.of(i)) {
      const Vec<D> r = xi - x[j];
      const Real d2 = dot<D>(r, r);
      if (d2 <= 0) continue;  // coincident particles exert no force (grad W(0) = 0)
      const Real d = std::sqrt(d2), dW = Wk.derivative(d);
      const Vec<D> gradW = r * (dW / d);  // W.gradient(r, d)
      if constexpr (viscous)
        accV += terms.viscosity(vi, rhoi, invRhoi, P.mass[j], P.density[j], invRho_[j], r, d2, P.velocity[j], gradW,
                                dW * d);
      if constexpr (pressure) accP += terms.pressure(pi, P.mass[j], pOverRho2_[j], gradW);
    }
    this->forEachGhost(walls, xi, [&](const BoundaryImage<D>& m, std::size_t j, const NeighborInfo<D>& nb) {
      if (nb.distance <= 0) return;  // i on the wall: its own image coincides with it
      const Real f = ghostFactor(m, x[j]);
      const Vec<D> r = m.linear(nb.radiusVector);
      const Real dW = Wk.derivative(nb.distance);
      const Vec<D> gradW = r * (dW / nb.distance);
      if constexpr (viscous) {
        const Real rhog = P.density[j] * f;
        accV += terms.viscosity(vi, rhoi, invRhoi, P.mass[j] * f, rhog, Real(1) / rhog, r, nb.distanceSquared,
                                m.ghostVelocity(P.velocity[j]), gradW, dW * nb.distance);
      }
      if constexpr (pressure) {
        // Ghost pressure continued hydrostatically to the image point (Adami et al. 2012,
        // eq. 27); its density and mass follow from the linearised equation of state.
        const Real rhoj = P.density[j];
        Real pg = P.pressure[j] + rhoj * (f - 1) * stiffness_;
        if (clamp) pg = std::max(pg, Real(0));
        const Real rhog = rhoj * f;
        accP += terms.pressure(pi, P.mass[j] * f, pg / (rhog * rhog), gradW);
      }
    });
    // boundary particles of solids (Adami et al. 2012)
    if (solids)
      this->solidWalls_.forEachNeighbor(xi, [&](const NeighborInfo<D>& nb) {
        if (nb.distance <= 0) return;
        solidPair<viscous, pressure>(Wk, terms, i, nb, accV, accP);
      });
    // same order as the separate stages: viscosity first, then pressure
    if constexpr (viscous) P.acceleration[i] += accV;
    if constexpr (pressure) P.acceleration[i] += accP;
  });
}

template <int D>
requires SupportedDim<D>
template <bool viscous, bool pressure, class K>
void WcsphSolver<D>::solidPair(const K& Wk, const PairForces<D>& terms, std::size_t i, const NeighborInfo<D>& nb,
                               Vec<D>& accV, Vec<D>& accP) const {
  // boundary particle w = nb.particleIndex of a solid on fluid particle i (Adami et al. 2012):
  // mass rho_w V_w, the extrapolated pressure and the wall velocity of solidWallPass;
  // nb.radiusVector = x_i - x_w
  const auto& P = this->particles_;
  const auto& Wl = this->solidWalls_;
  const auto w = static_cast<std::size_t>(nb.particleIndex);
  const Real rhow = Wl.density[w], mw = rhow * wallVolume_;
  const Real dW = Wk.derivative(nb.distance);
  const Vec<D> gradW = nb.radiusVector * (dW / nb.distance);
  if constexpr (viscous)
    accV += terms.viscosity(P.velocity[i], P.density[i], invRho_[i], mw, rhow, Real(1) / rhow, nb.radiusVector,
                            nb.distanceSquared, Wl.velocity[w], gradW, dW * nb.distance);
  if constexpr (pressure) {
    accP += terms.pressure(pOverRho2_[i], mw, Wl.pressure[w] / (rhow * rhow), gradW);
    // the short-range repulsion (boundary.solid_repulsion, Monaghan 1994 with the exponents 4 and 2):
    // D ((r0/r)^4 - (r0/r)^2) r_vec / r^2 within r0, zero at r0 and beyond. The wall's pressure
    // comes from the fluid's (solidWallPass), so a film at no pressure (clamped at 0) sliding
    // over a solid's floor is held up by the hydrostatic term alone and sinks through the first
    // layer's half spacing: the safety net then pushed it back every few steps (1,413 of the
    // 1,535 pushbacks of glass_3d with WCSPH in 2 s were on the glass's bottom, the poured jet
    // spreading in a film; 56 with r0 = 0.75 dx)
    if (nb.distanceSquared < repulsionR0Sq_) {
      const Real q2 = repulsionR0Sq_ / nb.distanceSquared;
      accP += (repulsionD_ * (q2 * q2 - q2) / nb.distanceSquared) * nb.radiusVector;
    }
  }
}

template <int D>
requires SupportedDim<D>
template <class K>
void WcsphSolver<D>::solidLoadPass(const K& Wk) {
  // What the fluid exerts on each boundary particle w: the reaction to the pair forces w exerts
  // on the fluid particles f within h of it (forcePass, the same terms: Newton's third law),
  //   F_w = - sum_f m_f (a_visc + a_pressure)_{f <- w},
  // a gather over the fluid around w; SolidWalls::loads() adds them up per solid.
  auto& Wl = this->solidWalls_;
  const auto& P = this->particles_;
  const auto terms = PairForces<D>::make(this->common_.supportRadius, params_.viscosity, params_.alpha, params_.beta,
                                         params_.epsilon, soundSpeed_);
  parallelFor(Wl.size(), [&](std::size_t w) {
    Vec<D> F(0);
    this->forEachFluidAround(Wl.position[w], [&](std::size_t f, const NeighborInfo<D>& nb) {
      NeighborInfo<D> fw = nb;  // seen from f: radiusVector = x_f - x_w
      fw.particleIndex = static_cast<int>(w);
      fw.radiusVector = -nb.radiusVector;
      Vec<D> aV(0), aP(0);
      solidPair<true, true>(Wk, terms, f, fw, aV, aP);
      F -= P.mass[f] * (aV + aP);
    });
    Wl.force[w] = F;
  });
  this->collectSolidLoads();
}

template <int D>
requires SupportedDim<D>
void WcsphSolver<D>::viscosityAndPressureAcceleration() {
  forceStages<true, true>();
  this->checkFinite(kStageNames[kPressure], "acceleration", nullptr, &this->particles_.acceleration);
  if (!this->solidWalls_.empty()) this->withSolverKernel([&](const auto& k) { solidLoadPass(k); });
}

template <int D>
requires SupportedDim<D> Real WcsphSolver<D>::stableTimeStep()
const {
  const auto& P = this->particles_;
  const Real h = this->common_.supportRadius;
  const Real hs = h / 2;  // smoothing length of this kernel (support = 2 hs)
  // maxima over all ranks when decomposed: exact, so every rank takes the same step
  const Real vmax = std::sqrt(this->maxOverParticles([&](std::size_t i) { return lengthSquared<D>(P.velocity[i]); }));
  const Real amax =
      std::sqrt(this->maxOverParticles([&](std::size_t i) { return lengthSquared<D>(P.acceleration[i]); }));
  // CFL: dt = lambda h / (c0 + max|v|) (the seed's eq. 10 with the sound speed added, as WCSPH
  // needs: Monaghan 1992; Becker & Teschner 2007 eq. 12).
  Real dt = this->common_.cflFactor * h / (soundSpeed_ + vmax);
  // Viscous diffusion limit 0.125 hs^2 / nu and force limit 0.25 sqrt(hs / max|a|)
  // (Monaghan 1992; Morris et al. 1997, eqs. 10-11).
  if (params_.viscosity > 0) dt = std::min(dt, Real(0.125) * hs * hs / params_.viscosity);
  if (amax > 0) dt = std::min(dt, Real(0.25) * std::sqrt(hs / amax));
  return std::min(dt, this->common_.maxTimeStep);
}

template <int D>
requires SupportedDim<D> Real WcsphSolver<D>::moveStep(Real dtCap) {
  Real dt = this->common_.fixedTimeStep > 0 ? this->common_.fixedTimeStep : stableTimeStep();
  dt = std::min(dt, dtCap);
  auto& P = this->particles_;
  // Symplectic Euler: v^{n+1} = v^n + dt a^n,  x^{n+1} = x^n + dt v^{n+1}.
  if (params_.density == DensityMethod::Continuity) {
    // Symplectic Euler with the density treated like the positions: the rate is evaluated
    // with the new velocities (at the old positions, on this step's neighbour lists). With the
    // old velocities the pair (rho, v) would be integrated by forward Euler, which amplifies
    // every acoustic wave a little each step (a Taylor-Green vortex blew up within 0.2 s).
    const std::size_t n = this->ownedCount();
    parallelFor(n, [&](std::size_t i) { P.velocity[i] += dt * P.acceleration[i]; });
    if (auto* d = this->decomposition_) d->refresh(P.velocity);  // the rate reads the new velocities
    withKernelAndWalls([&](const auto& k, const auto& w) { densityRatePass(k, w); });
    parallelFor(n, [&](std::size_t i) {
      P.position[i] += dt * P.velocity[i];
      P.density[i] += dt * densityRate_[i];
    });
    this->checkFinite(kStageNames[kMove], "density", &P.density, nullptr);
  } else {
    parallelFor(this->ownedCount(), [&](std::size_t i) {
      P.velocity[i] += dt * P.acceleration[i];
      P.position[i] += dt * P.velocity[i];
    });
  }
  this->checkFinite(kStageNames[kMove], "velocity", nullptr, &P.velocity);
  this->checkFinite(kStageNames[kMove], "position", nullptr, &P.position);
  return dt;
}

template <int D>
requires SupportedDim<D>
void WcsphSolver<D>::particleShifting(Real dt) {
  if (params_.shifting == ShiftingMethod::None) return;
  auto& P = this->particles_;
  auto* d = this->decomposition_;
  // decomposed, the ghosts' positions are those before the move: their owners' new ones first,
  // and the neighbours' grad C for the free-surface normal
  if (d) d->refresh(P.position);
  withKernelAndWalls([&](const auto& k, const auto& w) { concentrationGradientPass(k, w); });
  if (d) d->refresh(gradC_);
  withKernelAndWalls([&](const auto& k, const auto& w) { shiftPass(k, w, dt); });
  parallelFor(this->ownedCount(), [&](std::size_t i) { P.position[i] += shift_[i]; });
  this->checkFinite(kStageNames[kShift], "position", nullptr, &P.position);
}

template <int D>
requires SupportedDim<D>
template <class K, class W>
void WcsphSolver<D>::concentrationGradientPass(const K& Wk, const W& walls) {
  // grad C_i = sum_j V_j grad_i W_ij, V_j = m_j / rho_j (Lind et al. 2012,
  // section 3, without Monaghan's anti-clumping factor 1 + R (W_ij / W(dx))^4 they add), and the
  // divergence of position div r_i = -sum_j V_j r_ij . grad_i W_ij, r_ij = x_i - x_j, which is
  // the dimension D where the support is full and about D/2 at a free surface (Lind et al.
  // 2012, section 3.3). The wall ghosts and the periodic images fill the support like fluid:
  // a ghost has the volume of its particle (the ghost factor scales mass and density alike).
  auto& P = this->particles_;
  const std::span<const Vec<D>> x = P.position;
  const auto& nbrs = this->neighbors_;
  const bool solids = !this->solidWalls_.empty();
  parallelFor(this->ownedCount(), [&](std::size_t i) {
    const Vec<D> xi = x[i];
    Vec<D> grad(0);
    Real div = 0;
    const auto add = [&](std::size_t j, const Vec<D>& r, Real d) {
      const Vec<D> gradW = Wk.gradient(r, d);
      const Real Vj = P.mass[j] * invRho_[j];
      grad += Vj * gradW;
      div -= Vj * dot<D>(r, gradW);
    };
    for (const std::uint32_t j : nbrs.of(i)) {
      const Vec<D> r = xi - x[j];
      const Real d2 = dot<D>(r, r);
      if (d2 > 0) add(j, r, std::sqrt(d2));
    }
    this->forEachGhost(walls, xi, [&](const BoundaryImage<D>& m, std::size_t j, const NeighborInfo<D>& nb) {
      if (nb.distance > 0) add(j, m.linear(nb.radiusVector), nb.distance);
    });
    // the boundary particles of solids fill the support too, each with its lattice volume V_w:
    // without them a particle next to a solid sees the concentration fall towards the wall and
    // is shifted into it
    if (solids)
      this->solidWalls_.forEachNeighbor(xi, [&](const NeighborInfo<D>& nb) {
        if (!(nb.distance > 0)) return;
        const Vec<D> gradW = Wk.gradient(nb.radiusVector, nb.distance);
        grad += wallVolume_ * gradW;
        div -= wallVolume_ * dot<D>(nb.radiusVector, gradW);
      });
    gradC_[i] = grad;
    divR_[i] = div;
  });
}

template <int D>
requires SupportedDim<D>
template <class K, class W>
void WcsphSolver<D>::shiftPass(const K& Wk, const W& walls, Real dt) {
  // dr_i = -D_i grad C_i with the diffusivity D_i = A hs U dt (Lind et al. 2012,
  // section 3; hs = h/2 the smoothing length), so the shift scales with the distance the particle
  // (U = |v_i|) or the fastest particle (U = max |v_j|) moved in this step and vanishes in a
  // fluid at rest. On the free surface (div r_i below the
  // threshold) the concentration drops towards the outside, so -grad C_i would pull the particle
  // off the surface: only the part along the surface is kept, dr_i = -D_i (I - n n) grad C_i
  // (Lind et al. 2012: their free-surface form with the normal coefficient alpha = 0). The normal
  // is the kernel average of the neighbours' grad C (ghosts and images included), whose noise
  // along the surface averages out while its normal part adds up: n_i = -S_i / |S_i|,
  // S_i = sum_j V_j grad C_j W_ij + V_i grad C_i W(0).
  auto& P = this->particles_;
  const std::span<const Vec<D>> x = P.position;
  const auto& nbrs = this->neighbors_;
  const Real a = params_.shiftingCoefficient * (this->common_.supportRadius / 2) * dt;
  const Real surface = params_.shiftingSurfaceThreshold * static_cast<Real>(D);
  // U = max |v_j| (shifting_velocity "max"): over the fluid after the move, every rank's
  const bool flowWide = params_.shiftingVelocity == ShiftingVelocity::Max;
  const Real umax = flowWide ? this->maxSpeed() : Real(0);
  parallelFor(this->ownedCount(), [&](std::size_t i) {
    const Real Di = a * (flowWide ? umax : std::sqrt(lengthSquared<D>(P.velocity[i])));
    const Vec<D> gi = gradC_[i];
    if (!(divR_[i] < surface)) {
      shift_[i] = -Di * gi;
      return;
    }
    const Vec<D> xi = x[i];
    Vec<D> S = (P.mass[i] * invRho_[i] * Wk.selfValue()) * gi;
    for (const std::uint32_t j : nbrs.of(i)) {
      const Vec<D> r = xi - x[j];
      S += (P.mass[j] * invRho_[j] * Wk.value(std::sqrt(dot<D>(r, r)))) * gradC_[j];
    }
    this->forEachGhost(walls, xi, [&](const BoundaryImage<D>& m, std::size_t j, const NeighborInfo<D>& nb) {
      S += (P.mass[j] * invRho_[j] * Wk.value(nb.distance)) * m.linear(gradC_[j]);
    });
    const Real s2 = dot<D>(S, S);
    if (!(s2 > 0)) {
      shift_[i] = Vec<D>(0);  // nothing around to tell the surface's direction
      return;
    }
    const Vec<D> n = S / std::sqrt(s2);
    shift_[i] = -Di * (gi - dot<D>(gi, n) * n);
  });
}

template <int D>
requires SupportedDim<D> StepInfo WcsphSolver<D>::step(Real dtCap) {
  if (!initialized_) initialize();
  if (!(dtCap > 0)) throw std::invalid_argument("step: dtCap must be > 0");
  StageClock clock(this->timer_);
  auto& P = this->particles_;
  // State handed in from outside (initial data, edits between steps) is checked first, so a
  // bad value is blamed on the particle that carries it, not on its neighbours.
  this->checkFinite(kStageNames[kReset], "position", nullptr, &P.position);
  this->checkFinite(kStageNames[kReset], "velocity", nullptr, &P.velocity);
  // moving solids at the pose of the step's start (after a resume or a clock change)
  if (this->solidWalls_.moving() && !(this->solidWalls_.posedAt() == this->time_))
    this->solidWalls_.moveTo(this->time_);
  this->resetAcceleration();
  clock.lap(kReset);
  this->gridSearch();
  clock.lap(kGrid);
  densityAndPressure();
  clock.lap(kDensity);
  if (params_.fuseForceStages) {
    viscosityAndPressureAcceleration();
    clock.lap(kFused);
  } else {
    viscosityAcceleration();
    clock.lap(kViscosity);
    pressureAcceleration();
    clock.lap(kPressure);
  }
  const Real dt = moveStep(dtCap);
  // moving solids to the pose of the step's end, where the shift and the safety net meet them
  if (this->solidWalls_.moving()) this->solidWalls_.moveTo(this->time_ + dt);
  clock.lap(kMove);
  if (params_.shifting != ShiftingMethod::None) {
    particleShifting(dt);
    clock.lap(kShift);
  }
  this->checkBoundary();
  clock.lap(kBoundary);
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

template class WcsphSolver<2>;
template class WcsphSolver<3>;

}  // namespace sph
