#pragma once
// Scenes for the physics tests, written as scene text and loaded like files (scenes are built
// one way), and direct WCSPH set-ups for the tests of single stages.
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sph/io/checkpoint.hpp"
#include "sph/parallel/parallel_for.hpp"
#include "sph/scene/builtin_scenes.hpp"
#include "sph/scene/scene_loader.hpp"
#include "sph/scene/simulation.hpp"

namespace sph::test {

/// A resting column of water of width w and height H (and depth w in 3D) filling the bottom of
/// a box of the same width and 1.5 H high, on a lattice of the given spacing, started at
/// hydrostatic pressure; `overrides` as `--set` takes them (e.g. "wcsph.density=continuity").
inline std::string hydrostaticColumnJson(int D, float width, float height, float spacing) {
  auto vec = [&](float a, float last) {
    std::string s = "[" + jsonReal(a);
    for (int k = 1; k < D - 1; ++k) s += ", " + jsonReal(a);
    return s + ", " + jsonReal(last) + "]";
  };
  return "{\"name\": \"column\", \"dimension\": " + std::to_string(D) + ", \"domain\": {\"min\": " + vec(0, 0) +
         ", \"max\": " + vec(width, 1.5f * height) + "}, \"particle_spacing\": " + jsonReal(spacing) +
         ", \"fluids\": [{\"min\": " + vec(0, 0) + ", \"max\": " + vec(width, height) +
         "}], \"initial_pressure\": \"hydrostatic\", \"time\": {\"end\": 1000}, \"output\": {\"fps\": 0, \"formats\": "
         "[]}}";
}

/// A 2D container that is a solid (issue 12): a square turned by 45 degrees (a polygon, fluid
/// inside: a V below its middle) in a domain of 1 x 1, filled from a lattice block up to y = 0.5
/// (solid_wall_test.cpp says why its edges lie where they do); no frames.
inline std::string diamondContainerJson() {
  return R"({"name": "diamond", "dimension": 2, "domain": {"min": [0, 0], "max": [1, 1]},
    "particle_spacing": 0.01,
    "fluids": [{"min": [0.2, 0.2], "max": [0.8, 0.5]}],
    "solids": [{"shape": "polygon", "points": [[0.5, 0.295], [0.705, 0.5], [0.5, 0.705], [0.295, 0.5]],
                "inside": "fluid"}],
    "initial_pressure": "hydrostatic", "time": {"end": 1000}, "output": {"fps": 0, "formats": []}})";
}

/// A square container (fluid inside) rocking by 10 degrees with a period of 0.5 s about its
/// centre, a third full of water: a moving solid for the thread and resume bitwise tests.
inline std::string rockingContainerJson() {
  return R"({"name": "rocking", "dimension": 2, "domain": {"min": [0, 0], "max": [0.5, 0.5]},
    "particle_spacing": 0.01,
    "fluids": [{"min": [0.1, 0.1], "max": [0.4, 0.25]}],
    "solids": [{"shape": "box", "min": [0.1, 0.1], "max": [0.4, 0.4], "inside": "fluid",
                "motion": {"rotation": {"type": "sinusoid", "amplitude": 10, "period": 0.5}}}],
    "time": {"end": 1}, "output": {"fps": 0, "formats": []}})";
}

/// Builds a scene text in dimension D.
template <int D>
std::unique_ptr<Simulation<D>> simulationOf(const std::string& json, const std::vector<std::string>& overrides = {}) {
  AnySimulation any = makeSimulation(parseScene(json, "test scene", overrides));
  if (any->dimension() != D) throw std::runtime_error("test scene: wrong dimension");
  return std::unique_ptr<Simulation<D>>(static_cast<Simulation<D>*>(any.release()));
}

/// The rocking container (with `overrides`) after `steps` steps on `threads` threads (the thread
/// count restored to the default after).
inline std::unique_ptr<Simulation<2>> rockingContainerRun(int threads, int steps,
                                                          const std::vector<std::string>& overrides = {}) {
  setNumThreads(threads);
  auto s = simulationOf<2>(rockingContainerJson(), overrides);
  for (int n = 0; n < steps; ++n) s->step();
  setNumThreads(0);
  return s;
}

template <int D>
std::unique_ptr<Simulation<D>> hydrostaticColumn(float width, float height, float spacing,
                                                 const std::vector<std::string>& overrides = {}) {
  return simulationOf<D>(hydrostaticColumnJson(D, width, height, spacing), overrides);
}

/// The positions after `steps` steps of the 0.1 m column (spacing 5 mm in 2D, 1 cm in 3D) set
/// moving at 0.3 m/s along x so that every term works, run on `threads` threads: what the
/// 1-vs-2-thread bitwise tests compare.
template <int D>
std::vector<Vec<D>> movingColumnPositions(int threads, int steps, const std::vector<std::string>& overrides = {}) {
  setNumThreads(threads);
  auto s = hydrostaticColumn<D>(0.1f, 0.1f, D == 2 ? 0.005f : 0.01f, overrides);
  for (auto& v : s->particles().velocity) v[0] = 0.3f;
  for (int n = 0; n < steps; ++n) s->step();
  setNumThreads(0);
  return s->particles().position;
}

/// Two runs of the scene `json`: one for 2 x `steps` steps, and one that writes a checkpoint after
/// `steps`, is read back into a fresh simulation and runs the rest. Returns {uninterrupted,
/// resumed}, for the caller to compare.
template <int D>
std::pair<std::unique_ptr<Simulation<D>>, std::unique_ptr<Simulation<D>>> resumedRun(
    const std::string& json, const std::vector<std::string>& overrides, const std::string& tag, int steps = 25) {
  auto ref = simulationOf<D>(json, overrides);
  auto a = simulationOf<D>(json, overrides);
  for (int n = 0; n < steps; ++n) ref->step(), a->step();
  const auto file =
      std::filesystem::temp_directory_path() / ("sph_" + tag + "_" + std::to_string(::getpid()) + ".sphc");
  writeCheckpoint(file, *a);
  auto b = simulationOf<D>(json, overrides);
  readCheckpoint(file, *b);
  std::filesystem::remove(file);
  for (int n = 0; n < steps; ++n) ref->step(), b->step();
  return {std::move(ref), std::move(b)};
}

}  // namespace sph::test
