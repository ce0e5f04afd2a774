// The DFSPH solver (Bender & Koschier 2015, 2017): a body in free fall keeps its lattice and
// falls ballistically, a resting column holds hydrostatic pressure, and the run is bitwise the
// same for any thread count and across a checkpoint.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "../../physics/physics_util.hpp"
#include "../../unit/test_util.hpp"
#include "sph/io/checkpoint.hpp"
#include "sph/parallel/parallel_for.hpp"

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
  if (const char* e = std::getenv("DFSPH_OVR")) {
    std::string all = e;
    for (std::size_t a = 0; a < all.size();) {
      const std::size_t b = std::min(all.find(';', a), all.size());
      more.push_back(all.substr(a, b - a));
      a = b + 1;
    }
  }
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

// A column at rest for 0.5 s: it stays at rest (no speed beyond 5 % of sqrt(g H)), nearly
// incompressible, and its pressure is hydrostatic, p = rho0 g (H - y), within 10 % over the
// lower half (the upper layers carry little pressure and a free-surface deficit).
TYPED_TEST(DfsphTest, RestingColumnHoldsHydrostaticPressure) {
  constexpr int D = TestFixture::D;
  const Real H = 0.1f, dx = D == 2 ? 0.005f : 0.01f;
  auto s = test::hydrostaticColumn<D>(0.1f, H, dx, dfsph());
  while (s->time() < 0.5f) s->step();
  const auto& P = s->particles();
  Real vmax = 0;
  double err = 0, ref = 0;
  std::size_t imax = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (glm::length(P.velocity[i]) > vmax) imax = i;
    vmax = std::max(vmax, glm::length(P.velocity[i]));
    const Real y = P.position[i][D - 1];
    if (y > H / 2) continue;
    const double p0 = 1000.0 * 9.81 * (H - y);
    err += std::abs(P.pressure[i] - p0);
    ref += p0;
  }
  if (std::getenv("DFSPH_DIAG")) {
    std::printf("vmax at x0 %.4f y %.4f\n", P.position[imax][0], P.position[imax][D - 1]);
    double e[10] = {0}, r[10] = {0};
    for (std::size_t i = 0; i < P.size(); ++i) {
      const double y = P.position[i][D - 1];
      const int b = std::min(9, std::max(0, static_cast<int>(y / H * 10)));
      e[b] += P.pressure[i];
      r[b] += 1000.0 * 9.81 * (H - y);
    }
    for (int b = 0; b < 10; ++b) std::printf("  band %d p/p_hyd %.3f\n", b, e[b] / r[b]);
    double sy = 0, sp = 0, syy = 0, syp = 0, kin = 0, pot = 0, bottom = 1e9;
    int n = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      kin += 0.5 * P.mass[i] * glm::dot(P.velocity[i], P.velocity[i]);
      pot += P.mass[i] * 9.81 * H;
      const double y = P.position[i][D - 1];
      bottom = std::min(bottom, y);
      if (y > H - 3 * dx) continue;
      sy += y, sp += P.pressure[i], syy += y * y, syp += y * P.pressure[i], ++n;
    }
    const double slope = (n * syp - sy * sp) / (n * syy - sy * sy), icpt = (sp - slope * sy) / n;
    std::printf("slope/(-rho0 g) %.4f  p(bottom)/hyd %.4f  kinetic/mgH %.2e\n", slope / (-9810.0),
                (icpt + slope * bottom) / (9810.0 * (H - bottom)), kin / pot);
  }
  std::printf("[ measured ] %dD: max speed %.4f m/s, mean |p - rho0 g (H - y)| / rho0 g (H - y) in the lower half %.4f, "
              "worst mean compression %.4f %%, %llu steps\n",
              D, vmax, err / ref, 100 * s->counters().maxMeanCompression, static_cast<unsigned long long>(s->stepCount()));
  EXPECT_LT(vmax, 0.05f * std::sqrt(9.81f * H));
  EXPECT_LT(err / ref, 0.10) << "mean relative deviation from rho0 g (H - y) in the lower half";
  EXPECT_LT(s->counters().maxMeanCompression, 0.005f) << "worst step's mean compression";
}

TYPED_TEST(DfsphTest, OneAndTwoThreadsGiveBitwiseSameState) {
  constexpr int D = TestFixture::D;
  auto run = [](int threads) {
    setNumThreads(threads);
    auto s = test::hydrostaticColumn<D>(0.1f, 0.1f, D == 2 ? 0.005f : 0.01f, dfsph());
    for (auto& v : s->particles().velocity) v[0] = 0.3f;  // moving, so that every term works
    for (int n = 0; n < 40; ++n) s->step();
    setNumThreads(0);
    return s->particles().position;
  };
  const auto a = run(1), b = run(2);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])), 0);
}

// The warm-start pressures live in particle fields and the step history in the solver state:
// a resumed run continues bitwise.
TYPED_TEST(DfsphTest, ResumeFromCheckpointIsBitwise) {
  constexpr int D = TestFixture::D;
  const std::string json = test::hydrostaticColumnJson(D, 0.2f, 0.1f, D == 2 ? 0.005f : 0.01f);
  const auto overrides = dfsph({"fluids.0.max=" + std::string(D == 2 ? "[0.08,0.1]" : "[0.08,0.1,0.1]")});
  auto ref = test::simulationOf<D>(json, overrides);
  auto a = test::simulationOf<D>(json, overrides);
  for (int n = 0; n < 25; ++n) ref->step(), a->step();
  const auto file = std::filesystem::temp_directory_path() / ("sph_dfsph_" + std::to_string(::getpid()) + ".sphc");
  writeCheckpoint(file, *a);
  auto b = test::simulationOf<D>(json, overrides);
  readCheckpoint(file, *b);
  std::filesystem::remove(file);
  for (int n = 0; n < 25; ++n) ref->step(), b->step();
  const auto& A = ref->particles();
  const auto& B = b->particles();
  ASSERT_EQ(A.size(), B.size());
  EXPECT_EQ(ref->time(), b->time());
  EXPECT_EQ(0, std::memcmp(A.position.data(), B.position.data(), A.size() * sizeof(Vec<D>)));
  EXPECT_EQ(0, std::memcmp(A.velocity.data(), B.velocity.data(), A.size() * sizeof(Vec<D>)));
}

}  // namespace
}  // namespace sph
