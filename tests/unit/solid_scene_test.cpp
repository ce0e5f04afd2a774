// The scene's `solids` list (scene_loader.cpp): shapes parsed into geometry solids, fluid that
// starts inside them dropped, and every bad input a SceneError with its JSON path.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "scene_error_util.hpp"
#include "sph/geometry/mesh_solid.hpp"
#include "sph/scene/scene_loader.hpp"
#include "sph/scene/simulation.hpp"
#include "test_meshes.hpp"

namespace sph {
namespace {

using test::hasProblem;
using test::problemsOf;

// a 2D tank 1 x 1 with fluid in its lower half and one solid, set by --set solids.0=...
const char* kTank2D = R"({"dimension": 2, "domain": {"min": [0, 0], "max": [1, 1]}, "particle_spacing": 0.02,
  "fluids": [{"min": [0, 0], "max": [1, 0.5]}],
  "solids": [{"shape": "sphere", "center": [0.5, 0.2], "radius": 0.1}]})";
const char* kTank3D = R"({"dimension": 3, "domain": {"min": [0, 0, 0], "max": [1, 1, 1]}, "particle_spacing": 0.05,
  "fluids": [{"min": [0, 0, 0], "max": [1, 1, 0.5]}],
  "solids": [{"shape": "box", "min": [0.3, 0.3, 0], "max": [0.7, 0.7, 0.3]}]})";

TEST(SolidScene, ParsesShapesPlacementAndInside) {
  const SceneDesc s = parseScene(kTank2D, "test");
  ASSERT_EQ(s.solids.size(), 1u);
  ASSERT_TRUE(s.solids[0].solid2);
  EXPECT_EQ(s.solids[0].solid2->shape().kind(), "sphere");
  EXPECT_EQ(s.solids[0].solid2->interior(), Interior::Solid);
  EXPECT_NEAR(s.solids[0].solid2->distance(Vec<2>(0.5f, 0.5f)), 0.2f, 1e-6f);
  // a polygon container, turned and moved
  const SceneDesc p =
      parseScene(kTank2D, "test", {R"(solids.0={"shape": "polygon", "points": [[0, 0], [0.4, 0], [0.4, 0.4], [0, 0.4]],
                                     "translation": [0.5, 0.05], "rotation": {"angle": 90}, "inside": "fluid"})"});
  const Solid<2>& c = *p.solids[0].solid2;
  EXPECT_EQ(c.interior(), Interior::Fluid);
  // turned by 90 degrees about the origin then moved: x in [0.1, 0.5], y in [0.05, 0.45]
  EXPECT_NEAR(c.distance(Vec<2>(0.3f, 0.25f)), 0.2f, 1e-5f);  // inside: fluid side, 0.2 from every wall
  EXPECT_LT(c.distance(Vec<2>(0.7f, 0.25f)), 0);              // outside the square: material
  // the resolved scene carries the solids with their defaults
  EXPECT_NE(s.resolvedJson.find("\"inside\": \"solid\""), std::string::npos);
  // 3D: box, cylinder, plane
  const SceneDesc t =
      parseScene(kTank3D, "test", {R"(solids=[{"shape": "box", "min": [0.3, 0.3, 0], "max": [0.7, 0.7, 0.3]},
                                     {"shape": "cylinder", "center": [0.8, 0.8, 0.2], "radius": 0.1,
                                      "height": 0.2, "axis": [0, 0, 1]},
                                     {"shape": "plane", "point": [0, 0, 0.05], "normal": [0, 0, 1]}])"});
  ASSERT_EQ(t.solids.size(), 3u);
  EXPECT_EQ(t.solids[1].solid3->shape().kind(), "cylinder");
  EXPECT_NEAR(t.solids[2].solid3->distance(Vec<3>(0.5f, 0.5f, 0.25f)), 0.2f, 1e-6f);
}

