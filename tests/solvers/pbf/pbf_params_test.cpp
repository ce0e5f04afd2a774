// The PBF solver's parameters: every bad value is a scene error with its JSON path, all at once,
// and the rules between keys (min <= max iterations, min_dt <= /time/max_dt) as well.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../../unit/scene_error_util.hpp"
#include "sph/scene/scene_loader.hpp"
#include "sph/solvers/pbf/pbf_params.hpp"
#include "sph/solvers/registry.hpp"

namespace sph {
namespace {

const char* kScene = R"({"dimension": 2, "domain": {"min": [0, 0], "max": [1, 1]}, "particle_spacing": 0.05,
  "solver": "pbf", "fluids": [{"min": [0, 0], "max": [0.5, 0.5]}]})";

std::vector<std::string> problemsOf(const std::vector<std::string>& overrides) {
  return test::problemsOf(kScene, overrides);
}

bool anyStartsWith(const std::vector<std::string>& v, const std::string& s) {
  for (const auto& x : v)
    if (x.rfind(s, 0) == 0) return true;
  return false;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += "\n  " + x;
  return s;
}

TEST(PbfParams, DefaultsAreValidAndRegistered) {
  EXPECT_NO_THROW(parseScene(kScene, "test"));
  const SolverEntry* e = findSolver("pbf");
  ASSERT_NE(e, nullptr);
  EXPECT_TRUE(e->builtIn);
  PbfParams p;
  EXPECT_TRUE(rangeProblems(p).empty());
  EXPECT_TRUE(p.crossProblems(CommonParams::defaults(2)).empty());
}

TEST(PbfParams, EachBadValueIsASceneErrorWithItsPath) {
  struct Case {
    const char* set;
    const char* message;
  };
  const Case cases[] = {
      {"pbf.max_density_error=0", "/pbf/max_density_error: must be > 0, got 0"},
      {"pbf.max_density_error=-0.1", "/pbf/max_density_error: must be > 0, got -0.1"},
      {"pbf.min_iterations=0", "/pbf/min_iterations: must be >= 1, got 0"},
      {"pbf.max_iterations=0", "/pbf/max_iterations: must be >= 1, got 0"},
      {"pbf.relaxation=0", "/pbf/relaxation: must be > 0, got 0"},
      {"pbf.artificial_pressure=-1", "/pbf/artificial_pressure: must be >= 0, got -1"},
      {"pbf.artificial_pressure_exponent=0", "/pbf/artificial_pressure_exponent: must be in [1, 16], got 0"},
      {"pbf.artificial_pressure_distance=0", "/pbf/artificial_pressure_distance: must be in (0, 1], got 0"},
      {"pbf.xsph=1.5", "/pbf/xsph: must be in [0, 1], got 1.5"},
      {"pbf.vorticity=-0.1", "/pbf/vorticity: must be >= 0, got -0.1"},
      {"pbf.viscosity=-1", "/pbf/viscosity: must be >= 0, got -1"},
      {"pbf.min_dt=0", "/pbf/min_dt: must be > 0, got 0"},
      {"pbf.force_factor=0", "/pbf/force_factor: must be > 0, got 0"},
      {"pbf.min_dt=0.01", "/pbf/min_dt: must be <= /time/max_dt (0.005), got 0.01"},
      {"pbf.min_iterations=5", "/pbf/min_iterations: must be <= max_iterations (100), got 5"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> overrides = {c.set};
    if (std::string(c.set) == "pbf.min_iterations=5") overrides.push_back("pbf.max_iterations=3");
    const auto problems = problemsOf(overrides);
    const std::string want = std::string(c.set) == "pbf.min_iterations=5"
                                 ? "/pbf/min_iterations: must be <= max_iterations (3), got 5"
                                 : c.message;
    EXPECT_TRUE(anyStartsWith(problems, want)) << c.set << ":" << joined(problems);
  }
}

TEST(PbfParams, AllProblemsAreListedAtOnce) {
  const auto problems = problemsOf({"pbf.max_density_error=0", "pbf.max_iterations=0", "pbf.xsph=-1"});
  EXPECT_TRUE(anyStartsWith(problems, "/pbf/max_density_error")) << joined(problems);
  EXPECT_TRUE(anyStartsWith(problems, "/pbf/max_iterations")) << joined(problems);
  EXPECT_TRUE(anyStartsWith(problems, "/pbf/xsph")) << joined(problems);
}

TEST(PbfParams, SectionOfAnotherSolverIsRejected) {
  const auto problems = problemsOf({"wcsph.alpha=0.1"});
  EXPECT_TRUE(anyStartsWith(problems, "/wcsph: parameters of solver \"wcsph\", but /solver is \"pbf\""))
      << joined(problems);
}

}  // namespace
}  // namespace sph
