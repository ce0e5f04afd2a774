// MeshShape: the only translation unit that includes OpenVDB headers (about 25 s to compile,
// mostly parsing them); the grids sit behind MeshShape::Impl.
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <mutex>

#include "checks.hpp"
#include "sph/geometry/mesh_solid.hpp"

namespace sph {

using namespace geometry_detail;
using glm::dvec3;

struct MeshShape::Impl {
  openvdb::FloatGrid::Ptr distance;  ///< narrow-band SDF, flood-filled sign outside the band
  openvdb::Int32Grid::Ptr nearest;   ///< per band voxel: the index of the nearest triangle
  MeshPseudonormals normals;
  // the triangles around each vertex (compressed rows: fan[fanStart[v] .. fanStart[v + 1]))
  std::vector<std::uint32_t> fanStart, fan;
};

bool meshSupport() {
  return true;
}

MeshShape::MeshShape(TriangleMesh mesh, MeshTopology topology, const MeshSdfOptions& options)
    : mesh_(std::move(mesh)), topology_(topology), impl_(std::make_unique<Impl>()) {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
  for (const dvec3& v : mesh_.vertices) bounds_.extend(Vec<3>(v));
  volume_ = static_cast<Real>(std::abs(topology_.signedVolume));
  voxel_ = options.voxelSize;
  // band half-width in voxels: bandWidth, one more for the 8 voxels around a query point and one
  // in reserve (the outermost layer of the expanded band holds approximate nearest triangles)
  const float bandVoxels = std::ceil(static_cast<float>(options.bandWidth / options.voxelSize)) + 2;
  exactWithin_ = (bandVoxels - 2) * voxel_;

  const auto t0 = std::chrono::steady_clock::now();
  const auto xform = openvdb::math::Transform::createLinearTransform(static_cast<double>(voxel_));
  // Vec3s points in index space and this exact adapter type match the instantiation compiled
  // into libopenvdb (OPENVDB_USE_EXPLICIT_INSTANTIATION); other types compile the whole
  // algorithm here (95 s instead of 25 s).
  std::vector<openvdb::Vec3s> points;
  points.reserve(mesh_.vertices.size());
  for (const dvec3& v : mesh_.vertices) points.emplace_back(xform->worldToIndex(openvdb::Vec3d(v.x, v.y, v.z)));
  std::vector<openvdb::Vec3I> triangles;
  triangles.reserve(mesh_.triangles.size());
  for (const auto& t : mesh_.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  const openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> adapter(points, triangles);
  openvdb::util::NullInterrupter interrupter;
  impl_->nearest = openvdb::Int32Grid::create(-1);
  // flags 0: a signed field; the sign outside the band comes from flood filling the inactive
  // tiles (which is why an open mesh must be refused: it floods through the hole)
  impl_->distance = openvdb::tools::meshToVolume<openvdb::FloatGrid>(interrupter, adapter, *xform, bandVoxels,
                                                                     bandVoxels, 0, impl_->nearest.get());
  impl_->normals = pseudonormals(mesh_);
  // the triangle fan of every vertex
  auto& start = impl_->fanStart;
  start.assign(mesh_.vertices.size() + 1, 0);
  for (const auto& t : mesh_.triangles)
    for (std::uint32_t v : t) ++start[v + 1];
  for (std::size_t v = 0; v < mesh_.vertices.size(); ++v) start[v + 1] += start[v];
  impl_->fan.resize(start.back());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::uint32_t t = 0; t < mesh_.triangles.size(); ++t)
    for (std::uint32_t v : mesh_.triangles[t]) impl_->fan[fill[v]++] = t;
  buildSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

MeshShape::~MeshShape() = default;

// Queries use unregistered ("unsafe") accessors: a registered one locks the tree's accessor
// registry when made, which costs more than the query. Safe while the grids are read only.
Real MeshShape::gridDistance(const Vec<3>& x) const {
  const auto acc = impl_->distance->getConstUnsafeAccessor();
  const openvdb::Vec3d ip = impl_->distance->transform().worldToIndex(openvdb::Vec3d(x.x, x.y, x.z));
  float value = 0;
  openvdb::tools::BoxSampler::sample(acc, ip, value);  // trilinear
  return static_cast<Real>(value);
}

bool MeshShape::nearestInBand(const dvec3& x, Nearest& out) const {
  const openvdb::Vec3d ip = impl_->nearest->transform().worldToIndex(openvdb::Vec3d(x.x, x.y, x.z));
  const openvdb::Coord base = openvdb::Coord::floor(ip);
  const auto acc = impl_->nearest->getConstUnsafeAccessor();
  // the nearest triangles of the 8 voxels around x ...
  std::array<std::uint32_t, 256> seen;  // triangles tested (no allocation per query)
  std::size_t nSeen = 0;
  auto unseen = [&](std::uint32_t t) {
    return std::find(seen.begin(), seen.begin() + nSeen, t) == seen.begin() + nSeen;
  };
  for (int corner = 0; corner < 8; ++corner) {
    const openvdb::Coord ijk = base.offsetBy(corner & 1, (corner >> 1) & 1, corner >> 2);
    std::int32_t t = -1;
    if (!acc.probeValue(ijk, t) || t < 0 || std::size_t(t) >= mesh_.triangles.size()) return false;
    if (unseen(std::uint32_t(t))) seen[nSeen++] = std::uint32_t(t);
  }
  double best = std::numeric_limits<double>::infinity();
  out.triangle = 0;
  auto test = [&](std::uint32_t t) {
    const auto& f = mesh_.triangles[t];
    TriangleFeature feature;
    const dvec3 q =
        closestPointOnTriangle(x, mesh_.vertices[f[0]], mesh_.vertices[f[1]], mesh_.vertices[f[2]], &feature);
    const double d2 = glm::dot(x - q, x - q);
    if (d2 < best) {
      best = d2;
      out.q = q;
      out.triangle = t;
      // Baerentzen & Aanaes (2005): the pseudonormal of the nearest feature decides the side
      out.side = glm::dot(x - q, impl_->normals.of(t, feature, f)) < 0 ? -1 : 1;
    }
  };
  for (std::size_t k = 0; k < nSeen; ++k) test(seen[k]);
  // ... then a walk: while a triangle sharing a corner with the best one is nearer, move there.
  // A voxel's nearest triangle need not be x's, but x's is then close by on the surface; fans
  // (not just edge neighbours) carry the walk over vertices that several triangles are nearest at.
  while (true) {
    const std::uint32_t from = out.triangle;
    for (std::uint32_t v : mesh_.triangles[from])
      for (std::uint32_t i = impl_->fanStart[v]; i < impl_->fanStart[v + 1]; ++i) {
        const std::uint32_t t = impl_->fan[i];
        if (!unseen(t)) continue;
        // a long walk (triangles far smaller than a voxel, a corner of > 200 triangles): test all
        if (nSeen == seen.size()) {
          for (std::uint32_t u = 0; u < mesh_.triangles.size(); ++u) test(u);
          out.distance = std::sqrt(best);
          return true;
        }
        seen[nSeen++] = t;
        test(t);
      }
    if (out.triangle == from) break;
  }
  out.distance = std::sqrt(best);
  return true;
}

Real MeshShape::distance(const Vec<3>& x) const {
  Nearest n;
  Real d;
  if (nearestInBand(dvec3(x), n)) {
    d = static_cast<Real>(n.side * std::min(n.distance, double(exactWithin_)));
  } else {
    d = gridDistance(x) < 0 ? -exactWithin_ : exactWithin_;  // the flood fill's side
  }
  // outside, the distance to the bounding box is a lower bound too: better far away
  return d > 0 ? std::max(d, bounds_.outsideDistance(x)) : d;
}

Vec<3> MeshShape::normal(const Vec<3>& x) const {
  Nearest n;
  if (nearestInBand(dvec3(x), n) && n.distance < exactWithin_) {
    if (!onMeshSurface(n.distance, glm::length(dvec3(bounds_.size()))))
      return Vec<3>(n.side * (dvec3(x) - n.q) / n.distance);
    // on the surface, where x - q is no direction: its triangle's outward normal (exactNormal's
    // rule, without its brute force: ontoLayer's walks end on the surface)
    return Vec<3>(impl_->normals.face[n.triangle]);
  }
  return Vec<3>(exactNormal(mesh_, dvec3(x)));  // beyond the band: brute force
}

SurfaceMesh<3> MeshShape::surface(const Similarity<3>& T, const Aabb<3>&) const {
  SurfaceMesh<3> m;
  m.points.reserve(mesh_.vertices.size());
  for (const dvec3& v : mesh_.vertices) m.points.push_back(T.toWorld(Vec<3>(v)));
  m.cells.assign(mesh_.triangles.begin(), mesh_.triangles.end());
  return m;
}

bool MeshShape::hasFaceNormalTo(const Vec<3>& dir, Real tol) const {
  const dvec3 d(dir);
  for (const auto& t : mesh_.triangles) {
    const dvec3 n =
        glm::cross(mesh_.vertices[t[1]] - mesh_.vertices[t[0]], mesh_.vertices[t[2]] - mesh_.vertices[t[0]]);
    const double len = glm::length(n);
    if (len > 0 && 1 - std::abs(glm::dot(n, d)) / len < tol) return true;
  }
  return false;
}

Aabb<3> MeshShape::placedBounds(const Similarity<3>& T) const {
  Aabb<3> b;
  for (const dvec3& v : mesh_.vertices) b.extend(T.toWorld(Vec<3>(v)));
  return b;
}

std::size_t MeshShape::activeVoxels() const {
  return impl_->distance->activeVoxelCount();
}
std::size_t MeshShape::memoryBytes() const {
  return impl_->distance->memUsage() + impl_->nearest->memUsage();
}

std::shared_ptr<const MeshShape> makeMeshShape(TriangleMesh mesh, const MeshSdfOptions& options,
                                               const std::string& name, double scale) {
  requirePositive(options.voxelSize, "voxel_size");
  requirePositive(options.bandWidth, "band_width");
  const MeshTopology topology = validateMesh(mesh, name, "file");
  // the band holds about area / voxel^2 * 2 * (band voxels) voxels
  double area = 0;
  for (const auto& t : mesh.triangles) {
    const dvec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    area += glm::length(glm::cross(b - a, c - a)) / 2;
  }
  const double v = options.voxelSize;
  // a mesh within one voxel has no inside the field can see (scaled by 1e-20 it was taken for a
  // solid that dropped fluid 4-9 cm away from it): refused, in the placed size
  dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const dvec3& x : mesh.vertices) lo = glm::min(lo, x), hi = glm::max(hi, x);
  if (const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}); extent < v) {
    char voxel[32];  // the scene's voxel, back from the mesh's own units (6 digits: 0.05, not 0.049999997)
    std::snprintf(voxel, sizeof voxel, "%.6g", v * scale);
    throw GeometryError(scale != 1 ? "scale" : "file",
                        name + " spans " + formatNumber(extent * scale) + " m" +
                            (scale != 1 ? " (scaled " + formatNumber(scale) + " x)" : "") +
                            ", less than one voxel of its distance field (" + voxel +
                            " m): too small to resolve; scale it up or give a finer voxel_size");
  }
  const double voxels = area / (v * v) * 2 * (std::ceil(options.bandWidth / v) + 2);
  if (voxels > 4e8)
    throw GeometryError("voxel_size", formatNumber(static_cast<Real>(v * scale)) + " m is too fine for " + name +
                                          (scale != 1 ? " (scaled " + formatNumber(scale) + " x)" : "") +
                                          ": its distance field would need " + formatNumber(std::round(voxels)) +
                                          " voxels (limit 4e8)");
  return std::shared_ptr<const MeshShape>(new MeshShape(std::move(mesh), topology, options));
}

Solid<3> loadMeshSolid(const std::string& path, const MeshSdfOptions& options, const Placement<3>& placement,
                       Interior interior) {
  const Similarity<3> T(placement);  // placement errors before the file is read
  requirePositive(options.voxelSize, "voxel_size");
  requirePositive(options.bandWidth, "band_width");
  const MeshSdfOptions local{options.voxelSize / T.scale(), options.bandWidth / T.scale()};
  return Solid<3>(makeMeshShape(readMeshFile(path), local, "mesh '" + path + "'", T.scale()), placement, interior);
}

}  // namespace sph