// The fluid particles whose lattice points lie in a solid's material or within its skin (a
// quarter spacing outside the surface, kShellSkin) are not created; the count is the loader's,
// the simulation drops exactly those.
TEST(SolidScene, FluidInsideSolidsIsDroppedAndCounted) {
  const SceneDesc s = parseScene(kTank2D, "test");
  const auto all = countBlockParticles(s)[0];
  ASSERT_EQ(s.blockParticlesInSolids.size(), 1u);
  // the lattice points (i + 1/2) 0.02 strictly inside the disc of radius 0.1 + 0.005 (the skin,
  // a quarter of the spacing 0.02) about (0.5, 0.2), counted here in double precision: about
  // pi 0.105^2 / 0.02^2 = 86.6
  std::size_t inDisc = 0;
  const double reach = 0.1 + 0.25 * 0.02;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 25; ++j) {
      const double x = (i + 0.5) * 0.02 - 0.5, y = (j + 0.5) * 0.02 - 0.2;
      if (x * x + y * y < reach * reach * (1 - 1e-6)) ++inDisc;
    }
  EXPECT_EQ(s.blockParticlesInSolids[0], inDisc);
  AnySimulation sim = makeSimulation(s);
  EXPECT_EQ(sim->particleCount(), all - s.blockParticlesInSolids[0]);

  withDimension(*sim, [&](auto& run) {
    constexpr int D = std::decay_t<decltype(run)>::kDimension;
    for (const auto& x : run.particles().position)
      EXPECT_GE(s.solids[0].template solid<D>().distance(x), 0.25f * 0.02f * (1 - 1e-5f));
  });
  EXPECT_NE(
      summaryJson(*sim, {}).find("\"particles_dropped_in_solids\":" + std::to_string(s.blockParticlesInSolids[0])),
      std::string::npos);
}

TEST(SolidScene, BadInputIsASceneErrorWithItsPath) {
  auto with = [](const std::string& solid) { return std::vector<std::string>{"solids.0=" + solid}; };
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({"shape": "cone"})")),
                         "/solids/0/shape: must be one of \"box\", \"sphere\", \"plane\", \"polygon\", got \"cone\""));
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({"center": [0.5, 0.5], "radius": 0.1})")),
                         "/solids/0/shape: is required"));
  EXPECT_TRUE(hasProblem(problemsOf(kTank3D, with(R"({"shape": "polygon"})")), "/solids/0/shape: must be one of"));
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({"shape": "sphere", "center": [0.5, 0.5], "radius": -1})")),
                         "/solids/0/radius: must be finite and > 0, got -1"));
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({"shape": "sphere", "center": [0.5, 0.5], "radius": 0.1,
                                                       "inside": "water"})")),
                         "/solids/0/inside: must be one of \"solid\", \"fluid\", got \"water\""));
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({"shape": "sphere", "center": [0.5, 0.5], "radius": 0.1,
                                                       "colour": 3})")),
                         "/solids/0/colour: unknown key"));
  // degenerate and self-intersecting polygons
  EXPECT_TRUE(
      hasProblem(problemsOf(kTank2D, with(R"({"shape": "polygon", "points": [[0.1, 0.1], [0.2, 0.2], [0.3, 0.3]]})")),
                 "/solids/0/points: the polygon has zero area: all its points lie on one line"));
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({"shape": "polygon", "points": [[0.1, 0.1], [0.2, 0.1]]})")),
                         "/solids/0/points: a polygon needs at least 3 distinct points, got 2"));
  EXPECT_TRUE(hasProblem(
      problemsOf(kTank2D, with(R"({"shape": "polygon", "points": [[0.1, 0.1], [0.3, 0.3], [0.3, 0.1], [0.1, 0.3]]})")),
      "/solids/0/points: the polygon intersects itself: edge 0-1 meets edge 2-3"));
  EXPECT_TRUE(
      hasProblem(problemsOf(kTank2D, with(R"({"shape": "polygon", "points": [[0.1, 0.1], [0.2], [0.3, 0.3]]})")),
                 "/solids/0/points/1: must be an array of 2 numbers"));
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({"shape": "polygon"})")), "/solids/0/points: is required"));
  // placement
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({"shape": "sphere", "center": [0.5, 0.5], "radius": 0.1,
                                                       "scale": 0})")),
                         "/solids/0/scale:"));
  EXPECT_TRUE(hasProblem(problemsOf(kTank3D, with(R"({"shape": "box", "min": [0.3, 0.3, 0], "max": [0.7, 0.7, 0.3],
                                                       "rotation": {"angle": 10, "axis": [0, 0, 0]}})")),
                         "/solids/0/rotation/axis:"));
  // outside the domain
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({"shape": "sphere", "center": [3, 0.5], "radius": 0.1})")),
                         "/solids/0: solid outside the domain"));
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({"shape": "plane", "point": [0, -1], "normal": [0, 1]})")),
                         "/solids/0: solid outside the domain: the plane's material"));
  // the fluid entirely inside solids
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({"shape": "box", "min": [-0.02, -0.02], "max": [1.02, 0.52]})")),
                         "/fluids/0: fluid entirely inside solids: all 1250 particles"));
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({"shape": "box", "min": [0.2, 0.6], "max": [0.8, 0.9],
                                                       "inside": "fluid"})")),
                         "/fluids/0: fluid entirely inside solids"));
}

