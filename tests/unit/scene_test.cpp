// Scene files, the runner (Simulation), checkpoints and frame writers, at the library level (sph::io).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "scene_error_util.hpp"
#include "sph/io/checkpoint.hpp"
#include "sph/io/frame_writers.hpp"
#include "sph/scene/param_docs.hpp"
#include "sph/scene/scene_loader.hpp"
#include "sph/scene/simulation.hpp"
#include "sph/solvers/registry.hpp"
#include "sph/solvers/wcsph/wcsph_params.hpp"

namespace sph {
namespace {

const std::filesystem::path kScenes = SPH_SCENES_DIR;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

using test::hasProblem;
using test::problemsOf;

const char* kMinimal2D = R"({"dimension": 2, "domain": {"min": [0, 0], "max": [1, 1]}, "particle_spacing": 0.05,
  "fluids": [{"min": [0, 0], "max": [0.5, 0.5]}]})";

// docs/scene-format.md holds every parameter row as the visitors generate it (`sphkit info
// --params`), so the documented keys, defaults and ranges are the code's.
TEST(SceneFormatDoc, EveryParameterRowIsDocumentedAsGenerated) {
  const std::string doc = slurp(std::filesystem::path(SPH_DOCS_DIR) / "scene-format.md");
  std::size_t rows = 0;
  for (const auto& table : sceneParamTables(3)) {
    const SolverEntry* solver = findSolver(table.title);
    if (solver && !solver->builtIn) continue;  // a test's own solver
    for (const auto& row : table.rows) {
      ++rows;
      EXPECT_NE(doc.find(row + "\n"), std::string::npos)
          << "docs/scene-format.md lacks (or has another version of) this row of `" << table.title
          << "` (regenerate with sphkit info --params):\n"
          << row;
    }
  }
  EXPECT_GE(rows, 20u);
}

TEST(SceneDefault, BuiltInTextIsTheSceneFile) {
  EXPECT_EQ(std::string(defaultSceneText()), slurp(kScenes / "dam_break_2d.json"));
}

TEST(SceneDefault, DefaultSimulationIsTheSceneFile) {
  AnySimulation a = defaultSimulation();
  AnySimulation b = loadSimulation(kScenes / "dam_break_2d.json");
  auto& A = static_cast<Simulation<2>&>(*a).particles();
  auto& B = static_cast<Simulation<2>&>(*b).particles();
  ASSERT_EQ(A.size(), 3200u);  // 40 x 80 (Martin & Moyce column, 40 particles across)
  ASSERT_EQ(A.size(), B.size());
  for (int s = 0; s < 5; ++s) a->step(), b->step();
  EXPECT_EQ(0, std::memcmp(A.position.data(), B.position.data(), A.size() * sizeof(Vec<2>)));
  EXPECT_EQ(a->time(), b->time());
}

// The WCSPH defaults a scene gets (WcsphParams::sceneDefaults: continuity density, delta-SPH 0.1,
// shifting at the flow's largest speed with A = 4), and the specification's method one key away:
// "density": "summation" alone turns the diffusion and the shifting off; given explicitly they stay.
TEST(SceneLoader, WcsphDefaultsAndTheSpecificationsMethodOneKeyAway) {
  auto wcsph = [](const std::vector<std::string>& sets) {
    const SceneDesc s = parseScene(kMinimal2D, "test", sets);
    return dynamic_cast<const SolverParamsOf<WcsphParams>&>(*s.solverParams).value;
  };
  const WcsphParams d = wcsph({});
  EXPECT_EQ(d.density, DensityMethod::Continuity);
  EXPECT_EQ(d.densityDiffusion, Real(0.1));
  EXPECT_EQ(d.shifting, ShiftingMethod::Lind);
  EXPECT_EQ(d.shiftingVelocity, ShiftingVelocity::Max);
  EXPECT_EQ(d.shiftingCoefficient, Real(4));
  const WcsphParams spec = wcsph({"wcsph.density=\"summation\""});
  EXPECT_EQ(spec.density, DensityMethod::Summation);
  EXPECT_EQ(spec.densityDiffusion, Real(0));
  EXPECT_EQ(spec.shifting, ShiftingMethod::None);
  const WcsphParams chosen = wcsph({"wcsph.density=\"summation\"", "wcsph.shifting=\"lind\""});
  EXPECT_EQ(chosen.shifting, ShiftingMethod::Lind);
  // the C++ struct's own defaults are the specification's method
  EXPECT_EQ(WcsphParams{}.density, DensityMethod::Summation);
  EXPECT_EQ(WcsphParams{}.shifting, ShiftingMethod::None);
  EXPECT_TRUE(WcsphParams{}.validate().empty());
  EXPECT_TRUE(WcsphParams::sceneDefaults().validate().empty());
}

