#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sph/scene/fluid_block.hpp"
#include "sph/solvers/wcsph/wcsph_solver.hpp"
#include "test_util.hpp"

namespace sph {
namespace {

template <class T>
class ParamsTest : public ::testing::Test {
 public:
  static constexpr int D = T::value;
};
TYPED_TEST_SUITE(ParamsTest, test::Dims);

template <int D>
std::string initializeError(const WcsphParams<D>& p, const BoxBoundaryParams<D>& box, Real mass = 1) {
  WcsphSolver<D> s(p, box);
  ParticleInit<D> init;
  init.position = Vec<D>(0.5f);
  init.mass = mass;
  s.particles().add(init);
  try {
    s.initialize();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

template <int D>
WcsphParams<D> goodParams() {
  WcsphParams<D> p;
  p.supportRadius = 0.1f;
  return p;
}

TYPED_TEST(ParamsTest, DefaultsWithSupportRadiusAreValid) {
  constexpr int D = TestFixture::D;
  EXPECT_TRUE(goodParams<D>().validate().empty());
  EXPECT_EQ(initializeError<D>(goodParams<D>(), {}), "");
  // h is the one value without a default
  EXPECT_FALSE(WcsphParams<D>{}.validate().empty());
}

TYPED_TEST(ParamsTest, EachBadFieldIsNamed) {
  constexpr int D = TestFixture::D;
  const Real nan = std::numeric_limits<Real>::quiet_NaN();
  struct Case {
    const char* field;
    void (*apply)(WcsphParams<D>&);
  };
  const Case cases[] = {
      {"supportRadius", [](WcsphParams<D>& p) { p.supportRadius = 0; }},
      {"supportRadius", [](WcsphParams<D>& p) { p.supportRadius = -0.01f; }},
      {"stiffness", [](WcsphParams<D>& p) { p.stiffness = -5; }},
      {"restDensity", [](WcsphParams<D>& p) { p.restDensity = 0; }},
      {"viscosity", [](WcsphParams<D>& p) { p.viscosity = -1; }},
      {"cflFactor", [](WcsphParams<D>& p) { p.cflFactor = 2; }},
      {"gravity[1]", [](WcsphParams<D>& p) { p.gravity[1] = std::numeric_limits<Real>::quiet_NaN(); }},
      {"alpha", [](WcsphParams<D>& p) { p.alpha = -0.1f; }},
      {"epsilon", [](WcsphParams<D>& p) { p.epsilon = 0; }},
  };
  for (const Case& c : cases) {
    WcsphParams<D> p = goodParams<D>();
    c.apply(p);
    const auto problems = p.validate();
    ASSERT_EQ(problems.size(), 1u) << c.field;
    EXPECT_EQ(problems[0].rfind(c.field, 0), 0u) << problems[0];
    EXPECT_NE(initializeError<D>(p, {}).find(c.field), std::string::npos);
  }
  (void)nan;
}

TYPED_TEST(ParamsTest, AllProblemsAreListedAtOnce) {
  constexpr int D = TestFixture::D;
  WcsphParams<D> p;
  p.supportRadius = -1;
  p.stiffness = -1;
  p.gravity[0] = std::numeric_limits<Real>::infinity();
  BoxBoundaryParams<D> box;
  box.max[0] = -1;
  box.restitution = 2;
  const std::string msg = initializeError<D>(p, box, -3);
  for (const char* f : {"supportRadius: must be > 0, got -1", "stiffness", "gravity[0]", "box.max[0]",
                        "box.restitution", "mass: must be > 0, got -3"})
    EXPECT_NE(msg.find(f), std::string::npos) << f << " not in:\n" << msg;
}

TYPED_TEST(ParamsTest, ZeroMassAndNaNPositionRejected) {
  constexpr int D = TestFixture::D;
  EXPECT_NE(initializeError<D>(goodParams<D>(), {}, 0).find("(id 0).mass"), std::string::npos);
  WcsphSolver<D> s(goodParams<D>(), {});
  ParticleInit<D> init;
  init.mass = 1;
  init.position[0] = std::numeric_limits<Real>::quiet_NaN();
  s.particles().add(init);
  EXPECT_THROW(s.initialize(), std::invalid_argument);
}

TYPED_TEST(ParamsTest, AutomaticStiffnessFollowsFluidHeight) {
  constexpr int D = TestFixture::D;
  WcsphParams<D> p;
  p.supportRadius = 0.02f;
  BoxBoundaryParams<D> box;
  box.max = Vec<D>(1);
  WcsphSolver<D> s(p, box);
  Vec<D> hi(0.2f);
  hi[D - 1] = 0.4f;
  addFluidBox<D>(s.particles(), Vec<D>(0), hi, 0.01f, 1000);
  s.initialize();
  // c0 = 10 sqrt(2 g H), H = 0.4 m (top particle at 0.395 plus half a spacing)
  EXPECT_NEAR(s.soundSpeed(), 10 * std::sqrt(2 * 9.81 * 0.4), 1e-3);
  EXPECT_NEAR(s.stiffness(), 100 * 2 * 9.81 * 0.4, 0.05);
  // no gravity, nothing moving: the choice is impossible and must be asked for
  p.gravity = Vec<D>(0);
  WcsphSolver<D> still(p, box);
  addFluidBox<D>(still.particles(), Vec<D>(0), hi, 0.01f, 1000);
  EXPECT_THROW(still.initialize(), std::invalid_argument);
}

}  // namespace
}  // namespace sph