// Prescribed motion (geometry/motion.hpp): the pose of eq. (1) against its own derivatives by
// finite differences, its inverse, and the keyframes against their interpolation by hand.
TEST(SolidMotion, PoseVelocityAndAccelerationAreConsistent) {
  Motion<2> m;
  m.translation.kind = Signal::Kind::Sinusoid, m.translation.components = 2;
  m.translation.amplitude = {0.03, -0.01}, m.translation.period = 0.7, m.translation.phase = 0.4;
  m.rotation.kind = Signal::Kind::Sinusoid, m.rotation.amplitude = {0.5}, m.rotation.period = 1.3;
  m.center = {0.4, 0.2, 0};
  const Vec<2> x0(0.55f, 0.31f);
  for (double t : {0.0, 0.13, 0.5, 1.1}) {
    const auto p = m.pose(t);
    const Vec<2> x = Motion<2>::place(p, x0);
    const Vec<2> back = Motion<2>::unplace(p, x);
    EXPECT_NEAR(back[0], x0[0], 1e-6) << t;
    EXPECT_NEAR(back[1], x0[1], 1e-6) << t;
    // the distance to the centre's path is kept (rigid)
    const double r0 = std::hypot(x0[0] - 0.4, x0[1] - 0.2), r = std::hypot(x[0] - 0.4 - p.d[0], x[1] - 0.2 - p.d[1]);
    EXPECT_NEAR(r, r0, 1e-6);
    // velocity and acceleration of the material point against central differences of its path
    const double e = 1e-4;
    auto path = [&](double s) {
      const auto q = m.pose(s);
      Vec3d c = Motion<2>::lift(x0);
      for (int k = 0; k < 3; ++k) c[k] -= m.center[k];
      c = Motion<2>::rotate(q, c, q.theta);
      return Vec3d{c[0] + m.center[0] + q.d[0], c[1] + m.center[1] + q.d[1], 0};
    };
    const Vec3d a = path(t - e), b = path(t), c = path(t + e);
    const Vec<2> v = Motion<2>::velocityAt(p, x), acc = Motion<2>::accelerationAt(p, x);
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(v[k], (c[k] - a[k]) / (2 * e), 1e-5) << t;
      EXPECT_NEAR(acc[k], (c[k] - 2 * b[k] + a[k]) / (e * e), 2e-3) << t;
    }
  }
  // zero at t = 0: the solid starts where the scene places it
  const auto p0 = m.pose(0);
  EXPECT_EQ(p0.d[0], 0.0);
  EXPECT_EQ(p0.theta, 0.0);
  // keyframes: held before the first and after the last time, linear between, minus the value at 0
  Signal k;
  k.kind = Signal::Kind::Keyframes, k.components = 1, k.times = {0.5, 1.0, 2.0}, k.values = {1.0, 3.0, 2.0};
  EXPECT_EQ(k.value(0.2, 0), 0.0);
  EXPECT_DOUBLE_EQ(k.value(0.75, 0), 1.0);
  EXPECT_DOUBLE_EQ(k.value(1.5, 0), 1.5);
  EXPECT_DOUBLE_EQ(k.value(5, 0), 1.0);
  EXPECT_DOUBLE_EQ(k.rateAt(0.75, 0), 4.0);
  EXPECT_DOUBLE_EQ(k.rateAt(1.5, 0), -1.0);
  EXPECT_EQ(k.rateAt(0.2, 0), 0.0);
  EXPECT_DOUBLE_EQ(k.maxRate(0), 4.0);
  // 3D: a quarter turn about z takes x to y
  Motion<3> r;
  r.rotation.kind = Signal::Kind::Constant, r.rotation.rate = {M_PI / 2};
  const Vec<3> y = Motion<3>::place(r.pose(1), Vec<3>(1, 0, 0));
  EXPECT_NEAR(y[0], 0, 1e-6);
  EXPECT_NEAR(y[1], 1, 1e-6);
}

