// The DFSPH solver (Bender & Koschier 2015, 2017): a body in free fall keeps its lattice and
// falls ballistically, a resting column holds hydrostatic pressure, and the run is bitwise the
// same for any thread count and across a checkpoint.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "../../physics/physics_util.hpp"
#include "../../unit/test_util.hpp"
#include "sph/parallel/parallel_for.hpp"
#include "sph/scene/builtin_scenes.hpp"
#include "sph/solvers/dfsph/dfsph_params.hpp"

namespace sph {
namespace {

template <class T>
class DfsphTest : public ::testing::Test {
 public:
  static constexpr int D = T::value;
};
TYPED_TEST_SUITE(DfsphTest, test::Dims);

std::vector<std::string> dfsph(std::vector<std::string> more = {}) {
  more.insert(more.begin(), {"solver=dfsph", "wcsph=null"});
  return more;
}

// A block far from every wall, moving as one: its velocity field has no divergence and its
// interior is at rest density, so neither solve may act and every particle falls as
// v = v0 + g t (the pressure-free update is exact for a uniform field).
TYPED_TEST(DfsphTest, FreeFallingBlockFallsBallisticallyWithoutPressure) {
  constexpr int D = TestFixture::D;
  const Real dx = D == 2 ? 0.01f : 0.02f;
  auto s = test::simulationOf<D>(test::hydrostaticColumnJson(D, 1, 2, dx),
                                 dfsph({"fluids.0.min=" + std::string(D == 2 ? "[0.4,1.2]" : "[0.4,0.4,1.2]"),
                                        "fluids.0.max=" + std::string(D == 2 ? "[0.6,1.4]" : "[0.6,0.6,1.4]"),
                                        "initial_pressure=\"none\"", "dfsph.viscosity=0"}));
  for (int n = 0; n < 20; ++n) s->step();
  const Real t = s->time();
  ASSERT_GT(t, 0.02f);
  const auto& P = s->particles();
  for (std::size_t i = 0; i < P.size(); ++i) {
    EXPECT_NEAR(P.velocity[i][D - 1], -9.81f * t, 1e-4f * 9.81f * t) << "particle " << i;
    // float32 density sums of the lattice are rest density to ~1e-7: the same relative bound
    for (int k = 0; k < D - 1; ++k) EXPECT_NEAR(P.velocity[i][k], 0.0f, 1e-4f * 9.81f * t);
  }
}

/// The pressure profile of a column of height H: a least-squares line through the particles
/// below the free-surface layers (deeper than 3 dx), as slope / (-rho0 g) and its value at the
/// lowest particle over rho0 g (H - y) there: both 1 for p = rho0 g (H - y).
template <int D>
std::pair<double, double> pressureProfile(const ParticleSet<D>& P, double H, double dx) {
  double sy = 0, sp = 0, syy = 0, syp = 0, bottom = INFINITY;
  int n = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const double y = P.position[i][D - 1];
    bottom = std::min(bottom, y);
    if (y > H - 3 * dx) continue;
    sy += y, sp += P.pressure[i], syy += y * y, syp += y * P.pressure[i], ++n;
  }
  const double slope = (n * syp - sy * sp) / (n * syy - sy * sy), intercept = (sp - slope * sy) / n;
  const double rho0g = 1000.0 * 9.81;
  return {slope / -rho0g, (intercept + slope * bottom) / (rho0g * (H - bottom))};
}

// A column at rest for 0.5 s at DFSPH's own step (the criteria): the mean compression,
// averaged over the steps, is under max_density_error (0.05 %), and no step's mean exceeds it by
// more than the step-to-step scatter measured at rest (0.047-0.052 %: the solve stops on its
// first-order prediction, the measure counts the scatter's compressed side; 10 % allowed), the
// step is at least 10 x the WCSPH
// solver's on the same scene, the fluid stays at rest (the box column's bound of
// hydrostatic_test.cpp: kinetic energy below 1e-3 M g H), and the pressure profile is
// rho0 g (H - y) within 2 % in slope and at the bottom, averaged over the steps of the last
// 0.2 s (one step's fit moves by about 1 % with the particles' jitter).
TYPED_TEST(DfsphTest, RestingColumnHoldsHydrostaticPressure) {
  constexpr int D = TestFixture::D;
  // 20 rows of particles in 2D; in 3D 20 rows of a coarser lattice (2,000 particles), the column
  // twice as high so that the WCSPH step (h / c0 with c0 ~ sqrt(g H)) is as small against
  // DFSPH's (~ sqrt(dx / g)) as in 2D
  const Real H = D == 2 ? 0.1f : 0.2f, dx = D == 2 ? 0.005f : 0.01f;
  const Real wcsphDt = test::hydrostaticColumn<D>(0.1f, H, dx)->step().dt;
  auto s = test::hydrostaticColumn<D>(0.1f, H, dx, dfsph());
  double slope = 0, bottom = 0, minDt = INFINITY, meanCompression = 0;
  int late = 0, steps = 0;
  while (s->time() < 0.5f) {
    const auto info = s->step();
    minDt = std::min(minDt, static_cast<double>(info.dt));
    meanCompression += info.meanCompression, ++steps;
    if (s->time() < 0.3f) continue;
    const auto [a, b] = pressureProfile(s->particles(), H, dx);
    slope += a, bottom += b, ++late;
  }
  slope /= late, bottom /= late;
  const auto& P = s->particles();
  double kinetic = 0, potentialScale = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    kinetic += 0.5 * P.mass[i] * glm::dot(P.velocity[i], P.velocity[i]);
    potentialScale += P.mass[i] * 9.81 * H;
  }
  const double worstMean = s->counters().maxMeanCompression;
  double iterations = 0;
  for (const auto& d : s->solver().diagnostics())
    if (d.key == "mean_density_iterations") iterations = d.value;
  std::printf(
      "[ measured ] %dD: slope / (-rho0 g) %.4f, p(bottom) / rho0 g (H - y) %.4f (mean of %d steps), kinetic / "
      "(M g H) %.2e, mean compression %.4f %% (worst step %.4f %%), dt >= %.3g s = %.1f x WCSPH's %.3g s, %.1f density "
      "iterations per step\n",
      D, slope, bottom, late, kinetic / potentialScale, 100 * meanCompression / steps, 100 * worstMean, minDt,
      minDt / wcsphDt, wcsphDt, iterations);
  EXPECT_NEAR(slope, 1.0, 0.02);
  EXPECT_NEAR(bottom, 1.0, 0.02);
  EXPECT_LT(kinetic, 1e-3 * potentialScale);
  EXPECT_LT(meanCompression / steps, 0.0005) << "the mean compression against max_density_error = 0.05 %";
  EXPECT_LT(worstMean, 1.1 * 0.0005) << "the worst step's mean compression";
  EXPECT_GE(minDt, 10 * wcsphDt);
}

