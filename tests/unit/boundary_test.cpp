#include "sph/boundary/box_boundary.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "test_util.hpp"

namespace sph {
namespace {

template <class T>
class BoundaryTest : public ::testing::Test {
 public:
  static constexpr int D = T::value;
};
TYPED_TEST_SUITE(BoundaryTest, test::Dims);

template <int D>
BoxBoundary<D> unitBox() {
  BoxBoundaryParams<D> p;
  p.min = Vec<D>(0);
  p.max = Vec<D>(1);
  return BoxBoundary<D>(p);
}

TYPED_TEST(BoundaryTest, MirrorsCoverEveryCombinationOfNearbyWalls) {
  constexpr int D = TestFixture::D;
  const auto box = unitBox<D>();
  const Real h = 0.1f;
  auto images = [&](const Vec<D>& x) {
    std::vector<Vec<D>> out;
    box.forEachImage(x, h, [&](const BoundaryImage<D>& m) { out.push_back(m.image(x)); });
    return out;
  };
  EXPECT_TRUE(images(Vec<D>(0.5f)).empty());
  Vec<D> nearFloor(0.5f);
  nearFloor[D - 1] = 0.03f;
  auto one = images(nearFloor);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_NEAR(one[0][D - 1], -0.03f, 1e-6f);
  EXPECT_EQ(one[0][0], 0.5f);
  // in a corner: 2^D - 1 images, all distinct, each at the mirrored coordinates
  Vec<D> corner(0.02f);
  corner[0] = 0.97f;  // near the max wall on axis 0
  auto all = images(corner);
  ASSERT_EQ(all.size(), (1u << D) - 1);
  for (std::size_t a = 0; a < all.size(); ++a) {
    for (int k = 0; k < D; ++k) {
      const bool flipped = all[a][k] != corner[k];
      if (flipped) EXPECT_NEAR(all[a][k], k == 0 ? 1.03f : -0.02f, 1e-6f);
    }
    for (std::size_t b = a + 1; b < all.size(); ++b) EXPECT_NE(all[a], all[b]);
  }
  BoxBoundaryParams<D> off = box.params();
  off.ghostWalls = false;
  int n = 0;
  BoxBoundary<D>(off).forEachImage(corner, h, [&](const BoundaryImage<D>&) { ++n; });
  EXPECT_EQ(n, 0);
}

TYPED_TEST(BoundaryTest, MirrorIsAnIsometry) {
  constexpr int D = TestFixture::D;
  const auto box = unitBox<D>();
  std::mt19937 rng(4);
  for (int t = 0; t < 200; ++t) {
    const Vec<D> xi = test::randomVec<D>(rng, 0, 0.08f), xj = test::randomVec<D>(rng, 0, 0.2f);
    box.forEachImage(xi, 0.1f, [&](const BoundaryImage<D>& m) {
      // |x_i - R x_j| = |R x_i - x_j| and R(R x_i - x_j) = x_i - R x_j
      EXPECT_NEAR(glm::length(xi - m.image(xj)), glm::length(m.image(xi) - xj), 1e-6f);
      const Vec<D> a = m.linear(m.image(xi) - xj), b = xi - m.image(xj);
      for (int k = 0; k < D; ++k) EXPECT_NEAR(a[k], b[k], 1e-6f);
    });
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

}  // namespace
}  // namespace sph
