#include "sph/scene/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "sph/parallel/parallel_for.hpp"

#include "sph/io/atomic_file.hpp"
#include "sph/io/frame_writers.hpp"
#include "sph/scene/fluid_block.hpp"
#include "sph/scene/probes.hpp"
#include "sph/scene/scene_loader.hpp"
#include "sph/solvers/solver_base.hpp"

namespace sph {

namespace {

template <int D>
Vec<D> toVec(const Vec3d& v) {
  Vec<D> out;
  for (int k = 0; k < D; ++k) out[k] = static_cast<Real>(v[static_cast<std::size_t>(k)]);
  return out;
}

Real r(double v) {
  return static_cast<Real>(v);
}

/// A solver's setup problem as a scene error with the JSON path of the parameter (a key that is
/// a JSON pointer already, "/solids", names a part of the scene outside the solver's section).
SceneError sceneErrorOf(const SceneDesc& s, const SetupError& e) {
  const std::string head = s.name + ": the " + s.solver + " solver cannot be set up:";
  if (!e.problems.empty()) {
    // one problem a line, each at its path (one that names none is the solver section's)
    std::vector<std::string> items;
    for (const auto& p : e.problems) items.push_back(p.starts_with('/') ? p : "/" + s.solver + ": " + p);
    return SceneError(head, items);
  }
  const std::string path = e.key.starts_with('/') ? e.key : "/" + s.solver + (e.key.empty() ? "" : "/" + e.key);
  return SceneError(head, {path + ": " + e.message});
}

}  // namespace

// --- SimulationBase: the schedule ------------------------------------------------------------

std::uint64_t SimulationBase::frameCount() const {
  const double end = endTime(), fps = scene_.fps;
  const double tol = 1e-9 * std::max(1.0, end);
  const std::uint64_t grid = fps > 0 ? static_cast<std::uint64_t>(std::floor(end * fps + 1e-9)) + 1 : 0;
  const bool extraEnd = fps <= 0 || static_cast<double>(grid - 1) / fps < end - tol;
  return grid + (extraEnd ? 1 : 0);
}

double SimulationBase::frameTime(std::uint64_t k) const {
  const double end = endTime(), fps = scene_.fps;
  const std::uint64_t grid = fps > 0 ? static_cast<std::uint64_t>(std::floor(end * fps + 1e-9)) + 1 : 0;
  return k < grid ? static_cast<double>(k) / fps : end;
}

namespace {

/// True when the clock at t has reached frame k (to 1e-9 of the end time: the steps land on the
/// frame times in float).
bool frameReached(const SimulationBase& sim, std::uint64_t k, double t) {
  return t >= sim.frameTime(k) - 1e-9 * std::max(1.0, sim.endTime());
}

/// Reports the frames whose time the clock has reached and moves past them.
void consumeDueFrames(SimulationBase& sim, RunProgress& progress, RunObserver* obs) {
  const std::uint64_t frames = sim.frameCount();
  while (progress.nextFrame < frames && frameReached(sim, progress.nextFrame, sim.time())) {
    if (obs) obs->frame(progress.nextFrame);
    ++progress.nextFrame;
  }
}

/// The step cap of the schedule: the next frame time and the end time (none once past the end).
double scheduleCap(const SimulationBase& sim, const RunProgress& progress, double until) {
  const double tol = 1e-9 * std::max(1.0, sim.endTime());
  const double end = std::min(sim.endTime(), until);
  if (sim.time() >= end - tol) return std::numeric_limits<double>::infinity();
  double cap = end - sim.time();
  if (progress.nextFrame < sim.frameCount()) cap = std::min(cap, sim.frameTime(progress.nextFrame) - sim.time());
  return std::max(cap, tol);
}

}  // namespace

std::uint64_t SimulationBase::framesReachedBy(double t) const {
  // the frame times rise with k (the end frame, when off the grid, comes after the grid's last)
  const std::uint64_t frames = frameCount();
  std::uint64_t k = scene_.fps > 0 ? static_cast<std::uint64_t>(std::max(0.0, std::floor(t * scene_.fps) - 1)) : 0;
  k = std::min(k, frames);
  while (k < frames && frameReached(*this, k, t)) ++k;
  return k;
}

StepInfo SimulationBase::advance() {
  consumeDueFrames(*this, progress_, nullptr);
  const StepInfo info = step(scheduleCap(*this, progress_, std::numeric_limits<double>::infinity()));
  consumeDueFrames(*this, progress_, nullptr);
  return info;
}

RunStatus SimulationBase::run(RunObserver* obs, std::uint64_t maxSteps, double until) {
  const double end = std::min(endTime(), until);
  const std::uint64_t steps0 = stepCount();
  consumeDueFrames(*this, progress_, obs);
  while (!reached(end)) {
    const StepInfo info = step(scheduleCap(*this, progress_, until));
    consumeDueFrames(*this, progress_, obs);
    if (checkpointInterval_ > 0) {
      // (an interval so short that the count would not fit 62 bits, 1e-22 s, writes one every step:
      // the cast overflowed and wrote none)
      const double q = std::floor(time() / checkpointInterval_ + 1e-9);
      const std::uint64_t due = q < 4.6e18 ? static_cast<std::uint64_t>(q) : progress_.checkpointsWritten + 1;
      if (due > progress_.checkpointsWritten && !finished()) {
        progress_.checkpointsWritten = due;
        if (obs) obs->checkpoint(due);
      }
    }
    if (obs) obs->stepped(info);
    if (obs && obs->stopRequested()) return RunStatus::Stopped;
    if (maxSteps > 0 && stepCount() - steps0 >= maxSteps) return RunStatus::StepLimit;
  }
  return RunStatus::Finished;
}

std::string SimulationBase::probeCsv() const {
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

std::string SimulationBase::solidForceCsv() const {
  if (scene_.solids.empty()) return "";
  std::string out = dimension() == 2 ? "t,solid,fx,fy,tz\n" : "t,solid,fx,fy,fz,tx,ty,tz\n";
  char b[32];
  for (const auto& row : solidForceRows_) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i == 1)
        std::snprintf(b, sizeof b, ",%.0f", row[i]);  // the solid's index
      else
        std::snprintf(b, sizeof b, "%s%.9g", i ? "," : "", row[i]);
      out += b;
    }
    out += "\n";
  }
  return out;
}

