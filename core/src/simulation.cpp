#include "sph/scene/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sph/scene/fluid_block.hpp"
#include "sph/scene/probes.hpp"
#include "sph/scene/scene_loader.hpp"

namespace sph {

namespace {

template <int D>
Vec<D> toVec(const Vec3d& v) {
  Vec<D> out;
  for (int k = 0; k < D; ++k) out[k] = static_cast<Real>(v[static_cast<std::size_t>(k)]);
  return out;
}

Real r(double v) { return static_cast<Real>(v); }

}  // namespace

template <int D>
WcsphParams<D> wcsphParamsOf(const SceneDesc& s) {
  WcsphParams<D> p;
  p.restDensity = s.fluids.empty() ? Real(1000) : r(s.fluids.front().restDensity);
  p.supportRadius = r(s.supportRadius);
  p.kernel = kernelTypeOf(s);
  p.density = s.continuityDensity ? DensityMethod::Continuity : DensityMethod::Summation;
  p.densityDiffusion = r(s.densityDiffusion);
  p.backgroundPressure = r(s.backgroundPressure);
  p.equationOfState = s.taitEquation ? EquationOfState::Tait : EquationOfState::Linear;
  p.stiffness = r(s.stiffness);
  p.taitExponent = r(s.taitExponent);
  p.clampNegativePressure = s.clampNegativePressure;
  p.viscosity = r(s.viscosity);
  p.alpha = r(s.alpha);
  p.beta = r(s.beta);
  p.epsilon = r(s.epsilon);
  p.gravity = toVec<D>(s.gravity);
  p.cflFactor = r(s.cflFactor);
  p.fixedTimeStep = r(s.fixedTimeStep);
  p.maxTimeStep = r(s.maxTimeStep);
  p.reorderInterval = s.reorderInterval;
  p.checkFinite = s.checkFinite;
  return p;
}

template <int D>
BoxBoundaryParams<D> boxOf(const SceneDesc& s) {
  BoxBoundaryParams<D> b;
  b.min = toVec<D>(s.domainMin);
  b.max = toVec<D>(s.domainMax);
  b.restitution = r(s.restitution);
  b.ghostWalls = s.ghostWalls;
  b.slip = s.noSlip ? WallSlip::NoSlip : WallSlip::FreeSlip;
  for (int k = 0; k < D; ++k) b.periodic[static_cast<std::size_t>(k)] = s.periodic[static_cast<std::size_t>(k)];
  return b;
}

template <int D>
Simulation<D>::Simulation(SceneDesc scene) : scene_(std::move(scene)) {
  if (scene_.dimension != D) throw SceneError("Simulation<" + std::to_string(D) + ">: the scene has dimension " +
                                              std::to_string(scene_.dimension));
  const auto params = wcsphParamsOf<D>(scene_);
  solver_ = std::make_unique<WcsphSolver<D>>(params, boxOf<D>(scene_));
  auto& P = solver_->particles();
  std::size_t total = 0;
  for (auto c : countBlockParticles(scene_)) total += c;
  P.reserve(total);
  for (const auto& b : scene_.fluids) {
    const std::size_t first = P.size();
    if (b.shape == FluidBlockDesc::Shape::Box)
      addFluidBox<D>(P, toVec<D>(b.min), toVec<D>(b.max), r(b.spacing), params.restDensity, toVec<D>(b.velocity));
    else
      addFluidSphere<D>(P, toVec<D>(b.center), r(b.radius), r(b.spacing), params.restDensity, toVec<D>(b.velocity));
    // a particle inside the block sums to exactly rho0
    solver_->normalizeLatticeMass(r(b.spacing), first);
  }
  emitMass_ = params.restDensity * cellVolume<D>(r(scene_.particleSpacing)) / latticeDensitySum<D>(params.kernel, params.supportRadius, r(scene_.particleSpacing));
  if (scene_.hydrostaticStart && !P.empty()) {
    // the free surface: the top of the highest block along -g
    const Vec<D> g = params.gravity;
    const Real gl = glm::length(g);
    if (gl > 0) {
      const Vec<D> up = -g / gl;
      Real top = -std::numeric_limits<Real>::infinity();
      for (const auto& x : P.position) top = std::max(top, dot<D>(x, up));
      solver_->applyHydrostaticInitialState(top + r(scene_.particleSpacing) / 2);
    }
  }
  for (const auto& e : scene_.emitters)
    nozzleOffsets_.push_back(nozzleLattice<D>(toVec<D>(e.direction), r(e.radius), r(scene_.particleSpacing)));
  counters_.layersEmitted.assign(scene_.emitters.size(), 0);
}

template <int D>
void Simulation<D>::emit() {
  const double t = time();
  auto& P = solver_->particles();
  const Real rho0 = solver_->restDensity();
  const Real mass = emitMass_;
  for (std::size_t i = 0; i < scene_.emitters.size(); ++i) {
    const auto& e = scene_.emitters[i];
    const auto& layer = nozzleOffsets_[i];
    if (t < e.start || layer.empty()) continue;
    const double n = static_cast<double>(layer.size());
    const double rate = e.rate > 0 ? e.rate : n * e.speed / scene_.particleSpacing;
    const double interval = n / rate;  // s between layers
    // Layer k leaves the nozzle at t_k = start + k interval, for t_k < stop.
    auto& k = counters_.layersEmitted[i];
    const Vec<D> dir = toVec<D>(e.direction), pos = toVec<D>(e.position);
    while (true) {
      const double tk = e.start + static_cast<double>(k) * interval;
      if (tk > t || tk >= e.stop) break;
      // A layer that should have left earlier in this step has travelled on since.
      const Vec<D> travel = dir * r(e.speed * (t - tk));
      for (const auto& off : layer) {
        ParticleInit<D> p;
        p.position = pos + off + travel;
        p.velocity = dir * r(e.speed);
        p.mass = mass;
        p.density = rho0;
        P.add(p);
      }
      counters_.particlesEmitted += layer.size();
      ++k;
    }
  }
}

template <int D>
void Simulation<D>::sink() {
  if (scene_.sinks.empty()) return;
  std::vector<std::pair<Vec<D>, Vec<D>>> boxes;
  for (const auto& s : scene_.sinks) boxes.emplace_back(toVec<D>(s.min), toVec<D>(s.max));
  auto& P = solver_->particles();
  counters_.particlesRemoved += P.removeIf([&](std::size_t i) {
    const Vec<D>& x = P.position[i];
    for (const auto& [lo, hi] : boxes) {
      bool in = true;
      for (int k = 0; k < D && in; ++k) in = x[k] >= lo[k] && x[k] <= hi[k];
      if (in) return true;
    }
    return false;
  });
}

template <int D>
StepInfo Simulation<D>::step(double dtCap) {
  emit();
  const StepInfo info = solver_->step(std::isfinite(dtCap) ? r(dtCap) : std::numeric_limits<Real>::infinity());
  counters_.maxCompression = std::max(counters_.maxCompression, static_cast<double>(info.maxCompression));
  sink();
  if (!scene_.probes.empty() && time() >= nextProbe_ - 1e-12 * std::max(1.0, nextProbe_)) sampleProbes();
  return info;
}

template <int D>
void Simulation<D>::sampleProbes() {
  const auto& P = solver_->particles();
  const Real h = r(scene_.supportRadius), dx = r(scene_.particleSpacing);
  std::vector<double> row{time()};
  for (const auto& q : scene_.probes) {
    const Vec<D> x = toVec<D>(q.position);
    row.push_back(q.kind == ProbeDesc::Kind::Pressure ? probePressure<D>(P, x, h, solver_->kernelType())
                                                     : probeWaterHeight<D>(P, x, h, dx, solver_->kernelType()));
  }
  probeRows_.push_back(std::move(row));
  const double dt = scene_.probeInterval;
  nextProbe_ = dt > 0 ? (std::floor(time() / dt + 1e-9) + 1) * dt : 0;
}

template <int D>
std::string Simulation<D>::probeCsv() const {
  if (scene_.probes.empty()) return "";
  std::string out = "t";
  for (const auto& q : scene_.probes) out += "," + q.name;
  out += "\n";
  char b[32];
  for (const auto& row : probeRows_) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      std::snprintf(b, sizeof b, "%s%.9g", i ? "," : "", row[i]);
      out += b;
    }
    out += "\n";
  }
  return out;
}

AnySimulation makeSimulation(const SceneDesc& scene) {
  if (scene.dimension == 2) return std::make_unique<Simulation<2>>(scene);
  return std::make_unique<Simulation<3>>(scene);
}

AnySimulation loadSimulation(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  const SceneDesc s = loadSceneFile(file, overrides);
  checkMemory(s);
  return makeSimulation(s);
}

AnySimulation defaultSimulation(const std::vector<std::string>& overrides) {
  const SceneDesc s = parseScene(defaultSceneText(), "built-in default scene (scenes/dam_break_2d.json)", overrides,
                                 "dam_break_2d");
  checkMemory(s);
  return makeSimulation(s);
}

template class Simulation<2>;
template class Simulation<3>;
template WcsphParams<2> wcsphParamsOf<2>(const SceneDesc&);
template WcsphParams<3> wcsphParamsOf<3>(const SceneDesc&);
template BoxBoundaryParams<2> boxOf<2>(const SceneDesc&);
template BoxBoundaryParams<3> boxOf<3>(const SceneDesc&);

}  // namespace sph
