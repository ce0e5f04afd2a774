#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../unit/test_util.hpp"
#include "sph/scene/builtin_scenes.hpp"

namespace sph {
namespace {

template <class T>
class HydrostaticTest : public ::testing::Test {
 public:
  static constexpr int D = T::value;
};
TYPED_TEST_SUITE(HydrostaticTest, test::Dims);

// A column of water at rest on the defaults settles to p(y) = rho0 g (H - y) with about
// gH/c0^2 = 0.5 % compression (c0 = 10 sqrt(2gH)), and nothing leaves the box.
TYPED_TEST(HydrostaticTest, ColumnSettlesToHydrostaticPressure) {
  constexpr int D = TestFixture::D;
  const Real H = 0.2f, dx = 0.01f, rho0 = 1000, g = 9.81f;
  auto s = makeHydrostaticColumn<D>(D == 2 ? 0.2f : 0.1f, H, dx);
  while (s->time() < 1.5) s->step();
  const auto& P = s->particles();
  double maxCompression = 0, bottomP = 0, bottomExpected = 0;
  double interiorErr = 0;
  int bottom = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    EXPECT_TRUE(s->boundary().contains(P.position[i])) << "particle " << i;
    maxCompression = std::max(maxCompression, static_cast<double>(P.density[i] - rho0) / rho0);
    const double y = P.position[i][D - 1];
    if (y < dx) {
      bottomP += P.pressure[i];
      bottomExpected += rho0 * g * (H - y);
      ++bottom;
    }
    if (y > 2 * dx && y < H - 4 * dx)
      interiorErr = std::max(interiorErr, std::abs(P.pressure[i] - rho0 * g * (H - y)) / (rho0 * g * H));
  }
  ASSERT_GT(bottom, 0);
  this->RecordProperty("max_compression", std::to_string(maxCompression));
  EXPECT_LT(maxCompression, 0.01);
  EXPECT_GT(maxCompression, 0.0);
  EXPECT_NEAR(bottomP / bottomExpected, 1.0, 0.05) << "bottom pressure " << bottomP / bottom;
  EXPECT_LT(interiorErr, 0.05);
  double kinetic = 0;
  for (std::size_t i = 0; i < P.size(); ++i) kinetic += 0.5 * P.mass[i] * glm::dot(P.velocity[i], P.velocity[i]);
  double potentialScale = 0;
  for (std::size_t i = 0; i < P.size(); ++i) potentialScale += P.mass[i] * g * H;
  EXPECT_LT(kinetic, 1e-3 * potentialScale);
}

}  // namespace
}  // namespace sph
