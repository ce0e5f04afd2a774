#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "../../physics/physics_util.hpp"
#include "../../unit/test_util.hpp"
#include "sph/parallel/parallel_for.hpp"
#include "sph/scene/fluid_block.hpp"
#include "sph/solvers/wcsph/wcsph_solver.hpp"

namespace sph {
namespace {

template <class T>
class MotionTest : public ::testing::Test {
 public:
  static constexpr int D = T::value;
};
TYPED_TEST_SUITE(MotionTest, test::Dims);

// Particles further apart than h do not interact, so each falls freely. Symplectic Euler
// gives x_n = x0 + v0 t + g t^2/2 + g t dt/2 exactly: its error is g t dt / 2, first order.
TYPED_TEST(MotionTest, FreeFallFollowsBallisticPath) {
  constexpr int D = TestFixture::D;
  const Real h = 0.01f;
  for (Real dt : {1e-3f, 5e-4f}) {
    auto setup = test::boxSetup<D>(h, -100, 100);
    setup.common.fixedTimeStep = dt;
    WcsphParams p;
    p.stiffness = 100;
    WcsphSolver<D> s(setup, p);
    std::mt19937 rng(3);
    std::vector<Vec<D>> x0, v0;
    for (int i = 0; i < 20; ++i) {
      ParticleInit<D> init;
      init.position = Vec<D>(0);
      init.position[0] = static_cast<Real>(i) * 3 * h;
      // same horizontal speed: the particles keep their 3h spacing along x and never meet
      init.velocity = test::randomVec<D>(rng, -1, 1);
      init.velocity[0] = 0.5f;
      init.mass = 0.1f;
      s.particles().add(init);
      x0.push_back(init.position);
      v0.push_back(init.velocity);
    }
    const int steps = 500;
    for (int n = 0; n < steps; ++n) s.step();
    const double t = s.time();
    EXPECT_NEAR(t, steps * dt, 1e-6);
    const double g = 9.81;
    const auto& P = s.particles();
    for (std::size_t i = 0; i < P.size(); ++i) {
      const std::size_t k = P.id[i];
      for (int c = 0; c < D; ++c) {
        const double gc = c == D - 1 ? -g : 0.0;
        const double exact = x0[k][c] + v0[k][c] * t + 0.5 * gc * t * t;
        const double bound = 0.5 * std::abs(gc) * t * dt;
        EXPECT_NEAR(P.position[i][c], exact, bound + 2e-5) << "particle " << k << " axis " << c;
        EXPECT_NEAR(P.velocity[i][c], v0[k][c] + gc * t, 1e-4);
      }
      // and the vertical error is the first-order term itself, not smaller by luck
      const double err = P.position[i][D - 1] - (x0[k][D - 1] + v0[k][D - 1] * t - 0.5 * g * t * t);
      EXPECT_NEAR(err, -0.5 * g * t * dt, 0.05 * 0.5 * g * t * dt);
    }
  }
}

// Pressure and viscosity forces are pairwise equal and opposite: in a closed system without
// gravity or walls, sum_i m_i a_i = 0 up to round-off.
TYPED_TEST(MotionTest, InternalForcesConserveMomentum) {
  constexpr int D = TestFixture::D;
  auto setup = test::boxSetup<D>(0.05f, -10, 10);
  setup.common.gravity = {0, 0, 0};
  setup.walls.ghostWalls = false;
  WcsphParams p;
  p.stiffness = 400;
  p.viscosity = 1e-3f;
  p.alpha = 0.1f;
  p.beta = 0.2f;
  p.clampNegativePressure = false;
  WcsphSolver<D> s(setup, p);
  std::mt19937 rng(9);
  std::uniform_real_distribution<Real> mass(0.5f, 2.0f);
  for (int i = 0; i < 600; ++i) {
    ParticleInit<D> init;
    init.position = test::randomVec<D>(rng, 0, D == 2 ? 0.4f : 0.25f);
    init.velocity = test::randomVec<D>(rng, -1, 1);
    init.mass = mass(rng) * (D == 2 ? 0.4f : 0.03f);
    s.particles().add(init);
  }
  s.initialize();
  s.resetAcceleration();
  s.gridSearch();
  s.densityAndPressure();
  s.viscosityAcceleration();
  s.pressureAcceleration();
  const auto& P = s.particles();
  glm::vec<D, double> total(0);
  double scale = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    total += glm::vec<D, double>(P.acceleration[i]) * static_cast<double>(P.mass[i]);
    scale += glm::length(glm::vec<D, double>(P.acceleration[i])) * P.mass[i];
  }
  ASSERT_GT(scale, 1.0);  // forces are not trivially zero
  for (int k = 0; k < D; ++k) EXPECT_LT(std::abs(total[k]), 1e-5 * scale) << "axis " << k;
}

TYPED_TEST(MotionTest, OneAndTwoThreadsGiveBitwiseSameState) {
  constexpr int D = TestFixture::D;
  const auto a = test::movingColumnPositions<D>(1, 60), b = test::movingColumnPositions<D>(2, 60);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])), 0);
}

