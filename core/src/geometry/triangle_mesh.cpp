#include "sph/geometry/triangle_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <unordered_map>
#include <utility>

#include "checks.hpp"

namespace sph {

using namespace geometry_detail;
using glm::dvec3;

namespace {

std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
  return (std::uint64_t(a) << 32) | b;
}

bool finite(const dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void checkIndices(const TriangleMesh& m) {
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (std::uint32_t i : m.triangles[t])
      if (i >= m.vertices.size())
        throw GeometryError("", "triangle " + std::to_string(t) + " refers to vertex " + std::to_string(i) + " of " +
                                    std::to_string(m.vertices.size()));
}

/// A repeated corner, or |(b - a) x (c - a)| <= 1e-12 (longest edge)^2.
bool degenerate(const TriangleMesh& m, const std::array<std::uint32_t, 3>& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const dvec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
  const double e2 = std::max({glm::dot(b - a, b - a), glm::dot(c - b, c - b), glm::dot(a - c, a - c)});
  return glm::length(glm::cross(b - a, c - a)) <= 1e-12 * e2;
}

std::string plural(std::size_t n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

TriangleMesh weldVertices(const TriangleMesh& mesh) {
  checkIndices(mesh);
  TriangleMesh out;
  std::map<std::array<double, 3>, std::uint32_t> at;                // exact position -> new index
  std::map<std::array<std::uint64_t, 3>, std::uint32_t> nonFinite;  // the bits of a non-finite one
  std::vector<std::uint32_t> remap(mesh.vertices.size(), std::numeric_limits<std::uint32_t>::max());
  auto index = [&](std::uint32_t i) {
    if (remap[i] != std::numeric_limits<std::uint32_t>::max()) return remap[i];
    const dvec3& v = mesh.vertices[i];
    const auto next = static_cast<std::uint32_t>(out.vertices.size());
    if (!finite(v)) {
      // NaN has no order: merged by its bits, so that a file's one bad vertex, which an OBJ
      // importer copies into every face corner, is counted once
      std::array<std::uint64_t, 3> bits;
      std::memcpy(bits.data(), &v.x, sizeof(double));
      std::memcpy(bits.data() + 1, &v.y, sizeof(double));
      std::memcpy(bits.data() + 2, &v.z, sizeof(double));
      const auto [it, added] = nonFinite.try_emplace(bits, next);
      if (added) out.vertices.push_back(v);
      return remap[i] = it->second;
    }
    const auto [it, added] = at.try_emplace({v.x, v.y, v.z}, next);
    if (added) out.vertices.push_back(v);
    return remap[i] = it->second;
  };
  out.triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) out.triangles.push_back({index(t[0]), index(t[1]), index(t[2])});
  return out;
}

MeshTopology analyzeMesh(const TriangleMesh& m) {
  checkIndices(m);
  MeshTopology r;
  r.vertices = m.vertices.size();
  r.triangles = m.triangles.size();
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    if (!finite(m.vertices[i]) && r.nonFiniteVertices++ == 0) r.firstNonFinite = i;
  if (r.nonFiniteVertices) return r;

  std::unordered_map<std::uint64_t, std::uint32_t> undirected, directed;
  undirected.reserve(3 * m.triangles.size() / 2 + 1);
  directed.reserve(3 * m.triangles.size());
  const dvec3 o = m.vertices.empty() ? dvec3(0) : m.vertices[0];  // reference point: less cancellation
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& f = m.triangles[t];
    if (degenerate(m, f)) {
      if (r.degenerateTriangles++ == 0) r.firstDegenerate = t;
      continue;
    }
    const dvec3 a = m.vertices[f[0]] - o, b = m.vertices[f[1]] - o, c = m.vertices[f[2]] - o;
    r.signedVolume += glm::dot(a, glm::cross(b, c)) / 6;
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t i = f[e], j = f[(e + 1) % 3];
      ++undirected[edgeKey(std::min(i, j), std::max(i, j))];
      ++directed[edgeKey(i, j)];
    }
  }
  r.edges = undirected.size();
  // classify in triangle order, so the first example is the same on every platform
  bool seenOpen = false, seenNonManifold = false, seenMisoriented = false;
  for (const auto& f : m.triangles) {
    if (degenerate(m, f)) continue;
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t i = f[e], j = f[(e + 1) % 3];
      auto it = undirected.find(edgeKey(std::min(i, j), std::max(i, j)));
      const std::uint32_t uses = it->second;
      if (uses == 0) continue;  // counted already
      it->second = 0;
      if (uses == 1) {
        ++r.openEdges;
        if (!std::exchange(seenOpen, true)) r.firstOpen = {i, j};
      } else if (uses > 2) {
        ++r.nonManifoldEdges;
        if (!std::exchange(seenNonManifold, true)) r.firstNonManifold = {i, j};
      } else if (directed[edgeKey(i, j)] != 1) {  // both uses wound i -> j (or both j -> i)
        ++r.misorientedEdges;
        if (!std::exchange(seenMisoriented, true)) r.firstMisoriented = {i, j};
      }
    }
  }
  return r;
}