void SimulationBase::setSeriesState(SeriesState s) {
  probeRows_ = std::move(s.probeRows);
  solidForceRows_ = std::move(s.solidForceRows);
  solidImpulse_ = std::move(s.solidImpulse);
  solidSpan_ = s.solidSpan;
  nextLoadFrame_ = 0;  // found again from the next step's start
  nextProbe_ = 0;
  if (!probeRows_.empty()) nextProbe_ = nextProbeAfter(probeRows_.back().front());
}

double SimulationBase::nextProbeAfter(double t) const {
  const double dt = scene_.probeInterval;
  return dt > 0 ? (std::floor(t / dt + 1e-9) + 1) * dt : 0;
}

void SimulationBase::accumulateSolidLoads(const std::vector<SolidLoad>& loads, double before, double dt) {
  if (loads.empty()) return;
  if (solidImpulse_.size() != loads.size()) solidImpulse_.assign(loads.size(), SolidLoad{});
  if (nextLoadFrame_ == 0) {
    // the first frame after the start of this step (frame 0 is at t = 0 and ends no interval)
    nextLoadFrame_ = 1;
    while (nextLoadFrame_ < frameCount() && frameTime(nextLoadFrame_) <= before + 1e-9 * std::max(1.0, before))
      ++nextLoadFrame_;
  }
  for (std::size_t s = 0; s < loads.size(); ++s)
    for (int k = 0; k < 3; ++k) {
      solidImpulse_[s].force[k] += dt * loads[s].force[k];
      solidImpulse_[s].torque[k] += dt * loads[s].torque[k];
    }
  solidSpan_ += dt;
  if (nextLoadFrame_ >= frameCount() || !reached(frameTime(nextLoadFrame_)) || !(solidSpan_ > 0)) return;
  const int D = dimension();
  for (std::size_t s = 0; s < loads.size(); ++s) {
    std::vector<double> row{time(), static_cast<double>(s)};
    for (int k = 0; k < D; ++k) row.push_back(solidImpulse_[s].force[k] / solidSpan_);
    for (int k = D == 2 ? 2 : 0; k < 3; ++k) row.push_back(solidImpulse_[s].torque[k] / solidSpan_);
    solidForceRows_.push_back(std::move(row));
  }
  solidImpulse_.assign(loads.size(), SolidLoad{});
  solidSpan_ = 0;
  while (nextLoadFrame_ < frameCount() && reached(frameTime(nextLoadFrame_))) ++nextLoadFrame_;
}