TEST(SceneLoader, FillsDefaultsAndCountsParticles) {
  const SceneDesc s = parseScene(kMinimal2D, "test", {}, "minimal");
  EXPECT_EQ(s.name, "minimal");
  EXPECT_EQ(s.common.supportRadius, Real(0.1));  // 2 x spacing
  EXPECT_EQ(s.common.gravity[1], Real(-9.81));
  EXPECT_EQ(s.solver, "wcsph");
  ASSERT_EQ(s.fluids.size(), 1u);
  EXPECT_EQ(s.fluids[0].spacing, 0.05);
  EXPECT_EQ(countBlockParticles(s), std::vector<std::size_t>{100});  // 10 x 10
  EXPECT_EQ(s.formats, std::vector<std::string>{"vtk"});
}

TEST(SceneLoader, SetOverridesAnyKey) {
  const SceneDesc s = parseScene(kMinimal2D, "test",
                                 {"wcsph.stiffness=2e5", "fluids.0.velocity=[1,2]", "time.end=0.25", "name=renamed",
                                  "output.formats=[\"ply\",\"csv\"]"});
  EXPECT_EQ(s.number("/wcsph/stiffness"), 2e5);
  EXPECT_EQ(s.fluids[0].velocity[0], 1);
  EXPECT_EQ(s.fluids[0].velocity[1], 2);
  EXPECT_EQ(s.endTime, 0.25);
  EXPECT_EQ(s.name, "renamed");
  EXPECT_EQ(s.formats, (std::vector<std::string>{"ply", "csv"}));
  // an override of a key that does not exist is an unknown key, with its path
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"wcsph.stifness=1"}), "/wcsph/stifness: unknown key"));
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"fluids.3.spacing=1"}), "not an index"));
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"novalue"}), "key.path=value"));
  // a number no double holds is that, not a string (in a file it is "number overflow" too)
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"particle_spacing=1e400"}),
                         "--set particle_spacing: not valid JSON: number overflow, got 1e400"));
  // an index into an array the scene does not have would make an object with a key "0"
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"emitters.0.speed=1"}),
                         "--set emitters.0.speed: /emitters is not in the scene: an index needs an array to index"));
}

// sceneSolver reads `solver` the way the loader does: an override's value is JSON when it parses,
// else a plain string, so both spellings of --set name the same solver as the scene it loads.
TEST(SceneLoader, SceneSolverIsTheSolverTheLoaderSees) {
  const auto file = std::filesystem::temp_directory_path() / ("sph_solver_" + std::to_string(::getpid()) + ".json");
  {
    std::ofstream out(file);
    out << R"({"dimension": 2, "domain": {"min": [0, 0], "max": [1, 1]}, "particle_spacing": 0.05,
      "solver": "pbf", "fluids": [{"min": [0, 0], "max": [0.5, 0.5]}]})";
  }
  for (const std::vector<std::string>& ov : std::vector<std::vector<std::string>>{
           {}, {"solver=dfsph"}, {"solver=\"dfsph\""}, {"solver=dfsph", "solver=wcsph"}})
    EXPECT_EQ(sceneSolver(file, ov), loadSceneFile(file, ov).solver) << (ov.empty() ? "" : ov.back());
  EXPECT_EQ(sceneSolver(file), "pbf");
  EXPECT_EQ(sceneSolver(file, {"solver=\"dfsph\""}), "dfsph");
  std::filesystem::remove(file);
  // a file that is missing or not a JSON object names no solver: the default (loading it reports why)
  EXPECT_EQ(sceneSolver(file), SceneDesc{}.solver);
}

