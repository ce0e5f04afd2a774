#pragma once
// What the viewer needs from a running simulation, independent of its dimension: whole steps,
// reset, the particles as 3D points with one scalar field, live parameters, per-stage timings,
// and the runtime edits (add a block of fluid, remove a region). The core knows nothing of the
// viewer; this adapter pulls from its read-only fields (Box2D's pattern).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "sph/scene/fluid_block.hpp"
#include "sph/solvers/wcsph/wcsph_solver.hpp"
#include "sph/viewer/viewer.hpp"

namespace sph::viewer {

/// The solver parameters the panel edits live.
struct LiveParams {
  float stiffness = 0;     ///< k, m^2/s^2 (the value in use, automatic choice resolved)
  float viscosity = 0;     ///< nu, m^2/s
  float alpha = 0;         ///< artificial viscosity
  float cflFactor = 0;     ///< lambda
  glm::vec3 gravity{0};    ///< m/s^2 (2D: z ignored)
};

class SimulationView {
 public:
  virtual ~SimulationView() = default;
  virtual int dimension() const = 0;
  virtual std::string name() const = 0;
  /// Advances by n whole steps, never past `untilTime` s. Throws DivergenceError.
  virtual void step(int n, double untilTime = 1e300) = 0;
  /// Back to the initial state.
  virtual void reset() = 0;
  virtual double time() const = 0;
  virtual std::uint64_t stepCount() const = 0;
  virtual std::size_t particleCount() const = 0;
  /// m, the walls (2D: z = 0).
  virtual glm::vec3 boxMin() const = 0;
  virtual glm::vec3 boxMax() const = 0;
  /// m, particle spacing (drawn radius = half of it).
  virtual float spacing() const = 0;
  virtual float restDensity() const = 0;
  /// Positions (2D: z = 0) and the chosen field, one entry per particle.
  virtual void gather(ColorField field, std::vector<glm::vec3>& positions, std::vector<float>& values) const = 0;
  virtual LiveParams params() const = 0;
  virtual void setParams(const LiveParams& p) = 0;
  virtual const StageTimer& timings() const = 0;
  /// Adds a cube (square) of fluid with `perSide` particles per side centred at c (moved
  /// inside the walls); returns how many were added.
  virtual std::size_t addBlock(const glm::vec3& center, int perSide = 6) = 0;
  /// Removes the particles within `radius` of c; returns how many.
  virtual std::size_t removeSphere(const glm::vec3& center, float radius) = 0;
};

/// The scene file through sph::loadSimulation (empty: the built-in default scene), with
/// `key.path=value` overrides. Throws SceneError on a bad scene.
std::unique_ptr<SimulationView> loadSimulationView(const std::filesystem::path& scene,
                                                   const std::vector<std::string>& overrides = {});

/// A bare WCSPH solver rebuilt by `factory` on reset (for code-built scenes and tests).
template <int D>
std::unique_ptr<SimulationView> makeSolverView(std::function<std::unique_ptr<WcsphSolver<D>>()> factory,
                                               std::string name);

/// A 3D dam break of about `particles` particles: a water column filling a quarter of the
/// tank's length and half its height, at the -x wall.
std::unique_ptr<WcsphSolver<3>> makeDamBreak3D(std::size_t particles);

}  // namespace sph::viewer
