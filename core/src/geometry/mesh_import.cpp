// Mesh files through assimp: the only translation unit that includes assimp headers.
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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
      // a vertex at inf or NaN is kept as the file wrote it: through the transform its other
      // coordinates became NaN (0 x inf), and the message showed (inf, -nan, -nan) for "inf 1 1"
      const aiVector3D& v = m.mVertices[i];
      const bool finite = std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
      const aiVector3D p = finite ? xf * v : v;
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

/// Size in bytes of a PLY scalar type name (0 for an unknown name).
std::uint64_t plyTypeSize(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

/// What assimp would only find out by looping or by allocating what the header declares: a PLY
/// header that never ends, or element counts the file is too short to hold (at least two
/// characters per value in ASCII, a number and its separator; the types' sizes in binary).
void checkPlyHeader(std::ifstream& in, std::uint64_t fileSize, const std::string& what) {
  constexpr std::size_t kMaxHeader = 1 << 16;
  std::string header(kMaxHeader, '\0');
  in.read(header.data(), static_cast<std::streamsize>(header.size()));
  header.resize(static_cast<std::size_t>(in.gcount()));
  const std::size_t end = header.find("end_header");
  if (end == std::string::npos)
    throw GeometryError("file", what + "its PLY header has no end_header line" +
                                    (header.size() < kMaxHeader ? " (a truncated file?)" : " in its first 64 KiB"));
  const std::size_t eol = header.find('\n', end);
  const std::uint64_t body = fileSize - (eol == std::string::npos ? header.size() : eol + 1);
  std::istringstream lines(header.substr(0, end));
  std::string line;
  bool ascii = true;
  struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::uint64_t minBytes = 0;  // the least one element can take
  };
  std::vector<Element> elements;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "format") {
      std::string f;
      words >> f;
      ascii = f == "ascii";
    } else if (key == "element") {
      Element e;
      words >> e.name >> e.count;
      if (!words) return;  // a malformed line: assimp's parser says what is wrong with it
      elements.push_back(e);
    } else if (key == "property" && !elements.empty()) {
      std::string type;
      words >> type;
      if (type == "list") words >> type;  // the count's type: an empty list is the count alone
      elements.back().minBytes += ascii ? 2 : plyTypeSize(type);
    }
  }
  // the least the declared elements take, saturating (counts up to 2^64 - 1 in the header)
  std::uint64_t need = 0;
  std::string declared;
  for (const Element& e : elements) {
    const std::uint64_t add =
        e.minBytes == 0 ? 0 : (e.count > UINT64_MAX / e.minBytes ? UINT64_MAX : e.count * e.minBytes);
    need = need > UINT64_MAX - add ? UINT64_MAX : need + add;
    declared += (declared.empty() ? "" : ", ") + std::to_string(e.count) + " " + e.name;
  }
  if (need > body)
    throw GeometryError("file", what + "its PLY header declares " + declared + " (at least " + std::to_string(need) +
                                    " bytes), but " + std::to_string(body) +
                                    " bytes follow the header (a truncated or corrupt file?)");
}

/// A binary STL is 84 bytes of header and count, then 50 bytes a triangle; a file of another size
/// that does not start with "solid" (ASCII STL) is neither, and assimp's message does not say why.
void checkStlSize(std::ifstream& in, std::uint64_t fileSize, const std::string& what) {
  char head[84] = {};
  in.read(head, sizeof head);
  const auto got = static_cast<std::size_t>(in.gcount());
  std::string start(head, std::min<std::size_t>(got, 5));
  std::transform(start.begin(), start.end(), start.begin(), [](unsigned char c) { return std::tolower(c); });
  if (start == "solid") return;  // ASCII, or a binary file whose header starts so: assimp decides
  if (got < sizeof head)
    throw GeometryError("file", what +
                                    "a binary STL starts with 84 bytes of header and triangle count, this file has " +
                                    std::to_string(fileSize) + " (a truncated file?)");
  std::uint32_t count = 0;
  for (int k = 3; k >= 0; --k) count = count << 8 | static_cast<unsigned char>(head[80 + k]);  // little-endian
  const std::uint64_t expected = 84 + 50 * std::uint64_t(count);
  if (expected != fileSize)
    throw GeometryError("file", what + "its binary STL header declares " + std::to_string(count) +
                                    " triangles, 84 + 50 x " + std::to_string(count) + " = " +
                                    std::to_string(expected) + " bytes, but the file has " + std::to_string(fileSize) +
                                    " (a truncated or corrupt file?)");
}

}  // namespace

TriangleMesh readMeshFile(const std::string& path) {
  const std::string what = "cannot read mesh file '" + path + "': ";
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw GeometryError("file", what + "no such file");
  if (!std::filesystem::is_regular_file(status)) throw GeometryError("file", what + "not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw GeometryError("file", what + "permission denied or unreadable");
  {
    const std::uint64_t size = std::filesystem::file_size(path, ec);
    char magic[4] = {};
    in.read(magic, 4);
    in.clear(), in.seekg(0);
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (!ec && std::memcmp(magic, "ply", 3) == 0 && (magic[3] == '\n' || magic[3] == '\r'))
      checkPlyHeader(in, size, what);
    else if (!ec && ext == ".stl" && size > 0)
      checkStlSize(in, size, what);
  }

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