TEST(SceneLoader, ListsEveryProblemWithItsPath) {
  const char* bad = R"({"dimension": 2, "domain": {"min": [0, 0], "max": [1, 1]}, "particle_spacing": 0.05,
    "fluids": [{"min": [0, 0], "max": [0.5, 0.5]}, {"min": [0, 0], "max": [0.5, 0.5], "spacing": -0.01}],
    "wcsph": {"viscosity": "thick", "alpha": -1, "colour": 3}, "time": {"end": 0}, "kernel": {"support_radius": 0.01}})";
  const auto p = problemsOf(bad);
  EXPECT_TRUE(hasProblem(p, "/fluids/1/spacing: must be > 0, got -0.01"));
  EXPECT_TRUE(hasProblem(p, "/wcsph/viscosity: must be a number, got string \"thick\""));
  EXPECT_TRUE(hasProblem(p, "/wcsph/alpha: must be >= 0, got -1"));
  EXPECT_TRUE(hasProblem(p, "/wcsph/colour: unknown key"));
  EXPECT_TRUE(hasProblem(p, "/time/end: must be > 0, got 0"));
  EXPECT_TRUE(hasProblem(p, "/kernel/support_radius: must be > /particle_spacing"));
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"kernel.support_radius=1e38"}),
                         "/kernel/support_radius: must be at most 50 x /particle_spacing (2.5 m"));
  EXPECT_GE(p.size(), 6u);
}

TEST(SceneLoader, GeometryProblems) {
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"fluids.0.max=[1.5,0.5]"}), "/fluids/0: fluid outside the domain"));
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"fluids=[]"}), "no fluid"));
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"fluids.0.max=[0.01,0.5]"}), "/fluids/0: empty fluid"));
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"domain.max=[0,1]"}), "/domain/max/0: must be > /domain/min/0"));
  EXPECT_TRUE(
      hasProblem(problemsOf(kMinimal2D, {"fluids.0.max=[0.5]"}), "/fluids/0/max: must be an array of 2 numbers"));
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"dimension=4"}), "/dimension: must be 2 or 3"));
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"fluids.0.shape=\"sphere\""}), "/fluids/0/shape: must be one of"));
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"output.fps=1e7"}), "/output/fps: gives 10000001 frames"));
  // overlapping blocks would put two particles at the overlap's lattice sites; blocks meeting along
  // a face are fine
  const std::string first = "fluids=[{\"min\": [0, 0], \"max\": [0.5, 0.5]}, ";
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {first + "{\"min\": [0.4, 0], \"max\": [0.6, 0.5]}]"}),
                         "/fluids/1: overlaps /fluids/0"));
  EXPECT_TRUE(
      hasProblem(problemsOf(kMinimal2D, {first + "{\"shape\": \"disc\", \"center\": [0.55, 0.3], \"radius\": 0.1}]"}),
                 "/fluids/1: overlaps /fluids/0"));
  EXPECT_NO_THROW(parseScene(kMinimal2D, "test", {first + "{\"min\": [0.5, 0], \"max\": [0.7, 0.5]}]"}));
  // a probe named t would repeat probes.csv's time column
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"probes={\"points\": [{\"name\": \"t\", \"position\": [0.1, 0.1]}]}"}),
                         "/probes/points/0/name: must be non-empty, without commas, quotes or control characters (line "
                         "breaks, tabs, NUL), and not \"t\""));
  // a probe's name heads a CSV column: no NUL, tab or other control character in it
  for (const char* name : {"a\\u0000b", "a\\tb", "a\\nb"})
    EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {std::string("probes={\"points\": [{\"name\": \"") + name +
                                                   "\", \"position\": [0.1, 0.1]}]}"}),
                           "/probes/points/0/name: must be non-empty, without commas, quotes or control characters"))
        << name;
  // a sink that does not meet the domain would remove nothing
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {R"(sinks=[{"min":[0,0],"max":[0.1,0.1]},{"min":[5,5],"max":[6,6]}])"}),
                         "/sinks/1: lies outside the domain ([0.0,0.0] to [1.0,1.0]): it would remove nothing"));
  EXPECT_NO_THROW(parseScene(kMinimal2D, "test", {R"(sinks=[{"min":[0.9,-1],"max":[2,0.1]}])"}));  // it overlaps
  // a step that could never reach the end time: 1 s / 1e-30 s is 1e30 steps, more than 1e9
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"time.fixed_dt=1e-30"}),
                         "/time/fixed_dt: gives 1e+30 steps to /time/end (1 s), more than 1e+09, got 1e-30"));
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"time.max_dt=1e-12", "time.end=0.01"}),
                         "/time/max_dt: gives at least 1e+10 steps to /time/end (0.01 s), more than 1e+09"));
  EXPECT_NO_THROW(parseScene(kMinimal2D, "test", {"time.fixed_dt=1e-9"}));  // 1e9 steps: allowed
  // a name names the output folder: a NUL or a newline in it cannot
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"name=\"b\\u0000d\""}), "/name: must be a non-empty name"));
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"name=\"a\\nb\""}), "control characters, got \"a\\nb\""));
}

