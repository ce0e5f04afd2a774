// The scene's `solids` list (scene_loader.cpp): shapes parsed into geometry solids, fluid that
// starts inside them dropped, and every bad input a SceneError with its JSON path.
#include <gtest/gtest.h>

#include <unistd.h>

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

// The fluid particles whose lattice points lie in a solid's material are not created; the count
// is the loader's, the simulation drops exactly those.
TEST(SolidScene, FluidInsideSolidsIsDroppedAndCounted) {
  const SceneDesc s = parseScene(kTank2D, "test");
  const auto all = countBlockParticles(s)[0];
  ASSERT_EQ(s.blockParticlesInSolids.size(), 1u);
  // the lattice points (i + 1/2) 0.02 strictly inside the disc of radius 0.1 about (0.5, 0.2),
  // counted here in double precision: about pi 0.1^2 / 0.02^2 = 78.5
  std::size_t inDisc = 0;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 25; ++j) {
      const double x = (i + 0.5) * 0.02 - 0.5, y = (j + 0.5) * 0.02 - 0.2;
      if (x * x + y * y < 0.1 * 0.1 * (1 - 1e-6)) ++inDisc;
    }
  EXPECT_EQ(s.blockParticlesInSolids[0], inDisc);
  AnySimulation sim = makeSimulation(s);
  EXPECT_EQ(sim->particleCount(), all - s.blockParticlesInSolids[0]);

  withDimension(*sim, [&](auto& run) {
    constexpr int D = std::decay_t<decltype(run)>::kDimension;
    for (const auto& x : run.particles().position) EXPECT_GE(s.solids[0].template solid<D>().distance(x), 0);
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

}  // namespace
}  // namespace sph
