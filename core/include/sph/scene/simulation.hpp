#pragma once
// The runtime of a scene: the solver plus the scene's emitters and sinks and its clock. The
// `sphkit` command and the viewer both drive a run through this object:
//
//   sph::AnySimulation any = sph::loadSimulation("scenes/fountain_3d.json", {"wcsph.alpha=0.05"});
//   std::visit([](auto& sim) {
//     while (!sim->finished()) sim->step();         // emitters add, solver steps, sinks remove
//     auto& p = sim->solver().particles();          // read-only use of the fields
//   }, any);
//
// The dimension is chosen once, here: AnySimulation holds a Simulation<2> or a Simulation<3>.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "sph/scene/scene.hpp"
#include "sph/solvers/wcsph/wcsph_solver.hpp"

namespace sph {

/// Counters of a run that checkpoints carry along with the particles.
struct SimulationCounters {
  std::vector<std::uint64_t> layersEmitted;  ///< per emitter
  std::uint64_t particlesEmitted = 0;
  std::uint64_t particlesRemoved = 0;
  double maxCompression = 0;                 ///< max (rho - rho0)/rho0 over all steps so far
};

template <int D>
class Simulation {
 public:
  /// Builds the solver and fills the fluid blocks of an already validated scene.
  explicit Simulation(SceneDesc scene);

  const SceneDesc& scene() const { return scene_; }
  Solver<D>& solver() { return *solver_; }
  const Solver<D>& solver() const { return *solver_; }
  WcsphSolver<D>& wcsph() { return *solver_; }
  const WcsphSolver<D>& wcsph() const { return *solver_; }

  /// One step: emitters add the layers due by now, the solver advances by at most dtCap
  /// seconds, sinks remove the particles inside them. Throws DivergenceError on NaN/infinity.
  StepInfo step(double dtCap = std::numeric_limits<double>::infinity());

  double time() const { return solver_->time(); }
  double endTime() const { return scene_.endTime; }
  void setEndTime(double t) { scene_.endTime = t; }
  /// True once the clock reached the end time (to 1e-9 of it: the steps land on it in float).
  bool finished() const { return time() >= endTime() - 1e-9 * std::max(1.0, endTime()); }
  std::uint64_t stepCount() const { return solver_->stepCount(); }
  std::size_t particleCount() const { return solver_->particles().size(); }

  /// The scene's probes sampled so far: one row per sample, the time (s) first, then one value
  /// per probe (Pa, or m of water height). A sample is taken after the first step past each
  /// multiple of the scene's probe interval (after every step when it is 0). Not in checkpoints:
  /// a resumed run samples from the resume time on.
  const std::vector<std::vector<double>>& probeSamples() const { return probeRows_; }
  /// The samples as CSV (header `t,<probe name>...`, 9 significant digits); "" without probes.
  std::string probeCsv() const;

  const SimulationCounters& counters() const { return counters_; }
  /// For checkpoints: restores the counters.
  void setCounters(const SimulationCounters& c) { counters_ = c; }

 private:
  void emit();
  void sink();
  void sampleProbes();

  SceneDesc scene_;
  std::unique_ptr<WcsphSolver<D>> solver_;
  SimulationCounters counters_;
  std::vector<std::vector<double>> probeRows_;
  double nextProbe_ = 0;  ///< s, time of the next probe sample
  std::vector<std::vector<Vec<D>>> nozzleOffsets_;
  Real emitMass_ = 0;  ///< kg, mass of an emitted particle  ///< per emitter: the lattice points of one layer
};

/// Solver parameters and walls of a scene (what Simulation builds its solver from).
template <int D>
WcsphParams<D> wcsphParamsOf(const SceneDesc& scene);
template <int D>
BoxBoundaryParams<D> boxOf(const SceneDesc& scene);

using AnySimulation = std::variant<std::unique_ptr<Simulation<2>>, std::unique_ptr<Simulation<3>>>;

/// Builds the simulation of a validated scene in its dimension.
AnySimulation makeSimulation(const SceneDesc& scene);
/// Loads, validates (SceneError listing every problem), checks memory and builds.
AnySimulation loadSimulation(const std::filesystem::path& scene, const std::vector<std::string>& overrides = {});
/// The built-in default, scenes/dam_break_2d.json (compiled in).
AnySimulation defaultSimulation(const std::vector<std::string>& overrides = {});

extern template class Simulation<2>;
extern template class Simulation<3>;

}  // namespace sph
