#pragma once
// The runner: a scene's solver plus its emitters, sinks, probes, clock, frame schedule,
// checkpoint cadence and divergence guard. `sphkit run`, `sphkit validate`, the viewer, the
// benchmarks and the Python package all drive runs through it, so the same scene gives the same
// trajectory from every front end.
//
//   sph::AnySimulation sim = sph::loadSimulation("scenes/fountain_3d.json", {"wcsph.alpha=0.05"});
//   sim->run(&observer);                      // frames, checkpoints, guard: as `sphkit run`
//   while (!sim->finished()) sim->advance();  // or step by step, capped at the frame times
//   for (const auto& f : sim->fields()) ...   // the particle arrays, dimension erased
//
// The dimension is chosen once, where the scene is loaded: AnySimulation owns a Simulation<2>
// or a Simulation<3> behind the dimension-free SimulationBase; withDimension() hands code that
// needs the typed arrays the right one.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "sph/scene/scene.hpp"
#include "sph/solvers/solver.hpp"

namespace sph {

/// Counters of a run that checkpoints carry along with the particles.
struct SimulationCounters {
  std::vector<std::uint64_t> layersEmitted;  ///< per emitter
  std::uint64_t particlesEmitted = 0;
  std::uint64_t particlesRemoved = 0;
  double maxCompression = 0;      ///< max (rho - rho0)/rho0 over all steps so far
  double maxMeanCompression = 0;  ///< largest per-step mean of max(rho/rho0 - 1, 0)
  double maxP99Compression = 0;   ///< largest per-step 99th percentile of it
};

/// What a front end measured of a run, for its summary.
struct RunStats {
  std::uint64_t steps = 0;   ///< steps of this run (after a resume: since the resume)
  double wallSeconds = 0;    ///< s
  double particleSteps = 0;  ///< sum over the steps of the particle count
  std::uint64_t frames = 0;  ///< frames written
  std::string outputDir;     ///< "" : no output
};

/// (rho - rho0) / rho0 above which a step is a divergence: particles piled onto one another
/// (Simulation::step).
inline constexpr double kCollapsedCompression = 10;

/// Where a run stands in its schedule (checkpointed with it).
struct RunProgress {
  std::uint64_t nextFrame = 0;  ///< index of the next frame due
  std::uint64_t checkpointsWritten = 0;
};

/// What a front end does at the points of a run's schedule. Every method has a default that
/// does nothing.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /// The state is at frame `index` (time frameTime(index)): write it, draw it, sample it.
  virtual void frame(std::uint64_t index) { (void)index; }
  /// The k-th checkpoint of the cadence is due (after the first step past k x interval).
  virtual void checkpoint(std::uint64_t k) { (void)k; }
  /// After every step: progress bars.
  virtual void stepped(const StepInfo& info) { (void)info; }
  /// Polled after every step: true stops the run there (Ctrl-C).
  virtual bool stopRequested() { return false; }
};

/// One particle array, dimension erased: `count` particles of `components` values of `type`.
struct FieldView {
  enum class Type { Float, U64 };
  std::string name;
  void* data = nullptr;
  std::size_t count = 0;
  int components = 1;       ///< 1 (scalar) or the dimension (vectors)
  Type type = Type::Float;  ///< Float: the build's Real
  bool state = true;        ///< carried between steps (else scratch, recomputed within a step)
};

/// How run() ended.
enum class RunStatus {
  Finished,  ///< the end time (or `until`) was reached
  Stopped,   ///< the observer asked to stop
  StepLimit  ///< the step limit was reached first
};

class SimulationBase {
 public:
  virtual ~SimulationBase() = default;
  virtual int dimension() const = 0;
  const SceneDesc& scene() const { return scene_; }