TEST(SolidMotion, SceneKeysAndTheirErrors) {
  const std::string box = R"({"shape": "box", "min": [0.4, 0.1], "max": [0.5, 0.3], "motion": )";
  auto with = [&](const std::string& motion) { return std::vector<std::string>{"solids.0=" + box + motion + "}"}; };
  // read: degrees to radians, the centre by default the solid's bounds' centre
  auto sc = parseScene(kTank2D, "t", with(R"({"rotation": {"type": "constant", "angular_velocity": 90}})"));
  const Motion<2> m = sc.solids[0].motion<2>();
  EXPECT_NEAR(m.rotation.rate[0], M_PI / 2, 1e-12);
  EXPECT_NEAR(m.center[0], 0.45, 1e-6);
  EXPECT_NEAR(m.center[1], 0.2, 1e-6);
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({})")), "/solids/0/motion: needs a \"translation\""));
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({"translation": {"velocity": [1, 0]}})")),
                         "/solids/0/motion/translation/type: is required"));
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({"translation": {"type": "sinusoid", "amplitude": [0.01, 0],
                                                       "period": 0}})")),
                         "/solids/0/motion/translation/period: must be > 0"));
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({"translation": {"type": "keyframes", "times": [0, 1, 1],
                                                       "positions": [[0, 0], [0.1, 0], [0.2, 0]]}})")),
                         "/solids/0/motion/translation/times/2: must be > the time before it"));
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({"translation": {"type": "keyframes", "times": [0, 1],
                                                       "positions": [[0, 0]]}})")),
                         "/solids/0/motion/translation/positions: needs one entry per time (2), got 1"));
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({"translation": {"type": "constant", "velocity": [1, 0]},
                                                       "spin": 1})")),
                         "/solids/0/motion/spin: unknown key"));
  // a nozzle inside a solid would emit into it
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, {R"(emitters=[{"position": [0.5, 0.2], "speed": 1, "radius": 0.03}])"}),
                         "/emitters/0/position: inside /solids/0: the nozzle would emit into the solid"));
  // a motion that carries the solid out of the domain (1 m/s for the tank's run)
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, with(R"({"translation": {"type": "constant", "velocity": [1, 0]}})")),
                         "/solids/0/motion: the motion leaves the domain: at t = "));
  // a sinusoid of 1 m whose period divides the spacing of the evenly spread check times (every
  // one of them on a zero of the sine: it passed); its crest is checked too
  auto fast = with(R"({"translation": {"type": "sinusoid", "amplitude": [1, 0], "period": 1e-4}})");
  fast.push_back("time.end=1");
  EXPECT_TRUE(
      hasProblem(problemsOf(kTank2D, fast), "/solids/0/motion: the motion leaves the domain: at t = 2.5e-05 s"));
  // a moving plane (unbounded: the bounds' corners above do not apply) must keep its material in
  // the domain and leave room for the fluid: the floor y = 0.05 moving at 20 m/s passes y = 1 at
  // t = 0.0475 s (the first checked time after it 0.048 s), or y = 0 at 0.0025 s (0.003 s)
  const auto plane = [](const char* velocity) {
    return std::vector<std::string>{std::string(R"(solids=[{"shape": "plane", "point": [0, 0.05], "normal": [0, 1],
        "motion": {"translation": {"type": "constant", "velocity": )") +
                                    velocity + "}}}]"};
  };
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, plane("[0, 20]")),
                         "/solids/0/motion: the motion makes the plane's material fill the domain: at t = 0.048 s, "
                         "every corner of [0.0,0.0] .. [1.0,1.0] is behind it"));
  EXPECT_TRUE(hasProblem(problemsOf(kTank2D, plane("[0, -20]")),
                         "/solids/0/motion: the motion takes the plane's material out of the domain: at t = 0.003 s, "
                         "no corner of [0.0,0.0] .. [1.0,1.0] is behind it"));
  EXPECT_NO_THROW(parseScene(kTank2D, "t", plane("[0, 0.1]")));  // the floor rises from 0.05 to 0.15 m
  // 0.1 m in 1e-300 s: an infinite speed ("wall speed up to inf m/s", and the run went on); with
  // float particle data the time itself is refused, as no float holds it
  const auto tiny = with(R"({"translation": {"type": "keyframes", "times": [0, 1e-300],
                                 "positions": [[0, 0], [0.1, 0]]}})");
  if constexpr (sizeof(Real) == 4)
    EXPECT_TRUE(hasProblem(problemsOf(kTank2D, tiny),
                           "/solids/0/motion/translation/times/1: must be 0 or at least 1.1754944e-38 in size"));
  else
    EXPECT_TRUE(hasProblem(problemsOf(kTank2D, tiny),
                           "/solids/0/motion/translation: gives an infinite speed (its times or period too short"));
}

