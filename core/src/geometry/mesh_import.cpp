// Mesh files through assimp: the only translation unit that includes assimp headers.
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "sph/geometry/geometry_error.hpp"
#include "sph/geometry/mesh_solid.hpp"

namespace sph {

namespace {

/// Appends the triangles of node n and its children, placed by the node transforms.
void collect(const aiScene& scene, const aiNode& n, const aiMatrix4x4& parent, TriangleMesh& out) {
  const aiMatrix4x4 xf = parent * n.mTransformation;
  for (unsigned k = 0; k < n.mNumMeshes; ++k) {
    const aiMesh& m = *scene.mMeshes[n.mMeshes[k]];
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned i = 0; i < m.mNumVertices; ++i) {
      const aiVector3D p = xf * m.mVertices[i];
      out.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned i = 0; i < m.mNumFaces; ++i) {
      const aiFace& f = m.mFaces[i];
      if (f.mNumIndices == 3)
        out.triangles.push_back({base + f.mIndices[0], base + f.mIndices[1], base + f.mIndices[2]});
      // points and lines (1 or 2 indices) bound nothing; Triangulate splits polygons
    }
  }
  for (unsigned c = 0; c < n.mNumChildren; ++c) collect(scene, *n.mChildren[c], xf, out);
}

}  // namespace

TriangleMesh readMeshFile(const std::string& path) {
  const std::string what = "cannot read mesh file '" + path + "': ";
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw GeometryError("file", what + "no such file");
  if (!std::filesystem::is_regular_file(status)) throw GeometryError("file", what + "not a regular file");
  if (!std::ifstream(path, std::ios::binary)) throw GeometryError("file", what + "permission denied or unreadable");

  Assimp::Importer importer;
  // No JoinIdenticalVertices: it compares every vertex attribute, so STL corners (each with
  // its facet's normal) are never merged; weldVertices merges by position instead.
  // Read without post-processing first: on a truncated or corrupt file (a PLY whose faces name
  // vertices it does not hold) assimp's Triangulate crashes, so the faces are checked before it.
  const aiScene* scene = importer.ReadFile(path, 0);
  if (!scene) throw GeometryError("file", what + importer.GetErrorString());
  for (unsigned k = 0; k < scene->mNumMeshes; ++k) {
    const aiMesh* m = scene->mMeshes[k];
    if (!m || (m->mNumVertices > 0 && !m->mVertices) || (m->mNumFaces > 0 && !m->mFaces))
      throw GeometryError("file", what + "mesh " + std::to_string(k) + " is incomplete (a truncated file?)");
    for (unsigned i = 0; i < m->mNumFaces; ++i) {
      const aiFace& f = m->mFaces[i];
      if (f.mNumIndices == 0 || !f.mIndices)
        throw GeometryError("file", what + "face " + std::to_string(i) + " has no vertices (a truncated file?)");
      for (unsigned c = 0; c < f.mNumIndices; ++c)
        if (const unsigned v = f.mIndices[c]; v >= m->mNumVertices) {
          // assimp keeps indices unsigned: a negative one in the file comes out near 2^32
          const std::string index = v > 0x7fffffffu
                                        ? std::to_string(static_cast<std::int64_t>(v) - (std::int64_t(1) << 32))
                                        : std::to_string(v);
          throw GeometryError("file", what + "face " + std::to_string(i) + " names vertex " + index + " of " +
                                          std::to_string(m->mNumVertices) + " (a truncated or corrupt file?)");
        }
    }
  }
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate);
  if (!scene) throw GeometryError("file", what + importer.GetErrorString());
  TriangleMesh mesh;
  // a text file read as OBJ "succeeds" with no meshes: validateMesh reports "no triangles"
  if (scene->mRootNode) collect(*scene, *scene->mRootNode, aiMatrix4x4(), mesh);
  return weldVertices(mesh);
}

}  // namespace sph
