#pragma once
// What the viewer needs from a running simulation, independent of its dimension and solver:
// whole steps along the runner's schedule, reset, the particles as 3D points with one scalar
// field, the solver's live parameters (from its parameter visitor), per-stage timings, and the
// runtime edits (add a block of fluid, remove a region). The core knows nothing of the viewer;
// this adapter pulls from the runner's read-only fields (Box2D's pattern).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "sph/scene/simulation.hpp"
#include "sph/viewer/viewer.hpp"

namespace sph::viewer {

class SimulationView {
 public:
  /// `make` builds the run (again on every reset); `name` is shown in the title and panel.
  SimulationView(std::function<AnySimulation()> make, std::string name);

  int dimension() const { return sim_->dimension(); }
  const std::string& name() const { return name_; }
  /// Advances by n whole steps along the runner's frame schedule (SimulationBase::advance),
  /// stopping once the clock reaches `untilTime` s. Throws DivergenceError.
  void step(int n, double untilTime = 1e300);
  /// Back to the initial state.
  void reset();
  double time() const { return sim_->time(); }
  std::uint64_t stepCount() const { return sim_->stepCount(); }
  std::size_t particleCount() const { return sim_->particleCount(); }
  /// m, the domain (2D: z = 0).
  glm::vec3 boxMin() const;
  glm::vec3 boxMax() const;
  /// m, particle spacing (drawn radius = half of it).
  float spacing() const { return spacing_; }
  float restDensity() const;
  /// Positions (2D: z = 0) and the chosen field, one entry per particle.
  void gather(ColorField field, std::vector<glm::vec3>& positions, std::vector<float>& values) const;
  /// The solids' boundary particles where the solids are now (2D: z = 0), and the solid each
  /// belongs to; empty without solids (or for a solver without a wall model for them).
  void gatherSolids(std::vector<glm::vec3>& positions, std::vector<std::uint32_t>& owner) const;
  /// The solver's parameters that may change between steps (ParamInfo::live).
  std::vector<ParamRef> liveParams();
  /// Sets component c of the live parameter `key` to v (checked against its range and the
  /// solver's rules); returns "" or the problem, leaving the old value in place.
  std::string setParam(std::string_view key, double v, int c = 0);
  const StageTimer& timings() const;
  std::vector<Diagnostic> diagnostics() const { return sim_->diagnostics(); }
  /// Adds a cube (square) of fluid with `perSide` particles per side centred at c (moved
  /// inside the walls); returns how many were added.
  std::size_t addBlock(const glm::vec3& center, int perSide = 6);
  /// Removes the particles within `radius` of c; returns how many.
  std::size_t removeSphere(const glm::vec3& center, float radius);
  /// The runner (render() sets its frame schedule to the images it writes).
  SimulationBase& run() { return *sim_; }

 private:
  std::function<AnySimulation()> make_;
  std::string name_;
  AnySimulation sim_;
  float spacing_ = 0;
};

/// The scene file through sph::loadSimulation (empty: the built-in default scene), with
/// `key.path=value` overrides. Throws SceneError on a bad scene.
std::unique_ptr<SimulationView> loadSimulationView(const std::filesystem::path& scene,
                                                   const std::vector<std::string>& overrides = {});

/// A view of a scene given as text (scene files made in code: tests, the built-in 3D dam break).
std::unique_ptr<SimulationView> sceneTextView(const std::string& json, const std::string& name,
                                              const std::vector<std::string>& overrides = {});

/// The built-in 3D dam break of about `particles` particles, as scene text: a water column
/// filling a quarter of the tank's length and half its height, at the -x wall.
std::string damBreak3DSceneJson(std::size_t particles);

}  // namespace sph::viewer
