#include "sph/solvers/wcsph/wcsph_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sph/parallel/parallel_for.hpp"

namespace sph {

namespace {

std::string formatValue(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Adds "field: must be <rule>, got <value>" when ok is false.
void require(std::vector<std::string>& out, bool ok, const std::string& field, const std::string& rule, double value) {
  if (!ok) out.push_back(field + ": must be " + rule + ", got " + formatValue(value));
}

bool finite(double v) { return std::isfinite(v); }

enum Stage : std::size_t {
  kReset,
  kGrid,
  kDensity,
  kViscosity,
  kPressure,
  kMove,
  kBoundary,
  kFused,
};
const char* const kStageNames[] = {"resetAcceleration", "gridSearch", "densityAndPressure", "viscosityAcceleration",
                                   "pressureAcceleration", "moveStep", "checkBoundary",
                                   "viscosityAndPressureAcceleration"};

}  // namespace

DivergenceError::DivergenceError(std::string stage_, std::string field_, std::size_t index, ParticleId id_,
                                 double time_, std::uint64_t step_)
    : std::runtime_error("simulation diverged: " + field_ + " of particle " + std::to_string(index) + " (id " +
                         std::to_string(id_) + ") is not finite after stage " + stage_ + " in step " +
                         std::to_string(step_) + " at t = " + formatValue(time_) + " s"),
      stage(std::move(stage_)),
      field(std::move(field_)),
      particleIndex(index),
      particleId(id_),
      time(time_),
      step(step_) {}

template <int D>
std::vector<std::string> WcsphParams<D>::validate() const {
  std::vector<std::string> e;
  require(e, finite(restDensity) && restDensity > 0, "restDensity", "> 0", restDensity);
  require(e, finite(supportRadius) && supportRadius > 0, "supportRadius", "> 0", supportRadius);
  require(e, finite(stiffness) && stiffness >= 0, "stiffness", ">= 0 (0: automatic)", stiffness);
  require(e, finite(taitExponent) && taitExponent >= 1, "taitExponent", ">= 1", taitExponent);
  require(e, finite(viscosity) && viscosity >= 0, "viscosity", ">= 0", viscosity);
  require(e, finite(alpha) && alpha >= 0, "alpha", ">= 0", alpha);
  require(e, finite(beta) && beta >= 0, "beta", ">= 0", beta);
  require(e, finite(epsilon) && epsilon > 0, "epsilon", "> 0", epsilon);
  for (int k = 0; k < D; ++k)
    require(e, finite(gravity[k]), "gravity[" + std::to_string(k) + "]", "finite", gravity[k]);
  require(e, finite(cflFactor) && cflFactor > 0 && cflFactor <= 1, "cflFactor", "in (0, 1]", cflFactor);
  require(e, finite(fixedTimeStep) && fixedTimeStep >= 0, "fixedTimeStep", ">= 0 (0: adaptive)", fixedTimeStep);
  require(e, finite(maxTimeStep) && maxTimeStep > 0, "maxTimeStep", "> 0", maxTimeStep);
  require(e, gridSubdivision >= 1 && gridSubdivision <= 4, "gridSubdivision", "in 1..4", gridSubdivision);
  require(e, reorderInterval >= 0, "reorderInterval", ">= 0", reorderInterval);
  require(e, finite(densityDiffusion) && densityDiffusion >= 0, "densityDiffusion", ">= 0", densityDiffusion);
  if (densityDiffusion > 0 && density != DensityMethod::Continuity)
    e.push_back("densityDiffusion: needs density = Continuity (the delta-SPH term diffuses the integrated density), got " +
                formatValue(densityDiffusion) + " with density summation");
  require(e, finite(backgroundPressure) && backgroundPressure >= 0, "backgroundPressure", ">= 0", backgroundPressure);
  return e;
}

template <int D>
std::vector<std::string> validateBox(const BoxBoundaryParams<D>& b) {
  std::vector<std::string> e;
  for (int k = 0; k < D; ++k) {
    const std::string axis = "[" + std::to_string(k) + "]";
    require(e, finite(b.min[k]), "box.min" + axis, "finite", b.min[k]);
    require(e, finite(b.max[k]) && b.max[k] > b.min[k], "box.max" + axis, "finite and > box.min" + axis, b.max[k]);
  }
  require(e, finite(b.restitution) && b.restitution >= 0 && b.restitution <= 1, "box.restitution", "in [0, 1]",
          b.restitution);
  return e;
}

template <int D>
  requires SupportedDim<D>
WcsphSolver<D>::WcsphSolver(const Params& params, const BoxBoundaryParams<D>& box)
    : params_(params), boundary_(box) {
  for (const char* n : kStageNames) timer_.add(n);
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
void WcsphSolver<D>::initialize() {
  std::vector<std::string> problems = params_.validate();
  for (auto& s : validateBox(boundary_.params())) problems.push_back(std::move(s));
  if (params_.supportRadius > 0)
    for (int k = 0; k < D; ++k) {
      const bool periodic = boundary_.params().periodic[k];
      if (!periodic && !boundary_.params().ghostWalls) continue;
      const Real width = boundary_.params().max[k] - boundary_.params().min[k];
      if (width < 2 * params_.supportRadius)
        problems.push_back("box: must be at least 2 supportRadius wide on axis " + std::to_string(k) +
                           (periodic ? " (periodic)" : " for ghost walls") + ", got " + formatValue(width));
    }
  const auto& P = particles_;
  for (std::size_t i = 0; i < P.size() && problems.size() < 20; ++i) {
    const std::string who = "particle " + std::to_string(i) + " (id " + std::to_string(P.id[i]) + ")";
    if (!(std::isfinite(P.mass[i]) && P.mass[i] > 0)) problems.push_back(who + ".mass: must be > 0, got " + formatValue(P.mass[i]));
    if (!isFinite<D>(P.position[i])) problems.push_back(who + ".position: must be finite");
    if (!isFinite<D>(P.velocity[i])) problems.push_back(who + ".velocity: must be finite");
  }
  if (!problems.empty()) {
    std::string msg = "invalid WCSPH setup:";
    for (const auto& p : problems) msg += "\n  " + p;
    throw std::invalid_argument(msg);
  }

  if (params_.stiffness > 0) {
    stiffness_ = params_.stiffness;
  } else if (stiffness_ <= 0) {
    // c0 = 10 sqrt(2 |g| H) keeps the Mach number near 0.1 for flows driven by a fall of
    // height H (Monaghan 1994), i.e. density variations of about 1 %.
    const Real g = glm::length(params_.gravity);
    Real height = 0;
    if (g > 0) {
      const Vec<D> up = -params_.gravity / g;
      if (!P.empty()) {
        const Real hi = parallelMax<Real>(P.size(), -1e30f, [&](std::size_t i) { return dot<D>(P.position[i], up); });
        const Real lo = -parallelMax<Real>(P.size(), -1e30f, [&](std::size_t i) { return -dot<D>(P.position[i], up); });
        height = hi - lo + params_.supportRadius / 2;
      } else {
        height = std::abs(dot<D>(boundary_.params().max - boundary_.params().min, up));
      }
    }
    const Real vmax = std::sqrt(parallelMax<Real>(P.size(), 0, [&](std::size_t i) { return lengthSquared<D>(P.velocity[i]); }));
    const Real c0 = std::max(Real(10) * std::sqrt(Real(2) * g * height), Real(10) * vmax);
    if (!(c0 > 0))
      throw std::invalid_argument(
          "stiffness: cannot be chosen automatically without gravity or moving fluid; set it (k = c0^2, m^2/s^2)");
    stiffness_ = c0 * c0;
  }
  soundSpeed_ = std::sqrt(stiffness_);
  pOverRho2_.resize(P.size());
  invRho_.resize(P.size());
  initialized_ = true;
}

template <int D>
  requires SupportedDim<D>
Real WcsphSolver<D>::pressureOf(Real rho) const {
  const Real rho0 = params_.restDensity;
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
  requires SupportedDim<D>
Real WcsphSolver<D>::ghostFactor(const BoundaryImage<D>& m, const Vec<D>& xj) const {
  // rho_ghost / rho_j = 1 + dp / (k rho_j) with dp = rho_j g.(R x_j - x_j): the hydrostatic
  // pressure step to the image point, through the linearised equation of state.
  // Only the reflection counts: a periodic copy has j's own pressure.
  if (!m.reflects) return Real(1);
  return Real(1) + dot<D>(params_.gravity, m.reflected(xj) - xj) / stiffness_;
}

template <int D>
  requires SupportedDim<D>
Real WcsphSolver<D>::densityForPressure(Real p) const {
  const Real rho0 = params_.restDensity;
  if (params_.equationOfState == EquationOfState::Linear) return rho0 + p / stiffness_;
  const Real gamma = params_.taitExponent;
  const Real B = rho0 * stiffness_ / gamma;
  return rho0 * std::pow(Real(1) + p / B, Real(1) / gamma);
}

template <int D>
  requires SupportedDim<D>
void WcsphSolver<D>::normalizeLatticeMass(Real spacing, std::size_t first) {
  const Real f = latticeDensitySum<D>(params_.kernel, params_.supportRadius, spacing);
  for (std::size_t i = first; i < particles_.size(); ++i) particles_.mass[i] /= f;
}

template <int D>
  requires SupportedDim<D>
void WcsphSolver<D>::applyHydrostaticInitialState(Real surface) {
  initialize();
  const Real g = glm::length(params_.gravity);
  if (!(g > 0)) return;
  const Vec<D> up = -params_.gravity / g;
  const Real rho0 = params_.restDensity;
  auto& P = particles_;
  const bool continuity = params_.density == DensityMethod::Continuity;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const Real depth = std::max(Real(0), surface - dot<D>(P.position[i], up));
    const Real rho = densityForPressure(rho0 * g * depth);
    P.mass[i] *= rho / rho0;
    if (continuity) P.density[i] = rho;
  }
}

template <int D>
  requires SupportedDim<D>
void WcsphSolver<D>::checkFinite(std::size_t stage, const char* field, const std::vector<Real>* s,
                                 const std::vector<Vec<D>>* v) const {
  if (!params_.checkFinite) return;
  const std::size_t n = particles_.size();
  const std::size_t bad = parallelFindFirst(n, [&](std::size_t i) {
    return s ? !std::isfinite((*s)[i]) : !isFinite<D>((*v)[i]);
  });
  if (bad < n) throw DivergenceError(kStageNames[stage], field, bad, particles_.id[bad], time_, steps_);
}

template <int D>
  requires SupportedDim<D>
void WcsphSolver<D>::resetAcceleration() {
  auto& a = particles_.acceleration;
  const Vec<D> g = params_.gravity;
  parallelFor(particles_.size(), [&](std::size_t i) { a[i] = g; });
}

template <int D>
  requires SupportedDim<D>
void WcsphSolver<D>::gridSearch() {
  const Real h = params_.supportRadius;
  grid_.build(particles_.position, h, params_.gridSubdivision);
  if (params_.reorderInterval > 0 && steps_ % static_cast<std::uint64_t>(params_.reorderInterval) == 0) {
    // Sort the particles by cell so that neighbours sit close in memory.
    particles_.reorder(grid_.sortedIndices());
    grid_.markReordered();
  }
  neighbors_.build(grid_, particles_.position);
}

template <int D>
  requires SupportedDim<D>
void WcsphSolver<D>::densityAndPressure() {
  withSolverKernel([&](const auto& k) { densityPass(k); });
  auto& P = particles_;
  const Real rho0 = params_.restDensity;
  lastMaxCompression_ =
      parallelMax<Real>(P.size(), 0, [&](std::size_t i) { return (P.density[i] - rho0) / rho0; });
  checkFinite(kDensity, "density", &P.density, nullptr);
  checkFinite(kDensity, "pressure", &P.pressure, nullptr);
}

template <int D>
  requires SupportedDim<D>
template <class K>
void WcsphSolver<D>::densityPass(const K& W) {
  auto& P = particles_;
  const std::size_t n = P.size();
  const std::span<const Vec<D>> x = P.position;
  pOverRho2_.resize(n);
  invRho_.resize(n);
  if (params_.density == DensityMethod::Summation) {
    parallelFor(n, [&](std::size_t i) {
      // seed eq. 3, the particle itself included
      Real rho = P.mass[i] * W.selfValue();
      const Vec<D> xi = x[i];
      for (const std::uint32_t j : neighbors_.of(i)) rho += P.mass[j] * W.value(glm::length(xi - x[j]));
      // ghosts beyond the walls: |x_i - R x_j| = |R x_i - x_j|
      forEachGhost(xi, [&](const BoundaryImage<D>& m, std::size_t j, const NeighborInfo<D>& nb) {
        rho += P.mass[j] * ghostFactor(m, x[j]) * W.value(nb.distance);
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
void WcsphSolver<D>::densityRatePass(const K& W) {
  // d rho_i/dt = sum_j m_j (v_i - v_j).grad_i W_ij                       (Monaghan 1992, eq. 3.7)
  //            + delta hs c0 sum_j (m_j/rho_j) psi_ij.grad_i W_ij          (delta-SPH)
  // with psi_ij = 2 (rho_j - rho_i - rho^H_ji) (x_j - x_i)/|x_ij|^2: the diffusion term of
  // Molteni & Colagrossi (2009, eq. 9) and Antuono et al. (2010), less the density difference
  // rho^H_ji = rho0 g.(x_j - x_i)/c0^2 that hydrostatic equilibrium needs, so the term does not
  // diffuse the hydrostatic stratification away (Antuono et al. 2012, Comput. Phys. Commun. 183;
  // Fourtakis et al. 2019). hs = h/2 is the smoothing length.
  auto& P = particles_;
  const std::size_t n = P.size();
  const std::span<const Vec<D>> x = P.position;
  const Real h = params_.supportRadius;
  densityRate_.resize(n);
  const Real rho0 = params_.restDensity;
  const Real diffusion = params_.densityDiffusion * (h / 2) * soundSpeed_;
  // rho^H_ji = -gH.r_ij; along a periodic axis gravity is a body force with no hydrostatic
  // pressure gradient
  Vec<D> gH = params_.gravity * (rho0 / stiffness_);
  for (int k = 0; k < D; ++k)
    if (boundary_.params().periodic[k]) gH[k] = 0;
  parallelFor(n, [&](std::size_t i) {
    const Vec<D> xi = x[i], vi = P.velocity[i];
    const Real rhoi = P.density[i];
    Real rate = 0, diff = 0;
    auto pair = [&](const Vec<D>& r, Real d2, Real mj, Real rhoj, const Vec<D>& vj, const Vec<D>& gradW) {
      rate += mj * dot<D>(vi - vj, gradW);
      if (diffusion > 0) diff += (mj / rhoj) * Real(2) * (rhoj - rhoi + dot<D>(gH, r)) * -dot<D>(r, gradW) / d2;
    };
    for (const std::uint32_t j : neighbors_.of(i)) {
      const Vec<D> r = xi - x[j];
      const Real d2 = dot<D>(r, r);
      if (d2 <= 0) continue;
      pair(r, d2, P.mass[j], P.density[j], P.velocity[j], W.gradient(r, std::sqrt(d2)));
    }
    forEachGhost(xi, [&](const BoundaryImage<D>& m, std::size_t j, const NeighborInfo<D>& nb) {
      if (nb.distance <= 0) return;
      const Real f = ghostFactor(m, x[j]);
      const Vec<D> r = m.linear(nb.radiusVector);
      // the wall moves with the fluid's normal velocity mirrored: the free-slip image
      pair(r, nb.distanceSquared, P.mass[j] * f, P.density[j] * f, m.linear(P.velocity[j]), W.gradient(r, nb.distance));
    });
    densityRate_[i] = rate + diffusion * diff;
  });
}

// The pair terms of the two force stages, shared by the separate stages and the fused loop so
// that both give bitwise the same accelerations.
template <int D>
struct ForceTerms {
  Real h, h2, nu, eta2, alpha, beta, eps, cbar;

  /// Viscous acceleration on i from j (or a ghost) of mass mj, density rhoj, velocity vj, at
  /// radius vector r = x_i - x_j (|r|^2 = dist2 > 0), with gradW = grad W(r).
  /// invRhoi, invRhoj: 1/rho; rg = r.gradW (= |r| dW/dr).
  Vec<D> viscosity(const Vec<D>& vi, Real rhoi, Real invRhoi, Real mj, Real rhoj, Real invRhoj, const Vec<D>& r,
                   Real dist2, const Vec<D>& vj, const Vec<D>& gradW, Real rg) const {
    const Vec<D> vij = vi - vj;
    const Real vr = dot<D>(vij, r);
    // Physical viscosity, the SPH Laplacian of Morris, Fox & Zhu (1997, eq. 8) with mu = rho nu:
    //   nu lap(v)_i = sum_j m_j nu (rho_i + rho_j)/(rho_i rho_j) (r_ij.gradW_ij)/(r^2 + 0.01 hs^2) v_ij,
    // hs = h/2 the smoothing length. Symmetric in i and j, so linear momentum is conserved. It
    // replaces the seed's garbled eq. 7, keeping its intent. (The other common form, 2(d+2) nu
    // sum_j m_j/rho_j (v_ij.r_ij)/(r^2 + eta^2) gradW_ij (Monaghan 2005, sec. 6.2), is exact only
    // for a well-sampled kernel: with the 8 neighbours of a 2D lattice at h = 2 dx it rests on the
    // 4 diagonal ones alone and gives 0.65 nu; this form gives 1.002 nu. Measured with a decaying
    // shear wave, see validation/findings.md.)
    // (rho_i + rho_j)/(rho_i rho_j) = 1/rho_i + 1/rho_j: no division but the one below
    Vec<D> acc = (mj * nu * (invRhoi + invRhoj) * rg / (dist2 + eta2)) * vij;
    // Monaghan (1992) artificial viscosity, seed eq. 11, only for approaching particles:
    // -m_j Pi_ij gradW with Pi_ij = (-alpha cbar mu + beta mu^2) / rhoBar, mu = h v.r / (r^2 + eps h^2).
    if (vr < 0) {
      const Real mu = h * vr / (dist2 + eps * h2);
      const Real mOverRhoBar = Real(2) * mj / (rhoi + rhoj);
      acc += (mOverRhoBar * mu * (alpha * cbar - beta * mu)) * gradW;
    }
    return acc;
  }

  /// Pressure acceleration on i from j: symmetric gradient, seed eq. 6 (Monaghan 1992),
  /// -m_j (P_i/rho_i^2 + P_j/rho_j^2) grad W_ij; conserves linear momentum.
  Vec<D> pressure(Real pOverRho2i, Real mj, Real pOverRho2j, const Vec<D>& gradW) const {
    return -(mj * (pOverRho2i + pOverRho2j)) * gradW;
  }
};

template <int D>
  requires SupportedDim<D>
void WcsphSolver<D>::viscosityAcceleration() {
  forceStages<true, false>();
  checkFinite(kViscosity, "acceleration", nullptr, &particles_.acceleration);
}

template <int D>
  requires SupportedDim<D>
void WcsphSolver<D>::pressureAcceleration() {
  forceStages<false, true>();
  checkFinite(kPressure, "acceleration", nullptr, &particles_.acceleration);
}

template <int D>
  requires SupportedDim<D>
template <bool viscous, bool pressure>
void WcsphSolver<D>::forceStages() {
  withSolverKernel([&](const auto& k) { forcePass<viscous, pressure>(k); });
}

template <int D>
  requires SupportedDim<D>
template <bool viscous, bool pressure, class K>
void WcsphSolver<D>::forcePass(const K& W) {
  auto& P = particles_;
  const std::span<const Vec<D>> x = P.position;
  const Real h = params_.supportRadius;
  const ForceTerms<D> terms{h, h * h, params_.viscosity, Real(0.01) * (h / 2) * (h / 2), params_.alpha, params_.beta,
                            params_.epsilon, soundSpeed_};
  const bool clamp = params_.clampNegativePressure;
  parallelFor(P.size(), [&](std::size_t i) {
    Vec<D> accV(0), accP(0);
    const Vec<D> xi = x[i], vi = P.velocity[i];
    const Real rhoi = P.density[i], pi = pOverRho2_[i], invRhoi = invRho_[i];
    for (const std::uint32_t j : neighbors_.of(i)) {
      const Vec<D> r = xi - x[j];
      const Real d2 = dot<D>(r, r);
      if (d2 <= 0) continue;  // coincident particles exert no force (grad W(0) = 0)
      const Real d = std::sqrt(d2), dW = W.derivative(d);
      const Vec<D> gradW = r * (dW / d);  // W.gradient(r, d)
      if constexpr (viscous)
        accV += terms.viscosity(vi, rhoi, invRhoi, P.mass[j], P.density[j], invRho_[j], r, d2, P.velocity[j], gradW, dW * d);
      if constexpr (pressure) accP += terms.pressure(pi, P.mass[j], pOverRho2_[j], gradW);
    }
    forEachGhost(xi, [&](const BoundaryImage<D>& m, std::size_t j, const NeighborInfo<D>& nb) {
      if (nb.distance <= 0) return;  // i on the wall: its own image coincides with it
      const Real f = ghostFactor(m, x[j]);
      const Vec<D> r = m.linear(nb.radiusVector);
      const Real dW = W.derivative(nb.distance);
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
    // same order as the separate stages: viscosity first, then pressure
    if constexpr (viscous) P.acceleration[i] += accV;
    if constexpr (pressure) P.acceleration[i] += accP;
  });
}

template <int D>
  requires SupportedDim<D>
void WcsphSolver<D>::viscosityAndPressureAcceleration() {
  forceStages<true, true>();
  checkFinite(kPressure, "acceleration", nullptr, &particles_.acceleration);
}

template <int D>
  requires SupportedDim<D>
Real WcsphSolver<D>::stableTimeStep() const {
  const auto& P = particles_;
  const std::size_t n = P.size();
  const Real h = params_.supportRadius;
  const Real hs = h / 2;  // smoothing length of this kernel (support = 2 hs)
  const Real vmax = std::sqrt(parallelMax<Real>(n, 0, [&](std::size_t i) { return lengthSquared<D>(P.velocity[i]); }));
  const Real amax = std::sqrt(parallelMax<Real>(n, 0, [&](std::size_t i) { return lengthSquared<D>(P.acceleration[i]); }));
  // CFL: dt = lambda h / (c0 + max|v|) (the seed's eq. 10 with the sound speed added, as WCSPH
  // needs: Monaghan 1992; Becker & Teschner 2007 eq. 12).
  Real dt = params_.cflFactor * h / (soundSpeed_ + vmax);
  // Viscous diffusion limit 0.125 hs^2 / nu and force limit 0.25 sqrt(hs / max|a|)
  // (Monaghan 1992; Morris et al. 1997, eqs. 10-11).
  if (params_.viscosity > 0) dt = std::min(dt, Real(0.125) * hs * hs / params_.viscosity);
  if (amax > 0) dt = std::min(dt, Real(0.25) * std::sqrt(hs / amax));
  return std::min(dt, params_.maxTimeStep);
}

template <int D>
  requires SupportedDim<D>
Real WcsphSolver<D>::moveStep(Real dtCap) {
  Real dt = params_.fixedTimeStep > 0 ? params_.fixedTimeStep : stableTimeStep();
  dt = std::min(dt, dtCap);
  auto& P = particles_;
  // Symplectic Euler: v^{n+1} = v^n + dt a^n,  x^{n+1} = x^n + dt v^{n+1}.
  if (params_.density == DensityMethod::Continuity) {
    // Symplectic Euler with the density treated like the positions: the rate is evaluated
    // with the new velocities (at the old positions, on this step's neighbour lists). With the
    // old velocities the pair (rho, v) would be integrated by forward Euler, which amplifies
    // every acoustic wave a little each step (a Taylor-Green vortex blew up within 0.2 s).
    parallelFor(P.size(), [&](std::size_t i) { P.velocity[i] += dt * P.acceleration[i]; });
    withSolverKernel([&](const auto& k) { densityRatePass(k); });
    parallelFor(P.size(), [&](std::size_t i) {
      P.position[i] += dt * P.velocity[i];
      P.density[i] += dt * densityRate_[i];
    });
    checkFinite(kMove, "density", &P.density, nullptr);
  } else {
    parallelFor(P.size(), [&](std::size_t i) {
      P.velocity[i] += dt * P.acceleration[i];
      P.position[i] += dt * P.velocity[i];
    });
  }
  checkFinite(kMove, "velocity", nullptr, &P.velocity);
  checkFinite(kMove, "position", nullptr, &P.position);
  return dt;
}

template <int D>
  requires SupportedDim<D>
void WcsphSolver<D>::checkBoundary() {
  auto& P = particles_;
  parallelFor(P.size(), [&](std::size_t i) { boundary_.reflect(P.position[i], P.velocity[i]); });
}

template <int D>
  requires SupportedDim<D>
StepInfo WcsphSolver<D>::step(Real dtCap) {
  if (!initialized_) initialize();
  if (!(dtCap > 0)) throw std::invalid_argument("step: dtCap must be > 0");
  using Clock = std::chrono::steady_clock;
  auto t0 = Clock::now();
  auto lap = [&](std::size_t stage) {
    const auto t1 = Clock::now();
    timer_.record(stage, std::chrono::duration<double>(t1 - t0).count());
    t0 = t1;
  };
  // State handed in from outside (initial data, edits between steps) is checked first, so a
  // bad value is blamed on the particle that carries it, not on its neighbours.
  checkFinite(kReset, "position", nullptr, &particles_.position);
  checkFinite(kReset, "velocity", nullptr, &particles_.velocity);
  resetAcceleration();
  lap(kReset);
  gridSearch();
  lap(kGrid);
  densityAndPressure();
  lap(kDensity);
  if (params_.fuseForceStages) {
    viscosityAndPressureAcceleration();
    lap(kFused);
  } else {
    viscosityAcceleration();
    lap(kViscosity);
    pressureAcceleration();
    lap(kPressure);
  }
  const Real dt = moveStep(dtCap);
  lap(kMove);
  checkBoundary();
  lap(kBoundary);
  time_ += dt;
  ++steps_;
  StepInfo info;
  info.dt = dt;
  info.maxCompression = lastMaxCompression_;
  const auto& v = particles_.velocity;
  info.maxSpeed = std::sqrt(parallelMax<Real>(v.size(), 0, [&](std::size_t i) { return lengthSquared<D>(v[i]); }));
  return info;
}

template struct WcsphParams<2>;
template struct WcsphParams<3>;
template class WcsphSolver<2>;
template class WcsphSolver<3>;

}  // namespace sph