TEST(SceneLoader, ParseErrorGivesLineAndColumn) {
  const auto p = problemsOf("{\n  \"dimension\": 2,\n  \"domain\": {,\n}");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("not valid JSON: line 3, column 14"), std::string::npos) << p[0];
  // the parser stopped at a NUL and accepted the scene before it, whatever followed
  const auto nul = problemsOf(std::string(kMinimal2D) + "\n" + std::string(1, '\0') + "{\"particle_spacing\": -1}");
  ASSERT_EQ(nul.size(), 1u);
  EXPECT_NE(nul[0].find("not valid JSON: line 3, column 1: a NUL byte"), std::string::npos) << nul[0];
}

// /dev/zero (or a large data file named by mistake) is read up to a scene's largest size, not
// into memory whole
TEST(SceneLoader, RefusesAFileLargerThanAScene) {
  if (!std::filesystem::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero";
  try {
    loadSceneFile("/dev/zero");
    FAIL() << "read /dev/zero as a scene";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/zero: larger than 64 MiB, not a scene file"), std::string::npos)
        << e.what();
  }
}

TEST(SceneLoader, RefusesWhatDoesNotFitInMemory) {
  const SceneDesc s = parseScene(kMinimal2D, "test", {"particle_spacing=1e-6", "kernel.support_radius=2e-6"});
  EXPECT_THROW(checkMemory(s), SceneError);  // 2.5e11 particles
  try {
    checkMemory(s, 1e9);
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("/fluids/0: too many particles"), std::string::npos) << e.what();
  }
  // an emitter that would add more than the counts hold is named, with its own advice
  const SceneDesc jet = parseScene(kMinimal2D, "test",
                                   {"emitters=[{\"position\": [0.7, 0.7], \"direction\": [0, -1], \"radius\": 0.1, "
                                    "\"speed\": 1e38}]"});
  try {
    checkMemory(jet, 1e9);
    ADD_FAILURE() << "accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("/emitters/0: too many particles: more than 1e18 particles (use a larger "
                                         "spacing, or a lower rate, speed or radius)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(checkMemory(parseScene(kMinimal2D, "test")));
}

TEST(SceneLoader, SphereBlockMatchesItsVolume) {
  const SceneDesc s =
      parseScene(R"({"dimension": 3, "domain": {"min": [0,0,0], "max": [1,1,1]}, "particle_spacing": 0.02,
    "fluids": [{"shape": "sphere", "center": [0.5,0.5,0.5], "radius": 0.2}]})",
                 "test");
  const double n = static_cast<double>(countBlockParticles(s)[0]);
  const double expected = 4.0 / 3.0 * M_PI * std::pow(0.2 / 0.02, 3);  // volume / spacing^3
  EXPECT_NEAR(n, expected, 0.03 * expected);
  Simulation<3> sim(s);
  EXPECT_EQ(sim.particleCount(), countBlockParticles(s)[0]);
  for (const auto& x : sim.particles().position) EXPECT_LE(glm::length(x - Vec<3>(0.5f)), 0.2f + 1e-5f);
}