  // --- clock and schedule ---
  virtual double time() const = 0;
  virtual std::uint64_t stepCount() const = 0;
  virtual std::size_t particleCount() const = 0;
  double endTime() const { return scene_.endTime; }
  void setEndTime(double t) { scene_.endTime = t; }
  /// True once the clock reached the end time (to 1e-9 of it: the steps land on it in float).
  bool finished() const { return reached(endTime()); }
  /// Frames at k / fps up to the end time, plus one at the end when it is not on that grid; with
  /// fps 0 only the end. Frame times also cap the steps, with or without output, so a trajectory
  /// does not depend on the formats written.
  std::uint64_t frameCount() const;
  double frameTime(std::uint64_t k) const;
  /// How many frames of the schedule a run that reached time t has reported: those at or before
  /// t (to the schedule's tolerance). A checkpoint resumes its schedule from there, so that a run
  /// continued to a later end time writes the frames its first end time did not have.
  std::uint64_t framesReachedBy(double t) const;
  /// Changes the frame rate (before the run: it changes the step caps, hence the trajectory).
  void setFps(double fps) { scene_.fps = fps; }
  /// Seconds of simulated time between checkpoints (0: none).
  void setCheckpointInterval(double seconds) { checkpointInterval_ = seconds; }
  const RunProgress& progress() const { return progress_; }
  void setProgress(const RunProgress& p) { progress_ = p; }

  // --- stepping ---
  /// One step: emitters add the layers due by now, the solver advances by at most dtCap
  /// seconds, sinks remove the particles inside them, probes sample. Throws DivergenceError on
  /// NaN/infinity and when a particle is faster than the solver's speed limit.
  virtual StepInfo step(double dtCap = std::numeric_limits<double>::infinity()) = 0;
  /// One step capped at the next frame time and the end time: the steps `run` takes.
  StepInfo advance();
  /// Runs to `until` (default: the end time) along the schedule: frames due (frame 0 first),
  /// checkpoints due, and the observer's stop request, after every step; `maxSteps` > 0 stops
  /// after that many steps. Throws DivergenceError.
  RunStatus run(RunObserver* observer = nullptr, std::uint64_t maxSteps = 0,
                double until = std::numeric_limits<double>::infinity());

  // --- the data, dimension erased (bindings, writers) ---
  /// Every particle array: the built-in ones, then those the solver registered.
  virtual std::vector<FieldView> fields() = 0;
  /// The solver's parameters, to read or change between steps (take effect on the next step).
  virtual std::vector<ParamRef> params() = 0;
  /// Call after changing values through params(): problems ("key: ...") or empty when accepted.
  virtual std::vector<std::string> applyParams() = 0;
  virtual std::vector<Diagnostic> diagnostics() const = 0;
  virtual std::string_view solverName() const = 0;

  const SimulationCounters& counters() const { return counters_; }
  /// For checkpoints: restores the counters.
  void setCounters(const SimulationCounters& c) { counters_ = c; }
  /// The scene's probes sampled so far: one row per sample, the time (s) first, then one value
  /// per probe (Pa, or m of water height). A sample is taken after the first step past each
  /// multiple of the scene's probe interval (after every step when it is 0). Checkpoints carry
  /// them (seriesState), so a resumed run's series starts at t = 0 as the uninterrupted run's.
  const std::vector<std::vector<double>>& probeSamples() const { return probeRows_; }
  /// The samples as CSV (header `t,<probe name>...`, 9 significant digits); "" without probes.
  std::string probeCsv() const;
  /// The loads on the scene's solids so far: at every frame time after t = 0, one row per solid
  /// (t in s, the solid's index in `solids`, force fx fy [fz] in N, torque in N m: tz in 2D, tx
  /// ty tz in 3D, about the solid's reference point, SolidWalls::referencePoint), each the mean
  /// over the steps since the previous frame, weighted by their dt (the impulse over the
  /// interval divided by its length, so that acoustic noise averages out and impulses add up).
  /// In checkpoints with the interval under way, as the probes. Empty without solids.
  const std::vector<std::vector<double>>& solidForceSamples() const { return solidForceRows_; }
  /// The rows as CSV (header `t,solid,fx,fy,tz` in 2D, `t,solid,fx,fy,fz,tx,ty,tz` in 3D,
  /// 9 significant digits); "" without solids.
  std::string solidForceCsv() const;
  /// What a checkpoint keeps of the series: the probe and solid-force rows so far, and the
  /// solid loads' interval under way (its impulses per solid and its length in s).
  struct SeriesState {
    std::vector<std::vector<double>> probeRows, solidForceRows;
    std::vector<SolidLoad> solidImpulse;
    double solidSpan = 0;
  };
  SeriesState seriesState() const { return {probeRows_, solidForceRows_, solidImpulse_, solidSpan_}; }
  /// For checkpoints: restores the series; the next probe sample follows the last row's time as
  /// it did in the run that wrote them.
  void setSeriesState(SeriesState s);