// --- Simulation<D> ---------------------------------------------------------------------------

template <int D>
Simulation<D>::Simulation(SceneDesc sc) : SimulationBase(std::move(sc)) {
  if (scene_.dimension != D)
    throw SceneError("Simulation<" + std::to_string(D) + ">: the scene has dimension " +
                     std::to_string(scene_.dimension));
  if (!scene_.solverParams)
    throw SceneError(scene_.name + ": the scene has no solver parameters (not from the loader?)");
  solver_ = scene_.solverEntry().template make<D>(scene_.template solverSetup<D>(), *scene_.solverParams);
  // a solid too small for the lattice gets no boundary particles: fluid would pass through it
  const auto* base = dynamic_cast<const SolverBase<D>*>(solver_.get());
  const std::vector<std::size_t> shells = base ? base->solidWalls().countPerSolid() : std::vector<std::size_t>{};
  for (std::size_t s = 0; s < shells.size(); ++s)
    if (shells[s] == 0)
      throw SceneError(
          scene_.name + ": invalid scene (1 problem):",
          {"/solids/" + std::to_string(s) + ": has no boundary particles: it is too small for the particle spacing " +
           formatNumber(scene_.particleSpacing) + " m (make it larger or the spacing smaller)"});
  const CommonParams& common = solver_->common();
  auto& P = solver_->particles();
  std::size_t total = 0;
  for (auto c : countBlockParticles(scene_)) total += c;
  P.reserve(total);
  std::vector<Solid<D>> solids;
  for (const auto& sd : scene_.solids) solids.push_back(sd.template solid<D>());
  for (const auto& b : scene_.fluids) {
    const std::size_t first = P.size();
    if (b.shape == FluidBlockDesc::Shape::Box)
      addFluidBox<D>(P, toVec<D>(b.min), toVec<D>(b.max), r(b.spacing), common.restDensity, toVec<D>(b.velocity));
    else if (b.shape == FluidBlockDesc::Shape::Solid)
      addFluidSolid<D>(P, *b.template solid<D>(), toVec<D>(scene_.domainMin), r(b.spacing), common.restDensity,
                       toVec<D>(b.velocity));
    else
      addFluidSphere<D>(P, toVec<D>(b.center), r(b.radius), r(b.spacing), common.restDensity, toVec<D>(b.velocity));
    // particles that would start inside a solid (the count is the loader's, SceneDesc)
    if (!solids.empty())
      P.removeIf([&](std::size_t i) {
        return i >= first && !fluidPointFree<D>(solids, P.position[i], r(scene_.particleSpacing));
      });
    // a particle inside the block sums to exactly rho0
    solver_->normalizeLatticeMass(r(b.spacing), first);
  }
  const Real dx = r(scene_.particleSpacing);
  emitMass_ = common.restDensity * cellVolume<D>(dx) / latticeDensitySum<D>(common.kernel, common.supportRadius, dx);
  try {
    if (scene_.hydrostaticStart && !P.empty()) {
      // the free surface: the top of the highest block along -g
      const Vec<D> g = common.template gravityVec<D>();
      const Real gl = glm::length(g);
      if (gl > 0) {
        const Vec<D> up = -g / gl;
        Real top = -std::numeric_limits<Real>::infinity();
        for (const auto& x : P.position) top = std::max(top, dot<D>(x, up));
        solver_->applyHydrostaticInitialState(top + dx / 2);
      }
    }
    // Without emitters the first step would initialise in this very state: do it now, so a setup
    // problem is a scene error before anything runs. (Emitters add the first particles in the
    // first step, and an automatic choice must see them.)
    if (scene_.emitters.empty()) solver_->initialize();
  } catch (const SetupError& e) {
    throw sceneErrorOf(scene_, e);
  }
  // The arrays asked for in the frames exist once the solver has registered its own.
  {
    const auto known = exportableFields(P);
    std::vector<std::string> problems;
    for (std::size_t i = 0; i < scene_.outputFields.size(); ++i)
      if (std::find(known.begin(), known.end(), scene_.outputFields[i]) == known.end()) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        problems.push_back("/output/fields/" + std::to_string(i) + ": no particle array \"" + scene_.outputFields[i] +
                           "\" with the " + scene_.solver + " solver (arrays: " + list + ")");
      }
    if (!problems.empty()) throw SceneError(scene_.name + ": invalid scene:", problems);
  }
  for (const auto& e : scene_.emitters)
    nozzleOffsets_.push_back(nozzleLattice<D>(toVec<D>(e.direction), r(e.radius), dx));
  counters_.layersEmitted.assign(scene_.emitters.size(), 0);
}

