#include "sph/solvers/dfsph/dfsph_solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "sph/forces/pair_forces.hpp"
#include "sph/parallel/parallel_for.hpp"

namespace sph {

namespace {
/// The share of the previous step's pressure a solve starts from.
constexpr Real kWarmStartShare = 0.5;
/// The density solve aims below its tolerance by this times the last step's prediction gap (the
/// measured mean compression less the predicted one): the gap scatters from step to step (on the
/// 2D resting column of tests/solvers/dfsph, 0.0106 % on average, up to 0.021 %), and aiming by
/// the last gap alone let the worst step's mean reach 0.0554 % for a 0.05 % tolerance; 1.25 x
/// keeps it at 0.052 % for 4 % more iterations (1.5 x: 0.052 %, 10 % more).
constexpr Real kGapMargin = 1.25f;
/// A step whose solve leaves a particle faster than kMaxReach x cfl_factor spacings per step is
/// taken again (at most kMaxRetries times) with a shorter step.
constexpr Real kMaxReach = 1.5;
constexpr int kMaxRetries = 3;
/// A step whose move would leave the fluid's mean compression above kMaxMovedCompression x the
/// tolerance (or x the part of the compression it started from that a step shortened by the
/// caller leaves, when that is larger) is taken again with half the step. The solve's prediction of the density is
/// linear in dt: where a column lands on the floor at 1 m/s in a 5 ms step it predicted 0.05 % and the move gave 0.27 %
/// (3D bench dam break), 0.77 % in 2D.
constexpr Real kMaxMovedCompression = 2;
/// At most this many continuations of a density solve towards a lower target (above).
constexpr int kMaxExtraSolves = 4;

enum Stage : std::size_t {
  kReset,
  kGrid,
  kDensity,
  kDivergence,
  kViscosity,
  kPredict,
  kDensitySolve,
  kMove,
  kBoundary,
};
const char* const kStageNames[] = {"resetAcceleration", "gridSearch", "densityAndFactors",
                                   "divergenceSolve",   "viscosity",  "predictVelocity",
                                   "densitySolve",      "moveStep",   "checkBoundary"};

#if SPH_SSE2_EXACT
/// x_i - x_j of four neighbours j = jj[0..3] of the particle at xi (one lane each) and their
/// squared lengths, with the scalar operations in their order ((dx dx + dy dy) + dz dz, as
/// glm::dot): x holds the positions (a position is read as 4 floats where one follows it).
template <int D>
struct Offsets4 {
  __m128 rx, ry, rz, d2;
};
template <int D>
Offsets4<D> offsets4(const Vec<D>& xi, std::span<const Vec<D>> x, const std::uint32_t* jj) {
  static_assert(std::is_same_v<Real, float>, "positions are read as packed floats");
  __m128 p[4];
  for (int l = 0; l < 4; ++l) {
    const std::uint32_t j = jj[l];
    const Vec<D>& xj = x[j];
    p[l] = j + 1 < x.size() ? _mm_loadu_ps(&xj[0]) : _mm_setr_ps(xj[0], xj[1], D == 3 ? xj[D - 1] : 0.f, 0.f);
  }
  _MM_TRANSPOSE4_PS(p[0], p[1], p[2], p[3]);
  Offsets4<D> o;
  o.rx = _mm_sub_ps(_mm_set1_ps(xi[0]), p[0]);
  o.ry = _mm_sub_ps(_mm_set1_ps(xi[1]), p[1]);
  o.rz = _mm_setzero_ps();
  o.d2 = _mm_add_ps(_mm_mul_ps(o.rx, o.rx), _mm_mul_ps(o.ry, o.ry));
  if constexpr (D == 3) {
    o.rz = _mm_sub_ps(_mm_set1_ps(xi[2]), p[2]);
    o.d2 = _mm_add_ps(o.d2, _mm_mul_ps(o.rz, o.rz));
  }
  return o;
}
#endif

/// What saveState() writes: the solver's state that is not a particle field.
struct SavedState {
  Real lastDt, lastStepDt, scale, lastPredictedError;
  std::uint64_t densityIterations, divergenceIterations, solves, unconvergedDensity, unconvergedDivergence;
  std::uint64_t rejectedSteps;  // added after the first release: a state without it is read as 0
};
constexpr std::size_t kSavedStateV1 = offsetof(SavedState, rejectedSteps);

}  // namespace

template <int D>
requires SupportedDim<D> DfsphSolver<D>::DfsphSolver(const SolverSetup<D>& setup, const DfsphParams& params)
    : SolverBase<D>(setup),
      params_(params),
      kappa_(this->particles_.addScalarField("dfsph_kappa", FieldRole::State)),
      kappaV_(this->particles_.addScalarField("dfsph_kappa_v", FieldRole::State)),
      factor_(this->particles_.addScalarField("dfsph_factor", FieldRole::Scratch)),
      count_(this->particles_.addScalarField("dfsph_neighbor_count", FieldRole::Scratch)),
      invRho_(this->particles_.addScalarField("inv_density", FieldRole::Scratch)),
      rate_(this->particles_.addScalarField("density_rate", FieldRole::Scratch)),
      step_(this->particles_.addScalarField("dfsph_kappa_step", FieldRole::Scratch)) {
  for (std::size_t k = 0; k < std::size(kStageNames); ++k) stageIds_[k] = this->timer_.add(kStageNames[k]);
}

template <int D>
requires SupportedDim<D>
void DfsphSolver<D>::describeParams(ParamVisitor& v) {
  v.setDimension(D);
  this->describeCommon(v);
  params_.describe(v);
}

template <int D>
requires SupportedDim<D> std::vector<std::string> DfsphSolver<D>::paramsChanged() {
  std::vector<std::string> problems = this->paramProblems(params_);
  if (!problems.empty()) return problems;
  this->commonChanged();
  initialized_ = false;
  return {};
}

template <int D>
requires SupportedDim<D>
void DfsphSolver<D>::initialize() {
  this->throwIfSetupProblems(params_);
  const Real dx = this->spacing_, h = this->common_.supportRadius;
  sampleMass_ = this->latticeParticleMass();
  // A particle with far fewer neighbours than one inside the fluid (a splash, the free surface)
  // gets no divergence correction: its velocity divergence is a sampling artefact.
  const int reach = static_cast<int>(std::ceil(h / dx));
  int lattice = 0;
  if constexpr (D == 2) {
    for (int a = -reach; a <= reach; ++a)
      for (int b = -reach; b <= reach; ++b) lattice += (a || b) && (a * a + b * b) * dx * dx < h * h;
  } else {
    for (int a = -reach; a <= reach; ++a)
      for (int b = -reach; b <= reach; ++b)
        for (int c = -reach; c <= reach; ++c) lattice += (a || b || c) && (a * a + b * b + c * c) * dx * dx < h * h;
  }
  fullCount_ = Real(0.6) * static_cast<Real>(lattice);
  initialized_ = true;
}

template <int D>
requires SupportedDim<D> Real DfsphSolver<D>::speedLimit()
const {
  // a particle this fast would need a step below min_dt: flung out by a blow-up
  return this->common_.cflFactor * this->spacing_ / params_.step.minTimeStep;
}

template <int D>
requires SupportedDim<D>
void DfsphSolver<D>::applyHydrostaticInitialState(Real surface) {
  initialize();
  const Real g = glm::length(this->gravity_);
  if (!(g > 0)) return;
  const Vec<D> up = -this->gravity_ / g;
  auto& P = this->particles_;
  // kappa = p / rho with p = rho0 g (surface - height) and rho = rho0 (incompressible)
  for (std::size_t i = 0; i < P.size(); ++i) kappa_[i] = g * std::max(Real(0), surface - dot<D>(P.position[i], up));
}

template <int D>
requires SupportedDim<D> std::string DfsphSolver<D>::saveState()
const {
  const SavedState s{lastDt_,
                     lastStepDt_,
                     scale_.scale,
                     lastPredictedError_,
                     densityIterations_,
                     divergenceIterations_,
                     solves_,
                     unconvergedDensity_,
                     unconvergedDivergence_,
                     rejectedSteps_};
  std::string out(sizeof s, '\0');
  std::memcpy(out.data(), &s, sizeof s);
  return out + this->saveSolidState();
}

template <int D>
requires SupportedDim<D>
void DfsphSolver<D>::restoreState(std::string_view data) {
  SavedState s{};
  const std::size_t solid = this->solidStateSize();
  if (data.size() != sizeof s + solid && !(solid == 0 && data.size() == kSavedStateV1))
    throw std::invalid_argument("dfsph state: expected " + std::to_string(sizeof s + solid) + " bytes");
  std::memcpy(&s, data.data(), data.size() - solid);
  this->restoreSolidState(data.substr(data.size() - solid));
  if (!(std::isfinite(s.lastDt) && s.lastDt >= 0 && std::isfinite(s.scale) && s.scale > 0))
    throw std::invalid_argument("dfsph state: not finite");
  lastDt_ = s.lastDt;
  lastStepDt_ = s.lastStepDt;
  scale_.scale = s.scale;
  lastPredictedError_ = s.lastPredictedError;
  densityIterations_ = s.densityIterations, divergenceIterations_ = s.divergenceIterations, solves_ = s.solves;
  unconvergedDensity_ = s.unconvergedDensity, unconvergedDivergence_ = s.unconvergedDivergence;
  rejectedSteps_ = s.rejectedSteps;
  initialized_ = false;
}

template <int D>
requires SupportedDim<D> std::vector<Diagnostic> DfsphSolver<D>::diagnostics()
const {
  const double n = solves_ ? static_cast<double>(solves_) : 1.0;
  std::vector<Diagnostic> d = {
      {"mean_density_iterations", static_cast<double>(densityIterations_) / n, "",
       "density-solve iterations per step, mean over the run", true},
      {"mean_divergence_iterations", static_cast<double>(divergenceIterations_) / n, "",
       "divergence-solve iterations per step, mean over the run", true},
      {"unconverged_density_steps", static_cast<double>(unconvergedDensity_), "",
       "steps whose density solve stopped at max_iterations", true},
      {"unconverged_divergence_steps", static_cast<double>(unconvergedDivergence_), "",
       "steps whose divergence solve stopped at max_divergence_iterations", true},
      {"rejected_steps", static_cast<double>(rejectedSteps_), "",
       "steps taken again, shorter, because their solve made the fluid too fast for them or its move would "
       "have compressed it more than twice the tolerance",
       true},
      {"predicted_density_error_pct", 100.0 * lastPredictedError_, "%",
       "mean predicted compression at the end of the last density solve", true},
      {"time_step", lastDt_, "s", "the last step", true}};
  this->appendSolidDiagnostics(d);
  return d;
}

// --- the passes ------------------------------------------------------------------------------

// The Jacobi factor alpha_i = rho_i / (|sum_j m_j grad W_ij|^2 + sum_j |m_j grad W_ij|^2) is
// rho_i over the diagonal A_ii of the solves' operator (A = D G in q = kappa / rho, the density
// rate of the pressure acceleration) when every neighbour carries its own kappa. A wall ghost
// carries its particle's kappa and moves with its particle's mirrored velocity, so next to a
// wall the true diagonal has the terms of i's own images (in i's sums and in its neighbours')
// and of the ghosts of i's neighbours: with them the sum above underestimates A_ii by 14-42 %
// (measured against a probe, q = 1 at i alone, through the passes: they agree to 6 digits), i.e.
// the one-sided Jacobi over-relaxes there by up to 1.7 x, overshoots at an impact and cannot take
// it back within the step: particles were flung from the walls at 15-22 m/s in the 3D benchmark
// dam break (physical speeds there are below 9 m/s), and the CFL step shrank with them (894
// steps for 1 s at spacing 4 cm; 512 with the exact diagonal). So for the particles that see
// ghosts alpha_i = rho_i / A_ii, with
//   A_ii = S_i.c_i - sum_j c_j.(m_j grad W_ij) - sum_ghosts k (sign_k c_src(k)).g_ik,
//   S_i = sum over neighbours and ghosts of m grad W,  c_i = S_i + (i's own images' g),
//   c_s = d(G q)_s / d q_i = [s neighbour of i] m_i grad W_si + (the g of s's ghosts that image i).
// (Tried before with the resting column alone, where the over-relaxation speeds convergence:
// 27.6 -> 37.8 iterations a step in 3D; the impacts were not measured then.)
template <int D>
requires SupportedDim<D>
template <class K>
void DfsphSolver<D>::wallFactors(const K& Wk) {
  auto& P = this->particles_;
  const std::span<const Vec<D>> x = P.position;
  const auto& nbrs = this->neighbors_;
  const Real h = this->common_.supportRadius;
  Real hPow = h;
  for (int k = 0; k < D; ++k) hPow *= h;
  // direct_s = m_i grad W(x_s - x_i): the coefficient of q_i in (G q)_s where i is s's neighbour
  auto direct = [&](std::size_t s, std::size_t i) {
    const Vec<D> r = x[s] - x[i];
    const Real d = glm::length(r);
    return d > 0 && d < h ? (P.mass[i] * Wk.derivative(d) / d) * r : Vec<D>(0);
  };
  withPairGradients([&](const auto& pairs) {
    parallelFor(this->ownedCount(), [&](std::size_t i) {
      const std::uint32_t g0 = ghostBegin_[i], g1 = ghostBegin_[i + 1];
      if (g1 == g0) return;
      const Vec<D> xi = x[i];
      const std::span<const std::uint32_t> js = nbrs.of(i);
      const auto grad = pairs(nbrs.rangeOf(i));
      Vec<D> S(0), own(0);
      double a = 0;
      for (std::size_t k = 0; k < js.size(); ++k) {
        const Vec<D> g = grad(k, xi, x[js[k]]);
        S += g;
        a += static_cast<double>(P.mass[i] / P.mass[js[k]]) * dot<D>(g, g);  // -(m_i grad W_ji).(m_j grad W_ij)
      }
      for (std::uint32_t k = g0; k < g1; ++k) {
        S += ghostPairs_[k].g;
        if (ghostPairs_[k].source == i) own += ghostPairs_[k].g;
      }
      // a solid's sample: in i's sum, and in i's own term with the share of kappa_i in its kappa_b
      for (std::uint32_t k = sampleBegin_[i]; k < sampleBegin_[i + 1]; ++k)
        S += samplePairs_[k].g, own += samplePairs_[k].share * samplePairs_[k].g;
      const Vec<D> ci = S + own;
      a += dot<D>(S, ci);
      // T_si, the g of s's ghosts that image i, from i's own list: the ghost of i that s sees is the
      // mirror of the ghost of s that i sees, g_s = -(m_i / m_s) sign * g_i
      auto imagesOfIAt = [&](std::uint32_t s) {
        Vec<D> t(0);
        for (std::uint32_t k = g0; k < g1; ++k)
          if (ghostPairs_[k].source == s) t += ghostPairs_[k].sign * ghostPairs_[k].g;
        return -(P.mass[i] / P.mass[s]) * t;
      };
      for (std::uint32_t k = g0; k < g1; ++k) {
        const GhostPair& G = ghostPairs_[k];
        if (G.source == i) {
          a -= dot<D>(G.sign * ci, G.g);
          continue;
        }
        const Vec<D> T = imagesOfIAt(G.source), d = direct(G.source, i);
        // the neighbour term of s, once per source: -(T_si).(m_s grad W_is)
        bool first = true;
        for (std::uint32_t l = g0; l < k && first; ++l) first = ghostPairs_[l].source != G.source;
        if (first && lengthSquared<D>(d) > 0) a -= dot<D>(T, -(P.mass[G.source] / P.mass[i]) * d);
        a -= dot<D>(G.sign * (d + T), G.g);
      }
      const Real eps = Real(1e-6) * (P.mass[i] / hPow) * (P.mass[i] / hPow);
      factor_[i] = a > eps ? static_cast<Real>(P.density[i] / a) : Real(0);
    });
  });
}

template <int D>
requires SupportedDim<D>
void DfsphSolver<D>::densityAndFactors() {
  withKernelAndWalls([&](const auto& k, const auto& w) {
    countGhosts(w);
    if (!this->solidWalls_.empty()) sampleWeightPass(k);
    densityPass(k);
    wallFactors(k);
  });
  rateFresh_ = true;
  auto& P = this->particles_;
  lastError_ = this->measureDensityError(selectBuffer_);
  predictionGap_ = lastError_.mean - lastPredictedError_;
  this->checkFinite(kStageNames[kDensity], "density", &P.density, nullptr);
  if (auto* d = this->decomposition_) {
    // the passes read the neighbours' density (and 1 / rho): the ghosts get their owners'
    d->refresh(P.density);
    for (std::size_t g = this->ownedCount(); g < P.size(); ++g) invRho_[g] = Real(1) / P.density[g];
  }
}

template <int D>
requires SupportedDim<D>
template <class K>
void DfsphSolver<D>::sampleWeightPass(const K& Wk) {
  // Adami et al. (2012), eq. 27 over kappa = p / rho (the fluid's density taken as the wall's):
  // kappa_w = sum_f kappa_f W_wf / sum_f W_wf + (g - a_w).sum_f (x_w - x_f) W_wf / sum_f W_wf.
  // The first sum changes with every iteration (sampleKappaPass); its weights and the second, a
  // fixed part, are found here, once a step. The hydrostatic part is taken where it is positive
  // (below the fluid; a sample above it, at a free surface along a wall or under a ceiling, keeps
  // the fluid's kappa, so that no wall pulls).
  const auto& Wl = this->solidWalls_;
  sampleShepard_.resize(Wl.size());
  sampleHydrostatic_.resize(Wl.size());
  sampleKappa_.resize(Wl.size());
  parallelFor(Wl.size(), [&](std::size_t w) {
    Real sumW = 0;
    Vec<D> sumRW(0);
    this->forEachFluidAround(Wl.position[w], [&](std::size_t, const NeighborInfo<D>& nb) {
      const Real W = Wk.value(nb.distance);
      sumW += W;
      sumRW += W * nb.radiusVector;
    });
    sampleShepard_[w] = sumW > 0 ? Real(1) / sumW : Real(0);
    sampleHydrostatic_[w] =
        sumW > 0 ? std::max(dot<D>(this->gravity_ - Wl.wallAcceleration[w], sumRW) / sumW, Real(0)) : Real(0);
  });
}

template <int D>
requires SupportedDim<D>
template <class K>
void DfsphSolver<D>::sampleKappaPass(const K& Wk, const std::vector<Real>& kappa) {
  // the fluid's part of each sample's kappa_w (sampleWeightPass), from the kappa being applied
  const auto& Wl = this->solidWalls_;
  parallelFor(Wl.size(), [&](std::size_t w) {
    Real sum = 0;
    this->forEachFluidAround(
        Wl.position[w], [&](std::size_t f, const NeighborInfo<D>& nb) { sum += kappa[f] * Wk.value(nb.distance); });
    sampleKappa_[w] = sum * sampleShepard_[w];
  });
}

template <int D>
requires SupportedDim<D>
template <class W>
void DfsphSolver<D>::countGhosts(const W& walls) {
  auto& P = this->particles_;
  const std::size_t n = this->ownedCount();
  const std::span<const Vec<D>> x = P.position;
  ghostBegin_.assign(n + 1, 0);
  sampleBegin_.assign(n + 1, 0);
  const auto& Wl = this->solidWalls_;
  // the ghosts once a step, for the density pass and the viscosity pass (at the same positions)
  this->listGhosts(walls);
  parallelFor(n, [&](std::size_t i) {
    std::uint32_t c = 0, b = 0;
    this->forEachListedGhost(
        i, [&](const BoundaryImage<D>&, std::size_t, const NeighborInfo<D>& nb) { c += nb.distance > 0; });
    Wl.forEachNeighbor(x[i], [&](const NeighborInfo<D>& nb) { b += nb.distance > 0; });
    ghostBegin_[i + 1] = c;
    sampleBegin_[i + 1] = b;
  });
  for (std::size_t i = 0; i < n; ++i) ghostBegin_[i + 1] += ghostBegin_[i], sampleBegin_[i + 1] += sampleBegin_[i];
  ghostPairs_.resize(ghostBegin_[n]);
  samplePairs_.resize(sampleBegin_[n]);
}

template <int D>
requires SupportedDim<D>
template <class K>
void DfsphSolver<D>::densityPass(const K& Wk) {
  auto& P = this->particles_;
  const std::span<const Vec<D>> x = P.position;
  const auto& nbrs = this->neighbors_;
  const Real h = this->common_.supportRadius;
  Real hPow = h;  // h^(D+1): |m grad W| ~ m / h^(D+1)
  for (int k = 0; k < D; ++k) hPow *= h;
  const Real mb = sampleMass_;
  // what is kept per pair (pair_cache): the vectors, or the factors; the other's memory freed
  const PairCache mode = params_.pairCache;
  const bool vectors =
      mode == PairCache::Vectors || (mode == PairCache::Auto && nbrs.totalNeighbors() <= kAutoVectorPairs);
  if (vectors != pairVectors_) {
    pairGrad_.clear(), pairRg_.clear(), pairFactor_.clear();
    pairGrad_.shrink_to_fit(), pairRg_.shrink_to_fit(), pairFactor_.shrink_to_fit();
    pairVectors_ = vectors;
  }
  if (vectors) {
    const std::size_t blocks = std::max(nbrs.blockCount(), pairGrad_.size());
    pairGrad_.resize(blocks), pairRg_.resize(blocks);
    for (std::size_t b = 0; b < nbrs.blockCount(); ++b) {
      pairGrad_[b].resize(nbrs.blockSize(b));
      pairRg_[b].resize(nbrs.blockSize(b));
    }
  } else {
    pairFactor_.resize(std::max(nbrs.blockCount(), pairFactor_.size()));
    for (std::size_t b = 0; b < nbrs.blockCount(); ++b) pairFactor_[b].resize(nbrs.blockSize(b));
  }
  const std::vector<Vec<D>>& wallVelocity = this->solidWalls_.wallVelocity;
  parallelFor(this->ownedCount(), [&](std::size_t i) {
    const Vec<D> xi = x[i], vi = P.velocity[i];
    Real rho = P.mass[i] * Wk.selfValue();
    Vec<D> sumF(0);
    Real sumSq = 0;
    // the density rate of the velocities the step starts with, term by term as densityRatePass
    // adds it: the divergence solve's first (solve())
    Real rate = 0;
    const auto range = nbrs.rangeOf(i);
    const std::span<const std::uint32_t> js = nbrs.of(i);
    Vec<D>* grad = vectors ? pairGrad_[range.block].data() + range.begin : nullptr;
    Real* rg = vectors ? pairRg_[range.block].data() + range.begin : nullptr;
    Real* factors = vectors ? nullptr : pairFactor_[range.block].data() + range.begin;
    std::size_t count = js.size();
    // a fluid neighbour j's terms of the sums: m_j W_ij and g = m_j grad W_ij
    const auto addPair = [&](std::uint32_t j, Real mW, const Vec<D>& g) {
      rho += mW;
      sumF += g;
      sumSq += dot<D>(g, g);
      rate += dot<D>(vi - P.velocity[j], g);
    };
    std::size_t k0 = 0;
#if SPH_SSE2_EXACT
    if constexpr (std::is_same_v<K, CubicSplineKernel<D>> && std::is_same_v<Real, float>) {
      if (vectors) {
        // Four pairs at a time: |r|, W, W', the factor and the vector of each pair with the
        // scalar loop's operations (CubicSplineKernel::valueAndDerivative4), then the sums
        // below in the same order: the same bits.
        for (; k0 + 4 <= js.size(); k0 += 4) {
          const Offsets4<D> o = offsets4<D>(xi, x, js.data() + k0);
          const __m128 rx = o.rx, ry = o.ry, d2 = o.d2;
          [[maybe_unused]] const __m128 rz = o.rz;
          const __m128 d = _mm_sqrt_ps(d2);
          __m128 w, dw;
          Wk.valueAndDerivative4(d, w, dw);
          const std::uint32_t* jj = js.data() + k0;
          const __m128 m = _mm_setr_ps(P.mass[jj[0]], P.mass[jj[1]], P.mass[jj[2]], P.mass[jj[3]]);
          const __m128 f = _mm_and_ps(_mm_cmpgt_ps(d, _mm_setzero_ps()), _mm_div_ps(_mm_mul_ps(m, dw), d));
          alignas(16) float mw[4], gx[4], gy[4], gz[4];
          _mm_store_ps(mw, _mm_mul_ps(m, w));
          _mm_store_ps(gx, _mm_mul_ps(f, rx));
          _mm_store_ps(gy, _mm_mul_ps(f, ry));
          if constexpr (D == 3) _mm_store_ps(gz, _mm_mul_ps(f, rz));
          _mm_storeu_ps(rg + k0, _mm_mul_ps(dw, d));
          for (int l = 0; l < 4; ++l) {
            const std::size_t k = k0 + static_cast<std::size_t>(l);
            Vec<D> g;
            g[0] = gx[l], g[1] = gy[l];
            if constexpr (D == 3) g[2] = gz[l];
            grad[k] = g;
            addPair(jj[l], mw[l], g);
          }
        }
      }
    }
#endif
    for (std::size_t k = k0; k < js.size(); ++k) {
      const std::uint32_t j = js[k];
      const Vec<D> r = xi - x[j];
      const Real d = glm::length(r);
      const Real dW = Wk.derivative(d);
      const Real factor = d > 0 ? P.mass[j] * dW / d : Real(0);
      const Vec<D> g = factor * r;
      if (vectors) {
        grad[k] = g;
        rg[k] = dW * d;
      } else {
        factors[k] = factor;
      }
      addPair(j, P.mass[j] * Wk.value(d), g);
    }
    // the ghosts: mirror images beyond the walls, periodic images across the seams; a ghost
    // carries the kappa of the particle it images (the pressure mirrored, as the WCSPH solver's)
    GhostPair* ghost = ghostPairs_.data() + ghostBegin_[i];
    this->forEachListedGhost(i, [&](const BoundaryImage<D>& m, std::size_t j, const NeighborInfo<D>& nb) {
      ++count;
      rho += P.mass[j] * Wk.value(nb.distance);
      if (nb.distance <= 0) return;
      const Vec<D> r = m.linear(nb.radiusVector);
      const Vec<D> g = (P.mass[j] * Wk.derivative(nb.distance) / nb.distance) * r;
      *ghost++ = {static_cast<std::uint32_t>(j), m.sign, g};
      sumF += g;
      sumSq += dot<D>(g, g);
      rate += dot<D>(vi - m.sign * P.velocity[j], g);
    });
    // the solids' samples: static, of a lattice particle's mass, their kappa_b the fluid's
    // around them (Shepard), so kappa_i enters the pair once as i's own and once with its share
    // W_bi / sum_f W_bf of kappa_b (sumB: the diagonal's second term)
    Vec<D> sumB(0);
    SamplePair* sample = samplePairs_.data() + sampleBegin_[i];
    this->solidWalls_.forEachNeighbor(xi, [&](const NeighborInfo<D>& nb) {
      ++count;
      const Real Wb = Wk.value(nb.distance);
      rho += mb * Wb;
      if (!(nb.distance > 0)) return;
      const auto b = static_cast<std::uint32_t>(nb.particleIndex);
      const Vec<D> g = (mb * Wk.derivative(nb.distance) / nb.distance) * nb.radiusVector;
      const Real share = Wb * sampleShepard_[b];
      *sample++ = {b, g, share};
      sumF += g;
      sumB += share * g;
      rate += dot<D>(vi - wallVelocity[b], g);
    });
    P.density[i] = rho;
    rate_[i] = rate;
    count_[i] = static_cast<Real>(count);
    invRho_[i] = Real(1) / rho;
    const Real denom = dot<D>(sumF, sumF + sumB) + sumSq;
    const Real eps = Real(1e-6) * (P.mass[i] / hPow) * (P.mass[i] / hPow);
    factor_[i] = denom > eps ? rho / denom : Real(0);
  });
}

template <int D>
requires SupportedDim<D>
void DfsphSolver<D>::densityRatePass() {
  auto& P = this->particles_;
  const auto& nbrs = this->neighbors_;
  const std::vector<Vec<D>>& wallVelocity = this->solidWalls_.wallVelocity;
  const std::span<const Vec<D>> x = P.position;
  withPairGradients([&](const auto& pairs) {
    parallelFor(this->ownedCount(), [&](std::size_t i) {
      const Vec<D> xi = x[i], vi = P.velocity[i];
      Real rate = 0;
      const std::span<const std::uint32_t> js = nbrs.of(i);
      const auto grad = pairs(nbrs.rangeOf(i));
      for (std::size_t k = 0; k < js.size(); ++k) {
        const std::uint32_t j = js[k];
        rate += dot<D>(vi - P.velocity[j], grad(k, xi, x[j]));
      }
      // a wall's ghost moves with the free-slip image of its particle's velocity
      for (std::uint32_t k = ghostBegin_[i]; k < ghostBegin_[i + 1]; ++k) {
        const GhostPair& G = ghostPairs_[k];
        rate += dot<D>(vi - G.sign * P.velocity[G.source], G.g);
      }
      // a solid's sample moves with its material
      for (std::uint32_t k = sampleBegin_[i]; k < sampleBegin_[i + 1]; ++k)
        rate += dot<D>(vi - wallVelocity[samplePairs_[k].sample], samplePairs_[k].g);
      rate_[i] = rate;
    });
  });
}

template <int D>
requires SupportedDim<D>
void DfsphSolver<D>::pressurePass(std::vector<Real>& kappa, Real dt) {
  auto& P = this->particles_;
  const auto& nbrs = this->neighbors_;
  auto* d = this->decomposition_;
  if (d) d->refresh(kappa);  // the neighbours' kappa of this pass
  // kappa_j / rho_j once per particle: one load per neighbour in the pass below
  kappaOverRho_.resize(P.size());
  parallelFor(P.size(), [&](std::size_t i) { kappaOverRho_[i] = kappa[i] * invRho_[i]; });  // ghosts too
  const std::vector<Real>& kr = kappaOverRho_;
  if (!this->solidWalls_.empty()) this->withSolverKernel([&](const auto& k) { sampleKappaPass(k, kappa); });
  const Real invRho0 = Real(1) / this->common_.restDensity;
  const std::span<const Vec<D>> x = P.position;
  withPairGradients([&](const auto& pairs) {
    parallelFor(this->ownedCount(), [&](std::size_t i) {
      const Vec<D> xi = x[i];
      const Real ki = kr[i];
      Vec<D> acc(0);
      const std::span<const std::uint32_t> js = nbrs.of(i);
      const auto grad = pairs(nbrs.rangeOf(i));
      for (std::size_t k = 0; k < js.size(); ++k) {
        const std::uint32_t j = js[k];
        acc -= (ki + kr[j]) * grad(k, xi, x[j]);
      }
      for (std::uint32_t k = ghostBegin_[i]; k < ghostBegin_[i + 1]; ++k) {
        const GhostPair& G = ghostPairs_[k];
        acc -= (ki + kr[G.source]) * G.g;
      }
      for (std::uint32_t k = sampleBegin_[i]; k < sampleBegin_[i + 1]; ++k)
        acc -= (ki + sampleKappa_[samplePairs_[k].sample] * invRho0) * samplePairs_[k].g;
      P.velocity[i] += dt * acc;
    });
  });
  if (d) d->refresh(P.velocity);  // the next density rate reads the neighbours' new velocities
}

template <int D>
requires SupportedDim<D>
template <class K>
void DfsphSolver<D>::viscosityPass(const K& Wk) {
  auto& P = this->particles_;
  const std::span<const Vec<D>> x = P.position;
  const auto& nbrs = this->neighbors_;
  // the WCSPH solver's Morris viscosity, without artificial viscosity (alpha = 0)
  const Real h = this->common_.supportRadius;
  const auto terms = PairForces<D>::make(h, params_.viscosity, 0, 0, Real(0.01), 0);
  const bool viscous = params_.viscosity > 0;
  const bool solids = !this->solidWalls_.empty();
  const bool solidViscous = solids && viscous && this->wallParams_.slip == WallSlip::NoSlip;
  const Real mb = sampleMass_, invRho0 = Real(1) / this->common_.restDensity;
  const auto sampleMass = [mb](std::size_t) { return mb; };
  parallelFor(this->ownedCount(), [&](std::size_t i) {
    const Vec<D> xi = x[i], vi = P.velocity[i];
    const Real rhoi = P.density[i], invRhoi = invRho_[i];
    Vec<D> acc(0), hydrostatic(0);
    if (viscous) {
      // no artificial viscosity: the Morris term alone, with r.grad W = dW/dr |r| of each pair
      // from the density pass where it kept the vectors (the same bits: |r| there is the sqrt of
      // the same dot product)
      const auto range = nbrs.rangeOf(i);
      const std::span<const std::uint32_t> js = nbrs.of(i);
      const Real* rg = pairVectors_ ? pairRg_[range.block].data() + range.begin : nullptr;
      for (std::size_t k = 0; k < js.size(); ++k) {
        const std::uint32_t j = js[k];
        const Vec<D> r = xi - x[j];
        const Real d2 = dot<D>(r, r);
        if (d2 <= 0) continue;
        Real rgk;
        if (rg) {
          rgk = rg[k];
        } else {
          const Real d = std::sqrt(d2);
          rgk = Wk.derivative(d) * d;
        }
        acc += terms.morris(vi - P.velocity[j], invRhoi, P.mass[j], invRho_[j], d2, rgk);
      }
    }
    this->forEachListedGhost(i, [&](const BoundaryImage<D>& m, std::size_t j, const NeighborInfo<D>& nb) {
      if (nb.distance <= 0) return;
      const Vec<D> r = m.linear(nb.radiusVector);
      const Real dW = Wk.derivative(nb.distance);
      // the ghosts, moving with the wall model's image velocity (free-slip or no-slip)
      if (viscous)
        acc += terms.viscosity(vi, rhoi, invRhoi, P.mass[j], P.density[j], invRho_[j], r, nb.distanceSquared,
                               m.ghostVelocity(P.velocity[j]), r * (dW / nb.distance), dW * nb.distance);
      // The ghost pressure continued hydrostatically to the image point (Adami et al. 2012,
      // eq. 27; the WCSPH solver's ghostFactor): kappa_g = kappa_j + g.(R x_j - x_j), where that
      // step is positive (a floor; a ceiling's ghost keeps kappa_j, so no wall pulls). kappa
      // enters the pressure force linearly, so the step's part is a fixed acceleration, applied
      // once with the pressure-free forces; the solves work on kappa_j alone.
      if (m.reflects) {
        const Real hyd = std::max(dot<D>(this->gravity_, m.reflected(x[j]) - x[j]), Real(0));
        hydrostatic -= (P.mass[j] * hyd * invRho_[j] * Wk.derivative(nb.distance) / nb.distance) * r;
      }
    });
    // a solid's sample: the hydrostatic part of its kappa_b, a fixed acceleration as the ghosts';
    // no-slip, it moves with its material in the viscous terms
    if (solids) {
      for (std::uint32_t k = sampleBegin_[i]; k < sampleBegin_[i + 1]; ++k)
        hydrostatic -= (sampleHydrostatic_[samplePairs_[k].sample] * invRho0) * samplePairs_[k].g;
      if (solidViscous) this->addSolidViscosity(Wk, terms, xi, vi, rhoi, invRhoi, sampleMass, acc);
    }
    if (viscous) P.acceleration[i] += acc;
    P.acceleration[i] += hydrostatic;
  });
  if (solidViscous)
    this->solidViscousReaction(Wk, terms, sampleMass, solidViscousForce_);
  else if (solids)
    solidViscousForce_.assign(this->solidWalls_.size(), Vec<D>(0));
}

template <int D>
requires SupportedDim<D>
template <class K>
void DfsphSolver<D>::solidLoadPass(const K& Wk, Real dt) {
  // The reaction to what the passes above and the solves did to the fluid around each sample w:
  // the pressure force on f from w is -m_f (kappa_f / rho_f + kappa_w / rho0) m_b grad W_fw with
  // the kappas of both solves (the density solve's over the step, the divergence solve's impulse
  // psi = kappa_v dt over the same step: psi / dt) and kappa_w theirs extrapolated to w plus its
  // hydrostatic part; the solid feels minus that, plus the viscous reaction (nb.radiusVector =
  // x_w - x_f)
  auto& P = this->particles_;
  auto& Wl = this->solidWalls_;
  const Real mb = sampleMass_, invDt = Real(1) / dt, rho0 = this->common_.restDensity, invRho0 = Real(1) / rho0;
  if (auto* d = this->decomposition_) {
    // the solves added their last increments to the owned particles' kappa only
    d->refresh(kappa_);
    d->refresh(kappaV_);
  }
  parallelFor(Wl.size(), [&](std::size_t w) {
    Vec<D> own(0), sum(0);
    Real kappaW = 0;
    this->forEachFluidAround(Wl.position[w], [&](std::size_t f, const NeighborInfo<D>& nb) {
      const Real kappaF = kappa_[f] + kappaV_[f] * invDt;
      const Vec<D> g = (P.mass[f] * mb * Wk.derivative(nb.distance) / nb.distance) * nb.radiusVector;
      own += (kappaF * invRho_[f]) * g;
      sum += g;
      kappaW += kappaF * Wk.value(nb.distance);
    });
    kappaW = kappaW * sampleShepard_[w] + sampleHydrostatic_[w];
    Wl.force[w] = -(own + (kappaW * invRho0) * sum) + solidViscousForce_[w];
    Wl.pressure[w] = rho0 * kappaW;  // what the frames' solids write
    Wl.density[w] = rho0;
  });
  this->collectSolidLoads();
}

template <int D>
requires SupportedDim<D>
template <class K>
Real DfsphSolver<D>::movedCompression(const K& Wk, Real dt) {
  // A pair that comes within h during the step is not in the lists: it enters at the kernel's
  // edge, where W is small. The decomposed run's ghosts carry their owners' velocities (the
  // pressure passes refresh them).
  const auto& P = this->particles_;
  const auto& nbrs = this->neighbors_;
  const auto& Wl = this->solidWalls_;
  const std::span<const Vec<D>> x = P.position;
  const Real rho0 = this->common_.restDensity, mb = sampleMass_;
  std::vector<Vec<D>>& moved = movedPosition_;  // x + dt v of every particle (the ghosts too)
  moved.resize(P.size());
  parallelFor(P.size(), [&](std::size_t j) { moved[j] = x[j] + dt * P.velocity[j]; });
  const ExactSum local = parallelSum<ExactSum>(this->ownedCount(), [&](std::size_t i) {
    const Vec<D> xi = moved[i];
    Real rho = P.mass[i] * Wk.selfValue();
    const std::span<const std::uint32_t> js = nbrs.of(i);
    std::size_t k0 = 0;
#if SPH_SSE2_EXACT
    if constexpr (std::is_same_v<K, CubicSplineKernel<D>> && std::is_same_v<Real, float>) {
      // four pairs at a time with the scalar loop's operations (as densityPass), added in order
      for (; k0 + 4 <= js.size(); k0 += 4) {
        __m128 w, dw;
        Wk.valueAndDerivative4(_mm_sqrt_ps(offsets4<D>(xi, moved, js.data() + k0).d2), w, dw);
        const std::uint32_t* jj = js.data() + k0;
        alignas(16) float mw[4];
        _mm_store_ps(mw, _mm_mul_ps(_mm_setr_ps(P.mass[jj[0]], P.mass[jj[1]], P.mass[jj[2]], P.mass[jj[3]]), w));
        rho += mw[0], rho += mw[1], rho += mw[2], rho += mw[3];
      }
    }
#endif
    for (std::size_t k = k0; k < js.size(); ++k) rho += P.mass[js[k]] * Wk.value(glm::length(xi - moved[js[k]]));
    this->forEachListedGhost(i, [&](const BoundaryImage<D>& m, std::size_t j, const NeighborInfo<D>&) {
      rho += P.mass[j] * Wk.value(glm::length(xi - m.image(moved[j])));
    });
    Wl.forEachNeighbor(x[i], [&](const NeighborInfo<D>& nb) {
      const auto b = static_cast<std::size_t>(nb.particleIndex);
      rho += mb * Wk.value(glm::length(xi - (Wl.position[b] + dt * Wl.wallVelocity[b])));
    });
    return ExactSum::of(static_cast<double>(std::max((rho - rho0) / rho0, Real(0))));
  });
  const auto* dec = this->decomposition_;
  const double total = static_cast<double>(this->globalParticleCount());
  return total > 0 ? static_cast<Real>((dec ? dec->sumAll(local) : local).value() / total) : Real(0);
}

// --- the solves ------------------------------------------------------------------------------

template <int D>
requires SupportedDim<D>
int DfsphSolver<D>::solve(bool density, Real dt, Real target) {
  auto& P = this->particles_;
  const std::size_t n = this->ownedCount();
  const auto* dec = this->decomposition_;
  const std::size_t everyone = this->globalParticleCount();
  const Real rho0 = this->common_.restDensity;
  // The density solve's prediction is first order in dt, and the measure counts only
  // compression (max(rho/rho0 - 1, 0) of a density that scatters about the prediction): the
  // mean measured at the next step exceeds the predicted one, so the solve aims below its
  // tolerance by kGapMargin x the last step's gap (at most by half the tolerance). Measured on
  // the 2D resting column: the per-step mean then stays within 0.049-0.052 % for
  // max_density_error 0.05 %.
  const Real tolerance = (density ? params_.maxDensityError : params_.maxDivergenceError) / 100;
  // target >= 0: the density solve goes on from where it stopped (its kappa, the velocities and
  // rate_ as its last iteration left them), to that mean predicted compression
  const bool resume = density && target >= 0;
  const Real eta = resume    ? target
                   : density ? tolerance - std::clamp(kGapMargin * predictionGap_, Real(0), tolerance / 2)
                             : tolerance;
  const int minIt = resume ? 0 : density ? params_.minIterations : params_.minDivergenceIterations;
  const int maxIt = density ? params_.maxIterations : params_.maxDivergenceIterations;
  // The density solve works on kappa = p / rho (m^2/s^2), applied as dv = -dt a(kappa); the
  // divergence solve on psi = kappa_v dt (m^2/s), applied as dv = -a(psi): its velocity change
  // does not depend on the step.
  std::vector<Real>& total = density ? kappa_ : kappaV_;
  const Real apply = density ? dt : Real(1);
  const Real invDt2 = Real(1) / (dt * dt);
  if (everyone == 0) return 0;
  // The divergence solve follows densityAndFactors, whose density pass left rate_ at the density
  // rate of the velocities the step starts with (rateFresh_): its first rate pass would give the
  // same values. Every later one follows a pressure pass, or the predicted velocities.
  bool rateKnown = resume || (!density && rateFresh_);
  rateFresh_ = false;
  auto rates = [&] {
    if (!rateKnown) densityRatePass();
    rateKnown = false;
  };
  if (resume) {
    // nothing to start from: the solve's own state
  } else if (!params_.warmStart) {
    std::fill(total.begin(), total.end(), Real(0));
  } else {
    // Warm start: half the previous step's pressure, only where the fluid is headed for
    // compression (elsewhere a pressure could only push particles apart that nothing stops; the
    // solve's corrections are one-sided). The density solve's kappa corrects an error within its
    // step, so kappa dt^2 carries over to a longer step; to a shorter one kappa carries over as
    // it is: its velocity change dt kappa-gradient then shrinks with the step. (Scaled by
    // (dt_last / dt)^2 there, the impulse of an impact the last step stopped came back ever
    // larger as the steps after it shortened: the 2D bench dam break, 100 rows falling 5 cm onto
    // the floor, blew up at 0.103 s.)
    rates();
    const Real rescale =
        density && lastStepDt_ > 0 ? std::min(Real(1), (lastStepDt_ / dt) * (lastStepDt_ / dt)) : Real(1);
    const Real wf = kWarmStartShare * rescale;
    parallelFor(n, [&](std::size_t i) {
      const bool compressing =
          density ? (P.density[i] - rho0) * errorShare_ + dt * rate_[i] > 0 : rate_[i] > 0 && count_[i] >= fullCount_;
      total[i] = compressing ? wf * total[i] : Real(0);
    });
    pressurePass(total, apply);
  }
  int it = 0;
  Real error = 0;
  while (true) {
    rates();
    // Jacobi (Bender & Koschier 2017, algorithms 2 and 3): each particle's own correction of its
    // predicted compression, one-sided: an expanding particle (the free surface, a splash) gets
    // none, so kappa only grows within a step
    // the mean in an exact sum (exact_sum.hpp): the same bits on any number of ranks, so that
    // every rank, and the serial build, end the solve after the same iteration
    const ExactSum local = parallelSum<ExactSum>(n, [&](std::size_t i) {
      Real raw, err;
      if (density) {
        const Real predicted = rho0 + (P.density[i] - rho0) * errorShare_ + dt * rate_[i];
        err = std::max(predicted - rho0, Real(0));
        raw = (predicted - rho0) * factor_[i] * invDt2;
      } else {
        const Real rate = count_[i] < fullCount_ ? Real(0) : rate_[i];
        err = std::max(rate, Real(0)) * dt;
        raw = rate * factor_[i];
      }
      step_[i] = std::max(raw, Real(0));
      return ExactSum::of(static_cast<double>(err));
    });
    error = static_cast<Real>((dec ? dec->sumAll(local) : local).value() / (static_cast<double>(everyone) * rho0));
    if (it >= minIt && error <= eta) break;
    if (it >= maxIt) {
      ++(density ? unconvergedDensity_ : unconvergedDivergence_);
      break;
    }
    parallelFor(n, [&](std::size_t i) { total[i] += step_[i]; });
    pressurePass(step_, apply);
    ++it;
  }
  if (density) lastPredictedError_ = error;
  return it;
}

template <int D>
requires SupportedDim<D>
int DfsphSolver<D>::divergenceSolve(Real dt) {
  const int it = solve(false, dt);
  this->checkFinite(kStageNames[kDivergence], "velocity", nullptr, &this->particles_.velocity);
  return it;
}

template <int D>
requires SupportedDim<D>
int DfsphSolver<D>::densitySolve(Real dt, Real target) {
  const int it = solve(true, dt, target);
  this->checkFinite(kStageNames[kDensitySolve], "velocity", nullptr, &this->particles_.velocity);
  return it;
}

template <int D>
requires SupportedDim<D>
void DfsphSolver<D>::viscosity() {
  this->withSolverKernel([&](const auto& k) { viscosityPass(k); });
  this->checkFinite(kStageNames[kViscosity], "acceleration", nullptr, &this->particles_.acceleration);
}

template <int D>
requires SupportedDim<D> Real DfsphSolver<D>::timeStep(Real dtCap)
const {
  const auto& P = this->particles_;
  // the moving solids' samples count as particles: a paddle sets the pace before the fluid moves
  const Real vmax = std::max(this->maxSpeed(), this->solidWalls_.maxWallSpeed());
  const Real amax =
      std::sqrt(this->maxOverParticles([&](std::size_t i) { return lengthSquared<D>(P.acceleration[i]); }));
  const Real lambda = this->common_.cflFactor, dx = this->spacing_;
  Real dt = cflTimeStep(lambda, dx, vmax, params_.step.minTimeStep, this->common_.maxTimeStep) * scale_.scale;
  // the force bound, and the explicit viscosity's diffusion bound 0.125 hs^2 / nu (Morris et al. 1997)
  if (amax > 0) dt = std::min(dt, params_.step.forceFactor * std::sqrt(dx / amax));
  const Real hs = this->common_.supportRadius / 2;
  if (params_.viscosity > 0) dt = std::min(dt, Real(0.125) * hs * hs / params_.viscosity);
  dt = std::max(dt, params_.step.minTimeStep);
  if (this->common_.fixedTimeStep > 0) dt = this->common_.fixedTimeStep;
  return std::min(dt, dtCap);
}

template <int D>
requires SupportedDim<D> Real DfsphSolver<D>::nextTimeStep()
const {
  return timeStep(std::numeric_limits<Real>::infinity());
}

template <int D>
requires SupportedDim<D> StepInfo DfsphSolver<D>::step(Real dtCap) {
  if (!initialized_) initialize();
  if (!(dtCap > 0)) throw std::invalid_argument("step: dtCap must be > 0");
  StageClock clock(this->timer_);
  auto& P = this->particles_;
  this->checkFinite(kStageNames[kReset], "position", nullptr, &P.position);
  this->checkFinite(kStageNames[kReset], "velocity", nullptr, &P.velocity);
  // moving solids at the pose of the step's start (after a resume or a clock change)
  auto& Wl = this->solidWalls_;
  if (Wl.moving() && !(Wl.posedAt() == this->time_)) Wl.moveTo(this->time_);
  this->resetAcceleration();
  clock.lap(stageIds_[kReset]);
  this->gridSearch();
  clock.lap(stageIds_[kGrid]);
  densityAndFactors();
  clock.lap(stageIds_[kDensity]);
  if (!(lastDt_ > 0)) lastDt_ = timeStep(std::numeric_limits<Real>::infinity());
  lastDivergenceIterations_ = params_.divergenceSolver ? divergenceSolve(lastDt_) : 0;
  clock.lap(stageIds_[kDivergence]);
  viscosity();
  clock.lap(stageIds_[kViscosity]);
  // A step shortened by the caller (to land on a frame time) corrects only its share of the
  // density error already there: undoing it within a tiny step would take huge velocities.
  Real nominal = timeStep(std::numeric_limits<Real>::infinity());
  Real dt = 0;
  // The step is chosen from the velocities before the solve; a solve that makes the fluid much
  // faster (the jets of an impact) would move it further than its linear prediction holds. Such a
  // step is taken again, from the same velocities and warm start, with the CFL step of the
  // velocities the solve produced.
  const Real reach = kMaxReach * this->common_.cflFactor * this->spacing_;
  for (int attempt = 0;; ++attempt) {
    dt = std::min(nominal, dtCap);
    errorShare_ = dt / nominal;
    const bool retry = attempt < kMaxRetries && dt > params_.step.minTimeStep;
    if (retry) {
      savedVelocity_.assign(P.velocity.begin(), P.velocity.end());
      savedKappa_.assign(kappa_.begin(), kappa_.end());
    }
    parallelFor(this->ownedCount(), [&](std::size_t i) { P.velocity[i] += dt * P.acceleration[i]; });
    if (auto* d = this->decomposition_) d->refresh(P.velocity);
    clock.lap(stageIds_[kPredict]);
    lastDensityIterations_ = densitySolve(dt);
    densityIterations_ += static_cast<std::uint64_t>(lastDensityIterations_);
    clock.lap(stageIds_[kDensitySolve]);
    if (!retry) break;
    Real vmax = this->maxSpeed();
    bool tooFast = vmax * dt > reach;
    if (!tooFast) {
      // The mean compression the move will leave, against the tolerance (a step the caller
      // shortened also leaves (1 - errorShare_) of the compression it started from). Where it
      // is above, the solve goes on, aiming below the tolerance by this step's gap between the
      // move and its prediction; where that gap alone exceeds the tolerance, or the move is still
      // more than kMaxMovedCompression x above, the step is taken again with half the step.
      const Real allowed = std::max(params_.maxDensityError / 100, (1 - errorShare_) * lastError_.mean);
      const auto moved = [&] {
        Real m = 0;
        this->withSolverKernel([&](const auto& k) { m = movedCompression(k, dt); });
        return m;
      };
      Real after = moved();
      bool fixable = true;
      int extra = 0;
      for (; after > allowed && extra < kMaxExtraSolves; ++extra) {
        const Real target = allowed - (after - lastPredictedError_);
        if (!(target > 0)) {
          fixable = false;
          break;
        }
        const int more = densitySolve(dt, target);
        lastDensityIterations_ += more;
        densityIterations_ += static_cast<std::uint64_t>(more);
        after = moved();
      }
      clock.lap(stageIds_[kDensitySolve]);
      if (extra > 0) {
        // the solve's continuation may have made the fluid too fast for the step after all
        vmax = this->maxSpeed();
        tooFast = vmax * dt > reach;
      }
      if (!tooFast && !(after > allowed && (!fixable || after > kMaxMovedCompression * allowed))) break;
    }
    ++rejectedSteps_;
    std::copy(savedVelocity_.begin(), savedVelocity_.end(), P.velocity.begin());
    std::copy(savedKappa_.begin(), savedKappa_.end(), kappa_.begin());
    nominal = std::max(params_.step.minTimeStep,
                       tooFast ? std::min(nominal / 2, this->common_.cflFactor * this->spacing_ / vmax) : nominal / 2);
  }
  // The pressure written: both solves' (p = rho (kappa + psi / dt); the divergence solve's
  // impulse psi acts over this step). The density solve's alone missed the impact pressure the
  // divergence solve takes: Lobovsky's sensor 1 saw the wave arrive at T = 2.619 instead of
  // 2.414 (measured 2.444; low resolution, H/dx = 20).
  if (!Wl.empty()) this->withSolverKernel([&](const auto& k) { solidLoadPass(k, dt); });
  const Real invDt = Real(1) / dt;
  parallelFor(this->ownedCount(), [&](std::size_t i) {
    P.position[i] += dt * P.velocity[i];
    P.pressure[i] = (kappa_[i] + kappaV_[i] * invDt) * P.density[i];
  });
  this->checkFinite(kStageNames[kMove], "position", nullptr, &P.position);
  // moving solids to the pose of the step's end, where the safety net meets them
  if (Wl.moving()) Wl.moveTo(this->time_ + dt);
  clock.lap(stageIds_[kMove]);
  this->checkBoundary();
  clock.lap(stageIds_[kBoundary]);
  divergenceIterations_ += static_cast<std::uint64_t>(lastDivergenceIterations_);
  ++solves_;
  scale_.update(params_.step, lastDensityIterations_);
  lastDt_ = nominal;
  lastStepDt_ = dt;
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

template class DfsphSolver<2>;
template class DfsphSolver<3>;

}  // namespace sph