MeshTopology validateMesh(const TriangleMesh& mesh, const std::string& name, const std::string& key) {
  const MeshTopology t = analyzeMesh(mesh);
  auto at = [&](std::uint32_t i) { return formatPoint(mesh.vertices[i]); };
  std::vector<std::string> problems;
  if (t.triangles == 0) problems.push_back("has no triangles (only points or lines, or nothing at all)");
  if (t.nonFiniteVertices)
    problems.push_back("has " + plural(t.nonFiniteVertices, "vertex", "vertices") +
                       " with non-finite coordinates, the first is vertex " + std::to_string(t.firstNonFinite) +
                       " at " + at(static_cast<std::uint32_t>(t.firstNonFinite)));
  if (t.degenerateTriangles) {
    const auto& f = mesh.triangles[t.firstDegenerate];
    problems.push_back("has " + plural(t.degenerateTriangles, "degenerate triangle", "degenerate triangles") +
                       " (zero area or a repeated corner), the first is triangle " + std::to_string(t.firstDegenerate) +
                       " with corners " + at(f[0]) + ", " + at(f[1]) + ", " + at(f[2]));
  }
  if (t.openEdges)
    problems.push_back("is not closed: " + plural(t.openEdges, "open edge", "open edges") +
                       " (used by one triangle only), the first between " + at(t.firstOpen[0]) + " and " +
                       at(t.firstOpen[1]) + "; the inside of an open surface is undefined");
  if (t.nonManifoldEdges)
    problems.push_back("has " + plural(t.nonManifoldEdges, "non-manifold edge", "non-manifold edges") +
                       " (shared by more than two triangles), the first between " + at(t.firstNonManifold[0]) +
                       " and " + at(t.firstNonManifold[1]));
  if (t.misorientedEdges)
    problems.push_back("has inconsistent winding: " + plural(t.misorientedEdges, "edge is", "edges are") +
                       " used twice in the same direction (neighbouring triangles wound oppositely), the first from " +
                       at(t.firstMisoriented[0]) + " to " + at(t.firstMisoriented[1]));
  if (!problems.empty()) {
    std::string msg = name;
    for (std::size_t i = 0; i < problems.size(); ++i) msg += (i ? "; " : " ") + problems[i];
    throw GeometryError(key, msg);
  }
  return t;
}

double meshVolume(const TriangleMesh& mesh) {
  return std::abs(analyzeMesh(mesh).signedVolume);
}

dvec3 closestPointOnTriangle(const dvec3& p, const dvec3& a, const dvec3& b, const dvec3& c, TriangleFeature* feature) {
  // Ericson (2005) 5.1.5: find the Voronoi region of p among the corners, edges and face
  TriangleFeature unused;
  auto at = [f = feature ? feature : &unused](TriangleFeature which, const dvec3& q) {
    *f = which;
    return q;
  };
  const dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return at(TriangleFeature::Vertex0, a);
  const dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return at(TriangleFeature::Vertex1, b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return at(TriangleFeature::Edge0, a + ab * (d1 / (d1 - d3)));
  const dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return at(TriangleFeature::Vertex2, c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return at(TriangleFeature::Edge2, a + ac * (d2 / (d2 - d6)));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return at(TriangleFeature::Edge1, b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))));
  const double den = 1 / (va + vb + vc);  // inside the face: barycentric (u, v, w) = (va, vb, vc) / sum
  return at(TriangleFeature::Face, a + ab * (vb * den) + ac * (vc * den));
}