template <int D>
void Simulation<D>::emit() {
  const double t = time();
  auto& P = solver_->particles();
  const Real rho0 = solver_->common().restDensity;
  const Real mass = emitMass_;
  const std::size_t before = P.size();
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
  // Decomposed (docs/mpi.md), every rank emits the same layers with the same ids (the emission
  // depends on the time alone, and every rank's next id is the same); rank 0 keeps them and the
  // step's exchange hands them to the ranks whose regions they are in. (Every rank emitted the
  // same count, so all of them recount, or none: no collective in the steps without a layer.)
  Decomposition<D>* d = solver_->decomposition();
  if (d && P.size() != before) {
    if (d->rank() != 0) P.resize(before);
    d->recount(P.size());
  }
}

template <int D>
void Simulation<D>::sink() {
  if (scene_.sinks.empty()) return;
  std::vector<std::pair<Vec<D>, Vec<D>>> boxes;
  for (const auto& s : scene_.sinks) boxes.emplace_back(toVec<D>(s.min), toVec<D>(s.max));
  auto& P = solver_->particles();
  const std::size_t removed = P.removeIf([&](std::size_t i) {
    const Vec<D>& x = P.position[i];
    for (const auto& [lo, hi] : boxes) {
      bool in = true;
      for (int k = 0; k < D && in; ++k) in = x[k] >= lo[k] && x[k] <= hi[k];
      if (in) return true;
    }
    return false;
  });
  // decomposed, each rank removes its own particles; the count is over all ranks (exact: an integer)
  Decomposition<D>* d = solver_->decomposition();
  counters_.particlesRemoved += d ? static_cast<std::size_t>(d->sumAll(static_cast<double>(removed))) : removed;
  if (d) d->recount(P.size());
}

