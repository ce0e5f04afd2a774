#pragma once
// A windowless OpenGL 3.3 core context through EGL (Mesa's surfaceless platform, or the
// default display), for `sphkit render` on machines with no X server at all. Rendering goes
// to a framebuffer object; there is no default framebuffer.
#include <string>

namespace sph::viewer {

class EglContext {
 public:
  /// Creates the context, makes it current and loads OpenGL with GLAD; throws GlError.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  const std::string& glVersion() const { return version_; }
  const std::string& glRenderer() const { return renderer_; }

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string version_, renderer_;
};

}  // namespace sph::viewer
