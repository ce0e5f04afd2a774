#pragma once
// GLFW initialisation, the window and its OpenGL 3.3 core context (the seed's step 1), and
// their release. One GlWindow per process at a time (GLFW is initialised and terminated with it).
#include <stdexcept>
#include <string>

#include "gl.hpp"

namespace sph::viewer {

/// No X11/Wayland display to open a window on.
class NoDisplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// GLFW, the context or the OpenGL version failed.
class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// DISPLAY or WAYLAND_DISPLAY is set.
bool hasDisplay();

struct WindowConfig {
  int width = 1280, height = 800;
  std::string title = "sphkit";
  bool visible = true;  ///< false: a hidden window, for offscreen rendering
  bool vsync = false;
};

class GlWindow {
 public:
  /// Initialises GLFW (hints for a 3.3 core context), creates the window, makes its context
  /// current and loads OpenGL with GLAD. Throws NoDisplayError or GlError.
  explicit GlWindow(const WindowConfig& config);
  ~GlWindow();
  GlWindow(const GlWindow&) = delete;
  GlWindow& operator=(const GlWindow&) = delete;

  GLFWwindow* handle() const { return window_; }
  /// "4.5 (Core Profile) Mesa 22.3.6" and the renderer, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  const std::string& glVersion() const { return version_; }
  const std::string& glRenderer() const { return renderer_; }

  /// The last message GLFW's error callback received (empty if none).
  static std::string lastGlfwError();

 private:
  GLFWwindow* window_ = nullptr;
  std::string version_, renderer_;
};

}  // namespace sph::viewer