template <int D>
StepInfo Simulation<D>::step(double dtCap) {
  emit();
  const double before = time();
  StepInfo info;
  try {
    info = solver_->step(std::isfinite(dtCap) ? r(dtCap) : std::numeric_limits<Real>::infinity());
  } catch (const SetupError& e) {
    throw sceneErrorOf(scene_, e);
  }
  counters_.maxCompression = std::max(counters_.maxCompression, static_cast<double>(info.maxCompression));
  counters_.maxMeanCompression = std::max(counters_.maxMeanCompression, static_cast<double>(info.meanCompression));
  counters_.maxP99Compression = std::max(counters_.maxP99Compression, static_cast<double>(info.p99Compression));
  // The guards. A density above 11 rho0 means particles piled onto one another: a particle
  // whose neighbours all sat on it would reach about 6 rho0 in 2D and 10 rho0 in 3D (the cubic
  // spline at h = 2 dx: m W(0) = 0.45 / 0.32 rho0, 12 / 30 neighbours); a run that gets there
  // has lost its particles' spacing (a shift of 1e6 x its usual size reached 1e19 rho0 and
  // went on finite, with exit 0).
  if (info.maxCompression > kCollapsedCompression) {  // (NaN: the stages' finite checks name it)
    char b[200];
    std::snprintf(b, sizeof b,
                  "particles collapsed onto one another (max density %.3g x the rest density, above the limit %.3g x)",
                  1 + static_cast<double>(info.maxCompression), 1 + kCollapsedCompression);
    throw DivergenceError("guard", b, time(), stepCount());
  }
  // A particle faster than the solver's limit (WCSPH: 20 c0) has been flung out by a blow-up
  // that has not reached infinity yet.
  const Real limit = solver_->speedLimit();
  if (!(info.maxSpeed <= limit)) {
    char b[160];
    std::snprintf(b, sizeof b, "particles flung out (max speed %.6g m/s > the %s solver's limit %.6g m/s)",
                  static_cast<double>(info.maxSpeed), std::string(solver_->name()).c_str(), static_cast<double>(limit));
    throw DivergenceError("guard", b, time(), stepCount());
  }
  // A step too short to move the clock (accelerations so large, e.g. a gravity of 1e30 m/s^2,
  // that the time step underflows) would repeat for ever.
  if (!(time() > before)) {
    char b[160];
    std::snprintf(b, sizeof b, "no progress: the %s solver's time step (%.3g s) does not advance the clock from %.9g s",
                  std::string(solver_->name()).c_str(), static_cast<double>(info.dt), before);
    throw DivergenceError("guard", b, time(), stepCount());
  }
  if (!scene_.solids.empty()) accumulateSolidLoads(solver_->solidLoads(), before, time() - before);
  sink();
  if (!scene_.probes.empty() && time() >= nextProbe_ - 1e-12 * std::max(1.0, nextProbe_)) sampleProbes();
  return info;
}

template <int D>
void Simulation<D>::sampleProbes() {
  const auto& P = solver_->particles();
  const Real h = solver_->common().supportRadius, dx = r(scene_.particleSpacing);
  const KernelType kernel = solver_->common().kernel;
  std::vector<double> row{time()};
  const Decomposition<D>* d = solver_->decomposition();
  for (const auto& q : scene_.probes) {
    const Vec<D> x = toVec<D>(q.position);
    const bool pressure = q.kind == ProbeDesc::Kind::Pressure;
    const auto read = [&](const ParticleSet<D>& from) {
      if (pressure) return probePressure<D>(from, x, h, kernel);
      return q.kind == ProbeDesc::Kind::WettedHeight ? probeWettedHeight<D>(from, x, h, dx, kernel)
                                                     : probeWaterHeight<D>(from, x, h, dx, kernel);
    };
    if (!d) {
      row.push_back(read(P));
      continue;
    }
    // Decomposed (docs/mpi.md): every rank gets the particles the probe reads, from all ranks,
    // sorted by id, and reads them as the serial build reads its whole set (in index order, which
    // is the id order with numerics.reorder_interval=0): the same terms in the same order. The
    // selection is a superset (1 % wider than h, within h of the point; of the line for a gauge);
    // the probe applies its own test.
    const double reach = 1.01 * double(h), reach2 = reach * reach;
    const int dims = pressure ? D : D - 1;
    std::vector<std::size_t> near;
    for (std::size_t j = 0; j < P.size(); ++j) {
      double d2 = 0;
      for (int k = 0; k < dims; ++k) {
        const double e = double(x[k]) - double(P.position[j][k]);
        d2 += e * e;
      }
      if (d2 < reach2) near.push_back(j);
    }
    const ParticleSet<D> those = d->allGather(P, near);
    row.push_back(read(those));
  }
  probeRows_.push_back(std::move(row));
  nextProbe_ = nextProbeAfter(time());
}

