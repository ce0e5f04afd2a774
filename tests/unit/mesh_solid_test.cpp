// Mesh solids (sph::geometry): files in every format, the OpenVDB field against the exact
// brute-force distance, meshes against the analytic shapes they approximate, placement,
// containers, and every bad input. Skipped in a build without mesh support, where only the
// refusal is tested.
#include "sph/geometry/mesh_solid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

#include "geometry_test_util.hpp"
#include "sph/geometry/shapes.hpp"
#include "test_meshes.hpp"

namespace sph {
namespace {

using glm::dvec3;
using test::MeshFormat;

#define REQUIRE_MESH_SUPPORT() \
  if (!meshSupport()) GTEST_SKIP() << "built without mesh support"

/// Points near the surface of a mesh (a random vertex pushed along a random direction by up to
/// `spread`) and uniformly in its bounds grown by `spread`.
std::vector<Vec<3>> probePoints(const TriangleMesh& m, double spread, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, m.vertices.size() - 1);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  dvec3 lo(1e300), hi(-1e300);
  for (const dvec3& v : m.vertices) {
    lo = glm::min(lo, v);
    hi = glm::max(hi, v);
  }
  std::vector<Vec<3>> out;
  for (int i = 0; i < n; ++i) {
    if (i % 4 == 3) {
      const dvec3 t(u(rng), u(rng), u(rng));
      out.emplace_back(lo - spread + t * (hi - lo + 2 * spread));
    } else {
      const dvec3 dir = glm::normalize(dvec3(g(rng), g(rng), g(rng)));
      out.emplace_back(m.vertices[pick(rng)] + spread * u(rng) * dir);
    }
  }
  return out;
}

/// Largest |distance - exact| in voxels over the points within the exact band, and the number
/// of points beyond it whose sign is wrong or whose value exceeds the true |d| (it must be a
/// lower bound there).
struct FieldError {
  double maxVoxels = 0;
  int inBand = 0, beyondBand = 0, beyondBandWrong = 0;
};
template <class Exact>
FieldError compareField(const Solid<3>& s, const std::vector<Vec<3>>& pts, Exact&& exact, double voxel) {
  FieldError e;
  for (const Vec<3>& x : pts) {
    const double ref = exact(x), d = s.distance(x);
    if (std::abs(ref) < s.exactWithin()) {
      ++e.inBand;
      e.maxVoxels = std::max(e.maxVoxels, std::abs(d - ref) / voxel);
    } else {
      ++e.beyondBand;
      if ((d < 0) != (ref < 0) || std::abs(d) > std::abs(ref) + 1e-6) ++e.beyondBandWrong;
    }
  }
  return e;
}

struct MeshFile {
  test::TempDir dir;
  std::string path;
  MeshFile(const TriangleMesh& m, const std::string& name, MeshFormat f = MeshFormat::StlBinary)
      : path(dir.file(name)) {
    test::writeMesh(m, path, f);
  }
};

TEST(MeshSolidTest, ReadsObjStlPlyInAsciiAndBinary) {
  REQUIRE_MESH_SUPPORT();
  const TriangleMesh box = test::boxMesh({-0.5, 0.25, 1}, {1.5, 0.75, 2.5});
  const TriangleMesh ball = test::icosphere(2, 0.8, {0.1, 0.2, 0.3});
  test::TempDir dir;
  for (MeshFormat f : test::kAllFormats) {
    SCOPED_TRACE(test::formatName(f));
    for (const TriangleMesh* m : {&box, &ball}) {
      const std::string file = dir.file("m" + std::to_string(m == &box) + "_" + test::formatName(f) +
                                        (f == MeshFormat::Obj         ? ".obj"
                                         : f <= MeshFormat::StlBinary ? ".stl"
                                                                      : ".ply"));
      test::writeMesh(*m, file, f);
      const TriangleMesh read = readMeshFile(file);
      EXPECT_EQ(read.vertices.size(), m->vertices.size());  // STL's repeated corners welded
      EXPECT_EQ(read.triangles.size(), m->triangles.size());
      const MeshTopology t = validateMesh(read, file);
      EXPECT_NEAR(t.signedVolume, analyzeMesh(*m).signedVolume, 1e-6);  // same orientation, same volume
    }
  }
}

TEST(MeshSolidTest, SphereFieldMatchesBruteForce) {
  REQUIRE_MESH_SUPPORT();
  const TriangleMesh mesh = test::icosphere(4, 1.0);  // 5120 triangles
  const MeshFile file(mesh, "ico.stl");
  const double voxel = 0.02;
  const Solid<3> s = loadMeshSolid(file.path, {Real(voxel), Real(0.1)});
  EXPECT_GE(s.exactWithin(), 0.1 - 1e-6);
  const auto pts = probePoints(mesh, 0.3, 800, 1);
  const FieldError e = compareField(
      s, pts, [&](const Vec<3>& x) { return exactSignedDistance(mesh, dvec3(x)); }, voxel);
  // exact point-triangle distances within the band: float rounding only (measured < 1e-4 voxels;
  // OpenVDB's own trilinear field is off by up to 0.04 voxels here, 0.5 at a box's edges)
  EXPECT_LT(e.maxVoxels, 1e-3) << "max error " << e.maxVoxels << " voxels over " << e.inBand << " points";
  EXPECT_GT(e.inBand, 400);
  EXPECT_GT(e.beyondBand, 100);
  EXPECT_EQ(e.beyondBandWrong, 0);
  // normals within the band: the direction to the nearest point
  double worst = 0;
  for (const Vec<3>& x : pts) {
    if (std::abs(s.distance(x)) >= s.exactWithin()) continue;
    const double c = glm::dot(dvec3(s.normal(x)), exactNormal(mesh, dvec3(x)));
    worst = std::max(worst, std::acos(std::min(1.0, c)) * 180 / std::numbers::pi);
  }
  EXPECT_LT(worst, 0.1) << "worst normal " << worst << " degrees";
  // beyond the band the normal is the exact one
  const Vec<3> far(3, 0.5f, -1);
  EXPECT_NEAR(glm::length(dvec3(s.normal(far)) - exactNormal(mesh, dvec3(far))), 0, 1e-6);
}

TEST(MeshSolidTest, FineMeshInCoarseVoxelsIsStillExact) {
  REQUIRE_MESH_SUPPORT();
  // 20480 triangles, edges about 0.03, in voxels of 0.1: the nearest triangle of a voxel is
  // rarely the query's, the walk over neighbours finds it
  const TriangleMesh mesh = test::icosphere(5, 1.0);
  const double voxel = 0.1;
  const std::shared_ptr<const MeshShape> shape = makeMeshShape(mesh, {Real(voxel), Real(0.2)}, "icosphere");
  const Solid<3> s(shape);
  const auto pts = probePoints(mesh, 0.3, 240, 6);
  const FieldError e = compareField(
      s, pts, [&](const Vec<3>& x) { return exactSignedDistance(mesh, dvec3(x)); }, voxel);
  EXPECT_LT(e.maxVoxels, 1e-4) << "max error " << e.maxVoxels << " voxels over " << e.inBand << " points";
  EXPECT_EQ(e.beyondBandWrong, 0);
  EXPECT_GT(e.inBand, 120);
}

TEST(MeshSolidTest, TiltedBoxMeshIsThePlacedAnalyticBox) {
  REQUIRE_MESH_SUPPORT();
  const dvec3 lo(-0.3, -0.2, -0.1), hi(0.4, 0.3, 0.25), axis = glm::normalize(dvec3(1, 2, 0.5));
  const double angle = 35, voxel = 0.01;
  const TriangleMesh mesh = test::tiltedBoxMesh(lo, hi, axis, angle);
  const MeshFile file(mesh, "tilted.obj", MeshFormat::Obj);
  const Solid<3> fromMesh = loadMeshSolid(file.path, {Real(voxel), Real(0.04)});
  Placement<3> p;
  p.angle = Real(angle);
  p.axis = Vec<3>(axis);
  const Solid<3> analytic(std::make_shared<Box<3>>(Vec<3>(lo), Vec<3>(hi)), p);
  const auto pts = probePoints(mesh, 0.1, 2000, 2);
  const FieldError e = compareField(
      fromMesh, pts, [&](const Vec<3>& x) { return analytic.distance(x); }, voxel);
  // sharp edges and corners stay sharp: the distance is exact, not interpolated
  EXPECT_LT(e.maxVoxels, 1e-3) << "max error " << e.maxVoxels << " voxels over " << e.inBand << " points";
  EXPECT_GT(e.inBand, 1000);
  EXPECT_EQ(e.beyondBandWrong, 0);
  EXPECT_NEAR(fromMesh.volume(), analytic.volume(), 1e-5);
  for (int k = 0; k < 3; ++k) {  // the mesh's placed bounds are its vertices': the rotated box's corners
    EXPECT_NEAR(fromMesh.bounds().min[k], analytic.bounds().min[k], 1e-5);
    EXPECT_NEAR(fromMesh.bounds().max[k], analytic.bounds().max[k], 1e-5);
  }
  // its surface for the frames is its triangles, on the analytic box's surface, enclosing its
  // volume (divergence theorem)
  const SurfaceMesh<3> surf = fromMesh.surface({});
  EXPECT_EQ(surf.cells.size(), mesh.triangles.size());
  double enclosed = 0;
  for (const auto& c : surf.cells)
    enclosed += glm::dot(dvec3(surf.points[c[0]]), glm::cross(dvec3(surf.points[c[1]]), dvec3(surf.points[c[2]]))) / 6;
  EXPECT_NEAR(enclosed, analytic.volume(), 1e-5);
  for (const auto& x : surf.points) EXPECT_NEAR(analytic.distance(x), 0, 2e-6);
}

// A mesh's flat faces are its triangles: a box mesh has faces normal to each axis, the same box
// tilted has them along its rotated axes only.
TEST(MeshSolidTest, MeshFacesNormalToADirectionAreItsTriangles) {
  REQUIRE_MESH_SUPPORT();
  const dvec3 lo(-0.3, -0.2, -0.1), hi(0.4, 0.3, 0.25), axis = glm::normalize(dvec3(1, 2, 0.5));
  const Real tol = Real(1e-4);
  const auto box = makeMeshShape(test::boxMesh(lo, hi), {Real(0.02), Real(0.04)}, "box");
  const auto tilted = makeMeshShape(test::tiltedBoxMesh(lo, hi, axis, 35), {Real(0.02), Real(0.04)}, "tilted");
  for (int k = 0; k < 3; ++k) {
    dvec3 e(0);
    e[k] = 1;
    EXPECT_TRUE(box->hasFaceNormalTo(Vec<3>(e), tol)) << k;
    EXPECT_FALSE(tilted->hasFaceNormalTo(Vec<3>(e), tol)) << k;
    EXPECT_TRUE(tilted->hasFaceNormalTo(Vec<3>(test::quaternionRotate(e, axis, 35)), tol)) << k;
  }
}

TEST(MeshSolidTest, CylinderMeshIsTheCylinderWithinItsFaceting) {
  REQUIRE_MESH_SUPPORT();
  const int n = 96;
  const double r = 0.3, H = 0.5, voxel = 0.01;
  const TriangleMesh mesh = test::cylinderMesh({0.1, 0, 0.2}, r, H, n);
  const MeshFile file(mesh, "cyl.ply", MeshFormat::PlyBinary);
  const Solid<3> fromMesh = loadMeshSolid(file.path, {Real(voxel), Real(0.03)});
  const Solid<3> analytic(std::make_shared<Cylinder>(Vec<3>(0.1f, 0, 0.2f), Real(r), Real(H), Vec<3>(0, 0, 1)));
  const double sagitta = r * (1 - std::cos(std::numbers::pi / n));  // the facets lie inside the circle by up to this
  const auto pts = probePoints(mesh, 0.06, 1500, 3);
  const FieldError e = compareField(
      fromMesh, pts, [&](const Vec<3>& x) { return analytic.distance(x); }, voxel);
  EXPECT_LT(e.maxVoxels, 1e-3 + sagitta / voxel) << "max error " << e.maxVoxels << " voxels";
  // the prism's area n/2 r^2 sin(2 pi/n) times H
  EXPECT_NEAR(fromMesh.volume(), n / 2.0 * r * r * std::sin(2 * std::numbers::pi / n) * H, 1e-5);
}

TEST(MeshSolidTest, SphereMeshAndAnalyticSphereAgreeWithinOnePercent) {
  REQUIRE_MESH_SUPPORT();
  const double r = 0.5, dx = 0.02, thickness = 3 * dx;
  const TriangleMesh mesh = test::icosphere(4, r);
  const MeshFile file(mesh, "ico.obj", MeshFormat::Obj);
  const Solid<3> fromMesh = loadMeshSolid(file.path, {Real(dx), Real(thickness + dx)});
  const Solid<3> analytic(std::make_shared<Sphere<3>>(Vec<3>(0), Real(r)));
  EXPECT_NEAR(fromMesh.volume() / analytic.volume(), 1, 0.01);
  const Lattice<3> lat{Real(dx), Vec<3>(0.003f, -0.007f, 0.001f)};
  const double shellMesh = double(fromMesh.sampleShell(Real(thickness), lat).size());
  const double shellBall = double(analytic.sampleShell(Real(thickness), lat).size());
  EXPECT_NEAR(shellMesh / shellBall, 1, 0.01) << shellMesh << " vs " << shellBall << " shell points";
  const double fillMesh = double(fromMesh.fillLattice(lat).size());
  const double fillBall = double(analytic.fillLattice(lat).size());
  EXPECT_NEAR(fillMesh / fillBall, 1, 0.01) << fillMesh << " vs " << fillBall << " points";
  // and the shell holds the lattice's share of the shell volume 4/3 pi ((r + s)^3 - (r - t)^3), s
  // the skin kShellSkin dx outside the surface
  const double s = kShellSkin * dx;
  const double shellVolume = 4.0 / 3 * std::numbers::pi * (std::pow(r + s, 3) - std::pow(r - thickness, 3));
  EXPECT_NEAR(shellMesh * dx * dx * dx / shellVolume, 1, 0.02);
}

TEST(MeshSolidTest, PlacementAppliesToMeshes) {
  REQUIRE_MESH_SUPPORT();
  const TriangleMesh mesh = test::icosphere(3, 1.0);
  const MeshFile file(mesh, "ico.stl", MeshFormat::StlAscii);
  Placement<3> p;
  p.translation = {0.3f, -0.2f, 0.5f};
  p.angle = 40;
  p.axis = {1, 1, 0};
  p.scale = 0.5f;
  const double voxel = 0.01;  // world units: 0.02 in the file's
  const Solid<3> s = loadMeshSolid(file.path, {Real(voxel), Real(0.05)}, p);
  EXPECT_GE(s.exactWithin(), 0.05 - 1e-6);
  const Similarity<3> T(p);
  TriangleMesh placed = mesh;
  for (dvec3& v : placed.vertices) v = dvec3(T.toWorld(Vec<3>(v)));
  const auto pts = probePoints(placed, 0.15, 800, 4);
  const FieldError e = compareField(
      s, pts, [&](const Vec<3>& x) { return exactSignedDistance(placed, dvec3(x)); }, voxel);
  EXPECT_LT(e.maxVoxels, 1e-3) << "max error " << e.maxVoxels << " voxels";
  EXPECT_EQ(e.beyondBandWrong, 0);
  EXPECT_NEAR(s.volume(), 0.125 * meshVolume(mesh), 1e-5);
  // normals are rotated with the mesh
  for (const Vec<3>& x : pts)
    if (std::abs(s.distance(x)) < s.exactWithin()) {
      EXPECT_GT(glm::dot(dvec3(s.normal(x)), exactNormal(placed, dvec3(x))), std::cos(0.1 * std::numbers::pi / 180));
    }
}

TEST(MeshSolidTest, ContainerMeshHoldsTheFluidInside) {
  REQUIRE_MESH_SUPPORT();
  const TriangleMesh mesh = test::boxMesh({0, 0, 0}, {1, 0.5, 0.5});
  const MeshFile file(mesh, "tank.stl");
  const MeshSdfOptions opt{0.0125f, 0.1f};
  const Solid<3> obstacle = loadMeshSolid(file.path, opt);
  const Solid<3> tank = loadMeshSolid(file.path, opt, {}, Interior::Fluid);
  EXPECT_FALSE(tank.bounded());
  EXPECT_TRUE(std::isinf(tank.volume()));
  for (const Vec<3>& x : probePoints(mesh, 0.2, 300, 5)) {
    EXPECT_EQ(tank.distance(x), -obstacle.distance(x));
    EXPECT_EQ(tank.normal(x), -obstacle.normal(x));
  }
  // walls of two layers around the tank, within a region: every point outside the box, <= 0.1 away
  const Lattice<3> lat{0.05f};
  const auto walls = tank.sampleShell(0.1f, lat, Aabb<3>::of(Vec<3>(-1), Vec<3>(2)));
  ASSERT_FALSE(walls.empty());
  const Box<3> box(Vec<3>(0), Vec<3>(1, 0.5f, 0.5f));
  for (const Vec<3>& x : walls) {
    EXPECT_GT(box.distance(x), 0);
    EXPECT_LE(box.distance(x), 0.1f + 1e-5f);
  }
  // the lattice cells of a shell two cells thick around a 20 x 10 x 10 box: 24 x 14 x 14 - 20 x 10 x 10,
  // less the cells at the 12 edges and 8 corners farther than 0.1 (edge: 2 x 2 with one cell at
  // sqrt(2) 0.075 > 0.1; corner: 2^3 with 4 beyond)
  const double expected = 24 * 14 * 14 - 20 * 10 * 10 - 4 * (20 + 10 + 10) * 1 - 8 * 4;
  EXPECT_EQ(double(walls.size()), expected);
}

TEST(MeshSolidTest, BadFilesAreRefusedWithTheirProblem) {
  REQUIRE_MESH_SUPPORT();
  test::TempDir dir;
  const MeshSdfOptions opt{0.05f, 0.1f};
  auto load = [&](const std::string& name) { return loadMeshSolid(dir.file(name), opt); };
  auto write = [&](const std::string& name, const std::string& text) { std::ofstream(dir.file(name)) << text; };
  EXPECT_GEOMETRY_ERROR(load("missing.obj"), "file",
                        "cannot read mesh file '" + dir.file("missing.obj") + "': no such file");
  std::filesystem::create_directory(dir.file("folder.stl"));
  EXPECT_GEOMETRY_ERROR(load("folder.stl"), "file", "not a regular file");
  write("text.obj", "this is not a mesh\n");
  EXPECT_GEOMETRY_ERROR(load("text.obj"), "file", "mesh '" + dir.file("text.obj") + "' has no triangles");
  write("empty.stl", "");
  EXPECT_GEOMETRY_ERROR(load("empty.stl"), "file", "cannot read mesh file");
  write("garbage.ply", "not a ply header\n1 2 3\n");
  EXPECT_GEOMETRY_ERROR(load("garbage.ply"), "file", "cannot read mesh file");
  write("points.xyz", "1 2 3\n");
  EXPECT_GEOMETRY_ERROR(load("points.xyz"), "file", "cannot read mesh file");
  // files cut short: assimp reads them, and its triangulation crashed on what it read (faces
  // without vertices, indices past the vertices read)
  write("short.ply",
        "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 12\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n");
  EXPECT_GEOMETRY_ERROR(
      load("short.ply"), "file",
      "its PLY header declares 8 vertex, 12 face (at least 72 bytes), but 24 bytes follow the header");
  // a header that never ends: assimp's parser looped on it; counts the file cannot hold: assimp
  // allocated what they declared (gigabytes) before finding the file short
  write("no_end.ply", "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\n");
  EXPECT_GEOMETRY_ERROR(load("no_end.ply"), "file", "its PLY header has no end_header line (a truncated file?)");
  write("huge.ply",
        "ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 12\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n");
  // 1e9 vertices of three values, at least "0 " each, and 12 faces of at least a count: 6e9 + 24
  EXPECT_GEOMETRY_ERROR(load("huge.ply"), "file", "(at least 6000000024 bytes), but 6 bytes follow the header");
  write("huge_binary.ply",
        "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty double x\nproperty float y\n"
        "element face 4000000000\nproperty list uchar int vertex_indices\nend_header\n0123456789");
  // 4e9 x (8 + 4) + 4e9 x 1
  EXPECT_GEOMETRY_ERROR(load("huge_binary.ply"), "file",
                        "(at least 52000000000 bytes), but 10 bytes follow the header");
  // a negative index (assimp reads it as 2^32 - 1) is shown as the file wrote it
  write("negative.ply",
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
        "3 0 2 1\n3 0 1 3\n3 -1 3 2\n3 1 2 3\n");
  EXPECT_GEOMETRY_ERROR(load("negative.ply"), "file", "face 2 names vertex -1 of 4");
  test::writeMesh(test::boxMesh(dvec3(0), dvec3(1)), dir.file("cut.ply"), MeshFormat::PlyBinary);
  std::filesystem::resize_file(dir.file("cut.ply"), std::filesystem::file_size(dir.file("cut.ply")) * 2 / 3);
  EXPECT_GEOMETRY_ERROR(load("cut.ply"), "file", "cannot read mesh file");
  // a binary STL whose triangle count is not its size's (12 triangles: 684 bytes)
  test::writeMesh(test::boxMesh(dvec3(0), dvec3(1)), dir.file("count.stl"), MeshFormat::StlBinary);
  ASSERT_EQ(std::filesystem::file_size(dir.file("count.stl")), 684u);
  {
    std::fstream f(dir.file("count.stl"), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(80);
    const char count[4] = {char(0xe8), char(0x03), 0, 0};  // 1000, little-endian
    f.write(count, 4);
  }
  EXPECT_GEOMETRY_ERROR(load("count.stl"), "file",
                        "its binary STL header declares 1000 triangles, 84 + 50 x 1000 = 50084 bytes, but the file "
                        "has 684");
  write("stub.stl", std::string(40, 'x'));
  EXPECT_GEOMETRY_ERROR(load("stub.stl"), "file", "84 bytes of header and triangle count, this file has 40");
  // a vertex at infinity named by its coordinates as written (it read "(inf, -nan, -nan)")
  write("inf.obj", "v 0 0 0\nv inf 1 1\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  EXPECT_GEOMETRY_ERROR(load("inf.obj"), "file", "(inf, 1, 1)");
  test::writeMesh(test::openCube(), dir.file("open.stl"), MeshFormat::StlAscii);
  EXPECT_GEOMETRY_ERROR(load("open.stl"), "file", "is not closed: 4 open edges");
  test::writeMesh(test::flippedCube(), dir.file("flipped.obj"), MeshFormat::Obj);
  EXPECT_GEOMETRY_ERROR(load("flipped.obj"), "file",
                        "inconsistent winding: 3 edges are used twice in the same direction");
  test::writeMesh(test::twoTetsSharingAnEdge(), dir.file("fin.ply"), MeshFormat::PlyAscii);
  EXPECT_GEOMETRY_ERROR(load("fin.ply"), "file", "1 non-manifold edge");
  test::writeMesh(test::cubeWithDegenerateTriangle(), dir.file("sliver.obj"), MeshFormat::Obj);
  EXPECT_GEOMETRY_ERROR(load("sliver.obj"), "file", "1 degenerate triangle");
  // bad options and placements are refused before the file is read
  const std::string cube = dir.file("cube.stl");
  test::writeMesh(test::boxMesh(dvec3(0), dvec3(1)), cube, MeshFormat::StlBinary);
  EXPECT_GEOMETRY_ERROR(loadMeshSolid(cube, {0, 0.1f}), "voxel_size", "> 0");
  EXPECT_GEOMETRY_ERROR(loadMeshSolid(cube, {0.1f, -1}), "band_width", "> 0");
  EXPECT_GEOMETRY_ERROR(loadMeshSolid(cube, {1e-5f, 0.1f}), "voxel_size", "1e-05 m is too fine");
  // a unit cube scaled to 1e-20 m: within one voxel (0.05 m), its field had no inside
  Placement<3> tiny;
  tiny.scale = 1e-20;
  EXPECT_GEOMETRY_ERROR(loadMeshSolid(cube, opt, tiny), "scale",
                        "spans 1e-20 m (scaled 1e-20 x), less than one voxel of its distance field (0.05 m)");
  // a scaled mesh: the voxel size as the scene gave it (the SDF's own is 1e-5 / 0.001 = 0.01)
  Placement<3> small;
  small.scale = 0.001f;
  EXPECT_GEOMETRY_ERROR(loadMeshSolid(cube, {1e-8f, 1e-4f}, small), "voxel_size",
                        "1e-08 m is too fine for mesh '" + cube + "' (scaled 0.001 x)");
  Placement<3> p;
  p.scale = -2;
  EXPECT_GEOMETRY_ERROR(loadMeshSolid(dir.file("missing.obj"), opt, p), "scale", "> 0");
}

TEST(MeshSolidTest, BuildWithoutMeshSupportSaysSo) {
  if (meshSupport()) GTEST_SKIP() << "built with mesh support";
  EXPECT_GEOMETRY_ERROR(loadMeshSolid("any.stl", {0.1f, 0.1f}), "file", "sphkit was built without mesh support");
  EXPECT_GEOMETRY_ERROR(readMeshFile("any.stl"), "file", "sphkit was built without mesh support");
}

// A box given as a mesh gets the analytic box's shell: the same lattice points, put on the same
// layers (Solid::ontoLayer), with the same lines under its convex edges (Solid::convexEdgePoints).
// The box is SPHERIC Test 2's, whose faces lie between the lattice's planes at dx = 2 cm.
TEST(MeshSolidTest, BoxMeshGetsTheAnalyticBoxsShell) {
  REQUIRE_MESH_SUPPORT();
  const dvec3 lo(0.6635, 0.2985, 0.0), hi(0.8245, 0.7015, 0.161);
  const double dx = 0.02, h = 2 * dx;
  const MeshFile file(test::boxMesh(lo, hi), "box.obj", MeshFormat::Obj);
  const Solid<3> fromMesh = loadMeshSolid(file.path, {Real(dx), Real(h + 2 * dx)});
  const Solid<3> analytic(std::make_shared<Box<3>>(Vec<3>(lo), Vec<3>(hi)));
  const Lattice<3> lat{Real(dx), Vec<3>(0)};
  const Aabb<3> fluid = Aabb<3>::of(Vec<3>(0), Vec<3>(3.22f, 1, 1));
  const auto shell = analytic.sampleShell(Real(h), lat);
  ASSERT_EQ(fromMesh.sampleShell(Real(h), lat).size(), shell.size());
  int moved = 0, differ = 0;
  std::vector<Vec<3>> edgesMesh, edgesBox;
  for (const auto& x : shell) {
    const Vec<3> a = analytic.ontoLayer(x, Real(dx), Real(h)), m = fromMesh.ontoLayer(x, Real(dx), Real(h));
    moved += glm::length(dvec3(a) - dvec3(x)) > 1e-4 * dx;
    if (glm::length(dvec3(a) - dvec3(m)) > 1e-3 * dx) {
      if (++differ <= 5)
        ADD_FAILURE() << "lattice point " << x.x << " " << x.y << " " << x.z << ": box " << a.x << " " << a.y << " "
                      << a.z << ", mesh " << m.x << " " << m.y << " " << m.z;
    }
    analytic.convexEdgePoints(a, Real(dx), fluid, edgesBox);
    fromMesh.convexEdgePoints(a, Real(dx), fluid, edgesMesh);
  }
  EXPECT_EQ(differ, 0) << " of " << shell.size() << " shell points";
  EXPECT_GT(moved, 100);  // the layers are not the lattice's planes here
  EXPECT_GT(edgesBox.size(), 10u);
  EXPECT_EQ(edgesMesh.size(), edgesBox.size());
}

}  // namespace
}  // namespace sph