  /// True once the clock is at t, to the schedule's tolerance (1e-9 of t: the steps land on it
  /// in float, a little short).
  bool reached(double t) const { return time() >= t - 1e-9 * std::max(1.0, t); }

 protected:
  explicit SimulationBase(SceneDesc scene) : scene_(std::move(scene)) {}

  SceneDesc scene_;
  SimulationCounters counters_;
  RunProgress progress_;
  double checkpointInterval_ = 0;
  std::vector<std::vector<double>> probeRows_;
  double nextProbe_ = 0;  ///< s, time of the next probe sample
  /// The time of the probe sample after one at t: the next multiple of the probe interval (0 when
  /// the probes sample every step).
  double nextProbeAfter(double t) const;
  /// Adds a step's solid loads (dt s, taken from `before` s) to the running impulses and writes
  /// the rows of solidForceSamples() when the step reached a frame time.
  void accumulateSolidLoads(const std::vector<SolidLoad>& loads, double before, double dt);
  std::vector<std::vector<double>> solidForceRows_;
  std::vector<SolidLoad> solidImpulse_;  ///< N s and N m s since the last row
  double solidSpan_ = 0;                 ///< s covered by solidImpulse_
  std::uint64_t nextLoadFrame_ = 0;      ///< the frame of the next row (0: not yet found)

  // --- particles added and removed between steps, by front ends (the Python package) -------
 public:
  /// Adds particles at `positions` (m) with `velocities` (m/s), dimension() values per particle
  /// one after the other, with the mass of the scene's lattice (latticeParticleMass) and the
  /// rest density; they take part from the next step on. Returns their new ids. Throws
  /// std::invalid_argument, adding nothing, when the sizes differ or are not a multiple of the
  /// dimension, a value is not finite, or a position is outside the domain.
  virtual std::vector<ParticleId> addParticles(std::span<const Real> positions, std::span<const Real> velocities) = 0;
  /// Removes the particles with these ids (in any order, duplicates allowed); returns how many
  /// were removed. Throws std::invalid_argument naming an unknown id, removing nothing.
  virtual std::size_t removeParticles(std::span<const ParticleId> ids) = 0;
  /// ParticleSet::generation(): changes whenever the particle arrays may have moved, been
  /// resized or permuted (adding, removing, the reordering in a step), so a pointer of fields()
  /// taken before is stale once it differs.
  virtual std::uint64_t particleGeneration() const = 0;
};

template <int D>
class Simulation final : public SimulationBase {
 public:
  static constexpr int kDimension = D;
  /// Builds the solver of an already validated scene through the registry and fills the fluid
  /// blocks. Throws SceneError (with the JSON path) when the solver cannot be set up.
  explicit Simulation(SceneDesc scene);

  int dimension() const override { return D; }
  Solver<D>& solver() { return *solver_; }
  const Solver<D>& solver() const { return *solver_; }
  ParticleSet<D>& particles() { return solver_->particles(); }
  const ParticleSet<D>& particles() const { return solver_->particles(); }