class TempDir {
 public:
  TempDir() : path_(std::filesystem::temp_directory_path() / ("sph_solid_scene_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

std::vector<std::string> fileProblems(const std::filesystem::path& file) {
  return test::sceneErrorProblems([&] { loadSceneFile(file); }, file.string());
}

void writeText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// Mesh files are found relative to the scene file; missing and open meshes are refused.
TEST(SolidScene, MeshFilesRelativeToTheScene) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "assets");
  auto scene = [](const std::string& file, const std::string& inside = "solid") {
    return std::string(R"({"dimension": 3, "domain": {"min": [0, 0, 0], "max": [1, 1, 1]}, "particle_spacing": 0.05,
      "fluids": [{"min": [0, 0, 0], "max": [1, 1, 0.5]}],
      "solids": [{"shape": "mesh", "file": ")") +
           file + R"(", "inside": ")" + inside + R"("}]})";
  };
  writeText(dir.path() / "missing.json", scene("assets/nothing.obj"));
  EXPECT_TRUE(hasProblem(fileProblems(dir.path() / "missing.json"), "/solids/0/file:"));
  if (!meshSupport()) GTEST_SKIP() << "built without mesh support";
  EXPECT_TRUE(hasProblem(fileProblems(dir.path() / "missing.json"), "no such file"));
  test::writeMesh(test::openCube(), dir.path() / "assets" / "open.obj", test::MeshFormat::Obj);
  writeText(dir.path() / "open.json", scene("assets/open.obj"));
  EXPECT_TRUE(hasProblem(fileProblems(dir.path() / "open.json"), "/solids/0/file:"));
  EXPECT_TRUE(hasProblem(fileProblems(dir.path() / "open.json"), "is not closed"));
  // a closed box mesh as an obstacle: the same solid as the analytic box
  test::writeMesh(test::boxMesh({0.3, 0.3, 0}, {0.7, 0.7, 0.3}), dir.path() / "assets" / "box.stl",
                  test::MeshFormat::StlBinary);
  writeText(dir.path() / "box.json", scene("assets/box.stl"));
  const SceneDesc s = loadSceneFile(dir.path() / "box.json");
  ASSERT_TRUE(s.solids[0].solid3);
  EXPECT_EQ(s.solids[0].solid3->shape().kind(), "mesh");
  const SceneDesc a = parseScene(kTank3D, "test");
  EXPECT_EQ(s.blockParticlesInSolids[0], a.blockParticlesInSolids[0]);
  EXPECT_GT(a.blockParticlesInSolids[0], 0u);
}

// The particles of a scene's run, sorted (the lattice points of its blocks)
template <int D>
std::vector<std::array<float, D>> sortedPositions(const SceneDesc& s) {
  AnySimulation sim = makeSimulation(s);
  std::vector<std::array<float, D>> out;
  withDimension(*sim, [&](auto& run) {
    if constexpr (std::decay_t<decltype(run)>::kDimension == D)
      for (const auto& x : run.particles().position) {
        std::array<float, D> a;
        for (int k = 0; k < D; ++k) a[static_cast<std::size_t>(k)] = x[k];
        out.push_back(a);
      }
  });
  std::sort(out.begin(), out.end());
  return out;
}

