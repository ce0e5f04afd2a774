// The analytic solids, polygons, placement, the interior flag, sampling and the mesh checks
// (sph::core; the mesh files and their distance fields: mesh_solid_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "geometry_test_util.hpp"
#include "sph/geometry/shapes.hpp"
#include "sph/geometry/solid.hpp"
#include "sph/geometry/triangle_mesh.hpp"
#include "test_meshes.hpp"
#include "test_util.hpp"

namespace sph {
namespace {

using test::randomVec;

template <class T>
class GeometryTest : public ::testing::Test {
 public:
  static constexpr int D = T::value;
};
TYPED_TEST_SUITE(GeometryTest, test::Dims);

/// Closed form of the box SDF written without the library's formula: outside, the Euclidean
/// distance to the nearest point of the box (clamp); inside, minus the distance to the nearest face.
template <int D>
double boxDistance(const Vec<D>& x, const Vec<D>& lo, const Vec<D>& hi) {
  bool in = true;
  double out2 = 0, inner = 1e300;
  for (int k = 0; k < D; ++k) {
    const double c = std::clamp<double>(x[k], lo[k], hi[k]);
    out2 += (x[k] - c) * (x[k] - c);
    if (x[k] < lo[k] || x[k] > hi[k]) in = false;
    inner = std::min({inner, double(x[k]) - lo[k], double(hi[k]) - x[k]});
  }
  return in ? -inner : std::sqrt(out2);
}

/// The gradient of f at x by central differences (step eps).
template <int D, class F>
Vec<D> numericGradient(F&& f, const Vec<D>& x, double eps = 1e-3) {
  Vec<D> g;
  for (int k = 0; k < D; ++k) {
    Vec<D> a = x, b = x;
    a[k] += Real(eps);
    b[k] -= Real(eps);
    g[k] = Real((double(f(a)) - double(f(b))) / (2 * eps));
  }
  return g;
}

/// Every lattice point of region, filtered one by one: the reference for the block-skipping sampler.
template <int D, class Keep>
std::vector<Vec<D>> bruteLattice(const Lattice<D>& lat, const Aabb<D>& region, Keep&& keep) {
  std::array<int, D> lo{}, hi{};
  for (int k = 0; k < D; ++k) {
    lo[k] = int(std::ceil((region.min[k] - lat.origin[k]) / lat.spacing - 0.5));
    hi[k] = int(std::floor((region.max[k] - lat.origin[k]) / lat.spacing - 0.5));
  }
  std::vector<Vec<D>> out;
  std::array<int, D> i = lo;
  while (true) {
    Vec<D> x;
    for (int k = 0; k < D; ++k) x[k] = Real(lat.origin[k] + (double(i[k]) + 0.5) * lat.spacing);
    if (keep(x)) out.push_back(x);
    int k = 0;
    for (; k < D; ++k) {
      if (++i[k] <= hi[k]) break;
      i[k] = lo[k];
    }
    if (k == D) break;
  }
  return out;
}

template <int D>
void expectSamePointSets(std::vector<Vec<D>> a, std::vector<Vec<D>> b) {
  auto less = [](const Vec<D>& p, const Vec<D>& q) {
    for (int k = D - 1; k >= 0; --k)
      if (p[k] != q[k]) return p[k] < q[k];
    return false;
  };
  std::sort(a.begin(), a.end(), less);
  std::sort(b.begin(), b.end(), less);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "point " << i;
}

// --- analytic shapes ------------------------------------------------------------------------

TYPED_TEST(GeometryTest, BoxDistanceAndNormalMatchTheClosedForm) {
  constexpr int D = TestFixture::D;
  Vec<D> lo(-0.3f), hi(0.5f);
  hi[0] = 1.2f;
  const Solid<D> box(std::make_shared<Box<D>>(lo, hi));
  std::mt19937 rng(1);
  for (int n = 0; n < 2000; ++n) {
    const Vec<D> x = randomVec<D>(rng, -1, 2);
    const double ref = boxDistance<D>(x, lo, hi);
    ASSERT_NEAR(box.distance(x), ref, 2e-6) << n;
    EXPECT_EQ(box.inside(x), ref < 0);
    const Vec<D> g = numericGradient<D>([&](const Vec<D>& y) { return boxDistance<D>(y, lo, hi); }, x);
    // away from the medial axis and the box's edges the gradient is unique
    if (std::abs(glm::length(g) - 1) < 1e-3) {
      EXPECT_NEAR(glm::length(box.normal(x) - g), 0, 2e-3) << n;
    }
  }
  double volume = 1;
  for (int k = 0; k < D; ++k) volume *= hi[k] - lo[k];
  EXPECT_NEAR(box.volume(), volume, 1e-6);
  EXPECT_EQ(box.bounds().min, lo);
  EXPECT_EQ(box.bounds().max, hi);
}

TYPED_TEST(GeometryTest, SphereDistanceNormalVolumeAndBounds) {
  constexpr int D = TestFixture::D;
  Vec<D> c(0.2f);
  c[0] = -0.4f;
  const Real r = 0.7f;
  const Solid<D> ball(std::make_shared<Sphere<D>>(c, r));
  std::mt19937 rng(2);
  for (int n = 0; n < 1000; ++n) {
    const Vec<D> x = randomVec<D>(rng, -2, 2);
    const double dist = std::sqrt(double(lengthSquared<D>(x - c)));
    EXPECT_NEAR(ball.distance(x), dist - r, 2e-6);
    EXPECT_NEAR(glm::length(ball.normal(x) - (x - c) / Real(dist)), 0, 1e-5);
  }
  // pi r^2 and 4/3 pi r^3 from the area and volume of a unit ball, Gamma(D/2 + 1) = 1 or 3 sqrt(pi)/4
  const double unitBall = std::pow(std::numbers::pi, D / 2.0) / std::tgamma(D / 2.0 + 1);
  EXPECT_NEAR(ball.volume(), unitBall * std::pow(r, D), 1e-5);
  EXPECT_NEAR(ball.bounds().min[0], c[0] - r, 1e-6);
  EXPECT_NEAR(ball.bounds().max[D - 1], c[D - 1] + r, 1e-6);
}

TYPED_TEST(GeometryTest, PlaneIsAHalfSpaceBehindItsNormal) {
  constexpr int D = TestFixture::D;
  Vec<D> p(0.1f), n(1);
  n[0] = -2;
  const Solid<D> half(std::make_shared<HalfSpace<D>>(p, n));
  const Vec<D> unit = n / glm::length(n);
  std::mt19937 rng(3);
  for (int i = 0; i < 200; ++i) {
    const Vec<D> x = randomVec<D>(rng, -3, 3);
    EXPECT_NEAR(half.distance(x), dot<D>(x - p, unit), 1e-5);
    EXPECT_EQ(half.normal(x), unit);
  }
  EXPECT_TRUE(std::isinf(half.volume()));
  EXPECT_FALSE(half.bounded());
  // an axis-aligned plane bounds its half space on one side: the floor z <= 0.25
  Vec<D> up(0);
  up[D - 1] = 1;
  const Solid<D> floor(std::make_shared<HalfSpace<D>>(Vec<D>(0.25f), up));
  EXPECT_EQ(floor.bounds().max[D - 1], 0.25f);
  EXPECT_TRUE(std::isinf(floor.bounds().min[D - 1]));
  // a normal of any finite non-zero length is a direction (normalised in float, 1e20 overflowed
  // |n|^2 and gave NaN, 1e-25 underflowed)
  for (const Real length : {Real(1e20), Real(1e-25), Real(3e38)}) {
    const HalfSpace<D> scaled(Vec<D>(0.25f), length * up);
    EXPECT_EQ(scaled.normal(Vec<D>(0)), up) << length;
    EXPECT_EQ(scaled.distance(Vec<D>(0)), floor.distance(Vec<D>(0))) << length;
  }
}

TEST(GeometryTest3, CylinderMatchesTheClosedFormAlongAnyAxis) {
  // the closed form about the z axis, written case by case: beside the mantle, above a cap,
  // beyond the rim, inside
  const double r = 0.4, H = 1.2;
  auto zCylinder = [&](const glm::dvec3& x) {
    const double rho = std::hypot(x.x, x.y), h = std::abs(x.z);
    if (rho <= r && h <= H / 2) return -std::min(r - rho, H / 2 - h);
    if (rho <= r) return h - H / 2;
    if (h <= H / 2) return rho - r;
    return std::hypot(rho - r, h - H / 2);
  };
  const Vec<3> c(0.3f, -0.2f, 0.5f);
  const glm::dvec3 axis = glm::normalize(glm::dvec3(1, 2, 2));
  const Solid<3> cyl(std::make_shared<Cylinder>(c, Real(r), Real(H), Vec<3>(axis)));
  // the rotation taking z to the axis, as a quaternion about z x axis
  const glm::dvec3 about = glm::cross(glm::dvec3(0, 0, 1), axis);
  const double angle = std::acos(axis.z) * 180 / std::numbers::pi;
  std::mt19937 rng(4);
  for (int n = 0; n < 2000; ++n) {
    const Vec<3> x = randomVec<3>(rng, -1.5f, 1.5f) + c;
    const glm::dvec3 local = test::quaternionRotate(glm::dvec3(x - c), about, -angle);
    ASSERT_NEAR(cyl.distance(x), zCylinder(local), 3e-6) << n;
    const Vec<3> g = numericGradient<3>([&](const Vec<3>& y) { return cyl.distance(y); }, x);
    if (std::abs(glm::length(g) - 1) < 1e-3) {
      EXPECT_NEAR(glm::length(cyl.normal(x) - g), 0, 3e-3) << n;
    }
  }
  EXPECT_NEAR(cyl.volume(), std::numbers::pi * r * r * H, 1e-6);
  // tight bounds: the end discs' extremes, c +- (H/2 |a_k| + r sqrt(1 - a_k^2))
  for (int k = 0; k < 3; ++k) {
    const double e = H / 2 * std::abs(axis[k]) + r * std::sqrt(1 - axis[k] * axis[k]);
    EXPECT_NEAR(cyl.bounds().max[k], c[k] + e, 1e-6);
    EXPECT_NEAR(cyl.bounds().min[k], c[k] - e, 1e-6);
  }
}

// --- placement ------------------------------------------------------------------------------

TYPED_TEST(GeometryTest, PlacementScalesRotatesAndTranslates) {
  constexpr int D = TestFixture::D;
  Vec<D> lo(0), hi(1);
  hi[0] = 2;
  Placement<D> p;
  p.translation = Vec<D>(0.5f);
  p.angle = 33;
  p.axis = {0.3f, -0.5f, 1};
  p.scale = 1.7f;
  const Solid<D> placed(std::make_shared<Box<D>>(lo, hi), p);
  std::mt19937 rng(5);
  for (int n = 0; n < 1000; ++n) {
    const Vec<D> x = randomVec<D>(rng, -4, 5);
    // x_local = R^-1 (x - t) / s, the inverse rotation written independently: by -angle in the
    // plane (2D) or by the quaternion of -angle (3D)
    glm::dvec3 y(0);
    for (int k = 0; k < D; ++k) y[k] = (double(x[k]) - p.translation[k]) / p.scale;
    glm::dvec3 local;
    if constexpr (D == 2) {
      const double a = -p.angle * std::numbers::pi / 180;
      local = {std::cos(a) * y.x - std::sin(a) * y.y, std::sin(a) * y.x + std::cos(a) * y.y, 0};
    } else {
      local = test::quaternionRotate(y, glm::dvec3(p.axis), -p.angle);
    }
    Vec<D> l;
    for (int k = 0; k < D; ++k) l[k] = Real(local[k]);
    ASSERT_NEAR(placed.distance(x), p.scale * boxDistance<D>(l, lo, hi), 2e-5) << n;
    const Vec<D> g = numericGradient<D>([&](const Vec<D>& z) { return placed.distance(z); }, x);
    if (std::abs(glm::length(g) - 1) < 1e-3) {
      EXPECT_NEAR(glm::length(placed.normal(x) - g), 0, 3e-3) << n;
    }
  }
  EXPECT_NEAR(placed.volume(), 2 * std::pow(p.scale, D), 1e-5);
}

/// The volume (area in 2D) a closed surface encloses, by the divergence theorem: 1/6 sum over
/// triangles of a.(b x c), or 1/2 sum over segments of a x b (positive when wound outwards).
template <int D>
double enclosedBySurface(const SurfaceMesh<D>& m) {
  double v = 0;
  for (const auto& c : m.cells) {
    if constexpr (D == 2) {
      const glm::dvec2 a(m.points[c[0]]), b(m.points[c[1]]);
      v += (a.x * b.y - a.y * b.x) / 2;
    } else {
      const glm::dvec3 a(m.points[c[0]]), b(m.points[c[1]]), d(m.points[c[2]]);
      v += glm::dot(a, glm::cross(b, d)) / 6;
    }
  }
  return v;
}

/// The 3D surface as a TriangleMesh, for analyzeMesh.
TriangleMesh asTriangleMesh(const SurfaceMesh<3>& m) {
  TriangleMesh t;
  for (const auto& x : m.points) t.vertices.emplace_back(x);
  t.triangles.assign(m.cells.begin(), m.cells.end());
  return t;
}

// The surfaces written beside the frames (Solid::surface): placed by the solid's placement, on the
// solid's zero level set (exactly for boxes and polygons; curved shapes' vertices lie on the
// surface, their facets inside it), closed, wound outwards and enclosing the shape's volume:
// exactly for a box, a polygon; for a sphere and a cylinder the inscribed faceting's (2D: the
// n-gon's area n/2 sin(2 pi / n) r^2; a cylinder's side likewise; the sphere within 1 %).
TYPED_TEST(GeometryTest, SurfacesArePlacedClosedAndEncloseTheVolume) {
  constexpr int D = TestFixture::D;
  Placement<D> p;
  p.translation = Vec<D>(0.5f);
  p.angle = 33;
  p.axis = {0.3f, -0.5f, 1};
  p.scale = 1.7f;
  Vec<D> lo(0), hi(1);
  hi[0] = 2;
  const Aabb<D> none{};
  const Solid<D> box(std::make_shared<Box<D>>(lo, hi), p);
  const Solid<D> ball(std::make_shared<Sphere<D>>(Vec<D>(0.1f), 0.45f), p, Interior::Fluid);
  const double s = p.scale, n = kSurfaceSegments;
  const double ngon = n / 2 * std::sin(2 * std::numbers::pi / n);  // the inscribed n-gon's area / r^2
  const SurfaceMesh<D> b = box.surface(none), c = ball.surface(none);
  EXPECT_EQ(b.cells.size(), D == 2 ? 4u : 12u);
  EXPECT_NEAR(enclosedBySurface<D>(b), 2 * std::pow(s, D), 1e-4 * std::pow(s, D));
  for (const auto& x : b.points) EXPECT_NEAR(box.distance(x), 0, 2e-6);
  // vertices on the sphere (inside: fluid, so the material is outside; the surface is the same)
  for (const auto& x : c.points) EXPECT_NEAR(ball.distance(x), 0, 2e-6);
  const double r = 0.45 * s;
  if constexpr (D == 2) {
    EXPECT_NEAR(enclosedBySurface<D>(c), ngon * r * r, 1e-6);
  } else {
    const double exact = 4.0 / 3 * std::numbers::pi * r * r * r;
    EXPECT_LT(enclosedBySurface<D>(c), exact);
    // measured 0.9929: twice the n-gon's loss (0.29 % per circle, along the rings and the
    // meridians) and the non-planar quads' split; within the 1 % the issue asks of a sphere's mesh
    EXPECT_GT(enclosedBySurface<D>(c), 0.99 * exact);
    for (const auto& m : {b, c}) {
      const MeshTopology t = analyzeMesh(asTriangleMesh(m));
      EXPECT_EQ(t.openEdges, 0u);
      EXPECT_EQ(t.misorientedEdges, 0u);
      EXPECT_EQ(t.degenerateTriangles, 0u);
    }
  }
  // a plane: its piece within the clip box, every vertex on the plane and in the box; in 3D a
  // floor across the box is the box's cross-section (area 4 x 3 for a 4 x 3 x 2 box)
  Vec<D> clo(-1), chi(3);
  chi[D - 1] = 1;
  const Aabb<D> clip = Aabb<D>::of(clo, chi);
  Vec<D> up(0);
  up[D - 1] = 1;
  const Solid<D> floor(std::make_shared<HalfSpace<D>>(Vec<D>(0.25f), up));
  const SurfaceMesh<D> f = floor.surface(clip);
  ASSERT_FALSE(f.cells.empty());
  for (const auto& x : f.points) {
    EXPECT_NEAR(floor.distance(x), 0, 1e-6);
    EXPECT_TRUE(clip.contains(x));
  }
  double area = 0;
  for (const auto& cell : f.cells) {
    if constexpr (D == 2) {
      area += glm::length(f.points[cell[1]] - f.points[cell[0]]);
    } else {
      area += glm::length(glm::cross(f.points[cell[1]] - f.points[cell[0]], f.points[cell[2]] - f.points[cell[0]])) / 2;
    }
  }
  EXPECT_NEAR(area, D == 2 ? 4.0 : 16.0, 1e-5);
  // a tilted plane through the clip box too; one beyond it has no piece
  Vec<D> tilt(1);
  const Solid<D> slope(std::make_shared<HalfSpace<D>>(Vec<D>(0.5f), tilt / glm::length(tilt)));
  const SurfaceMesh<D> t = slope.surface(clip);
  EXPECT_GE(t.points.size(), static_cast<std::size_t>(D));
  for (const auto& x : t.points) EXPECT_NEAR(slope.distance(x), 0, 1e-5);
  const Solid<D> away(std::make_shared<HalfSpace<D>>(Vec<D>(10), up));
  EXPECT_TRUE(away.surface(clip).cells.empty());
}

TEST(GeometryTest3, CylinderSurfaceIsClosedAndInscribed) {
  Placement<3> p;
  p.translation = Vec<3>(0.2f, -0.1f, 0.3f);
  p.angle = 50;
  p.axis = {1, 1, 0};
  p.scale = 0.8f;
  const Solid<3> cyl(std::make_shared<Cylinder>(Vec<3>(0), 0.3f, 0.5f, Vec<3>(0, 1, 1)), p);
  const SurfaceMesh<3> m = cyl.surface({});
  for (const auto& x : m.points) EXPECT_NEAR(cyl.distance(x), 0, 2e-6);
  const double n = kSurfaceSegments, r = 0.3 * 0.8, H = 0.5 * 0.8;
  EXPECT_NEAR(enclosedBySurface<3>(m), n / 2 * std::sin(2 * std::numbers::pi / n) * r * r * H, 1e-6);
  const MeshTopology t = analyzeMesh(asTriangleMesh(m));
  EXPECT_EQ(t.openEdges, 0u);
  EXPECT_EQ(t.misorientedEdges, 0u);
}

TEST(PolygonTest, SurfaceIsThePlacedCorners) {
  Placement<2> p;
  p.translation = Vec<2>(0.5f, 0.2f);
  p.angle = 20;
  p.scale = 2;
  // clockwise: the surface comes out counter-clockwise (outward), enclosing the area
  const Solid<2> tri(std::make_shared<Polygon>(std::vector<Vec<2>>{{0, 0}, {0, 1}, {1, 0}}), p);
  const SurfaceMesh<2> m = tri.surface({});
  ASSERT_EQ(m.cells.size(), 3u);
  for (const auto& x : m.points) EXPECT_NEAR(tri.distance(x), 0, 1e-6);
  EXPECT_NEAR(enclosedBySurface<2>(m), 0.5 * 4, 1e-5);
}

TYPED_TEST(GeometryTest, RotationIsCounterClockwise) {
  constexpr int D = TestFixture::D;
  // [0, 2] x [0, 1] turned by 90 degrees about the origin (about z in 3D) is [-1, 0] x [0, 2]
  Vec<D> lo(0), hi(1);
  hi[0] = 2;
  Placement<D> p;
  p.angle = 90;
  const Solid<D> turned(std::make_shared<Box<D>>(lo, hi), p);
  Vec<D> eLo = lo, eHi = hi;
  eLo[0] = -1;
  eHi[0] = 0;
  eHi[1] = 2;
  std::mt19937 rng(6);
  for (int n = 0; n < 300; ++n) {
    const Vec<D> x = randomVec<D>(rng, -3, 3);
    EXPECT_NEAR(turned.distance(x), boxDistance<D>(x, eLo, eHi), 2e-6);
  }
  EXPECT_NEAR(turned.bounds().min[0], -1, 1e-6);
  EXPECT_NEAR(turned.bounds().max[1], 2, 1e-6);
}

TYPED_TEST(GeometryTest, PlacedSphereIsTheSphereAtTheMovedCentre) {
  constexpr int D = TestFixture::D;
  const Vec<D> c(0.3f);
  Placement<D> p;
  p.translation = Vec<D>(-1);
  p.translation[0] = 2;
  p.angle = 120;
  p.axis = {1, 1, 0};
  p.scale = 0.5f;
  const Solid<D> placed(std::make_shared<Sphere<D>>(c, 0.8f), p);
  const Vec<D> moved = Similarity<D>(p).toWorld(c);
  const Solid<D> direct(std::make_shared<Sphere<D>>(moved, 0.4f));
  std::mt19937 rng(7);
  for (int n = 0; n < 500; ++n) {
    const Vec<D> x = randomVec<D>(rng, -3, 3);
    EXPECT_NEAR(placed.distance(x), direct.distance(x), 2e-6);
    EXPECT_NEAR(glm::length(placed.normal(x) - direct.normal(x)), 0, 1e-5);
  }
  EXPECT_NEAR(placed.volume(), direct.volume(), 1e-6);
  EXPECT_NEAR(placed.bounds().min[0], moved[0] - 0.4f, 1e-6);
}

// --- inside: solid or fluid -----------------------------------------------------------------

TYPED_TEST(GeometryTest, ContainerFlipsTheSignAndTheNormal) {
  constexpr int D = TestFixture::D;
  auto shape = std::make_shared<Sphere<D>>(Vec<D>(0), 1);
  const Solid<D> obstacle(shape, {}, Interior::Solid);
  const Solid<D> container(shape, {}, Interior::Fluid);
  std::mt19937 rng(8);
  for (int n = 0; n < 200; ++n) {
    const Vec<D> x = randomVec<D>(rng, -2, 2);
    EXPECT_EQ(container.distance(x), -obstacle.distance(x));
    EXPECT_EQ(container.normal(x), -obstacle.normal(x));
    if (obstacle.distance(x) != 0) {
      EXPECT_NE(container.inside(x), obstacle.inside(x));
    }
  }
  // the container's material is everything outside the sphere
  EXPECT_TRUE(std::isinf(container.volume()));
  EXPECT_FALSE(container.bounded());
  EXPECT_NEAR(container.enclosedVolume(), obstacle.volume(), 0);
  EXPECT_TRUE(container.inside(Vec<D>(5)));
}

// --- sampling -------------------------------------------------------------------------------

TYPED_TEST(GeometryTest, ShellAndFillEqualPointByPointFiltering) {
  constexpr int D = TestFixture::D;
  Placement<D> p;
  p.angle = 25;
  p.axis = {1, 0.2f, 0.4f};
  p.translation = Vec<D>(0.05f);
  const Solid<D> box(std::make_shared<Box<D>>(Vec<D>(-0.4f), Vec<D>(0.3f)), p);
  const Solid<D> ball(std::make_shared<Sphere<D>>(Vec<D>(0.1f), 0.45f), Placement<D>{}, Interior::Fluid);
  const Lattice<D> lat{0.02f, Vec<D>(-0.013f)};
  const Real t = 0.07f;
  const Aabb<D> region = Aabb<D>::of(Vec<D>(-0.6f), Vec<D>(0.7f));
  for (const Solid<D>* s : {&box, &ball}) {
    SCOPED_TRACE(s->interior() == Interior::Fluid ? "container" : "box");
    const auto shell = s->sampleShell(t, lat, region);
    expectSamePointSets<D>(shell, bruteLattice<D>(lat, region, [&](const Vec<D>& x) {
                             const Real d = s->distance(x);
                             return d < kShellSkin * lat.spacing && d >= -t;
                           }));
    const auto fill = s->fillLattice(lat, region);
    expectSamePointSets<D>(fill, bruteLattice<D>(lat, region, [&](const Vec<D>& x) { return s->inside(x); }));
    EXPECT_GT(shell.size(), 100u);
  }
}

TYPED_TEST(GeometryTest, SampledVolumesApproachTheExactOnes) {
  constexpr int D = TestFixture::D;
  const Real r = 0.5f, dx = 0.01f, t = 0.03f;
  const Solid<D> ball(std::make_shared<Sphere<D>>(Vec<D>(0.0123f), r));
  const Lattice<D> lat{dx};
  // the lattice count times dx^D against the ball and the shell r - t <= |x - c| < r + s, s the
  // skin kShellSkin dx
  const double unitBall = std::pow(std::numbers::pi, D / 2.0) / std::tgamma(D / 2.0 + 1);
  const double fill = double(ball.fillLattice(lat).size()) * std::pow(dx, D);
  EXPECT_NEAR(fill / (unitBall * std::pow(r, D)), 1, 0.005);
  EXPECT_NEAR(fill / ball.volume(), 1, 0.005);
  const double shell = double(ball.sampleShell(t, lat).size()) * std::pow(dx, D);
  const double s = kShellSkin * dx;
  EXPECT_NEAR(shell / (unitBall * (std::pow(r + s, D) - std::pow(r - t, D))), 1, 0.01);
  // the shell of a box is exact: layers dx/2, 3dx/2, 5dx/2 deep in a box aligned with the lattice
  const Solid<D> box(std::make_shared<Box<D>>(Vec<D>(0), Vec<D>(0.4f)));
  const double inner = std::pow(40 - 6, D), outer = std::pow(40, D);
  EXPECT_EQ(double(box.sampleShell(t, lat).size()), outer - inner);
}

// Solid::ontoLayer. A box whose faces lie between the lattice's planes (SPHERIC Test 2's box on
// the 4 cm lattice from 0: its faces 0.09 dx, 0.04 dx, 0.525 dx from the nearest planes): every
// shell point lands at depth (k + 1/2) dx under its nearest face, the depth worked out here from
// the box's corners (boxDistance), k the layer floor(depth / dx + 1/4) the lattice point was in;
// it moves along the axes only, by less than one spacing (a point of a layer deeper than the box's
// half-thickness stays where it is). A box on the lattice's planes keeps
// its points bit for bit, and so do a rotated box and a ball (faces at an angle to the lattice).
TYPED_TEST(GeometryTest, ShellLayersOfFacesNormalToAnAxisLieAtHalfSpacings) {
  constexpr int D = TestFixture::D;
  const Real dx = 0.04f, t = 0.08f;
  const Lattice<D> lat{dx};
  Vec<D> lo(0.6635f), hi(0.8245f);
  lo[1] = 0.2985f, hi[1] = 0.7015f;
  const Solid<D> box(std::make_shared<Box<D>>(lo, hi));
  const auto shell = box.sampleShell(t, lat);
  ASSERT_GT(shell.size(), 20u);
  auto at = [](const Vec<D>& x) {
    std::string s = "at";
    for (int k = 0; k < D; ++k) s += " " + std::to_string(x[k]);
    return s;
  };
  double deepest = 1e300;  // the box's half-thickness, in spacings
  for (int k = 0; k < D; ++k) deepest = std::min(deepest, (double(hi[k]) - lo[k]) / 2 / dx);
  std::size_t moved = 0;
  for (const auto& x : shell) {
    const Vec<D> y = box.ontoLayer(x, dx, t);
    const double depth = -boxDistance<D>(x, lo, hi) / dx;  // in spacings, < 0 in the skin
    const double layer = std::max(0.0, std::floor(depth + 0.25));
    if (layer + 0.5 > deepest) {  // no such depth in the box: left where it is
      EXPECT_EQ(y, x) << at(x);
      continue;
    }
    EXPECT_NEAR(-boxDistance<D>(y, lo, hi) / dx, layer + 0.5, 2e-4) << at(x);
    for (int k = 0; k < D; ++k) EXPECT_LT(std::abs(double(y[k]) - x[k]), dx) << at(x);
    moved += y != x;
  }
  EXPECT_GT(moved, shell.size() / 2);  // the faces are off the lattice: most points move

  const Solid<D> onLattice(std::make_shared<Box<D>>(Vec<D>(0.64f), Vec<D>(0.84f)));
  Placement<D> turn;
  turn.angle = 25;
  turn.axis = {1, 0.2f, 0.4f};
  const Solid<D> turned(std::make_shared<Box<D>>(lo, hi), turn);
  const Solid<D> ball(std::make_shared<Sphere<D>>(Vec<D>(0.7123f), 0.2f));
  for (const Solid<D>* s : {&onLattice, &turned, &ball}) {
    const auto pts = s->sampleShell(t, lat);
    ASSERT_GT(pts.size(), 20u);
    for (const auto& x : pts) EXPECT_EQ(s->ontoLayer(x, dx, t), x) << at(x);
  }
}

// The same box on SPHERIC Test 2's own lattice, dx = 2 cm (its faces 0.225, 0.075, 0.05 dx from
// the nearest planes; the front face's lattice points 0.725 dx deep): under every face normal to
// an axis that a shell point is within the shell's thickness t of, not only its nearest one, the
// point lies no deeper than its layer (k + 1/2) dx, k = floor(depth / dx + 1/4) of the lattice
// point's depth, so that along the box's edges no column of points stands back from a face and
// leaves the fluid a gap to the surface: it is either on that layer or, shallower, where the
// lattice put it (it stands out of the face at the edge). Worked out per axis from the box's
// planes. No two points come closer than the lattice's spacing less the largest move.
TYPED_TEST(GeometryTest, ShellLayersAlongAnEdgeLieUnderBothFaces) {
  constexpr int D = TestFixture::D;
  const Real dx = 0.02f, t = 0.04f;
  const Lattice<D> lat{dx};
  Vec<D> lo(0.6635f), hi(0.8245f);
  lo[D - 1] = 0.0f, hi[D - 1] = 0.161f;
  if constexpr (D == 3) lo[1] = 0.2985f, hi[1] = 0.7015f;
  const Solid<D> box(std::make_shared<Box<D>>(lo, hi));
  const auto shell = box.sampleShell(t, lat);
  ASSERT_GT(shell.size(), 40u);
  std::vector<Vec<D>> moved;
  int edgePoints = 0, deeperBefore = 0;
  for (const auto& x : shell) {
    const Vec<D> y = box.ontoLayer(x, dx, t);
    moved.push_back(y);
    int faces = 0;
    for (int a = 0; a < D; ++a) {
      const double below = (double(x[a]) - lo[a]) / dx, above = (double(hi[a]) - x[a]) / dx;  // < 0 outside
      const double depth = std::min(below, above);
      if (depth > 2.0) continue;  // farther than t from both faces along a
      ++faces;
      const double layer = std::max(0.0, std::floor(depth + 0.25)) + 0.5;
      const double now = below <= above ? (double(y[a]) - lo[a]) / dx : (double(hi[a]) - y[a]) / dx;
      EXPECT_LT(now, layer + 2e-4) << "axis " << a << " at " << x[0] << " " << x[1];
      if (!(std::abs(now - layer) < 2e-4))
        EXPECT_NEAR(now, depth, 2e-4) << "axis " << a << " at " << x[0] << " " << x[1];
      deeperBefore += depth > layer + 2e-4;
    }
    edgePoints += faces >= 2;
  }
  EXPECT_GT(edgePoints, 10);
  EXPECT_GT(deeperBefore, 10);  // the lattice alone left points deeper than their layer
  double closest = 1e300;
  for (std::size_t i = 0; i < moved.size(); ++i)
    for (std::size_t j = i + 1; j < moved.size(); ++j)
      closest = std::min(closest, double(glm::length(moved[i] - moved[j])));
  EXPECT_GT(closest / dx, 0.75 - 1e-4);  // a move is at most 1/4 spacing towards a face
  std::printf(
      "[ measured ] %dD box at dx = 2 cm: %zu shell points, %d within t of two faces or more, %d times deeper "
      "than a face's layer on the lattice, closest %.3f dx\n",
      D, shell.size(), edgePoints, deeperBefore, closest / dx);
}

// Solid::convexEdgePoints on the same box and lattice, standing on the floor of a domain: one
// point a quarter spacing under both faces of each convex edge at every lattice column along it
// (the 4 top edges and the 4 upright ones in 3D, the 2 top corners in 2D), none along the edges on
// the floor (the fluid cannot get beyond them) and none on a face's own shell.
TYPED_TEST(GeometryTest, ConvexEdgePointsLieAQuarterSpacingUnderBothFaces) {
  constexpr int D = TestFixture::D;
  const Real dx = 0.02f, t = 0.04f;
  const Lattice<D> lat{dx};
  Vec<D> lo(0.6635f), hi(0.8245f), dmax(1);
  lo[D - 1] = 0.0f, hi[D - 1] = 0.161f, dmax[0] = 3.22f;
  if constexpr (D == 3) lo[1] = 0.2985f, hi[1] = 0.7015f;
  const Solid<D> box(std::make_shared<Box<D>>(lo, hi));
  const Aabb<D> domain = Aabb<D>::of(Vec<D>(0), dmax);
  std::vector<Vec<D>> edges;
  for (const auto& x : box.sampleShell(t, lat)) box.convexEdgePoints(box.ontoLayer(x, dx, t), dx, domain, edges);
  // lattice coordinates (i + 1/2) dx strictly between lo and hi along an axis
  auto columns = [&](int k) {
    return int(std::floor(double(hi[k]) / dx - 0.5) - std::ceil(double(lo[k]) / dx - 0.5)) + 1;
  };
  int expected = 2;  // 2D: the two top corners
  if constexpr (D == 3) expected = 2 * columns(0) + 2 * columns(1) + 4 * columns(2);
  EXPECT_EQ(int(edges.size()), expected);
  for (const auto& e : edges) {
    // under which faces, in spacings (the bottom face left out: it has no convex edge)
    std::vector<double> under;
    for (int k = 0; k < D; ++k) {
      under.push_back((double(hi[k]) - e[k]) / dx);
      if (k < D - 1) under.push_back((double(e[k]) - lo[k]) / dx);
    }
    std::sort(under.begin(), under.end());
    EXPECT_NEAR(under[0], 0.25, 1e-4);
    EXPECT_NEAR(under[1], 0.25, 1e-4);
    EXPECT_GT(under[2], 0.5 - 1e-4);
  }
}

TYPED_TEST(GeometryTest, BadSizesAreRefusedWithTheirKey) {
  constexpr int D = TestFixture::D;
  const Real nan = std::numeric_limits<Real>::quiet_NaN(), inf = std::numeric_limits<Real>::infinity();
  EXPECT_GEOMETRY_ERROR(Sphere<D>(Vec<D>(0), -1), "radius", "must be finite and > 0, got -1");
  EXPECT_GEOMETRY_ERROR(Sphere<D>(Vec<D>(0), 0), "radius", "> 0");
  EXPECT_GEOMETRY_ERROR(Sphere<D>(Vec<D>(nan), 1), "center", "must be finite");
  EXPECT_GEOMETRY_ERROR(Box<D>(Vec<D>(0), Vec<D>(-1)), "max", "must be > min on every axis");
  EXPECT_GEOMETRY_ERROR(Box<D>(Vec<D>(0), Vec<D>(inf)), "max", "must be finite");
  EXPECT_GEOMETRY_ERROR(HalfSpace<D>(Vec<D>(0), Vec<D>(0)), "normal", "non-zero");
  auto ball = std::make_shared<Sphere<D>>(Vec<D>(0), 1);
  Placement<D> p;
  p.scale = 0;
  EXPECT_GEOMETRY_ERROR(Solid<D>(ball, p), "scale", "> 0, got 0");
  p.scale = 1;
  p.angle = inf;
  EXPECT_GEOMETRY_ERROR(Solid<D>(ball, p), "rotation/angle", "finite");
  p.angle = 0;
  p.translation[0] = nan;
  EXPECT_GEOMETRY_ERROR(Solid<D>(ball, p), "translation", "finite");
  const Solid<D> s(ball);
  EXPECT_GEOMETRY_ERROR(s.sampleShell(0, Lattice<D>{0.1f}), "thickness", "> 0");
  EXPECT_GEOMETRY_ERROR(s.sampleShell(0.1f, Lattice<D>{nan}), "spacing", "finite");
  EXPECT_GEOMETRY_ERROR(s.fillLattice(Lattice<D>{-0.1f}), "spacing", "> 0");
  const Solid<D> container(ball, {}, Interior::Fluid);
  EXPECT_GEOMETRY_ERROR(container.sampleShell(0.1f, Lattice<D>{0.1f}), "region", "unbounded");
  // the full message starts with the key, as a scene reader prefixes it with the JSON path
  EXPECT_EQ(test::geometryErrorOf([] { Sphere<D>(Vec<D>(0), -2); }), "radius: must be finite and > 0, got -2");
}

TEST(GeometryTest3, CylinderAndAxisErrors) {
  EXPECT_GEOMETRY_ERROR(Cylinder(Vec<3>(0), 1, -1, Vec<3>(0, 0, 1)), "height", "> 0");
  EXPECT_GEOMETRY_ERROR(Cylinder(Vec<3>(0), 1, 1, Vec<3>(0)), "axis", "non-zero");
  // an axis of any finite non-zero length (normalised in double)
  for (const Real length : {Real(1e20), Real(1e-25)}) {
    const Cylinder c(Vec<3>(0), 1, 2, Vec<3>(0, 0, length));
    EXPECT_FLOAT_EQ(c.distance(Vec<3>(0, 0, 3)), 2.0f) << length;  // 2 above the cap at z = 1
    EXPECT_FLOAT_EQ(c.distance(Vec<3>(3, 0, 0)), 2.0f) << length;  // 2 beside the wall
  }
  Placement<3> p;
  p.axis = {0, 0, 0};
  EXPECT_GEOMETRY_ERROR(Solid<3>(std::make_shared<Sphere<3>>(Vec<3>(0), 1), p), "rotation/axis", "non-zero");
}

// --- polygons -------------------------------------------------------------------------------

/// The exact SDF of a polygon written independently: the nearest edge by projection in double,
/// the sign by the even-odd rule.
double polygonReference(const std::vector<Vec<2>>& pts, const Vec<2>& x) {
  double best = 1e300;
  bool in = false;
  const std::size_t n = pts.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const glm::dvec2 a(pts[j]), b(pts[i]), p(x);
    const double t = std::clamp(glm::dot(p - a, b - a) / glm::dot(b - a, b - a), 0.0, 1.0);
    best = std::min(best, glm::length(p - (a + t * (b - a))));
    if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
  }
  return in ? -best : best;
}

TEST(PolygonTest, ExactDistanceInEitherWinding) {
  // an L shape (concave corner at (0.4, 0.3))
  std::vector<Vec<2>> ccw = {{0, 0}, {1, 0}, {1, 0.3f}, {0.4f, 0.3f}, {0.4f, 1}, {0, 1}};
  std::vector<Vec<2>> cw(ccw.rbegin(), ccw.rend());
  const Polygon a(ccw), b(cw);
  EXPECT_FALSE(a.givenClockwise());
  EXPECT_TRUE(b.givenClockwise());
  std::mt19937 rng(9);
  for (int n = 0; n < 3000; ++n) {
    const Vec<2> x = randomVec<2>(rng, -0.5f, 1.5f);
    const double ref = polygonReference(ccw, x);
    ASSERT_NEAR(a.distance(x), ref, 2e-6) << n;
    ASSERT_EQ(a.distance(x), b.distance(x));
    EXPECT_EQ(a.normal(x), b.normal(x));
    const Vec<2> g = numericGradient<2>([&](const Vec<2>& y) { return polygonReference(ccw, y); }, x);
    if (std::abs(glm::length(g) - 1) < 1e-3) {
      EXPECT_NEAR(glm::length(a.normal(x) - g), 0, 3e-3) << n;
    }
  }
  EXPECT_NEAR(a.volume(), 1 * 0.3 + 0.4 * 0.7, 1e-6);  // the two rectangles of the L
  EXPECT_EQ(a.volume(), b.volume());
  // on an edge the normal is the edge's outward normal
  EXPECT_NEAR(glm::length(a.normal(Vec<2>(0.7f, 0.3f)) - Vec<2>(0, 1)), 0, 1e-6);
  EXPECT_NEAR(glm::length(b.normal(Vec<2>(0, 0.5f)) - Vec<2>(-1, 0)), 0, 1e-6);
}

// hasFaceNormalTo: which directions a flat piece of each shape's boundary is normal to. The
// expected answers are the shapes' own faces, worked out by hand.
TEST(GeometryTest3, ShapesSayWhichDirectionsTheirFlatFacesAreNormalTo) {
  const Real tol = Real(1e-4);
  const Vec<3> x(1, 0, 0), y(0, 1, 0), z(0, 0, 1), tilted = glm::normalize(Vec<3>(1, 0, 1));
  const Box<3> box(Vec<3>(0), Vec<3>(1, 2, 3));
  for (const Vec<3>& d : {x, y, z, -x}) EXPECT_TRUE(box.hasFaceNormalTo(d, tol));
  EXPECT_FALSE(box.hasFaceNormalTo(tilted, tol));
  EXPECT_FALSE(box.hasFaceNormalTo(glm::normalize(Vec<3>(1, 0.02f, 0)), tol));  // 1.1 degrees off: 2e-4
  EXPECT_TRUE(box.hasFaceNormalTo(glm::normalize(Vec<3>(1, 0.005f, 0)), tol));  // 0.3 degrees: 1.25e-5
  const Sphere<3> ball(Vec<3>(0), 1);
  for (const Vec<3>& d : {x, y, z, tilted}) EXPECT_FALSE(ball.hasFaceNormalTo(d, tol));
  const Cylinder can(Vec<3>(0), 1, 2, tilted);  // only its caps are flat
  EXPECT_TRUE(can.hasFaceNormalTo(tilted, tol));
  EXPECT_TRUE(can.hasFaceNormalTo(-tilted, tol));
  for (const Vec<3>& d : {x, y, z}) EXPECT_FALSE(can.hasFaceNormalTo(d, tol));
  const HalfSpace<3> floor(Vec<3>(0), z);
  EXPECT_TRUE(floor.hasFaceNormalTo(-z, tol));
  EXPECT_FALSE(floor.hasFaceNormalTo(x, tol));
  // a triangle with one horizontal edge (normal -y) and two slanted ones
  const Polygon wedge({{0, 0}, {2, 0}, {1, 1}});
  EXPECT_TRUE(wedge.hasFaceNormalTo(Vec<2>(0, 1), tol));
  EXPECT_FALSE(wedge.hasFaceNormalTo(Vec<2>(1, 0), tol));
  EXPECT_TRUE(wedge.hasFaceNormalTo(glm::normalize(Vec<2>(1, 1)), tol));  // the edge (2,0)-(1,1)
  const Sphere<2> unit(Vec<2>(0), 1);
  EXPECT_FALSE(unit.hasFaceNormalTo(Vec<2>(1, 0), tol));
}

TEST(PolygonTest, RegularPolygonApproachesItsCircle) {
  const int n = 64;
  const double r = 0.5;
  std::vector<Vec<2>> pts;
  for (int i = 0; i < n; ++i)
    pts.emplace_back(Real(r * std::cos(2 * std::numbers::pi * i / n)),
                     Real(r * std::sin(2 * std::numbers::pi * i / n)));
  pts.push_back(pts.front());  // a closing point is dropped
  const Polygon poly(pts);
  EXPECT_EQ(poly.points().size(), std::size_t(n));
  // area n/2 r^2 sin(2 pi / n); distance within the sagitta r (1 - cos(pi/n)) of the circle's
  EXPECT_NEAR(poly.volume(), n / 2.0 * r * r * std::sin(2 * std::numbers::pi / n), 1e-6);
  const double sagitta = r * (1 - std::cos(std::numbers::pi / n));
  std::mt19937 rng(10);
  for (int k = 0; k < 500; ++k) {
    const Vec<2> x = randomVec<2>(rng, -1, 1);
    EXPECT_NEAR(poly.distance(x), glm::length(x) - r, sagitta + 1e-6);
  }
}

TEST(PolygonTest, DegenerateAndSelfIntersectingPolygonsAreRefused) {
  EXPECT_GEOMETRY_ERROR(Polygon({{0, 0}, {1, 0}}), "points", "at least 3 distinct points, got 2");
  EXPECT_GEOMETRY_ERROR(Polygon({{0, 0}, {0, 0}, {1, 1}, {0, 0}}), "points",
                        "at least 3 distinct points, got 2 (of 4 given)");
  EXPECT_GEOMETRY_ERROR(Polygon({{0, 0}, {1, 1}, {3, 3}, {2, 2}}), "points", "zero area");
  // a bow tie: edge 0-1 crosses edge 2-3 at (0.5, 0.5)
  EXPECT_GEOMETRY_ERROR(Polygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}), "points",
                        "intersects itself: edge 0-1 meets edge 2-3 at (0.5, 0.5)");
  // a spike folding back onto the previous edge
  EXPECT_GEOMETRY_ERROR(Polygon({{0, 0}, {2, 0}, {1, 0}, {1, 1}}), "points", "intersects itself");
  // two corners touching (a pinched figure)
  EXPECT_GEOMETRY_ERROR(Polygon({{0, 0}, {1, 0}, {0.5f, 0.5f}, {1, 1}, {0, 1}, {0.5f, 0.5f}}), "points",
                        "intersects itself");
  EXPECT_GEOMETRY_ERROR(Polygon({{0, 0}, {1, 0}, {std::numeric_limits<Real>::quiet_NaN(), 1}}), "points/2", "finite");
}

