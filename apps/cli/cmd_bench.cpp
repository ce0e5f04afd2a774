// sphkit bench: whole-step throughput of the benchmark dam break (SPlisHSPlasH's comparison
// scene, see makeBenchDamBreak) at chosen sizes: particles, mean neighbours, ms per step,
// particle-steps per second, the per-stage split, peak memory and threads.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "sph/parallel/parallel_for.hpp"
#include "sph/scene/builtin_scenes.hpp"
#include "sph/scene/scene_loader.hpp"
#include "sph/scene/simulation.hpp"

namespace sphkit {

namespace {

struct BenchOptions {
  std::vector<int> dims;
  std::vector<std::string> sets;
  std::vector<std::size_t> particles;
  int steps = 0;  // 0: chosen per size
  int warmup = 3;
  int threads = 0;
  bool json = false;
  int subdivision = 0;  // 0: the solver's default
  bool separateForces = false;
  std::string solver = "wcsph";
  double simTime = 0;  // > 0: run to this simulated time instead of a number of steps
};

// Peak resident memory of this process (VmHWM), bytes; 0 if unknown.
std::size_t peakResidentBytes() {
  std::ifstream f("/proc/self/status");
  std::string key;
  while (f >> key) {
    if (key == "VmHWM:") {
      std::size_t kb = 0;
      f >> kb;
      return kb * 1024;
    }
    std::string rest;
    std::getline(f, rest);
  }
  return 0;
}

std::size_t currentResidentBytes() {
  std::ifstream f("/proc/self/statm");
  std::size_t pages = 0, resident = 0;
  f >> pages >> resident;
  return resident * 4096;
}

nlohmann::ordered_json benchOne(int dim, std::size_t requested, int steps, int warmup, const BenchOptions& o) {
  const std::size_t before = currentResidentBytes();
  std::vector<std::string> overrides;
  if (o.subdivision > 0) overrides.push_back("numerics.grid_subdivision=" + std::to_string(o.subdivision));
  if (o.separateForces) overrides.push_back("wcsph.fuse_force_stages=false");
  overrides.insert(overrides.end(), o.sets.begin(), o.sets.end());
  if (o.solver != "wcsph") {
    // the bench scene is written for WCSPH (a fixed step, a wcsph section): another solver takes
    // its own adaptive step
    overrides.push_back("solver=\"" + o.solver + "\"");
    overrides.push_back("wcsph=null");
    overrides.push_back("time.fixed_dt=0");
  }
  const sph::SceneDesc scene =
      sph::parseScene(sph::benchDamBreakSceneJson(dim, requested), "sphkit bench scene", overrides);
  // a size that does not fit the memory is refused before building, as `sphkit run` refuses it
  // (200 million particles grew to 19 GB in 2 minutes before)
  sph::checkMemory(scene);
  sph::AnySimulation sim = sph::makeSimulation(scene);
  const std::size_t n = sim->particleCount();
  if (steps <= 0) steps = static_cast<int>(std::clamp<std::size_t>(20'000'000 / std::max<std::size_t>(n, 1), 5, 200));
  for (int k = 0; k < warmup; ++k) sim->step();
  // mean neighbours (the particle itself included) in the state being timed
  double neighbours = 0, wall = 0;
  std::vector<sph::StageTimer::Entry> stages;
  sph::withDimension(*sim, [&](auto& run) {
    auto& solver = run.solver();
    neighbours = solver.meanNeighbors() + 1;
    solver.resetTimings();
    const auto t0 = std::chrono::steady_clock::now();
    if (o.simTime > 0) {
      // at least one step: a time shorter than a step (1e-30 s) timed none and printed inf ms/step
      steps = 0;
      const double end = run.time() + o.simTime;
      do {
        run.step();
        ++steps;
      } while (run.time() < end);
    } else {
      for (int k = 0; k < steps; ++k) run.step();
    }
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stages = solver.timings().entries();
  });
  const std::size_t after = currentResidentBytes();
  nlohmann::ordered_json r;
  r["dim"] = dim;
  r["solver"] = std::string(sim->solverName());
  r["particles"] = n;
  r["steps"] = steps;
  r["mean_neighbors"] = neighbours;
  r["ms_per_step"] = 1e3 * wall / steps;
  r["particle_steps_per_s"] = static_cast<double>(n) * steps / wall;
  r["threads"] = sph::numThreads();
  if (o.simTime > 0) {
    r["sim_time_s"] = o.simTime;
    r["wall_time_s"] = wall;
  }
  // the density-error figures of the run (warm-up included) and the solver's own (iterations)
  r["mean_density_error_pct"] = 100 * sim->counters().maxMeanCompression;
  r["p99_density_error_pct"] = 100 * sim->counters().maxP99Compression;
  r["max_density_error_pct"] = 100 * sim->counters().maxCompression;
  nlohmann::ordered_json diag = nlohmann::ordered_json::object();
  sph::withDimension(*sim, [&](auto& run) {
    for (const auto& d : run.solver().diagnostics()) diag[d.key] = d.value;
  });
  r["solver_diagnostics"] = diag;
  for (const auto& p : sim->params()) {
    if (p.info.key == "grid_subdivision") r["grid_subdivision"] = static_cast<int>(p.number());
    if (p.info.key == "fuse_force_stages") r["fused_forces"] = p.number() != 0;
  }
  r["resident_bytes_per_particle"] =
      after > before ? static_cast<double>(after - before) / static_cast<double>(n) : 0.0;
  r["peak_resident_bytes"] = peakResidentBytes();
  nlohmann::ordered_json st = nlohmann::ordered_json::object();
  for (const auto& e : stages) st[e.name] = 1e3 * e.seconds / steps;
  r["stage_ms_per_step"] = st;
  return r;
}

/// "    label: key value key value ..." of a JSON object of numbers, each value in `format`.
void printEntries(const char* label, const nlohmann::ordered_json& entries, const char* format) {
  std::printf("    %s:", label);
  for (auto it = entries.begin(); it != entries.end(); ++it) {
    std::printf(" %s ", it.key().c_str());
    std::printf(format, it.value().get<double>());
  }
  std::printf("\n");
}

int bench(const BenchOptions& o) {
  if (o.threads > 0) sph::setNumThreads(o.threads);
  std::vector<int> dims = o.dims.empty() ? std::vector<int>{2, 3} : o.dims;
  std::vector<std::size_t> sizes =
      o.particles.empty() ? std::vector<std::size_t>{10'000, 100'000, 1'000'000} : o.particles;
  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  bool diverged = false;
  for (int d : dims) {
    for (std::size_t n : sizes) {
      if (!o.json) std::fprintf(stderr, "sphkit bench: %dD, ~%zu particles ...\n", d, n);
      nlohmann::ordered_json r;
      try {
        r = benchOne(d, n, o.steps, o.warmup, o);
      } catch (const sph::SceneError& e) {
        error(e.what());  // an unknown --solver, a value the solver rejects
        return kBadInput;
      } catch (const sph::DivergenceError& e) {
        // one size blowing up is a result: say so, go on with the others, exit 3 at the end
        diverged = true;
        if (o.json) {
          all.push_back({{"dim", d}, {"requested_particles", n}, {"solver", o.solver}, {"diverged", e.what()}});
        } else {
          std::printf("%dD  ~%zu particles  %s: diverged: %s\n", d, n, o.solver.c_str(), e.what());
          std::fflush(stdout);
        }
        continue;
      }
      if (!o.json) {
        std::printf(
            "%dD  particles %9zu  neighbours %5.1f  %9.3f ms/step  %10.4g particle-steps/s  %4.0f B/particle  threads "
            "%d\n",
            d, r["particles"].get<std::size_t>(), r["mean_neighbors"].get<double>(), r["ms_per_step"].get<double>(),
            r["particle_steps_per_s"].get<double>(), r["resident_bytes_per_particle"].get<double>(),
            r["threads"].get<int>());
        printEntries("stages (ms/step)", r["stage_ms_per_step"], "%.3f");
        if (o.simTime > 0)
          std::printf(
              "    %s: %.3g s simulated in %.2f s wall, %d steps, density error mean %.3f %% p99 %.2f %% max %.1f %%\n",
              r["solver"].get<std::string>().c_str(), o.simTime, r["wall_time_s"].get<double>(), r["steps"].get<int>(),
              r["mean_density_error_pct"].get<double>(), r["p99_density_error_pct"].get<double>(),
              r["max_density_error_pct"].get<double>());
        printEntries("solver", r["solver_diagnostics"], "%.4g");
        std::fflush(stdout);
      }
      all.push_back(std::move(r));
    }
  }
  if (o.json)
    std::printf("%s\n", all.dump(2).c_str());
  else
    std::printf("peak resident memory  %.1f MiB\n", static_cast<double>(peakResidentBytes()) / (1024.0 * 1024.0));
  return diverged ? kDiverged : kOk;
}

}  // namespace

Command addBenchCommand(CLI::App& app) {
  auto* sub = app.add_subcommand("bench", "Measure whole-step throughput on the benchmark dam break");
  auto o = std::make_shared<BenchOptions>();
  sub->add_option("--dim", o->dims, "Dimensions to run (2, 3; default both)")->check(CLI::IsMember({2, 3}));
  // from 100: below that the bench scene's spacing leaves the box narrower than its ghost walls
  // need (2D from 3 particles, 3D from 16), and nothing below 100 measures a step
  sub->add_option("--particles", o->particles, "Approximate particle counts (default 10000 100000 1000000)")
      ->check(CLI::Range(std::size_t{100}, std::size_t{200'000'000}));
  sub->add_option("--steps", o->steps, "Timed steps per size (default: about 2e7 particle-steps, 5..200)")
      ->check(CLI::Range(1, 1'000'000));
  sub->add_option("--warmup", o->warmup, "Untimed steps first")->check(CLI::Range(0, 1000));
  sub->add_option("--threads", o->threads, "OpenMP threads (default: all)")->check(sphkit::threadCount());
  sub->add_flag("--json", o->json, "Print one JSON array instead of the table");
  sub->add_option("--grid-subdivision", o->subdivision, "Grid cells per support radius (1: the seed's cells of size h)")
      ->check(CLI::Range(1, 4));
  sub->add_flag("--separate-forces", o->separateForces, "Run viscosity and pressure as two passes (not fused)");
  sub->add_option("--solver", o->solver,
                  "Solver to time (a registered one: wcsph, dfsph, pbf; others at their adaptive step)");
  sub->add_option("--set", o->sets,
                  "Override a key of the bench scene (key.path=value), e.g. wcsph.density=continuity: the bench "
                  "scene runs the specification's density summation")
      ->type_name("KEY=VALUE");
  sub->add_option("--sim-time", o->simTime, "Run each size for this simulated time (s) instead of a number of steps")
      ->check(sphkit::positiveNumber());
  return {sub, [o] { return bench(*o); }};
}

}  // namespace sphkit
