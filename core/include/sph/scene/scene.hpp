#pragma once
// A scene: everything a run needs, as read from a scene file (docs/scene-format.md), already
// validated and with every default filled in. Dimension-agnostic: vectors are stored as three
// numbers, of which the first `dimension` are used. SI units throughout.
#include <array>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sph/boundary/mirror_walls.hpp"
#include "sph/geometry/motion.hpp"
#include "sph/geometry/solid.hpp"
#include "sph/solvers/common_params.hpp"
#include "sph/solvers/registry.hpp"

namespace sph {

using Vec3d = std::array<double, 3>;

/// Thrown when a scene (or a checkpoint) cannot be used: lists every problem, one per line,
/// each starting with the JSON path it concerns (`/fluids/1/spacing: must be > 0, got -0.01`).
class SceneError : public std::runtime_error {
 public:
  SceneError(std::string what, std::vector<std::string> problems = {});
  std::vector<std::string> problems;
};

struct FluidBlockDesc {
  /// Sphere is a disc in 2D; Solid is the inside of a polygon (2D) or a closed mesh (3D), filled on
  /// the scene's lattice (domain min + (k + 1/2) spacing, forEachSolidPoint)
  enum class Shape { Box, Sphere, Solid };
  Shape shape = Shape::Box;
  Vec3d min{}, max{};                      ///< m, box corners (Box)
  Vec3d center{};                          ///< m (Sphere)
  double radius = 0;                       ///< m (Sphere)
  std::string shapeName;                   ///< as written: "box", "disc", "sphere", "polygon" or "mesh"
  std::shared_ptr<const Solid<2>> solid2;  ///< Solid, built when dimension == 2
  std::shared_ptr<const Solid<3>> solid3;  ///< Solid, built when dimension == 3
  template <int D>
  const Solid<D>* solid() const {
    if constexpr (D == 2)
      return solid2.get();
    else
      return solid3.get();
  }
  double spacing = 0;         ///< m, lattice spacing of the particles
  double restDensity = 1000;  ///< kg/m^3
  Vec3d velocity{};           ///< m/s, initial velocity
};

/// A nozzle: a disc (a segment in 2D) of the given radius, normal to `direction`, that emits
/// layers of particles on a lattice of the scene's spacing at `speed` along `direction`, at
/// `rate` particles per second, from `start` to `stop` seconds.
struct EmitterDesc {
  Vec3d position{};   ///< m, centre of the nozzle
  Vec3d direction{};  ///< unit vector (normalised by the loader)
  double speed = 0;   ///< m/s
  double radius = 0;  ///< m
  double rate = 0;    ///< particles/s (0 in the file: a continuous jet, layerSize * speed / spacing)
  double start = 0;   ///< s
  double stop = 0;    ///< s
};

/// A region that removes every particle inside it after each step.
struct SinkDesc {
  Vec3d min{}, max{};  ///< m, box corners
};

/// A measuring point, sampled during a run and written as a CSV time series (`probes.csv`):
/// the pressure at `position`, or the water height over the bed on the vertical line through
/// it (top-down, or its wetted length), `position` being the line's foot on the bed
/// (core/include/sph/scene/probes.hpp).
struct ProbeDesc {
  enum class Kind { Pressure, WaterHeight, WettedHeight };
  std::string name;  ///< CSV column name
  Kind kind = Kind::Pressure;
  Vec3d position{};  ///< m
};

/// A static solid (the scene's `solids` list, docs/scene-format.md): its description as read and
/// the Solid<D> (signed distance field) built from it by the loader, for the scene's dimension.
struct SolidDesc {
  std::string shape;                       ///< "box", "sphere", "cylinder", "plane", "polygon", "mesh"
  std::string file;                        ///< mesh: the path as written in the scene
  std::string resolvedFile;                ///< mesh: the path relative to the scene file's folder
  std::shared_ptr<const Solid<2>> solid2;  ///< built when dimension == 2
  std::shared_ptr<const Solid<3>> solid3;  ///< built when dimension == 3
  /// `motion` (geometry/motion.hpp): translation (m) and rotation (radians) of time; none when
  /// static. The centre is `motion.center` when given, else the solid's reference point.
  Signal translation, rotation;
  bool centerGiven = false;
  Vec3d center{}, axis{0, 0, 1};
  bool moves() const { return translation.active() || rotation.active(); }
  /// The Motion<D> of the solid (valid once the solid is built).
  template <int D>
  Motion<D> motion() const {
    Motion<D> m;
    m.translation = translation, m.rotation = rotation, m.axis = axis;
    if (centerGiven) {
      m.center = center;
    } else {
      const Vec<D> c = solid<D>().referencePoint();
      for (int k = 0; k < D; ++k) m.center[static_cast<std::size_t>(k)] = double(c[k]);
    }
    return m;
  }
  template <int D>
  const Solid<D>& solid() const {
    if constexpr (D == 2)
      return *solid2;
    else
      return *solid3;
  }
};

/// The most frames a run may schedule (fps x end time): more would mostly be steps shortened to
/// land on frame times (a run with `every` = 1e-20 s from Python hung).
inline constexpr double kMaxFrames = 1e6;
/// The most steps a scene's fixed step (or the adaptive step's upper bound, /time/max_dt) may give
/// to its end time: a billion steps is about a day for a few thousand particles on a laptop's core;
/// fixed_dt = 1e-30 s ran without end.
inline constexpr double kMaxSteps = 1e9;
/// "" when `fps` frames per second to the end time `end` (s) stay within kMaxFrames, else what is
/// wrong, for the caller to put behind its own subject: "gives 10000001 frames over 1 s, more than
/// 1000000". The one check of the scene loader (/output/fps), Python's schedule and render.
std::string tooManyFrames(double fps, double end);

struct SceneDesc {
  std::string name;  ///< identifies the run (output folder, marker file)
  std::string description;
  int dimension = 2;
  Vec3d domainMin{}, domainMax{};  ///< m, the domain box
  std::array<bool, 3> periodic{};  ///< per axis (the first `dimension` are used)
  double particleSpacing = 0;      ///< m, the scene's lattice spacing (emitters, wall model)
  std::vector<FluidBlockDesc> fluids;
  std::vector<EmitterDesc> emitters;
  std::vector<SinkDesc> sinks;
  std::vector<ProbeDesc> probes;
  std::vector<SolidDesc> solids;
  /// Fluid-block particles that start inside solids (fluidPointFree) and are not created, per block.
  std::vector<std::size_t> blockParticlesInSolids;
  double probeInterval = 0;       ///< s between probe samples (0: after every step)
  bool hydrostaticStart = false;  ///< start at hydrostatic pressure (Solver::applyHydrostaticInitialState)