// An emitter without a sink: layer k leaves at t_k = k * spacing / speed (a continuous jet),
// so after the step starting at t the count is layerSize * (floor(t speed / spacing) + 1).
TEST(SimulationEmitter, AddsLayersAtTheScheduledRate) {
  SceneDesc s = loadSceneFile(kScenes / "fountain_3d.json", {"sinks=[]", "emitters.0.stop=0.05"});
  Simulation<3> sim(s);
  {
    // the first layer leaves along the direction at the speed
    Simulation<3> one(s);
    one.step();
    const Vec<3> dir = glm::normalize(Vec<3>(0.5f, 0, 1));
    ASSERT_EQ(one.particleCount(), 12u);
    for (const auto& v : one.particles().velocity) EXPECT_NEAR(glm::dot(v, dir), 2.0f, 0.01f);
  }
  const auto layer = emitterLayerSize(s, s.emitters[0]);
  EXPECT_EQ(layer, 12u);  // lattice points of spacing 1 cm within 2 cm of the nozzle centre
  const double speed = 2.0, dx = 0.01;
  while (sim.time() < 0.08) {
    const double t = sim.time();
    sim.step();
    const double layers = std::min(std::floor(t * speed / dx + 1e-9) + 1, std::ceil(0.05 * speed / dx - 1e-9));
    ASSERT_EQ(sim.particleCount(), layer * static_cast<std::size_t>(layers)) << "t = " << t;
  }
  EXPECT_EQ(sim.counters().particlesEmitted, sim.particleCount());
  EXPECT_EQ(sim.particleCount(), 12u * 10u);  // 10 layers at t = 0, 0.005, ..., 0.045
}

double soundSpeedOf(const std::vector<Diagnostic>& diagnostics) {
  for (const auto& d : diagnostics)
    if (d.key == "sound_speed") return d.value;
  return -1;
}

// The automatic sound speed of a scene whose fluid all comes from an emitter counts the speed
// the jet reaches at the floor, by energy: c0 = 10 sqrt(v^2 + 2 |g| f), f the nozzle's height
// above the domain's floor. It is the same before the first step (what `sphkit info` reports) and
// after it (what the run uses). Before, the run saw only the first layers and took 10 v (the
// fountain: 20 m/s), and `info` took the domain's height (39.6 m/s).
TEST(SimulationEmitter, AutomaticSoundSpeedCountsTheFall) {
  struct Case {
    std::vector<std::string> set;
    double speed, g, height;  // the nozzle's speed, |g|, and the nozzle's height above the floor
  };
  const std::vector<Case> cases = {
      {{}, 2.0, 9.81, 0.05},                                                            // the fountain as shipped
      {{"emitters.0.position=[0.3,0.3,0.6]", "emitters.0.speed=0.5"}, 0.5, 9.81, 0.6},  // a slow jet from high up
      // gravity up: the floor is the lid, 0.2 m above the nozzle
      {{"emitters.0.position=[0.3,0.3,0.6]", "gravity=[0,0,4]", "sinks=[]"}, 2.0, 4.0, 0.2}};
  for (const auto& c : cases) {
    std::vector<std::string> set = c.set;
    set.push_back("emitters.0.stop=0.05");
    const SceneDesc s = loadSceneFile(kScenes / "fountain_3d.json", set);
    const double expected = 10 * std::sqrt(c.speed * c.speed + 2 * c.g * c.height);
    Simulation<3> before(s);
    before.solver().initialize();
    EXPECT_NEAR(soundSpeedOf(before.diagnostics()), expected, 1e-5 * expected) << c.height;
    Simulation<3> run(s);
    run.step();
    ASSERT_GT(run.particleCount(), 0u);
    EXPECT_NEAR(soundSpeedOf(run.diagnostics()), expected, 1e-5 * expected) << c.height;
  }
}

TEST(SimulationSink, RemovesParticlesInside) {
  SceneDesc s = parseScene(kMinimal2D, "test", {"sinks=[{\"min\":[0,0],\"max\":[0.2,0.2]}]"});
  Simulation<2> sim(s);
  EXPECT_EQ(sim.particleCount(), 100u);
  sim.step();
  // the 4 x 4 particles at 0.025 + 0.05 k <= 0.2 start inside the sink
  EXPECT_EQ(sim.counters().particlesRemoved, 16u);
  EXPECT_EQ(sim.particleCount(), 84u);
  EXPECT_TRUE(sim.particles().consistent());
}