TYPED_TEST(DfsphTest, OneAndTwoThreadsGiveBitwiseSameState) {
  constexpr int D = TestFixture::D;
  const auto a = test::movingColumnPositions<D>(1, 40, dfsph()), b = test::movingColumnPositions<D>(2, 40, dfsph());
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])), 0);
}

// What the solves keep per neighbour pair (dfsph.pair_cache: the gradient vectors, or the
// factors they are formed from again at each read) changes speed and memory, not a bit. With
// vectors the density pass also forms four pairs at a time (SSE2, the cubic spline's
// valueAndDerivative4), with factors one at a time: this checks that those agree too.
TYPED_TEST(DfsphTest, PairVectorsAndPairFactorsGiveBitwiseSameState) {
  constexpr int D = TestFixture::D;
  const auto a = test::movingColumnPositions<D>(2, 40, dfsph({"dfsph.pair_cache=\"vectors\""}));
  const auto b = test::movingColumnPositions<D>(2, 40, dfsph({"dfsph.pair_cache=\"factors\""}));
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])), 0);
}

// The warm-start pressures live in particle fields and the step history in the solver state:
// a resumed run continues bitwise.
TYPED_TEST(DfsphTest, ResumeFromCheckpointIsBitwise) {
  constexpr int D = TestFixture::D;
  const std::string json = test::hydrostaticColumnJson(D, 0.2f, 0.1f, D == 2 ? 0.005f : 0.01f);
  const auto overrides = dfsph({"fluids.0.max=" + std::string(D == 2 ? "[0.08,0.1]" : "[0.08,0.1,0.1]")});
  const auto [ref, b] = test::resumedRun<D>(json, overrides, "dfsph");
  const auto& A = ref->particles();
  const auto& B = b->particles();
  ASSERT_EQ(A.size(), B.size());
  EXPECT_EQ(ref->time(), b->time());
  EXPECT_EQ(0, std::memcmp(A.position.data(), B.position.data(), A.size() * sizeof(Vec<D>)));
  EXPECT_EQ(0, std::memcmp(A.velocity.data(), B.velocity.data(), A.size() * sizeof(Vec<D>)));
}

// The bench dam break in 2D (sphkit bench --solver dfsph): 100 rows of particles fall 5 cm onto
// the floor. The incompressible solve has to stop the column's bottom within one step; it
// cannot converge there in max_iterations, and what it leaves compressed is pushed apart over
// the next steps. Those steps are shorter (the jets of the impact are fast), and when the warm
// start carried kappa dt^2 to them, the impact's pressure came back as an ever larger impulse:
// at 0.3 s the fluid had 8.8 x its initial mechanical energy (particles at 42 m/s), or the run
// was stopped as flung out. Energy can only be lost after t = 0 (walls and impact are
// inelastic, nothing drives the fluid): kinetic + potential energy at 0.3 s must be below the
// initial potential energy. Measured: 0.93 E0 (the energy overshoots by up to 9 % for a few
// steps at the impact, then drops).
// Every step's mean compression, as measured after its move, stays within the tolerance (to the
// 10 % the resting column is allowed, above): the solve's prediction is linear in dt, and the
// landing steps, taken on it alone, left 0.57-0.77 % (2,500 and 10,000 particles) for the 0.05 %
// asked; the step now checks the density its move gives (DfsphSolver::movedCompression) and
// solves on, or is taken again shorter. Measured: 0.0508 %.
TEST(DfsphImpact, ColumnLandingOnTheFloorLosesEnergyAndKeepsTheTolerance) {
  auto s = test::simulationOf<2>(benchDamBreakSceneJson(2, 10000), dfsph({"time.fixed_dt=0"}));
  const auto energy = [&] {
    const auto& P = s->particles();
    double e = 0;
    for (std::size_t i = 0; i < P.size(); ++i)
      e += P.mass[i] * (0.5 * lengthSquared<2>(P.velocity[i]) + 9.81 * P.position[i][1]);
    return e;
  };
  const double e0 = energy();
  while (s->time() < 0.3f) s->step();
  EXPECT_LT(energy(), e0);
  EXPECT_LE(s->counters().maxMeanCompression, 1.1 * DfsphParams{}.maxDensityError / 100)
      << "the worst step's mean compression after its move";
}

}  // namespace
}  // namespace sph