template <int D>
std::vector<FieldView> Simulation<D>::fields() {
  auto& P = solver_->particles();
  std::vector<FieldView> out;
  const std::size_t n = P.size();
  P.forEachField([&](const char* name, auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    FieldView f;
    f.name = name;
    f.data = v.data();
    f.count = n;
    if constexpr (std::is_same_v<T, ParticleId>) {
      f.type = FieldView::Type::U64;
    } else if constexpr (std::is_same_v<T, Real>) {
      f.type = FieldView::Type::Float;
    } else {
      f.type = FieldView::Type::Float;
      f.components = D;
    }
    out.push_back(std::move(f));
  });
  for (const auto& s : P.scalarFields())
    if (s->role == FieldRole::Scratch) out.push_back({s->name, s->data.data(), n, 1, FieldView::Type::Float, false});
  for (const auto& s : P.vectorFields())
    if (s->role == FieldRole::Scratch) out.push_back({s->name, s->data.data(), n, D, FieldView::Type::Float, false});
  return out;
}

template <int D>
std::vector<ParamRef> Simulation<D>::params() {
  detail::RefCollector c;
  solver_->describeParams(c);
  return std::move(c.refs);
}

std::string summaryJson(const SimulationBase& sim, const RunStats& st) {
  const SceneDesc& scene = sim.scene();
  nlohmann::json j;
  j["scene"] = scene.name;
  j["dimension"] = sim.dimension();
  j["solver"] = std::string(sim.solverName());
  j["particles"] = sim.particleCount();
  j["steps"] = st.steps;
  j["total_steps"] = sim.stepCount();
  j["sim_time"] = sim.time();
  j["wall_time_s"] = st.wallSeconds;
  j["particle_steps_per_s"] = st.wallSeconds > 0 ? st.particleSteps / st.wallSeconds : 0.0;
  j["mean_density_error_pct"] = 100 * sim.counters().maxMeanCompression;
  j["p99_density_error_pct"] = 100 * sim.counters().maxP99Compression;
  j["max_density_error_pct"] = 100 * sim.counters().maxCompression;
  j["output_dir"] = st.outputDir.empty() ? nlohmann::json(nullptr) : nlohmann::json(st.outputDir);
  j["frames"] = st.frames;
  j["formats"] = scene.formats;
  j["threads"] = numThreads();
  j["particles_emitted"] = sim.counters().particlesEmitted;
  j["particles_removed"] = sim.counters().particlesRemoved;
  if (!scene.solids.empty()) {
    std::size_t dropped = 0;
    for (auto n : scene.blockParticlesInSolids) dropped += n;
    j["solids"] = scene.solids.size();
    j["particles_dropped_in_solids"] = dropped;
  }
  nlohmann::json d = nlohmann::json::object();
  for (const auto& x : sim.diagnostics()) d[x.key] = x.value;
  j["solver_diagnostics"] = d;
  return j.dump();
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
  const SceneDesc s =
      parseScene(defaultSceneText(), "built-in default scene (scenes/dam_break_2d.json)", overrides, "dam_break_2d");
  checkMemory(s);
  return makeSimulation(s);
}

// --- particles added and removed between steps, one frame on demand (the Python package) ----