template <int D>
void expectSameState(const Simulation<D>& a, const Simulation<D>& b) {
  const auto& A = a.particles();
  const auto& B = b.particles();
  ASSERT_EQ(A.size(), B.size());
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.stepCount(), b.stepCount());
  EXPECT_EQ(0, std::memcmp(A.position.data(), B.position.data(), A.size() * sizeof(Vec<D>)));
  EXPECT_EQ(0, std::memcmp(A.velocity.data(), B.velocity.data(), A.size() * sizeof(Vec<D>)));
  EXPECT_EQ(0, std::memcmp(A.density.data(), B.density.data(), A.size() * sizeof(Real)));
  EXPECT_EQ(A.id, B.id);
}

TEST(Checkpoint, ResumeIsBitwiseIdenticalWithEmittersAndSinks) {
  // a sink across the jet's path, so that particles are removed early
  const SceneDesc s = loadSceneFile(kScenes / "fountain_3d.json",
                                    {"emitters.0.stop=0.3", R"(sinks=[{"min":[0.2,0,0],"max":[0.6,0.6,0.8]}])"});
  Simulation<3> ref(s);
  AnySimulation first = makeSimulation(s);
  auto& a = static_cast<Simulation<3>&>(*first);
  for (int i = 0; i < 150; ++i) ref.step(), a.step();
  const auto file = std::filesystem::temp_directory_path() / ("sph_ckpt_" + std::to_string(::getpid()) + ".sphc");
  // a run counter the checkpoint keeps as it was, and the schedule's position, which the resume
  // takes from the clock: the frames k / fps at or before t (t is before the end time)
  RunProgress pr;
  pr.nextFrame = 7;
  pr.checkpointsWritten = 5;
  a.setProgress(pr);
  writeCheckpoint(file, a);
  AnySimulation resumed = makeSimulation(s);
  readCheckpoint(file, *resumed);
  ASSERT_GT(s.fps, 0);
  ASSERT_LT(a.time(), s.endTime);
  EXPECT_EQ(resumed->progress().nextFrame, static_cast<std::uint64_t>(std::floor(a.time() * s.fps)) + 1);
  EXPECT_EQ(resumed->progress().checkpointsWritten, 5u);
  auto& b = static_cast<Simulation<3>&>(*resumed);
  expectSameState(a, b);
  for (int i = 0; i < 450; ++i) ref.step(), b.step();
  expectSameState(ref, b);
  EXPECT_GT(ref.counters().particlesRemoved, 0u) << "the run should reach the sink";
  EXPECT_EQ(ref.counters().particlesEmitted, b.counters().particlesEmitted);
  EXPECT_EQ(ref.counters().particlesRemoved, b.counters().particlesRemoved);
  EXPECT_EQ(ref.counters().maxCompression, b.counters().maxCompression);
  std::filesystem::remove(file);
}

// FNV-1a 64 of the payload after the 40-byte header, written out here from its definition
// (offset basis 14695981039346656037, prime 1099511628211); versions up to 2 used the basis
// 1469598103934665603.
std::uint64_t payloadHash(const std::string& file, std::uint64_t basis = 14695981039346656037ull) {
  std::uint64_t hash = basis;
  for (std::size_t i = 40; i < file.size(); ++i) hash = (hash ^ static_cast<unsigned char>(file[i])) * 1099511628211ull;
  return hash;
}

// A version 2 checkpoint (before the series were kept) is still read: the same file less the
// series' 48 bytes (a scene without probes and solids: two empty row blocks of (rows, width), no
// solids, an interval of length 0), with version 2 and its length and checksum redone.
TEST(Checkpoint, VersionTwoIsStillRead) {
  const SceneDesc s = parseScene(kMinimal2D, "test");
  AnySimulation sim = makeSimulation(s);
  for (int i = 0; i < 3; ++i) sim->step();
  const std::string v3 = encodeCheckpoint(*sim);
  std::uint64_t stored = 0;
  std::memcpy(&stored, v3.data() + 32, sizeof stored);
  EXPECT_EQ(stored, payloadHash(v3)) << "the header's checksum is FNV-1a 64 of the payload";
  auto& a = static_cast<Simulation<2>&>(*sim);
  const std::uint64_t n = a.particles().size();
  std::string tail(48, '\0');
  tail.append(reinterpret_cast<const char*>(&n), sizeof n);
  const std::size_t at = v3.find(tail);
  ASSERT_NE(at, std::string::npos) << "the empty series before the particle count";
  std::string v2 = v3.substr(0, at) + v3.substr(at + 48);
  const std::uint32_t version = 2;
  std::memcpy(v2.data() + 8, &version, sizeof version);
  const std::uint64_t payload = v2.size() - 40, hash = payloadHash(v2, 1469598103934665603ull);
  std::memcpy(v2.data() + 24, &payload, sizeof payload);
  std::memcpy(v2.data() + 32, &hash, sizeof hash);
  const auto file = std::filesystem::temp_directory_path() / ("sph_v2_" + std::to_string(::getpid()) + ".sphc");
  { std::ofstream(file, std::ios::binary) << v2; }
  AnySimulation fresh = makeSimulation(s);
  readCheckpoint(file, *fresh);
  expectSameState(a, static_cast<Simulation<2>&>(*fresh));
  std::filesystem::remove(file);
}

