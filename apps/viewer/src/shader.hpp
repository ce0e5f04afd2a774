#pragma once
// Shader programs compiled from files (the seed's step 4). Compile and link failures throw
// ShaderError naming the file and carrying the driver's log; nothing is left allocated.
#include <filesystem>
#include <stdexcept>
#include <string>

#include <glm/glm.hpp>

#include "gl.hpp"

namespace sph::viewer {

class ShaderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ShaderProgram {
 public:
  ShaderProgram() = default;
  /// Reads, compiles and links `vertexPath` and `fragmentPath`.
  ShaderProgram(const std::filesystem::path& vertexPath, const std::filesystem::path& fragmentPath);
  ~ShaderProgram();
  ShaderProgram(ShaderProgram&& o) noexcept : id_(o.id_) { o.id_ = 0; }
  ShaderProgram& operator=(ShaderProgram&& o) noexcept;
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  void use() const { glUseProgram(id_); }
  GLuint id() const { return id_; }
  void set(const char* name, const glm::mat4& m) const;
  void set(const char* name, const glm::vec3& v) const;
  void set(const char* name, float v) const;
  void set(const char* name, int v) const;

 private:
  GLuint id_ = 0;
};

/// Compiles one shader stage from a file; throws ShaderError("PATH: ...") on failure.
GLuint compileShaderFile(GLenum stage, const std::filesystem::path& path);

}  // namespace sph::viewer
