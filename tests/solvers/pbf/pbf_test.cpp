// The PBF solver (Macklin & Mueller 2013): a particle and a body in free fall fall
// ballistically, a resting column stays at rest at a step far beyond the WCSPH one, a dam break
// follows Martin & Moyce as the WCSPH one does, a fixed count of four iterations keeps a 3D dam
// break within 1 % compression, and the run is bitwise the same for any thread count and across
// a checkpoint.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

#include "../../physics/physics_util.hpp"
#include "../../unit/test_util.hpp"
#include "sph/parallel/parallel_for.hpp"
#include "sph/solvers/pbf/pbf_solver.hpp"

namespace sph {
namespace {

template <class T>
class PbfTest : public ::testing::Test {
 public:
  static constexpr int D = T::value;
};
TYPED_TEST_SUITE(PbfTest, test::Dims);

std::vector<std::string> pbf(std::vector<std::string> more = {}) {
  more.insert(more.begin(), {"solver=pbf", "wcsph=null"});
  return more;
}

/// "[a, last]" in 2D, "[a, a, last]" in 3D (the last axis is up).
std::string point(int D, const char* a, const char* last) {
  return std::string("[") + a + (D == 3 ? std::string(",") + a : "") + "," + last + "]";
}

const PbfSolver<2>& pbfOf(const Simulation<2>& s) {
  return dynamic_cast<const PbfSolver<2>&>(s.solver());
}
const PbfSolver<3>& pbfOf(const Simulation<3>& s) {
  return dynamic_cast<const PbfSolver<3>&>(s.solver());
}

// Symplectic Euler under gravity alone gives v = -g t exactly and a fall of
// g sum_k dt_k t_k, which lies between g t^2 / 2 and g t^2 / 2 + g t max(dt) / 2 (a Riemann sum of
// g t over the steps, taken at their ends). The constraint has nothing to correct: a lone
// particle sums to less than rest density, the interior of a lattice block to rest density (to
// float rounding, ~1e-7), so a particle and a block must fall so; XSPH of a uniform velocity is 0.
template <int D>
void checkFreeFall(const std::string& lo, const std::string& hi) {
  const Real dx = D == 2 ? 0.01f : 0.02f, g = 9.81f;
  auto s = test::simulationOf<D>(test::hydrostaticColumnJson(D, 1, 2, dx),
                                 pbf({"fluids.0.min=" + lo, "fluids.0.max=" + hi, "initial_pressure=\"none\""}));
  ASSERT_GT(s->particles().size(), 0u);
  std::vector<Real> y0;
  for (const auto& x : s->particles().position) y0.push_back(x[D - 1]);
  std::vector<ParticleId> ids = s->particles().id;
  Real maxDt = 0;
  for (int n = 0; n < 40; ++n) maxDt = std::max(maxDt, s->step().dt);
  const Real t = static_cast<Real>(s->time());
  ASSERT_GT(t, 0.1f);
  const auto& P = s->particles();
  ASSERT_EQ(P.size(), y0.size());
  for (std::size_t i = 0; i < P.size(); ++i) {
    const std::size_t k = static_cast<std::size_t>(std::find(ids.begin(), ids.end(), P.id[i]) - ids.begin());
    // float32 sums over the steps: a relative 1e-4 covers their rounding
    EXPECT_NEAR(P.velocity[i][D - 1], -g * t, 1e-4f * g * t) << "particle " << i;
    for (int a = 0; a < D - 1; ++a) EXPECT_NEAR(P.velocity[i][a], 0.0f, 1e-4f * g * t);
    const Real fall = y0[k] - P.position[i][D - 1];
    EXPECT_GE(fall, 0.5f * g * t * t * (1 - 1e-4f)) << "particle " << i;
    EXPECT_LE(fall, (0.5f * g * t * t + 0.5f * g * t * maxDt) * (1 + 1e-4f)) << "particle " << i;
  }
}

TYPED_TEST(PbfTest, FreeFallingParticleAndBlockFallBallistically) {
  constexpr int D = TestFixture::D;
  {
    SCOPED_TRACE("one particle");
    checkFreeFall<D>(point(D, "0.5", "1.5"), point(D, D == 2 ? "0.51" : "0.52", D == 2 ? "1.51" : "1.52"));
  }
  {
    SCOPED_TRACE("a block");
    checkFreeFall<D>(point(D, "0.4", "1.2"), point(D, "0.6", "1.4"));
  }
}

// A column at rest for 1 s at a fixed step of 10 x the WCSPH step of the same scene (2.9 ms in
// 2D, 5.7 ms in 3D; PBF's adaptive step stays below it at rest, force_factor 0.1): it stays at
// rest, every step converges within the tolerance of the density solve, nothing leaves the box.
TYPED_TEST(PbfTest, RestingColumnStaysAtRestAtTenTimesTheWcsphStep) {
  constexpr int D = TestFixture::D;
  const Real H = 0.1f, dx = D == 2 ? 0.005f : 0.01f, g = 9.81f;
  Real wcsphDt = 0;
  {
    auto w = test::hydrostaticColumn<D>(0.1f, H, dx);
    wcsphDt = w->step().dt;
  }
  const std::string dt = jsonReal(10 * wcsphDt);
  auto s = test::hydrostaticColumn<D>(0.1f, H, dx, pbf({"time.fixed_dt=" + dt, "time.max_dt=" + dt}));
  while (s->time() < 1.0) EXPECT_GE(s->step().dt, 10 * wcsphDt * (1 - 1e-6f));
  const auto& P = s->particles();
  Real vmax = 0;
  double kinetic = 0, potentialScale = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    EXPECT_TRUE(s->solver().domain().contains(P.position[i])) << "particle " << i;
    vmax = std::max(vmax, glm::length(P.velocity[i]));
    kinetic += 0.5 * P.mass[i] * glm::dot(P.velocity[i], P.velocity[i]);
    potentialScale += P.mass[i] * g * H;
  }
  // 5 % of sqrt(g H), the speed of a surface wave as deep as the column; the kinetic energy
  // bound of the WCSPH hydrostatic test
  EXPECT_LT(vmax, 0.05f * std::sqrt(g * H));
  EXPECT_LT(kinetic, 1e-3 * potentialScale);
  // every step ended within the tolerance (none stopped at max_iterations), and the common
  // measure of every step's density (the same mean, at the same positions) is within it
  EXPECT_EQ(pbfOf(*s).unconvergedSteps(), 0u);
  EXPECT_LE(s->counters().maxMeanCompression, PbfParams{}.maxDensityError / 100) << "worst step's mean compression";
}

// The 2D dam break of the WCSPH test (Martin & Moyce's column, a/dx = 20) with the bounds it
// meets: the surge has crossed the 6a tank by t = 0.5 s (T = 14.7), and during the collapse the
// largest compression stays below 3 %.
TEST(PbfDamBreak2D, SurgeCrossesTheTankAsInMartinAndMoyce) {
  const double a = 0.05715, dx = a / 20;
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", v);
    return std::string(b);
  };
  auto s = test::simulationOf<2>(std::string(defaultSceneText()),
                                 pbf({"particle_spacing=" + num(dx), "kernel.support_radius=" + num(2 * dx)}));
  double collapseCompression = 0;
  while (s->time() < 0.2)
    collapseCompression = std::max(collapseCompression, static_cast<double>(s->step().maxCompression));
  while (s->time() < 0.5) s->step();
  const auto& P = s->particles();
  double front = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    ASSERT_TRUE(s->solver().domain().contains(P.position[i])) << "particle " << i;
    ASSERT_TRUE(std::isfinite(P.density[i]));
    front = std::max(front, static_cast<double>(P.position[i][0]));
  }
  EXPECT_GT(front, 5.5 * a);
  EXPECT_LT(collapseCompression, 0.03);
}