template <int D>
std::vector<ParticleId> Simulation<D>::addParticles(std::span<const Real> positions, std::span<const Real> velocities) {
  const auto str = [](std::size_t v) { return std::to_string(v); };
  if (positions.size() % D != 0)
    throw std::invalid_argument("addParticles: " + str(positions.size()) + " position values are not " +
                                std::to_string(D) + " per particle");
  if (velocities.size() != positions.size())
    throw std::invalid_argument("addParticles: " + str(positions.size() / D) + " positions but " +
                                str(velocities.size()) + " velocity values (want " + std::to_string(D) +
                                " per particle)");
  const std::size_t n = positions.size() / D;
  const Domain<D>& box = solver_->domain();
  const auto tuple = [](auto&& component) {  // "(x, y[, z])"
    std::string t = "(";
    for (int k = 0; k < D; ++k) t += (k ? ", " : "") + formatNumber(static_cast<double>(component(k)));
    return t + ")";
  };
  const auto point = [&](std::span<const Real> v, std::size_t i) { return tuple([&](int k) { return v[i * D + k]; }); };
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < D; ++k) {
      const Real x = positions[i * D + k], v = velocities[i * D + k];
      if (!std::isfinite(x) || !std::isfinite(v))
        throw std::invalid_argument(
            "addParticles: particle " + str(i) + " has a non-finite " +
            (std::isfinite(x) ? "velocity " + point(velocities, i) : "position " + point(positions, i)));
      if (!(x >= box.min[k] && x <= box.max[k]))
        throw std::invalid_argument("addParticles: particle " + str(i) + " at " + point(positions, i) +
                                    " is outside the domain " + tuple([&](int c) { return box.min[c]; }) + " .. " +
                                    tuple([&](int c) { return box.max[c]; }));
    }
  auto& P = solver_->particles();
  P.reserve(P.size() + n);
  std::vector<ParticleId> ids;
  ids.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    ParticleInit<D> p;
    for (int k = 0; k < D; ++k) {
      p.position[k] = positions[i * D + k];
      p.velocity[k] = velocities[i * D + k];
    }
    p.mass = emitMass_;
    p.density = solver_->common().restDensity;
    ids.push_back(P.add(p));
  }
  return ids;
}

template <int D>
std::size_t Simulation<D>::removeParticles(std::span<const ParticleId> ids) {
  auto& P = solver_->particles();
  if (ids.empty()) return 0;
  std::vector<ParticleId> want(ids.begin(), ids.end());
  std::sort(want.begin(), want.end());
  want.erase(std::unique(want.begin(), want.end()), want.end());
  std::vector<std::uint8_t> found(want.size(), 0);
  std::vector<std::uint8_t> drop(P.size(), 0);
  for (std::size_t i = 0; i < P.size(); ++i) {
    const auto it = std::lower_bound(want.begin(), want.end(), P.id[i]);
    if (it != want.end() && *it == P.id[i]) {
      drop[i] = 1;
      found[static_cast<std::size_t>(it - want.begin())] = 1;
    }
  }
  for (std::size_t j = 0; j < want.size(); ++j)
    if (!found[j])
      throw std::invalid_argument(
          "removeParticles: no particle with id " + std::to_string(want[j]) +
          (want[j] < P.nextId() ? " (removed before)" : " (ids so far are below " + std::to_string(P.nextId()) + ")"));
  return P.removeIf([&](std::size_t i) { return drop[i] != 0; });
}

std::string frameFormatOf(const std::filesystem::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".vtu") return "vtk";
  if (ext == ".ply") return "ply";
  if (ext == ".csv") return "csv";
  return "";
}

void writeFrame(const SimulationBase& sim, const std::filesystem::path& file, const std::string& format) {
  const std::string fmt = format.empty() ? frameFormatOf(file) : format;
  if (fmt != "vtk" && fmt != "ply" && fmt != "csv")
    throw std::invalid_argument(
        format.empty()
            ? "writeFrame: " + file.string() + ": unknown frame format (the name must end in .vtu, .ply or .csv)"
            : "writeFrame: unknown frame format \"" + format + "\" (one of \"vtk\", \"ply\", \"csv\")");
  const FrameData f =
      withDimension(sim, [&](const auto& s) { return frameOf(s.particles(), s.time(), sim.scene().outputFields); });
  writeFileAtomic(file, fmt == "vtk" ? encodeVtu(f) : fmt == "ply" ? encodePly(f) : encodeCsv(f));
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace sph
