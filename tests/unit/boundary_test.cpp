#include "sph/boundary/box_boundary.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.hpp"

namespace sph {
namespace {

template <class T>
class BoundaryTest : public ::testing::Test {
 public:
  static constexpr int D = T::value;
};
TYPED_TEST_SUITE(BoundaryTest, test::Dims);

// V(d) by brute force: mirror layers at -(d + (k + 1/2) dx) beyond the wall, each a fine
// lattice of points (step dx/50) in the plane, summed with weight dx * delta^(D-1).
template <int D>
double mirrorLayerVolume(const CubicSplineKernel<D>& W, double d, double dx) {
  const double h = W.supportRadius();
  const int n = D == 2 ? 400 : 120;
  const double delta = 2 * h / n;
  const int m = D == 2 ? n : n * n;
  double sum = 0;
  for (int layer = 0; d + (layer + 0.5) * dx < h; ++layer) {
    for (int k = 0; k < m; ++k) {
      int rest = k;
      Vec<D> x;
      x[0] = static_cast<Real>(-(d + (layer + 0.5) * dx));
      for (int c = 1; c < D; ++c) {
        x[c] = static_cast<Real>(-h + (rest % n + 0.5) * delta);
        rest /= n;
      }
      sum += W.value(glm::length(x));
    }
  }
  return sum * dx * std::pow(delta, D - 1);
}

TYPED_TEST(BoundaryTest, WallVolumeMatchesBruteForceIntegral) {
  constexpr int D = TestFixture::D;
  const CubicSplineKernel<D> W(0.1f);
  WallIntegralTable<D> table;
  table.build(W, 0.05f);
  // the exact half-space integral at the wall is 1/2; the layered form is close to it
  EXPECT_NEAR(table.volume(0), 0.5, 0.05);
  EXPECT_EQ(table.volume(0.1f), 0);
  EXPECT_EQ(table.volume(0.2f), 0);
  for (double q : {0.05, 0.25, 0.5, 0.75}) {
    const double d = q * 0.1;
    EXPECT_NEAR(table.volume(static_cast<Real>(d)), mirrorLayerVolume<D>(W, d, 0.05), 2e-3) << "d/h = " << q;
  }
}

TYPED_TEST(BoundaryTest, SlabIsMinusDerivativeOfVolume) {
  constexpr int D = TestFixture::D;
  const CubicSplineKernel<D> W(0.1f);
  WallIntegralTable<D> table;
  table.build(W, 0.05f);
  for (double q = 0.05; q < 0.95; q += 0.1) {
    const Real d = static_cast<Real>(q * 0.1), e = 1e-3f;
    const double fd = -(table.volume(d + e) - table.volume(d - e)) / (2 * e);
    EXPECT_NEAR(table.slab(d), fd, 1e-2 * table.slab(0)) << "d/h = " << q;
    // the last mirror layer (at d + dx/2) leaves the support at d = h - dx/2
    if (d < 0.1f - 0.025f - e) EXPECT_GT(table.slab(d), 0) << "d/h = " << q;
    EXPECT_GE(table.slab(d), 0);
  }
}

TYPED_TEST(BoundaryTest, ReflectPutsParticleBackAndReversesNormalVelocity) {
  constexpr int D = TestFixture::D;
  BoxBoundaryParams<D> p;
  p.min = Vec<D>(0);
  p.max = Vec<D>(1);
  p.restitution = 0.5f;
  BoxBoundary<D> box(p);
  Vec<D> x(0.5f), v(1.0f);
  x[0] = -0.1f;
  v[0] = -2;
  EXPECT_TRUE(box.reflect(x, v));
  EXPECT_EQ(x[0], 0);
  EXPECT_EQ(v[0], 1);  // -0.5 * -2
  EXPECT_EQ(v[1], 1);  // tangential untouched
  x[D - 1] = 1.5f;
  EXPECT_TRUE(box.reflect(x, v));
  EXPECT_EQ(x[D - 1], 1);
  EXPECT_EQ(v[D - 1], -0.5f);
  Vec<D> inside(0.5f), w(3.0f);
  EXPECT_FALSE(box.reflect(inside, w));
  EXPECT_EQ(w[0], 3.0f);
  EXPECT_TRUE(box.contains(inside));
}

TYPED_TEST(BoundaryTest, WallTermsVanishAwayFromWallsAndPointInward) {
  constexpr int D = TestFixture::D;
  BoxBoundaryParams<D> p;
  p.min = Vec<D>(0);
  p.max = Vec<D>(1);
  BoxBoundary<D> box(p);
  box.prepare(CubicSplineKernel<D>(0.1f), 0.05f);
  EXPECT_EQ(box.wallVolume(Vec<D>(0.5f)), 0);
  Vec<D> nearFloor(0.5f);
  nearFloor[D - 1] = 0.02f;
  EXPECT_GT(box.wallVolume(nearFloor), 0.1f);
  const Vec<D> g = box.wallSlabNormal(nearFloor);
  EXPECT_GT(g[D - 1], 0);  // inward normal of the floor is +up
  EXPECT_EQ(g[0], 0);
  p.wallDensity = false;
  BoxBoundary<D> off(p);
  off.prepare(CubicSplineKernel<D>(0.1f), 0.05f);
  EXPECT_EQ(off.wallVolume(nearFloor), 0);
}

}  // namespace
}  // namespace sph