template <int D>
void expectSamePoints(const std::vector<std::array<float, D>>& a, const std::vector<std::array<float, D>>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t k = 0; k < static_cast<std::size_t>(D); ++k) ASSERT_NEAR(a[i][k], b[i][k], 1e-6) << i;
}

// A fluid block shaped by a polygon (2D) or a closed mesh (3D): its inside filled on the scene's
// lattice (domain min + (k + 1/2) spacing). A shape whose faces lie on the lattice's cell faces
// gives the box block of its corners, particle for particle; a tilted one its area.
TEST(SolidScene, FluidBlocksShapedByPolygonsAndMeshes) {
  const char* tank = R"({"dimension": 2, "domain": {"min": [0, 0], "max": [1, 1]}, "particle_spacing": 0.02,
    "fluids": [{"min": [0.1, 0.1], "max": [0.5, 0.3]}]})";
  const std::string square =
      R"(fluids=[{"shape": "polygon", "points": [[0.1, 0.1], [0.5, 0.1], [0.5, 0.3], [0.1, 0.3]]}])";
  const SceneDesc box = parseScene(tank, "t"), poly = parseScene(tank, "t", {square});
  EXPECT_EQ(countBlockParticles(poly)[0], 200u);  // 20 x 10
  expectSamePoints<2>(sortedPositions<2>(box), sortedPositions<2>(poly));
  // the same rectangle turned 45 degrees, centred on (0.3, 0.4) by its placement: the lattice
  // points strictly inside it, counted here in double precision in its own axes (218; its area
  // is 200 cells)
  const SceneDesc turned = parseScene(
      tank, "t", {R"(fluids=[{"shape": "polygon", "points": [[-0.2, -0.1], [0.2, -0.1], [0.2, 0.1], [-0.2, 0.1]],
           "translation": [0.3, 0.4], "rotation": {"angle": 45}}])"});
  std::size_t inTurned = 0;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 50; ++j) {
      const double c = std::cos(M_PI / 4), sn = std::sin(M_PI / 4), x = (i + 0.5) * 0.02 - 0.3,
                   y = (j + 0.5) * 0.02 - 0.4;
      if (std::abs(c * x + sn * y) < 0.2 && std::abs(-sn * x + c * y) < 0.1) ++inTurned;
    }
  EXPECT_EQ(countBlockParticles(turned)[0], inTurned);
  // its particles lie inside the turned square: |u|, |v| within 0.2, 0.1 in its own axes
  AnySimulation sim = makeSimulation(turned);
  EXPECT_EQ(sim->particleCount(), countBlockParticles(turned)[0]);
  withDimension(*sim, [&](auto& run) {
    for (const auto& x : run.particles().position) {
      const double c = std::cos(M_PI / 4), sn = std::sin(M_PI / 4), dx = x[0] - 0.3, dy = x[1] - 0.4;
      EXPECT_LE(std::abs(c * dx + sn * dy), 0.2 + 1e-6);
      EXPECT_LE(std::abs(-sn * dx + c * dy), 0.1 + 1e-6);
    }
  });
  // bad input at the block's path
  EXPECT_TRUE(hasProblem(problemsOf(tank, {R"(fluids=[{"shape": "mesh", "file": "x.obj"}])"}),
                         "/fluids/0/shape: must be one of"));
  EXPECT_TRUE(hasProblem(problemsOf(tank, {R"(fluids=[{"shape": "polygon", "points": [[0.1, 0.1], [0.5, 0.3],
                                                [0.5, 0.1], [0.1, 0.3]]}])"}),
                         "/fluids/0"));  // a bow tie: self-intersecting
  EXPECT_TRUE(hasProblem(
      problemsOf(tank, {R"(fluids=[{"shape": "polygon", "points": [[0.1, 0.1], [1.5, 0.1],
                                                [0.1, 0.3]]}])"}),
      "/fluids/0: fluid outside the domain: the polygon spans [0.1,0.1] .. [1.5,0.3], not inside the domain"));
  EXPECT_TRUE(hasProblem(problemsOf(tank, {R"(fluids=[{"min": [0, 0], "max": [0.2, 0.2]},
                                                {"shape": "polygon", "points": [[0.1, 0.1], [0.5, 0.1], [0.1, 0.3]]}])"}),
                         "/fluids/1: overlaps /fluids/0"));
  EXPECT_NO_THROW(parseScene(tank, "t", {R"(fluids=[{"min": [0, 0], "max": [0.1, 0.1]},
                                            {"shape": "polygon", "points": [[0.1, 0.1], [0.5, 0.1], [0.1, 0.3]]}])"}));
  // with a solid in it: the shaped block's own points are the ones counted as dropped (the
  // square's points within the disc of radius 0.05 + the skin 0.005 about (0.3, 0.2): counted here)
  const SceneDesc holed =
      parseScene(tank, "t", {square, R"(solids=[{"shape": "sphere", "center": [0.3, 0.2], "radius": 0.05}])"});
  std::size_t inHole = 0;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 10; ++j) {
      const double x = 0.1 + (i + 0.5) * 0.02 - 0.3, y = 0.1 + (j + 0.5) * 0.02 - 0.2;
      if (x * x + y * y < 0.055 * 0.055 * (1 - 1e-6)) ++inHole;
    }
  EXPECT_EQ(holed.blockParticlesInSolids[0], inHole);
  EXPECT_EQ(makeSimulation(holed)->particleCount(), 200u - inHole);

  // 3D: a box mesh on the lattice's cell faces gives the box block; a sphere mesh the analytic
  // sphere's volume
  if (!meshSupport()) GTEST_SKIP() << "built without mesh support";
  TempDir dir;
  test::writeMesh(test::boxMesh({0.2, 0.2, 0}, {0.6, 0.6, 0.4}), dir.path() / "cube.obj", test::MeshFormat::Obj);
  test::writeMesh(test::icosphere(4, 0.25, {0.5, 0.5, 0.5}), dir.path() / "ball.stl", test::MeshFormat::StlBinary);
  const std::string tank3 = R"({"dimension": 3, "domain": {"min": [0, 0, 0], "max": [1, 1, 1]},
    "particle_spacing": 0.05, "fluids": [{"min": [0.2, 0.2, 0], "max": [0.6, 0.6, 0.4]}]})";
  writeText(dir.path() / "box.json", tank3);
  writeText(dir.path() / "mesh.json",
            std::string(tank3).replace(tank3.find("\"fluids\""), std::string::npos,
                                       R"("fluids": [{"shape": "mesh", "file": "cube.obj"}]})"));
  writeText(dir.path() / "ball.json",
            std::string(tank3).replace(tank3.find("\"fluids\""), std::string::npos,
                                       R"("fluids": [{"shape": "mesh", "file": "ball.stl"}]})"));
  const SceneDesc b3 = loadSceneFile(dir.path() / "box.json"), m3 = loadSceneFile(dir.path() / "mesh.json");
  EXPECT_EQ(countBlockParticles(m3)[0], 512u);  // 8^3
  expectSamePoints<3>(sortedPositions<3>(b3), sortedPositions<3>(m3));
  // the icosphere of radius 0.25 about (0.5, 0.5, 0.5) (level 4, its faces within 0.4 % of the
  // sphere): the lattice points inside the sphere, counted here (552; its volume is 523.6 cells),
  // within the points of the 0.4 % shell between the icosphere and the sphere
  std::size_t inBall = 0;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j)
      for (int k = 0; k < 20; ++k) {
        const double x = (i + 0.5) * 0.05 - 0.5, y = (j + 0.5) * 0.05 - 0.5, z = (k + 0.5) * 0.05 - 0.5;
        if (x * x + y * y + z * z < 0.25 * 0.25) ++inBall;
      }
  const SceneDesc ball = loadSceneFile(dir.path() / "ball.json");
  EXPECT_NEAR(double(countBlockParticles(ball)[0]), double(inBall), 0.01 * double(inBall));
  EXPECT_NE(ball.resolvedJson.find("ball.stl"), std::string::npos);
}

}  // namespace
}  // namespace sph
