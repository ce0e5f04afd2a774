#pragma once
// Solids bounded by a triangle mesh from a file (target sph::geometry; docs/geometry.md).
//
// Reading: assimp (OBJ, STL ascii and binary, PLY ascii and binary; any format assimp reads),
// polygons triangulated, node transforms applied, vertices welded by exact position (STL
// repeats every corner per facet). The mesh must pass validateMesh (triangle_mesh.hpp): closed,
// manifold, consistently wound, no degenerate triangles.
//
// Distance: OpenVDB's meshToVolume builds a sparse narrow band of voxels around the surface
// holding, per voxel, the distance and the index of the nearest triangle, and classifies every
// other voxel and tile as inside or outside by flood fill from the outside. A query at x within
// the band starts from the nearest triangles recorded at the 8 voxels around x, walks over the
// triangle fans of the nearest one's corners while a nearer triangle turns up, and signs the
// exact point-triangle distance (triangle_mesh.hpp) with the angle-weighted pseudonormal of the
// nearest feature (Baerentzen & Aanaes 2005): exact, not interpolated, so sharp edges stay sharp. The band reaches
// bandWidth from the surface on both sides plus two voxels (the 8-voxel stencil and a margin), so distance() is exact
// for |d| < bandWidth (= exactWithin()); beyond it, it is +-bandWidth with the sign of the flood fill (outside: the
// distance to the bounding box where larger), a lower bound on |d|. normal() is the direction to the nearest point
// within the band and the brute-force one beyond it.
//
// Without assimp and OpenVDB at configure time every function here throws GeometryError
// ("file", "sphkit was built without mesh support ...").
#include <memory>
#include <string>

#include "sph/geometry/solid.hpp"
#include "sph/geometry/triangle_mesh.hpp"

namespace sph {

/// The SDF grid's resolution.
struct MeshSdfOptions {
  /// m, > 0: the grid spacing. It sets memory, build time and the resolution of the inside/outside
  /// classification far from the surface, not the accuracy; the particle spacing is a good choice.
  Real voxelSize = 0;
  /// m, > 0: distance() is exact for |d| < bandWidth; at least the shell thickness and the kernel
  /// support, plus one spacing.
  Real bandWidth = 0;
};

/// Whether this build reads meshes (assimp and OpenVDB were found).
bool meshSupport();

/// Reads a mesh file: triangles, node transforms applied, vertices welded by exact position.
/// Not validated. Throws GeometryError("file", ...) when the file is missing or unreadable,
/// or when assimp cannot parse it (its message is included).
TriangleMesh readMeshFile(const std::string& path);

/// A closed triangle mesh as a shape, with its narrow-band SDF.
class MeshShape final : public Shape<3> {
 public:
  ~MeshShape() override;
  Real distance(const Vec<3>& x) const override;
  Vec<3> normal(const Vec<3>& x) const override;
  Aabb<3> bounds() const override { return bounds_; }
  /// The vertices' bounds under T: tight.
  Aabb<3> placedBounds(const Similarity<3>& T) const override;
  /// |V| by the divergence theorem (triangle_mesh.hpp), exact for the mesh.
  Real volume() const override { return volume_; }
  Real exactWithin() const override { return exactWithin_; }
  /// The search for the nearest triangle starts from the 8 voxels around x, whose own nearest
  /// triangles are within |x - corner| + d of x: should it stop short, the distance found
  /// exceeds the true one by at most 2 |x - corner| <= one voxel diagonal, sqrt(3) voxels.
  Real errorBound() const override { return Real(1.7320508) * voxel_; }
  bool hasFaceNormalTo(const Vec<3>& dir, Real tol) const override;
  std::string_view kind() const override { return "mesh"; }
  /// The mesh's triangles placed by T (the clip is for unbounded shapes; a mesh is closed).
  SurfaceMesh<3> surface(const Similarity<3>& T, const Aabb<3>& clip) const override;

  const TriangleMesh& mesh() const { return mesh_; }
  const MeshTopology& topology() const { return topology_; }
  Real voxelSize() const { return voxel_; }
  std::size_t activeVoxels() const;
  std::size_t memoryBytes() const;
  double buildSeconds() const { return buildSeconds_; }
  /// The grid's own value at x (trilinear interpolation of the voxels), for comparison.
  Real gridDistance(const Vec<3>& x) const;

 private:
  struct Impl;  // the OpenVDB grids (mesh_shape.cpp, the only file that includes OpenVDB)
  struct Nearest {
    double distance;  ///< to the nearest point q, m
    glm::dvec3 q;
    double side;             ///< +1 outside, -1 inside
    std::uint32_t triangle;  ///< the triangle q lies on
  };
  /// The nearest point among the triangles of the 8 voxels around x; false beyond the band.
  bool nearestInBand(const glm::dvec3& x, Nearest& out) const;
  MeshShape(TriangleMesh mesh, MeshTopology topology, const MeshSdfOptions& options);
  friend std::shared_ptr<const MeshShape> makeMeshShape(TriangleMesh mesh, const MeshSdfOptions& options,
                                                        const std::string& name, double scale);

  TriangleMesh mesh_;
  MeshTopology topology_;
  Aabb<3> bounds_;
  Real volume_ = 0, voxel_ = 0, exactWithin_ = 0;
  double buildSeconds_ = 0;
  std::unique_ptr<Impl> impl_;
};

/// Validates the mesh (validateMesh with `name` in the message, key "file") and builds its SDF;
/// options in the mesh's own units. Throws GeometryError for invalid options ("voxel_size",
/// "band_width") or a grid of more than 4e8 voxels. `scale` is the placement's: the messages give
/// the voxel size in the scene's units (x scale), as the scene wrote it.
std::shared_ptr<const MeshShape> makeMeshShape(TriangleMesh mesh, const MeshSdfOptions& options,
                                               const std::string& name, double scale = 1);

/// readMeshFile + makeMeshShape + Solid: options in world units (divided by placement.scale for
/// the mesh's own frame).
Solid<3> loadMeshSolid(const std::string& path, const MeshSdfOptions& options, const Placement<3>& placement = {},
                       Interior interior = Interior::Solid);

}  // namespace sph