  CommonParams common;           ///< what every solver shares (kernel, gravity, time step, numerics)
  WallParams walls;              ///< the `boundary` section
  std::string solver = "wcsph";  ///< a registry name (solvers/registry.hpp)
  std::shared_ptr<const SolverParams> solverParams;  ///< the solver's own, from its section

  double endTime = 1;                     ///< s
  double fps = 30;                        ///< frames per second of simulated time (0: only the last)
  std::vector<std::string> formats;       ///< of "vtk", "ply", "csv"
  std::vector<std::string> outputFields;  ///< further particle arrays in every frame (FrameData::Extra)
  std::string outputFolder;               ///< "" : out/<name>

  /// The resolved scene as canonical JSON (every key, defaults filled in): what `info` prints
  /// and what checkpoints store to recognise their scene.
  std::string resolvedJson;

  /// What the scene's solver is built from.
  template <int D>
  SolverSetup<D> solverSetup() const {
    SolverSetup<D> s;
    s.common = common;
    s.walls = walls;
    s.particleSpacing = static_cast<Real>(particleSpacing);
    for (int k = 0; k < D; ++k) {
      const auto u = static_cast<std::size_t>(k);
      s.domain.min[k] = static_cast<Real>(domainMin[u]);
      s.domain.max[k] = static_cast<Real>(domainMax[u]);
      s.domain.periodic[u] = periodic[u];
    }
    bool moving = false;
    for (const auto& d : solids) s.solids.push_back(d.template solid<D>()), moving = moving || d.moves();
    if (moving)
      for (const auto& d : solids) s.motions.push_back(d.template motion<D>());
    s.sourceSpeed = static_cast<Real>(emittedSpeedBound());
    return s;
  }
  /// The fastest the emitters' fluid can become, m/s: over the emitters, sqrt(v^2 + 2 |g| f), v
  /// the nozzle's speed and f its height above the domain's lowest corner along -g (energy: a
  /// jet that falls to the floor, whichever way it leaves). 0 without emitters.
  double emittedSpeedBound() const;
  /// The registry entry of `solver` (the loader has checked it exists).
  const SolverEntry& solverEntry() const;
  /// A number of the resolved scene by JSON pointer ("/wcsph/viscosity", "/gravity/1"), as the
  /// scene file wrote it (double precision); NaN if absent. For references computed from the
  /// scene's values (validation's analytic solutions).
  double number(const std::string& jsonPointer) const;
};

/// Whether a fluid particle may start at x: at least the skin kShellSkin x spacing outside every
/// solid (distance >= kShellSkin spacing, solid.hpp), spacing the scene's particle spacing. The
/// boundary particles are the lattice points of the same spacing nearer than that or in the
/// material (SolidWalls, Solid::sampleShell), so a fluid block on that lattice and the walls
/// together fill the lattice without a gap or an overlap.
template <int D>
bool fluidPointFree(const std::vector<Solid<D>>& solids, const Vec<D>& x, Real spacing) {
  const Real skin = kShellSkin * spacing;
  for (const auto& s : solids)
    if (s.distance(x) < skin) return false;
  return true;
}

/// Particles the fluid blocks of a scene produce (exact, without building them), per block.
std::vector<std::size_t> countBlockParticles(const SceneDesc& scene);
/// Particles one emitter adds per layer, and in total over its active time.
std::size_t emitterLayerSize(const SceneDesc& scene, const EmitterDesc& e);
std::size_t emitterTotalParticles(const SceneDesc& scene, const EmitterDesc& e);
/// Estimated memory of a run with this many particles at its peak, bytes.
double estimateMemoryBytes(int dimension, double particles);

}  // namespace sph