// Macklin & Mueller's fixed count of four iterations per step (min = max = 4): in a small 3D dam
// break (the dam_break_3d scene at 1 cm, 4,000 particles) the mean compression of every step,
// collapse and impact on the far wall included, stays below 1 %.
TEST(PbfDamBreak3D, FourIterationsKeepTheMeanCompressionBelowOnePercent) {
  std::ifstream in(std::string(SPH_SCENES_DIR) + "/dam_break_3d.json");
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(json.empty());
  auto s = test::simulationOf<3>(json, pbf({"particle_spacing=0.01", "kernel.support_radius=0.02",
                                            "pbf.min_iterations=4", "pbf.max_iterations=4"}));
  while (s->time() < 0.6) s->step();
  EXPECT_EQ(pbfOf(*s).meanIterations(), 4.0);
  EXPECT_LT(s->counters().maxMeanCompression, 0.01);
  const auto& P = s->particles();
  double front = 0;
  for (std::size_t i = 0; i < P.size(); ++i) front = std::max(front, static_cast<double>(P.position[i][0]));
  EXPECT_GT(front, 0.55) << "by t = 0.6 s the surge has reached the far wall at 0.6 m";
}

TYPED_TEST(PbfTest, OneAndTwoThreadsGiveBitwiseSameState) {
  constexpr int D = TestFixture::D;
  // every term on: artificial pressure, vorticity confinement, XSPH and viscosity
  const auto overrides = pbf({"pbf.artificial_pressure=0.01", "pbf.vorticity=0.01", "pbf.viscosity=1e-4"});
  const auto a = test::movingColumnPositions<D>(1, 40, overrides);
  const auto b = test::movingColumnPositions<D>(2, 40, overrides);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])), 0);
}

// The solver's counters and step scale are its saved state, the rest lives in the particles: a
// resumed run continues bitwise.
TYPED_TEST(PbfTest, ResumeFromCheckpointIsBitwise) {
  constexpr int D = TestFixture::D;
  const std::string json = test::hydrostaticColumnJson(D, 0.2f, 0.1f, D == 2 ? 0.005f : 0.01f);
  const auto overrides = pbf({"fluids.0.max=" + std::string(D == 2 ? "[0.08,0.1]" : "[0.08,0.1,0.1]"),
                              "pbf.vorticity=0.01", "pbf.time_step=\"iterations\""});
  const auto [ref, b] = test::resumedRun<D>(json, overrides, "pbf");
  const auto& A = ref->particles();
  const auto& B = b->particles();
  ASSERT_EQ(A.size(), B.size());
  EXPECT_EQ(ref->time(), b->time());
  EXPECT_EQ(0, std::memcmp(A.position.data(), B.position.data(), A.size() * sizeof(Vec<D>)));
  EXPECT_EQ(0, std::memcmp(A.velocity.data(), B.velocity.data(), A.size() * sizeof(Vec<D>)));
  EXPECT_EQ(pbfOf(*ref).meanIterations(), pbfOf(*b).meanIterations());
}

}  // namespace
}  // namespace sph
