#pragma once
// Geometry the viewer draws: the seed's sphere from sector and stack counts (step 3), a disc
// for 2D scenes, and the domain's box outline.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace sph::viewer {

/// The seed's vertex: position and colour.
struct Vertex {
  glm::vec3 position;
  glm::vec3 color;
};

struct Mesh {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;  ///< triangles (or line pairs for outlines)
};

/// Sphere of this radius centred at 0: (stacks + 1) rings of (sectors + 1) vertices, UV-sphere
/// style; 2 * sectors * (stacks - 1) triangles. sectors >= 3, stacks >= 2.
Mesh makeSphere(float radius, int sectors, int stacks, const glm::vec3& color = glm::vec3(1));

/// Disc of this radius in the xy plane, facing +z: a centre vertex and `sectors` triangles.
Mesh makeDisc(float radius, int sectors, const glm::vec3& color = glm::vec3(1));

/// The 12 edges of the box [lo, hi] as line pairs (2D: pass lo.z = hi.z, giving 4 edges twice).
Mesh makeBoxOutline(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& color);

}  // namespace sph::viewer