TEST(PolygonTest, PlacedPolygonBoundsAreTight) {
  Placement<2> p;
  p.angle = 90;
  p.translation = {1, 0};
  const Solid<2> tri(std::make_shared<Polygon>(std::vector<Vec<2>>{{0, 0}, {2, 0}, {0, 1}}), p);
  // (0,0), (2,0), (0,1) turned by 90 degrees: (0,0), (0,2), (-1,0); then moved by (1, 0)
  EXPECT_NEAR(tri.bounds().min[0], 0, 1e-6);
  EXPECT_NEAR(tri.bounds().max[0], 1, 1e-6);
  EXPECT_NEAR(tri.bounds().max[1], 2, 1e-6);
  EXPECT_NEAR(tri.volume(), 1, 1e-6);
}

// --- triangle meshes (checks and the brute-force oracle; no file, no OpenVDB) ---------------

TEST(TriangleMeshTest, ClosedCubeIsValidWithItsVolume) {
  const TriangleMesh cube = test::boxMesh({0, 0, 0}, {1, 2, 3});
  const MeshTopology t = validateMesh(cube, "cube");
  EXPECT_EQ(t.edges, 18u);  // Euler: V - E + F = 2 with V = 8, F = 12
  EXPECT_TRUE(t.valid());
  EXPECT_NEAR(t.signedVolume, 6, 1e-12);
  const TriangleMesh sphere = test::icosphere(3, 1);
  EXPECT_TRUE(analyzeMesh(sphere).valid());
  EXPECT_EQ(analyzeMesh(sphere).edges, 3 * sphere.triangles.size() / 2);
}