  double time() const override { return solver_->time(); }
  std::uint64_t stepCount() const override { return solver_->stepCount(); }
  /// Over all ranks when the solver runs decomposed (docs/mpi.md).
  std::size_t particleCount() const override { return solver_->globalParticleCount(); }
  StepInfo step(double dtCap = std::numeric_limits<double>::infinity()) override;
  std::vector<FieldView> fields() override;
  std::vector<ParamRef> params() override;
  std::vector<std::string> applyParams() override { return solver_->paramsChanged(); }
  std::vector<Diagnostic> diagnostics() const override { return solver_->diagnostics(); }
  std::string_view solverName() const override { return solver_->name(); }
  /// Mass of a particle of the scene's lattice (emitters, blocks added at run time), kg.
  Real latticeParticleMass() const { return emitMass_; }

 private:
  void emit();
  void sink();
  void sampleProbes();

  std::unique_ptr<Solver<D>> solver_;
  std::vector<std::vector<Vec<D>>> nozzleOffsets_;  ///< per emitter: the lattice points of one layer
  Real emitMass_ = 0;                               ///< kg, mass of an emitted particle

  // --- particles added and removed between steps (SimulationBase) ---------------------------
 public:
  std::vector<ParticleId> addParticles(std::span<const Real> positions, std::span<const Real> velocities) override;
  std::size_t removeParticles(std::span<const ParticleId> ids) override;
  std::uint64_t particleGeneration() const override { return solver_->particles().generation(); }
};

using AnySimulation = std::unique_ptr<SimulationBase>;

/// Calls f(Simulation<2>&) or f(Simulation<3>&) for the dimension of `sim`; returns what f returns.
template <class F>
decltype(auto) withDimension(SimulationBase& sim, F&& f) {
  if (sim.dimension() == 2) return f(static_cast<Simulation<2>&>(sim));
  return f(static_cast<Simulation<3>&>(sim));
}
template <class F>
decltype(auto) withDimension(const SimulationBase& sim, F&& f) {
  if (sim.dimension() == 2) return f(static_cast<const Simulation<2>&>(sim));
  return f(static_cast<const Simulation<3>&>(sim));
}

/// The summary of a run as one JSON object (what `sphkit run --json` prints and Python's
/// `sim.summary()` returns): scene, dimension, solver, particles, steps, total_steps, sim_time,
/// wall_time_s, particle_steps_per_s, mean_density_error_pct, p99_density_error_pct,
/// max_density_error_pct, output_dir, frames, formats, threads, particles_emitted,
/// particles_removed, solver_diagnostics.
std::string summaryJson(const SimulationBase& sim, const RunStats& stats);

/// Builds the simulation of a validated scene in its dimension (SceneError if its solver cannot
/// be set up).
AnySimulation makeSimulation(const SceneDesc& scene);
/// Loads, validates (SceneError listing every problem), checks memory and builds.
AnySimulation loadSimulation(const std::filesystem::path& scene, const std::vector<std::string>& overrides = {});
/// The built-in default, scenes/dam_break_2d.json (compiled in).
AnySimulation defaultSimulation(const std::vector<std::string>& overrides = {});

extern template class Simulation<2>;
extern template class Simulation<3>;

// --- one frame on demand (the Python package) --------------------------------------------------

/// The frame format of a file name: "vtk" (.vtu), "ply" or "csv"; "" for another extension.
std::string frameFormatOf(const std::filesystem::path& file);
/// Writes the current particles as one frame in a format of `sphkit run` ("vtk", "ply", "csv";
/// "" : from the file's extension), with the scene's `output.fields`, atomically. Throws
/// std::invalid_argument for an unknown format, std::runtime_error when the file cannot be
/// written.
void writeFrame(const SimulationBase& sim, const std::filesystem::path& file, const std::string& format = "");

}  // namespace sph