TEST(Checkpoint, CorruptTruncatedOrForeignFilesAreRefused) {
  const SceneDesc s = parseScene(kMinimal2D, "test");
  AnySimulation sim = makeSimulation(s);
  sim->step();
  const std::string good = encodeCheckpoint(*sim);
  const auto file = std::filesystem::temp_directory_path() / ("sph_bad_" + std::to_string(::getpid()) + ".sphc");
  auto expectError = [&](const std::string& data, const std::string& what, const SceneDesc& scene) {
    { std::ofstream(file, std::ios::binary) << data; }
    AnySimulation fresh = makeSimulation(scene);
    try {
      readCheckpoint(file, *fresh);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  std::string flipped = good;
  flipped[flipped.size() - 5] ^= 0x40;
  expectError(flipped, "checksum", s);
  expectError(good.substr(0, good.size() - 100), "truncated", s);
  expectError(good.substr(0, 20), "truncated", s);
  expectError("hello world, not a checkpoint", "bad magic", s);
  std::string version = good;
  version[8] = 9;
  expectError(version, "version 9 is not supported", s);
  expectError(good, "different scene", parseScene(kMinimal2D, "test", {"wcsph.alpha=0.5"}));
  const SceneDesc s3 =
      parseScene(R"({"dimension": 3, "domain": {"min": [0,0,0], "max": [1,1,1]}, "particle_spacing": 0.1,
    "fluids": [{"min": [0,0,0], "max": [0.5,0.5,0.5]}]})",
                 "test");
  expectError(good, "2D, the scene 3D", s3);
  std::filesystem::remove(file);
  AnySimulation fresh = makeSimulation(s);
  EXPECT_THROW(readCheckpoint("/nonexistent/x.sphc", *fresh), CheckpointError);
}

TEST(FrameWriters, CsvAndPlyLayout) {
  ParticleSet<2> P;
  ParticleInit<2> p;
  p.position = Vec<2>(0.25f, 0.5f);
  p.velocity = Vec<2>(1, -2);
  p.mass = 1;
  p.density = 1000;
  P.add(p);
  P.pressure[0] = 12.5f;
  const auto f = frameOf(P, 0.5);
  EXPECT_EQ(encodeCsv(f), "id,x,y,vx,vy,density,pressure\n0,0.25,0.5,1,-2,1000,12.5\n");
  const std::string ply = encodePly(f);
  const auto hdr = ply.find("end_header\n") + 11;
  ASSERT_NE(hdr, std::string::npos);
  EXPECT_EQ(ply.size() - hdr, 8 * sizeof(Real) + 4);
  Real z = -1;
  std::memcpy(&z, ply.data() + hdr + 2 * sizeof(Real), sizeof(Real));
  EXPECT_EQ(z, 0);  // 2D: z = 0
  EXPECT_EQ(frameFileName("vtk", 12), "frame_000012.vtu");
}

