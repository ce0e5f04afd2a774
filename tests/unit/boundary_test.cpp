#include "sph/boundary/wall_model.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "sph/neighbors/ghost_neighbor_list.hpp"
#include "sph/neighbors/uniform_grid.hpp"
#include "sph/parallel/parallel_for.hpp"
#include "test_util.hpp"

namespace sph {
namespace {

template <class T>
class BoundaryTest : public ::testing::Test {
 public:
  static constexpr int D = T::value;
};
TYPED_TEST_SUITE(BoundaryTest, test::Dims);

/// A box domain with its wall parameters, asked through the wall model they make (as a solver
/// asks it: withWalls picks the concrete model).
template <int D>
struct BoxSpec {
  Domain<D> domain;
  WallParams walls;
  BoxSpec() {
    domain.min = Vec<D>(0);
    domain.max = Vec<D>(1);
  }
  template <class F>
  void forEachImage(const Vec<D>& x, Real h, F&& f) const {
    withWalls<D>(makeWallModel<D>(domain, walls), [&](const auto& w) { w.forEachImage(x, h, f); });
  }
  bool reflect(Vec<D>& x, Vec<D>& v) const {
    return withWalls<D>(makeWallModel<D>(domain, walls), [&](const auto& w) { return w.enforce(x, v); });
  }
  bool contains(const Vec<D>& x) const { return domain.contains(x); }
};

template <int D>
BoxSpec<D> unitBox() {
  return BoxSpec<D>();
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
  BoxSpec<D> off = box;
  off.walls.ghostWalls = false;
  int n = 0;
  off.forEachImage(corner, h, [&](const BoundaryImage<D>&) { ++n; });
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
  BoxSpec<D> p;
  p.domain.min = Vec<D>(0);
  p.domain.max = Vec<D>(1);
  p.walls.restitution = 0.5f;
  const BoxSpec<D>& box = p;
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

TYPED_TEST(BoundaryTest, PeriodicAxisGivesShiftedCopiesAndWraps) {
  constexpr int D = TestFixture::D;
  BoxSpec<D> p;
  p.domain.min = Vec<D>(0);
  p.domain.max = Vec<D>(1);
  p.domain.max[0] = 2;  // L = 2 along the periodic axis 0
  p.domain.periodic[0] = true;
  const BoxSpec<D>& box = p;
  const Real h = 0.1f;
  // near the lower seam: one image, a translation by +L, with the velocity unchanged
  Vec<D> x(0.5f);
  x[0] = 0.04f;
  std::vector<BoundaryImage<D>> imgs;
  box.forEachImage(x, h, [&](const BoundaryImage<D>& m) { imgs.push_back(m); });
  ASSERT_EQ(imgs.size(), 1u);
  EXPECT_FALSE(imgs[0].reflects);
  EXPECT_NEAR(imgs[0].image(x)[0], 2.04f, 1e-6f);
  const Vec<D> v(0.3f);
  EXPECT_EQ(imgs[0].ghostVelocity(v), v);
  EXPECT_EQ(imgs[0].linear(v), v);
  // near the upper seam and the floor: seam, wall, and both
  x[0] = 1.97f;
  x[D - 1] = 0.02f;
  imgs.clear();
  box.forEachImage(x, h, [&](const BoundaryImage<D>& m) { imgs.push_back(m); });
  ASSERT_EQ(imgs.size(), 3u);
  int both = 0;
  for (const auto& m : imgs) {
    const Vec<D> y = m.image(x);
    if (m.reflects && m.shift[0] != 0) {
      ++both;
      EXPECT_NEAR(y[0], -0.03f, 1e-6f);
      EXPECT_NEAR(y[D - 1], -0.02f, 1e-6f);
    }
  }
  EXPECT_EQ(both, 1);
  // leaving through a seam wraps around, velocity untouched; walls still reflect
  Vec<D> out(0.5f), w(1.0f);
  out[0] = 2.25f;
  EXPECT_FALSE(box.reflect(out, w));
  EXPECT_NEAR(out[0], 0.25f, 1e-6f);
  EXPECT_EQ(w, Vec<D>(1.0f));
  out[0] = -0.5f;
  box.reflect(out, w);
  EXPECT_NEAR(out[0], 1.5f, 1e-6f);
  out[D - 1] = -0.1f;
  w[D - 1] = -1;
  EXPECT_TRUE(box.reflect(out, w));
  EXPECT_EQ(out[D - 1], 0);
}

TYPED_TEST(BoundaryTest, NoSlipGhostsCarryTheReversedVelocity) {
  constexpr int D = TestFixture::D;
  BoxSpec<D> p;
  p.walls.slip = WallSlip::NoSlip;
  const BoxSpec<D>& box = p;
  Vec<D> v;
  for (int k = 0; k < D; ++k) v[k] = Real(0.1) * (k + 1);
  Vec<D> nearFloor(0.5f);
  nearFloor[D - 1] = 0.01f;
  int n = 0;
  box.forEachImage(nearFloor, 0.1f, [&](const BoundaryImage<D>& m) {
    ++n;
    // v_ghost = 2 v_wall - v = -v (Adami et al. 2012, eq. 23), so (v + v_ghost)/2 = 0 on the wall
    EXPECT_EQ(m.ghostVelocity(v), -v);
  });
  EXPECT_EQ(n, 1);
  // the free-slip ghost only reverses the normal component
  p.walls.slip = WallSlip::FreeSlip;
  p.forEachImage(nearFloor, 0.1f, [&](const BoundaryImage<D>& m) {
    Vec<D> expect = v;
    expect[D - 1] = -v[D - 1];
    EXPECT_EQ(m.ghostVelocity(v), expect);
  });
}

// The grid plus the periodic images find exactly the minimum-image neighbours (brute force).
TYPED_TEST(BoundaryTest, PeriodicImagesGiveTheMinimumImageNeighbours) {
  constexpr int D = TestFixture::D;
  BoxSpec<D> p;
  p.domain.min = Vec<D>(-0.3f);
  p.domain.max = Vec<D>(0.5f);
  for (int k = 0; k < D; ++k) p.domain.periodic[static_cast<std::size_t>(k)] = true;
  const BoxSpec<D>& box = p;
  const Real h = 0.1f, L = 0.8f;
  std::mt19937 rng(21);
  std::vector<Vec<D>> x(D == 2 ? 800 : 3000);
  for (auto& xi : x) xi = test::randomVec<D>(rng, -0.3f, 0.5f);
  UniformGrid<D> grid;
  grid.build(x, h);
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::vector<std::pair<int, double>> found, expected;
    grid.forEachNeighbor(x[i], x,
                         [&](const NeighborInfo<D>& nb) { found.emplace_back(nb.particleIndex, nb.distance); });
    box.forEachImage(x[i], h, [&](const BoundaryImage<D>& m) {
      grid.forEachNeighbor(m.image(x[i]), x,
                           [&](const NeighborInfo<D>& nb) { found.emplace_back(nb.particleIndex, nb.distance); });
    });
    for (std::size_t j = 0; j < x.size(); ++j) {
      double d2 = 0;
      for (int k = 0; k < D; ++k) {
        double d = double(x[i][k]) - double(x[j][k]);
        d -= L * std::round(d / L);  // minimum image
        d2 += d * d;
      }
      if (d2 < double(h) * h) expected.emplace_back(static_cast<int>(j), std::sqrt(d2));
    }
    std::sort(found.begin(), found.end());
    std::sort(expected.begin(), expected.end());
    ASSERT_EQ(found.size(), expected.size()) << "particle " << i;
    for (std::size_t a = 0; a < found.size(); ++a) {
      EXPECT_EQ(found[a].first, expected[a].first);
      EXPECT_NEAR(found[a].second, expected[a].second, 1e-5);
    }
    pairs += found.size();
  }
  EXPECT_GT(pairs, x.size() * 3);  // not an empty check
}

// The ghost list (neighbors/ghost_neighbor_list.hpp) replays the wall model's images and the
// grid's queries around them: the same images and neighbour records, bit for bit and in the same
// order, for 1 and 2 threads; and each image's ghosts are the particles within h of the image
// point (brute force).
TYPED_TEST(BoundaryTest, GhostListReplaysTheImageQueries) {
  constexpr int D = TestFixture::D;
  BoxSpec<D> box;  // walls on every axis but the first, which is periodic
  box.domain.periodic[0] = true;
  const Real h = 0.1f;
  std::mt19937 rng(8);
  std::vector<Vec<D>> x(D == 2 ? 1500 : 6000);
  for (auto& xi : x) xi = test::randomVec<D>(rng, 0.0f, 1.0f);
  UniformGrid<D> grid;
  grid.build(x, h, 2);
  struct Record {
    Vec<D> sign, shift;
    std::size_t j;
    NeighborInfo<D> nb;
  };
  auto same = [](const Record& a, const Record& b) {
    return a.sign == b.sign && a.shift == b.shift && a.j == b.j && a.nb.particleIndex == b.nb.particleIndex &&
           a.nb.distance == b.nb.distance && a.nb.distanceSquared == b.nb.distanceSquared &&
           a.nb.radiusVector == b.nb.radiusVector;
  };
  const std::size_t n = x.size() - 7;  // the list covers the first n (the owned ones)
  for (int threads : {1, 2}) {
    setNumThreads(threads);
    GhostNeighborList<D> list;
    withWalls<D>(makeWallModel<D>(box.domain, box.walls), [&](const auto& w) { list.build(w, grid, x, n, h); });
    std::size_t ghosts = 0, imaged = 0;
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<Record> queried, listed;
      std::size_t brute = 0;
      box.forEachImage(x[i], h, [&](const BoundaryImage<D>& m) {
        grid.forEachNeighbor(m.image(x[i]), x, [&](const NeighborInfo<D>& nb) {
          queried.push_back({m.sign, m.shift, static_cast<std::size_t>(nb.particleIndex), nb});
        });
        const Vec<D> q = m.image(x[i]);
        for (const Vec<D>& xj : x) {
          double d2 = 0;
          for (int k = 0; k < D; ++k) d2 += (double(q[k]) - double(xj[k])) * (double(q[k]) - double(xj[k]));
          brute += d2 < double(h) * h;
        }
      });
      list.forEachOf(i, [&](const BoundaryImage<D>& m, std::size_t j, const NeighborInfo<D>& nb) {
        listed.push_back({m.sign, m.shift, j, nb});
      });
      ASSERT_EQ(listed.size(), queried.size()) << "particle " << i;
      EXPECT_EQ(list.countOf(i), listed.size());
      for (std::size_t a = 0; a < listed.size(); ++a) EXPECT_TRUE(same(listed[a], queried[a])) << i << " " << a;
      EXPECT_EQ(listed.size(), brute) << "particle " << i;
      ghosts += listed.size();
      imaged += !listed.empty();
    }
    EXPECT_GT(imaged, n / 10);  // near the walls and the seams: not an empty check
    EXPECT_GT(ghosts, imaged * 3);
  }
  setNumThreads(0);
}

}  // namespace
}  // namespace sph