const dvec3& MeshPseudonormals::of(std::size_t t, TriangleFeature f, const std::array<std::uint32_t, 3>& c) const {
  switch (f) {
    case TriangleFeature::Face:
      return face[t];
    case TriangleFeature::Edge0:
      return edge[t][0];
    case TriangleFeature::Edge1:
      return edge[t][1];
    case TriangleFeature::Edge2:
      return edge[t][2];
    case TriangleFeature::Vertex0:
      return vertex[c[0]];
    case TriangleFeature::Vertex1:
      return vertex[c[1]];
    case TriangleFeature::Vertex2:
      return vertex[c[2]];
  }
  return face[t];
}

MeshPseudonormals pseudonormals(const TriangleMesh& m) {
  MeshPseudonormals n;
  const double orientation = analyzeMesh(m).signedVolume < 0 ? -1.0 : 1.0;  // a mesh wound inward is flipped
  n.face.resize(m.triangles.size());
  n.edge.resize(m.triangles.size());
  n.vertex.assign(m.vertices.size(), dvec3(0));
  std::unordered_map<std::uint64_t, dvec3> edgeSum;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& f = m.triangles[t];
    const dvec3 p[3] = {m.vertices[f[0]], m.vertices[f[1]], m.vertices[f[2]]};
    n.face[t] = orientation * glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
    for (int k = 0; k < 3; ++k) {
      const dvec3 u = glm::normalize(p[(k + 1) % 3] - p[k]), w = glm::normalize(p[(k + 2) % 3] - p[k]);
      n.vertex[f[k]] += std::acos(std::clamp(glm::dot(u, w), -1.0, 1.0)) * n.face[t];
      const std::uint32_t i = f[k], j = f[(k + 1) % 3];
      edgeSum[edgeKey(std::min(i, j), std::max(i, j))] += n.face[t];
    }
  }
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& f = m.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = f[k], j = f[(k + 1) % 3];
      n.edge[t][k] = edgeSum[edgeKey(std::min(i, j), std::max(i, j))];
    }
  }
  return n;
}

double windingNumber(const TriangleMesh& mesh, const dvec3& p) {
  double sum = 0;
  for (const auto& f : mesh.triangles) {
    const dvec3 a = mesh.vertices[f[0]] - p, b = mesh.vertices[f[1]] - p, c = mesh.vertices[f[2]] - p;
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    const double num = glm::dot(a, glm::cross(b, c));
    const double den = la * lb * lc + glm::dot(a, b) * lc + glm::dot(b, c) * la + glm::dot(c, a) * lb;
    sum += 2 * std::atan2(num, den);
  }
  return sum / (4 * std::numbers::pi);
}

namespace {

/// Nearest triangle of p and the nearest point on it.
double nearest(const TriangleMesh& mesh, const dvec3& p, std::size_t& tri, dvec3& q) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& f = mesh.triangles[t];
    const dvec3 c = closestPointOnTriangle(p, mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]]);
    const double d2 = glm::dot(p - c, p - c);
    if (d2 < best) {
      best = d2;
      tri = t;
      q = c;
    }
  }
  return std::sqrt(best);
}

}  // namespace

double exactSignedDistance(const TriangleMesh& mesh, const dvec3& p) {
  std::size_t t = 0;
  dvec3 q;
  const double d = nearest(mesh, p, t, q);
  return std::abs(windingNumber(mesh, p)) > 0.5 ? -d : d;
}

dvec3 exactNormal(const TriangleMesh& mesh, const dvec3& p) {
  std::size_t t = 0;
  dvec3 q;
  const double d = nearest(mesh, p, t, q);
  // off the surface: p - q (on it, p - q is rounding noise: a point on SPHERIC Test 2's box face
  // as a mesh got the normal of another face, and its shell's layers stood off the faces)
  dvec3 lo = mesh.vertices.empty() ? dvec3(0) : mesh.vertices[0], hi = lo;
  for (const dvec3& v : mesh.vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
  if (!onMeshSurface(d, glm::length(hi - lo)))
    return (std::abs(windingNumber(mesh, p)) > 0.5 ? -1.0 : 1.0) * (p - q) / d;
  // on the surface: the face normal, flipped for a mesh wound inward (a negative signed volume;
  // the winding number is no guide here: its own triangle's solid angle is +-2 pi by the sign of
  // a rounding zero)
  const auto& f = mesh.triangles[t];
  const dvec3 n =
      glm::normalize(glm::cross(mesh.vertices[f[1]] - mesh.vertices[f[0]], mesh.vertices[f[2]] - mesh.vertices[f[0]]));
  return analyzeMesh(mesh).signedVolume < 0 ? -n : n;
}

}  // namespace sph
