#pragma once
// The viewer's window and loop: input, whole simulation steps between frames, one instanced
// draw of all particles, the ImGui panel. Used by `sphkit view` (visible window) and
// `sphkit render` (hidden window drawing into a framebuffer object of the requested size).
#include <array>
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "camera.hpp"
#include "color_map.hpp"
#include "egl_context.hpp"
#include "gl_context.hpp"
#include "image.hpp"
#include "particle_renderer.hpp"
#include "simulation_view.hpp"

namespace sph::viewer {

/// Background colour (ParaView's blue-grey: every colour-map colour stands out against it).
inline constexpr glm::vec3 kBackground(0.32f, 0.34f, 0.43f);

/// Particle drawing: Auto uses the sphere mesh (2D: discs) up to a threshold, sprites above.
/// llvmpipe spends ~0.2 s per million mesh vertices, so 3D switches early; 2D discs are cheap.
enum class StyleChoice { Auto, Mesh, Sprites };
inline constexpr std::size_t kSpriteThreshold3D = 5000, kSpriteThreshold2D = 30000;

struct AppConfig {
  int width = 1280, height = 800;  ///< window (and offscreen image) size
  bool visible = true;             ///< false: hidden window + framebuffer object (offscreen)
  bool panel = true;               ///< the ImGui control panel (off: only the legend)
  bool imgui = true;               ///< ImGui at all (legend and panel)
  ColorField colorBy = ColorField::Speed;
  int stepsPerFrame = 1;
  bool paused = false;
  std::filesystem::path shaderDir;          ///< empty: defaultShaderDir()
  int sphereSectors = 0, sphereStacks = 0;  ///< 0: chosen from the particle count
  StyleChoice style = StyleChoice::Auto;
  bool forceEgl = false;  ///< offscreen: EGL even when an X display is there (tests)
};

/// SPHKIT_SHADER_DIR when set, else the shaders folder of the source tree.
std::filesystem::path defaultShaderDir();

/// What the panel shows and edits.
struct ViewState {
  bool paused = false;
  int stepsPerFrame = 1;
  ColorField colorBy = ColorField::Speed;
  ColorMapKind colorMap = ColorMapKind::Viridis;
  bool autoRange = true;
  float rangeLo = 0, rangeHi = 1;  ///< colour-map range (auto: last frame's min and max)
  float removeRadius = 0;          ///< m, radius of the region the X key clears
  int addPerSide = 6;              ///< particles per side of a clicked-in block
  bool showPanel = true;
  bool showSolids = true;  ///< the solids' boundary particles, semi-transparent (key B)
  std::string message;     ///< last event or error, shown in the panel
};

struct FrameStats {
  double simSeconds = 0;    ///< last frame: simulation steps
  double drawSeconds = 0;   ///< last frame: gather + colour + upload + draw + UI (until GPU done)
  double frameSeconds = 0;  ///< last frame, whole
  double fps = 0;           ///< smoothed
  int stepsLastFrame = 0;
};

class ViewerApp {
 public:
  ViewerApp(std::unique_ptr<SimulationView> sim, const AppConfig& config);
  ~ViewerApp();
  ViewerApp(const ViewerApp&) = delete;
  ViewerApp& operator=(const ViewerApp&) = delete;

  bool shouldClose() const;
  /// One iteration of the loop: poll events, move the camera for held keys, run the frame's
  /// steps, draw, swap.
  void frame();
  /// Camera movement for the keys held now, over dt seconds.
  void update(double dt);
  /// Steps the simulation (unless paused) by the frame's steps, not past untilTime.
  void advance(double untilTime = 1e300);
  /// Draws the current state into the window's back buffer (or the offscreen target).
  void render();
  /// The picture render() just drew (read before the swap).
  Image readPixels() const;
  void swap();

  // Input, as the GLFW callbacks deliver it (public so tests can inject events).
  void onKey(int key, int action, int mods);
  void onCursor(double x, double y);
  void onMouseButton(int button, int action, int mods);
  void onScroll(double dy);
  void onFramebufferSize(int width, int height);

  /// Point in the scene under a window position (pixels), if the ray meets the domain.
  std::optional<glm::vec3> pick(double x, double y) const;
  void resetSimulation();
  void singleStep();

  Camera& camera() { return camera_; }
  SimulationView& simulation() { return *sim_; }
  ViewState& state() { return state_; }
  const FrameStats& stats() const { return stats_; }
  ParticleRenderer& renderer() { return *renderer_; }
  GlWindow& window() { return *window_; }  ///< only with a GLFW window (not offscreen through EGL)
  bool hasWindow() const { return window_ != nullptr; }
  const std::string& glVersion() const;
  const std::string& glRenderer() const;
  int framebufferWidth() const { return fbWidth_; }
  int framebufferHeight() const { return fbHeight_; }
  void resetCamera();

 private:
  void buildInstances();
  void drawUi();
  void buildUi();
  void createOffscreenTarget();

  AppConfig config_;
  std::unique_ptr<SimulationView> sim_;
  std::unique_ptr<GlWindow> window_;
  std::unique_ptr<EglContext> egl_;
  std::unique_ptr<ParticleRenderer> renderer_;
  bool imguiReady_ = false, uiWarm_ = false;
  Camera camera_;
  ViewState state_;
  FrameStats stats_;
  int fbWidth_ = 0, fbHeight_ = 0;
  GLuint fbo_ = 0, colorRb_ = 0, depthRb_ = 0;

  std::array<bool, 512> keys_{};
  bool shift_ = false;
  bool dragging_ = false, leftDown_ = false, rightDown_ = false;
  double pressX_ = 0, pressY_ = 0, cursorX_ = 0, cursorY_ = 0;
  std::chrono::steady_clock::time_point lastFrame_;
  bool firstFrame_ = true;
  int screenshots_ = 0;

  std::vector<glm::vec3> positions_;
  std::vector<float> values_;
  std::vector<Instance> instances_, solidInstances_;
  std::vector<glm::vec3> solidPositions_;
  std::vector<std::uint32_t> solidOwners_;
};

}  // namespace sph::viewer