TEST(TriangleMeshTest, WeldMergesRepeatedCorners) {
  // a triangle soup, as an STL file gives: every corner repeated
  const TriangleMesh cube = test::boxMesh({0, 0, 0}, {1, 1, 1});
  TriangleMesh soup;
  for (const auto& t : cube.triangles) {
    const auto base = static_cast<std::uint32_t>(soup.vertices.size());
    for (std::uint32_t i : t) soup.vertices.push_back(cube.vertices[i]);
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  EXPECT_EQ(analyzeMesh(soup).openEdges, 36u);
  const TriangleMesh welded = weldVertices(soup);
  EXPECT_EQ(welded.vertices.size(), 8u);
  EXPECT_TRUE(analyzeMesh(welded).valid());
}

TEST(TriangleMeshTest, BrokenMeshesAreRefusedWithCounts) {
  EXPECT_GEOMETRY_ERROR(validateMesh(test::openCube(), "mesh 'a.obj'"), "file",
                        "mesh 'a.obj' is not closed: 4 open edges (used by one triangle only), the first between");
  EXPECT_GEOMETRY_ERROR(validateMesh(test::flippedCube(), "m"), "file",
                        "has inconsistent winding: 3 edges are used twice in the same direction");
  EXPECT_GEOMETRY_ERROR(validateMesh(test::twoTetsSharingAnEdge(), "m"), "file",
                        "has 1 non-manifold edge (shared by more than two triangles), the first between");
  EXPECT_GEOMETRY_ERROR(validateMesh(test::cubeWithDegenerateTriangle(), "m"), "file",
                        "has 1 degenerate triangle (zero area or a repeated corner), the first is triangle 12 with "
                        "corners (0, 0, 0), (0.5, 0, 0), (1, 0, 0)");
  EXPECT_GEOMETRY_ERROR(validateMesh(TriangleMesh{}, "m"), "file", "m has no triangles");
  TriangleMesh nan = test::boxMesh({0, 0, 0}, {1, 1, 1});
  nan.vertices[3].y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_GEOMETRY_ERROR(validateMesh(nan, "m"), "file", "1 vertex with non-finite coordinates, the first is vertex 3");
  // as an OBJ importer gives it: a vertex per face corner, the bad one copied into each of its
  // triangles; welded, it is still one vertex
  TriangleMesh corners;
  for (const auto& f : nan.triangles) {
    const auto base = static_cast<std::uint32_t>(corners.vertices.size());
    for (const std::uint32_t v : f) corners.vertices.push_back(nan.vertices[v]);
    corners.triangles.push_back({base, base + 1, base + 2});
  }
  ASSERT_GT(corners.vertices.size(), nan.vertices.size());
  EXPECT_GEOMETRY_ERROR(validateMesh(weldVertices(corners), "m"), "file",
                        "has 1 vertex with non-finite coordinates, the first is vertex ");
  EXPECT_GEOMETRY_ERROR(validateMesh(weldVertices(corners), "m"), "file", " at (1, nan, 0)");
  const MeshTopology t = analyzeMesh(test::twoTetsSharingAnEdge());
  EXPECT_EQ(t.openEdges, 0u);
  EXPECT_EQ(t.misorientedEdges, 0u);
}

TEST(TriangleMeshTest, BruteForceDistanceIsTheBoxDistance) {
  // the oracle itself against the closed form, also with the mesh wound inward
  const Vec<3> lo(-0.2f, 0, 0.1f), hi(0.7f, 0.5f, 0.9f);
  const TriangleMesh box = test::boxMesh(glm::dvec3(lo), glm::dvec3(hi));
  TriangleMesh inward = box;
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  std::mt19937 rng(11);
  for (int n = 0; n < 500; ++n) {
    const Vec<3> x = randomVec<3>(rng, -1, 1.5f);
    const double ref = boxDistance<3>(x, lo, hi);
    ASSERT_NEAR(exactSignedDistance(box, glm::dvec3(x)), ref, 1e-6);
    ASSERT_NEAR(exactSignedDistance(inward, glm::dvec3(x)), ref, 1e-6);
    EXPECT_NEAR(std::abs(windingNumber(box, glm::dvec3(x))), ref < 0 ? 1 : 0, 1e-9);
    const Vec<3> g = numericGradient<3>([&](const Vec<3>& y) { return boxDistance<3>(y, lo, hi); }, x);
    if (std::abs(glm::length(g) - 1) < 1e-3) {
      EXPECT_NEAR(glm::length(glm::dvec3(g) - exactNormal(box, glm::dvec3(x))), 0, 3e-3);
      EXPECT_NEAR(glm::length(glm::dvec3(g) - exactNormal(inward, glm::dvec3(x))), 0, 3e-3);
    }
  }
  EXPECT_NEAR(meshVolume(inward), 0.9 * 0.5 * 0.8, 1e-6);
  EXPECT_LT(analyzeMesh(inward).signedVolume, 0);
  // on the surface, exactly or within a float's rounding: the face's outward normal (there p - q
  // is rounding noise and the winding number +-1/2 by the sign of a zero)
  for (int n = 0; n < 300; ++n) {
    const int k = n % 3, side = (n / 3) % 2;
    Vec<3> x = randomVec<3>(rng, 0, 1);
    for (int j = 0; j < 3; ++j) x[j] = lo[j] + Real(0.05 + 0.9 * x[j]) * (hi[j] - lo[j]);  // off the edges
    x[k] = side ? hi[k] : lo[k];
    glm::dvec3 e(0), p(x);
    e[k] = side ? 1 : -1;
    if (n % 2) p[k] = std::nextafter(p[k], n % 4 == 1 ? 2.0 : -2.0);  // on it, or a double's ulp off it
    EXPECT_NEAR(glm::length(exactNormal(box, p) - e), 0, 1e-9) << n;
    EXPECT_NEAR(glm::length(exactNormal(inward, p) - e), 0, 1e-9) << n;
  }
}

}  // namespace
}  // namespace sph