// The fused force pass (the default) must give exactly what the two separate stages give.
TYPED_TEST(MotionTest, FusedForceStagesEqualSeparateStages) {
  constexpr int D = TestFixture::D;
  auto run = [](bool fused) {
    auto s = test::hydrostaticColumn<D>(
        0.1f, 0.1f, D == 2 ? 0.005f : 0.01f,
        {std::string("wcsph.fuse_force_stages=") + (fused ? "true" : "false"), "wcsph.alpha=0.1", "wcsph.beta=0.1"});
    for (auto& v : s->particles().velocity) v[0] = 0.3f;
    for (int n = 0; n < 30; ++n) s->step();
    return s->particles().position;
  };
  const auto a = run(true), b = run(false);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])), 0);
}

TYPED_TEST(MotionTest, ParticlesAddedAndRemovedMidRun) {
  constexpr int D = TestFixture::D;
  auto s = test::hydrostaticColumn<D>(0.1f, 0.1f, 0.01f);
  const std::size_t n0 = s->particles().size();
  for (int n = 0; n < 30; ++n) s->step();
  // add a small block above the fluid, remove every particle in the left half-column
  Vec<D> lo(0.03f), hi(0.07f);
  lo[D - 1] = 0.12f;
  hi[D - 1] = 0.14f;
  const std::size_t added = addFluidBox<D>(s->particles(), lo, hi, 0.01f, 1000);
  ASSERT_GT(added, 0u);
  auto& P = s->particles();
  const std::size_t removed =
      P.removeIf([&](std::size_t i) { return P.position[i][0] < 0.05f && P.position[i][D - 1] < 0.1f; });
  ASSERT_GT(removed, 0u);
  EXPECT_EQ(P.size(), n0 + added - removed);
  for (int n = 0; n < 60; ++n) s->step();
  EXPECT_TRUE(P.consistent());
  EXPECT_EQ(P.size(), n0 + added - removed);
  for (std::size_t i = 0; i < P.size(); ++i) {
    EXPECT_TRUE(s->solver().domain().contains(P.position[i]));
    EXPECT_TRUE(std::isfinite(P.density[i]) && P.density[i] > 0);
  }
}

TYPED_TEST(MotionTest, BlowUpIsReportedWithStageAndParticle) {
  constexpr int D = TestFixture::D;
  auto s = test::hydrostaticColumn<D>(0.1f, 0.1f, 0.01f);
  s->step();
  s->particles().velocity[7][0] = std::numeric_limits<Real>::infinity();
  const ParticleId id = s->particles().id[7];
  try {
    s->step();
    FAIL() << "no DivergenceError";
  } catch (const DivergenceError& e) {
    EXPECT_EQ(e.particleId, id);
    EXPECT_EQ(e.step, 1u);
    EXPECT_NE(std::string(e.what()).find("id " + std::to_string(id)), std::string::npos) << e.what();
    EXPECT_FALSE(e.stage.empty());
  }
}

// A gravity that fits a float but makes every step underflow to 0 s (1e30 m/s^2 with the
// stiffness given, so that the scene is valid) stopped nothing: the run repeated its zero step
// for ever. The runner now stops it as a divergence (exit 3) after the first step.
TYPED_TEST(MotionTest, AStepThatCannotAdvanceTheClockIsADivergence) {
  constexpr int D = TestFixture::D;
  const std::string g = D == 2 ? "gravity=[0,-1e30]" : "gravity=[0,0,-1e30]";
  auto s = test::hydrostaticColumn<D>(0.1f, 0.1f, 0.01f, {g, "wcsph.stiffness=1e6", "initial_pressure=\"none\""});
  try {
    s->step();
    FAIL() << "no DivergenceError; dt = " << s->time();
  } catch (const DivergenceError& e) {
    EXPECT_NE(std::string(e.what()).find("no progress"), std::string::npos) << e.what();
    EXPECT_EQ(e.step, 1u);  // the zero step counted
  }
}

TYPED_TEST(MotionTest, ParticlesPiledOntoOnePointAreADivergence) {
  // 80 particles of a resting column moved onto one point: a density of about 80 m W(0), 36 rho0
  // in 2D and 25 rho0 in 3D (m W(0) = 0.45 / 0.32 rho0 at h = 2 dx), far above the 11 rho0 of
  // the guard; the rest of the column stays as it was, finite and slow. Density summation sees
  // the pile at once (a carried density, continuity, would grow towards it step by step).
  constexpr int D = TestFixture::D;
  auto s = test::hydrostaticColumn<D>(
      0.1f, 0.1f, 0.01f, {"wcsph.density=\"summation\"", "wcsph.density_diffusion=0", "wcsph.shifting=\"none\""});
  auto& P = s->particles();
  ASSERT_GE(P.size(), 80u);
  Vec<D> c(0.05f);
  for (std::size_t i = 0; i < 80; ++i) P.position[i] = c;
  try {
    s->step();
    FAIL() << "no DivergenceError";
  } catch (const DivergenceError& e) {
    EXPECT_NE(std::string(e.what()).find("particles collapsed onto one another (max density "), std::string::npos)
        << e.what();
    EXPECT_EQ(e.step, 1u);
  }
}

}  // namespace
}  // namespace sph
