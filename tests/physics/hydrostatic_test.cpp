#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "../unit/test_util.hpp"
#include "physics_util.hpp"

namespace sph {
namespace {

template <class T>
class HydrostaticTest : public ::testing::Test {
 public:
  static constexpr int D = T::value;
};
TYPED_TEST_SUITE(HydrostaticTest, test::Dims);

// The solver options a column must stay hydrostatic with.
enum class Variant { Defaults, Summation, WendlandC2, NoSlip };
const char* variantName(Variant v) {
  switch (v) {
    case Variant::Defaults:
      return "defaults (continuity density, delta-SPH 0.1, shifting)";
    case Variant::Summation:
      return "density summation (the specification's method)";
    case Variant::WendlandC2:
      return "Wendland C2";
    case Variant::NoSlip:
      return "no-slip walls";
  }
  return "";
}

template <int D>
void checkColumnSettles(Variant variant) {
  SCOPED_TRACE(variantName(variant));
  const Real H = D == 2 ? 0.2f : 0.1f, dx = 0.01f, rho0 = 1000, g = 9.81f;
  std::vector<std::string> overrides;
  // (the defaults' delta-SPH term has its hydrostatic part subtracted: it must not drain the column)
  if (variant == Variant::Summation) overrides = {"wcsph.density=summation"};
  if (variant == Variant::WendlandC2) {
    // A kernel for wider supports: at h = 2 dx its lattice gradient moment is 5-6 % short of the
    // integral and the column settles 8 % too steep (2D). Measured slopes / (-rho0 g): 2D at 3 dx
    // 1.064, at 4 dx 1.031; 3D at 3 dx 0.992. (Summation: 1.048 in 2D, 0.991 in 3D; continuity +
    // delta-SPH 1.012 and 0.994; no-slip 1.015 and 0.998; measured before shifting was a default.)
    overrides = {"kernel.type=wendland_c2", "kernel.support_radius=" + jsonReal((D == 2 ? 4 : 3) * dx)};
  }
  if (variant == Variant::NoSlip) overrides = {"boundary.wall=no_slip"};
  auto s = test::hydrostaticColumn<D>(D == 2 ? 0.2f : 0.1f, H, dx, overrides);
  while (s->time() < 1.0) s->step();
  const auto& P = s->particles();
  std::vector<double> layerP(2, 0), layerY(2, 0);
  std::vector<int> layerN(2, 0);
  double maxCompression = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    EXPECT_TRUE(s->solver().domain().contains(P.position[i])) << "particle " << i;
    maxCompression = std::max(maxCompression, static_cast<double>(P.density[i] - rho0) / rho0);
    const double y = P.position[i][D - 1];
    const int b = y < dx ? 0 : 1;
    layerP[b] += P.pressure[i];
    layerY[b] += y;
    ++layerN[b];
  }
  EXPECT_LT(maxCompression, 0.01);
  EXPECT_GT(maxCompression, 0.0);
  // bottom layer: mean pressure against rho0 g (H - y) at the layer's mean height
  ASSERT_GT(layerN[0], 0);
  const double bottom = layerP[0] / layerN[0], bottomY = layerY[0] / layerN[0];
  EXPECT_NEAR(bottom / (rho0 * g * (H - bottomY)), 1.0, 0.05) << "bottom pressure " << bottom << " Pa";
  // the profile: a least-squares line through the particles below the free-surface layers
  // has slope -rho0 g and meets p = 0 at the surface, each within 5 %
  double sy = 0, sp = 0, syy = 0, syp = 0;
  int n = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const double y = P.position[i][D - 1];
    if (y > H - 3 * dx) continue;
    sy += y, sp += P.pressure[i], syy += y * y, syp += y * P.pressure[i], ++n;
  }
  const double slope = (n * syp - sy * sp) / (n * syy - sy * sy);
  const double intercept = (sp - slope * sy) / n;
  EXPECT_NEAR(slope / (-rho0 * g), 1.0, 0.05) << "dp/dy = " << slope;
  EXPECT_NEAR(intercept / (rho0 * g * H), 1.0, 0.05) << "p(0) = " << intercept;
  double kinetic = 0, potentialScale = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    kinetic += 0.5 * P.mass[i] * glm::dot(P.velocity[i], P.velocity[i]);
    potentialScale += P.mass[i] * g * H;
  }
  EXPECT_LT(kinetic, 1e-3 * potentialScale);
}

// A column of water at rest settles to p(y) = rho0 g (H - y) with about gH/c0^2 = 0.5 %
// compression (c0 = 10 sqrt(2gH)), and nothing leaves the box: on the defaults and with each
// density, kernel and wall option.
TYPED_TEST(HydrostaticTest, ColumnSettlesToHydrostaticPressure) {
  for (Variant v : {Variant::Defaults, Variant::Summation, Variant::WendlandC2, Variant::NoSlip})
    checkColumnSettles<TestFixture::D>(v);
}

}  // namespace
}  // namespace sph
