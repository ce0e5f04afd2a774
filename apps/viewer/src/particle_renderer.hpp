#pragma once
// Draws every particle in one instanced call (one sphere or disc mesh, a per-instance buffer
// of position and colour refreshed each frame), the solids' boundary particles the same way in a
// second call, semi-transparent over the fluid, and the domain's box outline.
#include <cstdint>
#include <filesystem>
#include <vector>

#include <glm/glm.hpp>

#include "meshes.hpp"
#include "shader.hpp"

namespace sph::viewer {

/// One particle as the GPU sees it: 16 bytes.
struct Instance {
  glm::vec3 position;   ///< m
  std::uint32_t color;  ///< RGBA8
};
static_assert(sizeof(Instance) == 16);

/// How opaque the solids' boundary particles are drawn, and their colour (RGBA8, a light grey).
inline constexpr float kSolidAlpha = 0.35f;
inline constexpr std::uint32_t kSolidColor = 0xffc8c8c8u;

/// How particles are drawn: the seed's instanced sphere mesh, or one point sprite per particle
/// shaded as a sphere (for large counts on software renderers). Both are a single draw call.
enum class ParticleStyle { Mesh, Sprites };

class ParticleRenderer {
 public:
  /// Loads particle.vert/.frag, sprite.vert/.frag and line.vert/.frag from shaderDir (throws ShaderError) and
  /// builds the mesh: a sphere of sectors x stacks for 3D, a disc for 2D.
  ParticleRenderer(const std::filesystem::path& shaderDir, int dimension, int sectors = 12, int stacks = 8);
  ~ParticleRenderer();
  ParticleRenderer(const ParticleRenderer&) = delete;
  ParticleRenderer& operator=(const ParticleRenderer&) = delete;

  /// Rebuilds the sphere with other sector and stack counts.
  void setSphereDetail(int sectors, int stacks);
  int sectors() const { return sectors_; }
  int stacks() const { return stacks_; }
  std::size_t trianglesPerParticle() const { return style_ == ParticleStyle::Mesh ? indexCount_ / 3 : 0; }
  void setStyle(ParticleStyle s) { style_ = s; }
  ParticleStyle style() const { return style_; }
  /// With the mesh style, draw as sprites (whole points) when an orthographic (2D) view shows the
  /// discs smaller than kSmallDiscPixels across: a disc of 2-3 pixels rasterised from triangles
  /// covers different pixels from one particle to the next, and a lattice of them shows a moire.
  void setSmallAsSprites(bool on) { smallAsSprites_ = on; }
  static constexpr float kSmallDiscPixels = 4;

  /// Replaces the per-instance buffer (orphaned and refilled each frame).
  void upload(const std::vector<Instance>& instances);
  /// Replaces the solids' instances (their boundary particles; empty: nothing drawn), drawn after
  /// the fluid with their colour's alpha, blended, without writing depth (the fluid behind a
  /// solid shows through it; a solid's particles do not hide each other).
  void uploadSolids(const std::vector<Instance>& instances);
  void setBox(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& color);

  /// Draws the uploaded particles (one glDrawElementsInstanced) and the box outline.
  /// viewportHeight (pixels) sizes the sprites; orthographic tells how they scale with depth.
  void draw(const glm::mat4& view, const glm::mat4& projection, float radius, int viewportHeight = 0,
            bool orthographic = false) const;
  /// Number of draw calls issued by the last draw() (for tests: 1 for particles + 1 for the solids
  /// when there are any + 1 for the box).
  int lastDrawCalls() const { return drawCalls_; }

 private:
  void buildMesh();
  /// One set of instances with its two vertex arrays: the mesh's and the sprites'.
  struct InstanceSet {
    GLuint vbo = 0, meshVao = 0, spriteVao = 0;
    GLsizei count = 0;
  };
  void createSet(InstanceSet& set);
  static void fill(InstanceSet& set, const std::vector<Instance>& instances);
  void drawSet(const InstanceSet& set, const glm::mat4& view, const glm::mat4& projection, float radius,
               int viewportHeight, bool orthographic, float alpha) const;

  int dimension_, sectors_, stacks_;
  ParticleStyle style_ = ParticleStyle::Mesh;
  bool smallAsSprites_ = false;
  ShaderProgram particleShader_, spriteShader_, lineShader_;
  GLuint vbo_ = 0, ebo_ = 0;  // the mesh, shared by both sets
  InstanceSet fluid_, solids_;
  GLuint boxVao_ = 0, boxVbo_ = 0, boxEbo_ = 0;
  GLsizei indexCount_ = 0, boxIndexCount_ = 0;
  mutable int drawCalls_ = 0;
};

}  // namespace sph::viewer
