#include "particle_renderer.hpp"

#include <cstddef>

namespace sph::viewer {

namespace {

/// The mesh attributes of the bound vertex array, position (0) and colour (1), the seed's vertex
/// structure, read from `vbo`.
void vertexAttributes(GLuint vbo) {
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, color)));
}

}  // namespace

ParticleRenderer::ParticleRenderer(const std::filesystem::path& shaderDir, int dimension, int sectors, int stacks)
    : dimension_(dimension),
      sectors_(sectors),
      stacks_(stacks),
      particleShader_(shaderDir / "particle.vert", shaderDir / "particle.frag"),
      spriteShader_(shaderDir / "sprite.vert", shaderDir / "sprite.frag"),
      lineShader_(shaderDir / "line.vert", shaderDir / "line.frag") {
  glGenBuffers(1, &vbo_);
  glGenBuffers(1, &ebo_);
  createSet(fluid_);
  createSet(solids_);
  buildMesh();

  glGenVertexArrays(1, &boxVao_);
  glGenBuffers(1, &boxVbo_);
  glGenBuffers(1, &boxEbo_);
  glBindVertexArray(boxVao_);
  vertexAttributes(boxVbo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, boxEbo_);
  glBindVertexArray(0);
}

ParticleRenderer::~ParticleRenderer() {
  const GLuint buffers[] = {vbo_, ebo_, fluid_.vbo, solids_.vbo, boxVbo_, boxEbo_};
  glDeleteBuffers(6, buffers);
  const GLuint arrays[] = {fluid_.meshVao, fluid_.spriteVao, solids_.meshVao, solids_.spriteVao, boxVao_};
  glDeleteVertexArrays(5, arrays);
}

void ParticleRenderer::createSet(InstanceSet& set) {
  glGenBuffers(1, &set.vbo);
  glGenVertexArrays(1, &set.meshVao);
  glBindVertexArray(set.meshVao);
  vertexAttributes(vbo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_);
  // Per-instance attributes: centre (2) and RGBA8 colour (3), advanced once per instance.
  auto instanceAttributes = [&](bool perInstance) {
    glBindBuffer(GL_ARRAY_BUFFER, set.vbo);
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, sizeof(Instance),
                          reinterpret_cast<void*>(offsetof(Instance, position)));
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Instance),
                          reinterpret_cast<void*>(offsetof(Instance, color)));
    if (perInstance) glVertexAttribDivisor(2, 1), glVertexAttribDivisor(3, 1);
  };
  instanceAttributes(true);
  glBindVertexArray(0);
  // Sprites read the same instance buffer, one vertex per particle.
  glGenVertexArrays(1, &set.spriteVao);
  glBindVertexArray(set.spriteVao);
  instanceAttributes(false);
  glBindVertexArray(0);
}

void ParticleRenderer::buildMesh() {
  const Mesh mesh = dimension_ == 2 ? makeDisc(1.0f, sectors_) : makeSphere(1.0f, sectors_, stacks_);
  glBindVertexArray(fluid_.meshVao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(Vertex)), mesh.vertices.data(),
               GL_STATIC_DRAW);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
               mesh.indices.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  indexCount_ = static_cast<GLsizei>(mesh.indices.size());
}

void ParticleRenderer::setSphereDetail(int sectors, int stacks) {
  if (sectors == sectors_ && stacks == stacks_) return;
  sectors_ = sectors;
  stacks_ = stacks;
  buildMesh();
}

void ParticleRenderer::fill(InstanceSet& set, const std::vector<Instance>& instances) {
  glBindBuffer(GL_ARRAY_BUFFER, set.vbo);
  const auto bytes = static_cast<GLsizeiptr>(instances.size() * sizeof(Instance));
  glBufferData(GL_ARRAY_BUFFER, bytes, nullptr, GL_STREAM_DRAW);  // orphan the old storage
  if (bytes) glBufferSubData(GL_ARRAY_BUFFER, 0, bytes, instances.data());
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  set.count = static_cast<GLsizei>(instances.size());
}

void ParticleRenderer::upload(const std::vector<Instance>& instances) {
  fill(fluid_, instances);
}

void ParticleRenderer::uploadSolids(const std::vector<Instance>& instances) {
  fill(solids_, instances);
}

void ParticleRenderer::setBox(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& color) {
  const Mesh box = makeBoxOutline(lo, hi, color);
  glBindVertexArray(boxVao_);
  glBindBuffer(GL_ARRAY_BUFFER, boxVbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(box.vertices.size() * sizeof(Vertex)), box.vertices.data(),
               GL_STATIC_DRAW);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(box.indices.size() * sizeof(std::uint32_t)),
               box.indices.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  boxIndexCount_ = static_cast<GLsizei>(box.indices.size());
}

void ParticleRenderer::drawSet(const InstanceSet& set, const glm::mat4& view, const glm::mat4& projection, float radius,
                               int viewportHeight, bool orthographic, float alpha) const {
  if (set.count == 0) return;
  const glm::vec3 lightWorld(0.35f, -0.5f, 0.8f);
  // a disc's diameter in pixels in an orthographic view (sprite.vert's point size)
  const bool small = smallAsSprites_ && orthographic &&
                     radius * projection[1][1] * static_cast<float>(viewportHeight) < kSmallDiscPixels;
  if (small || style_ == ParticleStyle::Sprites) {
    spriteShader_.use();
    spriteShader_.set("uView", view);
    spriteShader_.set("uProjection", projection);
    spriteShader_.set("uRadius", radius);
    spriteShader_.set("uViewportHeight", static_cast<float>(viewportHeight));
    spriteShader_.set("uOrtho", orthographic ? 1 : 0);
    spriteShader_.set("uLit", dimension_ == 3 ? 1 : 0);
    spriteShader_.set("uLightDirView", glm::mat3(view) * lightWorld);
    spriteShader_.set("uAlpha", alpha);
    glEnable(GL_PROGRAM_POINT_SIZE);
    glBindVertexArray(set.spriteVao);
    glDrawArrays(GL_POINTS, 0, set.count);
  } else {
    particleShader_.use();
    particleShader_.set("uView", view);
    particleShader_.set("uProjection", projection);
    particleShader_.set("uRadius", radius);
    particleShader_.set("uLit", dimension_ == 3 ? 1 : 0);
    particleShader_.set("uLightDir", lightWorld);
    particleShader_.set("uAlpha", alpha);
    glBindVertexArray(set.meshVao);
    glDrawElementsInstanced(GL_TRIANGLES, indexCount_, GL_UNSIGNED_INT, nullptr, set.count);
  }
  ++drawCalls_;
}

void ParticleRenderer::draw(const glm::mat4& view, const glm::mat4& projection, float radius, int viewportHeight,
                            bool orthographic) const {
  drawCalls_ = 0;
  drawSet(fluid_, view, projection, radius, viewportHeight, orthographic, 1.0f);
  if (solids_.count > 0) {
    // over the fluid, blended, depth tested but not written
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    drawSet(solids_, view, projection, radius, viewportHeight, orthographic, kSolidAlpha);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }
  if (boxIndexCount_ > 0) {
    lineShader_.use();
    lineShader_.set("uView", view);
    lineShader_.set("uProjection", projection);
    glBindVertexArray(boxVao_);
    glDrawElements(GL_LINES, boxIndexCount_, GL_UNSIGNED_INT, nullptr);
    ++drawCalls_;
  }
  glBindVertexArray(0);
}

}  // namespace sph::viewer