TEST(FrameWriters, FurtherArraysOnRequest) {
  ParticleSet<2> P;
  auto& w = P.addScalarField("warm_start", FieldRole::State);
  auto& g = P.addVectorField("grad", FieldRole::Scratch);
  ParticleInit<2> p;
  p.mass = 2;
  p.density = 1000;
  P.add(p);
  w[0] = 0.5f;
  g[0] = Vec<2>(3, 4);
  const auto f = frameOf(P, 0.0, {"mass", "warm_start", "grad"});
  EXPECT_EQ(encodeCsv(f), "id,x,y,vx,vy,density,pressure,mass,warm_start,grad_x,grad_y\n0,0,0,0,0,1000,0,2,0.5,3,4\n");
  const std::string vtu = encodeVtu(f);
  EXPECT_NE(vtu.find("Name=\"warm_start\""), std::string::npos);
  EXPECT_NE(vtu.find("Name=\"grad\" NumberOfComponents=\"3\""), std::string::npos);
  const std::string ply = encodePly(f);
  EXPECT_NE(ply.find("property float grad_y\n"), std::string::npos);
  EXPECT_EQ(ply.size() - (ply.find("end_header\n") + 11), 8 * sizeof(Real) + 4 + 5 * sizeof(Real));
  EXPECT_THROW(frameOf(P, 0.0, {"nonsense"}), std::invalid_argument);
  // in a scene: the WCSPH solver's arrays by name, an unknown name is a scene error
  EXPECT_NO_THROW(makeSimulation(parseScene(kMinimal2D, "test", {R"(output.fields=["inv_density","mass"])"})));
  try {
    makeSimulation(parseScene(kMinimal2D, "test", {R"(output.fields=["mass","kappa"])"}));
    ADD_FAILURE() << "accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("/output/fields/1: no particle array \"kappa\" with the wcsph solver"),
              std::string::npos)
        << e.what();
  }
}

TEST(SceneLoader, ValuesThatOverflowAFloatAndImpossibleSetupsAreSceneErrors) {
  // found by mutating every number of scenes/dam_break_2d.json to 1e300
  for (const char* ov : {"gravity=[0,1e300]", "fluids.0.velocity=[1e300,0]", "fluids.0.rest_density=1e300",
                         "domain.max=[1e300,1]", "wcsph.stiffness=1e300"}) {
    const auto p = problemsOf(kMinimal2D, {ov});
    EXPECT_TRUE(hasProblem(p, "must fit a " + std::to_string(8 * sizeof(Real)) + "-bit float"))
        << ov << ": " << p.front();
  }
  // an integer key beyond int: 2^64 - 1 was read as -1, 3e9 clamped silently
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"numerics.reorder_interval=18446744073709551615"}),
                         "/numerics/reorder_interval: must fit a 32-bit integer, got 18446744073709551615"));
  EXPECT_TRUE(hasProblem(problemsOf(kMinimal2D, {"numerics.reorder_interval=3000000000"}),
                         "/numerics/reorder_interval: must fit a 32-bit integer, got 3000000000"));
  // automatic stiffness with nothing to scale it by: no gravity, no motion
  const SceneDesc still = parseScene(kMinimal2D, "test", {"gravity=[0,0]"});
  try {
    makeSimulation(still);
    ADD_FAILURE() << "accepted";
  } catch (const SceneError& e) {
    ASSERT_EQ(e.problems.size(), 1u);
    EXPECT_EQ(e.problems[0].rfind("/wcsph/stiffness: cannot be chosen automatically", 0), 0u) << e.problems[0];
  }
  // an automatic choice that overflows names what made it: here the fluid's speed 3e19 m/s
  // (c0 = 3e20 fits a float, c0^2 does not), not gravity
  try {
    makeSimulation(parseScene(kMinimal2D, "test", {"fluids.0.velocity=[3e19,0]"}));
    ADD_FAILURE() << "accepted";
  } catch (const SceneError& e) {
    ASSERT_EQ(e.problems.size(), 1u);
    EXPECT_EQ(
        e.problems[0].rfind("/wcsph/stiffness: the automatic choice c0 = 10 x the fastest fluid particle's speed", 0),
        0u)
        << e.problems[0];
  }
  // with the stiffness set, or the fluid moving, it runs
  EXPECT_NO_THROW(makeSimulation(parseScene(kMinimal2D, "test", {"gravity=[0,0]", "wcsph.stiffness=100"})));
  EXPECT_NO_THROW(makeSimulation(parseScene(kMinimal2D, "test", {"gravity=[0,0]", "fluids.0.velocity=[1,0]"})));
}

}  // namespace
}  // namespace sph
