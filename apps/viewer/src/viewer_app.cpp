#include "viewer_app.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "sph/solvers/solver.hpp"

namespace sph::viewer {

namespace {
using Clock = std::chrono::steady_clock;

ViewerApp* appOf(GLFWwindow* w) {
  return static_cast<ViewerApp*>(glfwGetWindowUserPointer(w));
}

void keyCallback(GLFWwindow* w, int key, int, int action, int mods) {
  // Releases always get through, so a key held before the panel took focus does not stick.
  if (action != GLFW_RELEASE && ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureKeyboard) return;
  appOf(w)->onKey(key, action, mods);
}
void cursorCallback(GLFWwindow* w, double x, double y) {
  appOf(w)->onCursor(x, y);
}
void mouseButtonCallback(GLFWwindow* w, int button, int action, int mods) {
  if (action == GLFW_PRESS && ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse) return;
  appOf(w)->onMouseButton(button, action, mods);
}
void scrollCallback(GLFWwindow* w, double, double dy) {
  if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse) return;
  appOf(w)->onScroll(dy);
}
void framebufferSizeCallback(GLFWwindow* w, int width, int height) {
  appOf(w)->onFramebufferSize(width, height);
}

/// Ray against the box [lo, hi] (slab method): the entry and exit distances, if it meets it.
bool intersectBox(const Ray& r, const glm::vec3& lo, const glm::vec3& hi, float& tNear, float& tFar) {
  tNear = 0;
  tFar = std::numeric_limits<float>::max();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(r.direction[k]) < 1e-12f) {
      if (r.origin[k] < lo[k] || r.origin[k] > hi[k]) return false;
      continue;
    }
    float a = (lo[k] - r.origin[k]) / r.direction[k], b = (hi[k] - r.origin[k]) / r.direction[k];
    if (a > b) std::swap(a, b);
    tNear = std::max(tNear, a);
    tFar = std::min(tFar, b);
    if (tNear > tFar) return false;
  }
  return true;
}
}  // namespace

std::filesystem::path defaultShaderDir() {
  if (const char* env = std::getenv("SPHKIT_SHADER_DIR"); env && *env) return env;
  return SPH_VIEWER_SHADER_DIR;
}

ViewerApp::ViewerApp(std::unique_ptr<SimulationView> sim, const AppConfig& config)
    : config_(config), sim_(std::move(sim)) {
  WindowConfig wc;
  wc.width = config.width;
  wc.height = config.height;
  wc.visible = config.visible;
  wc.title = "sphkit - " + sim_->name();
  GLFWwindow* w = nullptr;
  if (!config.visible && (config.forceEgl || !hasDisplay())) {
    // Offscreen with no X server: a windowless EGL context.
    try {
      egl_ = std::make_unique<EglContext>();
    } catch (const GlError& e) {
      throw NoDisplayError(std::string("no X display, and no windowless OpenGL through EGL either: ") + e.what());
    }
  } else {
    window_ = std::make_unique<GlWindow>(wc);
    w = window_->handle();
    glfwSetWindowUserPointer(w, this);
    glfwSetKeyCallback(w, keyCallback);
    glfwSetCursorPosCallback(w, cursorCallback);
    glfwSetMouseButtonCallback(w, mouseButtonCallback);
    glfwSetScrollCallback(w, scrollCallback);
    glfwSetFramebufferSizeCallback(w, framebufferSizeCallback);
  }

  if (config.visible) {
    glfwGetFramebufferSize(w, &fbWidth_, &fbHeight_);
  } else {
    fbWidth_ = config.width;
    fbHeight_ = config.height;
    createOffscreenTarget();
  }
  glViewport(0, 0, fbWidth_, fbHeight_);
  glEnable(GL_DEPTH_TEST);

  const std::size_t n = sim_->particleCount();
  int sectors = config.sphereSectors, stacks = config.sphereStacks;
  if (sectors <= 0) sectors = n <= 20000 ? 12 : (n <= 60000 ? 8 : 6);
  if (stacks <= 0) stacks = n <= 20000 ? 8 : (n <= 60000 ? 6 : 4);
  if (sim_->dimension() == 2) sectors = std::max(sectors, 12);
  renderer_ = std::make_unique<ParticleRenderer>(config.shaderDir.empty() ? defaultShaderDir() : config.shaderDir,
                                                 sim_->dimension(), sectors, stacks);
  renderer_->setBox(sim_->boxMin(), sim_->boxMax(), glm::vec3(0.75f));
  const std::size_t spriteAbove = sim_->dimension() == 3 ? kSpriteThreshold3D : kSpriteThreshold2D;
  if (config.style == StyleChoice::Sprites || (config.style == StyleChoice::Auto && n > spriteAbove))
    renderer_->setStyle(ParticleStyle::Sprites);
  renderer_->setSmallAsSprites(config.style == StyleChoice::Auto);

  if (config.imgui) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the user's folder
    ImGui::StyleColorsDark();
    if (w) ImGui_ImplGlfw_InitForOpenGL(w, true);  // chains to the callbacks installed above
    ImGui_ImplOpenGL3_Init("#version 330 core");
    imguiReady_ = true;
  }

  camera_.orthographic = sim_->dimension() == 2;
  state_.paused = config.paused;
  state_.stepsPerFrame = std::max(1, config.stepsPerFrame);
  state_.colorBy = config.colorBy;
  state_.showPanel = config.panel;
  const glm::vec3 ext = sim_->boxMax() - sim_->boxMin();
  state_.removeRadius = 0.08f * std::max({ext.x, ext.y, ext.z});
  resetCamera();
}

ViewerApp::~ViewerApp() {
  if (imguiReady_) {
    ImGui_ImplOpenGL3_Shutdown();
    if (window_) ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  renderer_.reset();
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (colorRb_) glDeleteRenderbuffers(1, &colorRb_);
  if (depthRb_) glDeleteRenderbuffers(1, &depthRb_);
  window_.reset();  // destroys the window, terminates GLFW
  egl_.reset();
}

void ViewerApp::createOffscreenTarget() {
  glGenFramebuffers(1, &fbo_);
  glGenRenderbuffers(1, &colorRb_);
  glGenRenderbuffers(1, &depthRb_);
  glBindRenderbuffer(GL_RENDERBUFFER, colorRb_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, fbWidth_, fbHeight_);
  glBindRenderbuffer(GL_RENDERBUFFER, depthRb_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, fbWidth_, fbHeight_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colorRb_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depthRb_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw GlError("cannot create an offscreen framebuffer of " + std::to_string(fbWidth_) + " x " +
                  std::to_string(fbHeight_) + " pixels");
}

void ViewerApp::resetCamera() {
  const float aspect = static_cast<float>(std::max(fbWidth_, 1)) / static_cast<float>(std::max(fbHeight_, 1));
  // 2D: the box between the overlay's bands, the legend at the bottom (its two lines and bar
  // with ImGui's default 13-pixel font, padding and the 10-pixel margin: about 76 pixels) and
  // the status line at the top (about 40), so that neither covers the fluid (at 640 x 360 the
  // legend hid a quarter of the dam break's column)
  const float height = static_cast<float>(std::max(fbHeight_, 1));
  const float bottom = imguiReady_ ? 76.0f / height : 0.0f, top = imguiReady_ ? 40.0f / height : 0.0f;
  camera_.frameBox(sim_->boxMin(), sim_->boxMax(), aspect, bottom, top);
}

bool ViewerApp::shouldClose() const {
  return window_ && glfwWindowShouldClose(window_->handle());
}

const std::string& ViewerApp::glVersion() const {
  return window_ ? window_->glVersion() : egl_->glVersion();
}
const std::string& ViewerApp::glRenderer() const {
  return window_ ? window_->glRenderer() : egl_->glRenderer();
}

void ViewerApp::frame() {
  const auto start = Clock::now();
  const double dt = firstFrame_ ? 0.0 : std::chrono::duration<double>(start - lastFrame_).count();
  firstFrame_ = false;
  lastFrame_ = start;
  if (window_) glfwPollEvents();
  update(std::min(dt, 0.1));
  try {
    advance();
  } catch (const DivergenceError& e) {
    state_.paused = true;
    state_.message = std::string("simulation diverged, paused: ") + e.what();
    std::cerr << "sphkit view: " << state_.message << "\n";
  } catch (const std::exception& e) {  // e.g. a parameter edited to an invalid value
    state_.paused = true;
    state_.message = std::string("simulation stopped, paused: ") + e.what();
    std::cerr << "sphkit view: " << state_.message << "\n";
  }
  render();
  swap();
  stats_.frameSeconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (stats_.frameSeconds > 0) {
    const double inst = 1.0 / stats_.frameSeconds;
    stats_.fps = stats_.fps > 0 ? 0.9 * stats_.fps + 0.1 * inst : inst;
  }
}

void ViewerApp::update(double dt) {
  const float fdt = static_cast<float>(dt);
  auto held = [&](int key) { return key >= 0 && key < static_cast<int>(keys_.size()) && keys_[key]; };
  if (held(GLFW_KEY_W)) camera_.move(Camera::Move::Forward, fdt, shift_);
  if (held(GLFW_KEY_S)) camera_.move(Camera::Move::Backward, fdt, shift_);
  if (held(GLFW_KEY_A)) camera_.move(Camera::Move::Left, fdt, shift_);
  if (held(GLFW_KEY_D)) camera_.move(Camera::Move::Right, fdt, shift_);
  if (held(GLFW_KEY_E)) camera_.move(Camera::Move::Up, fdt, shift_);
  if (held(GLFW_KEY_Q)) camera_.move(Camera::Move::Down, fdt, shift_);
}

void ViewerApp::advance(double untilTime) {
  const auto t0 = Clock::now();
  stats_.stepsLastFrame = 0;
  if (!state_.paused) {
    const auto before = sim_->stepCount();
    sim_->step(state_.stepsPerFrame, untilTime);
    stats_.stepsLastFrame = static_cast<int>(sim_->stepCount() - before);
  }
  stats_.simSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
}

void ViewerApp::singleStep() {
  try {
    sim_->step(1);
  } catch (const std::exception& e) {
    state_.message = std::string("simulation stopped: ") + e.what();
  }
}

void ViewerApp::resetSimulation() {
  sim_->reset();
  state_.message = "reset";
}

void ViewerApp::buildInstances() {
  sim_->gather(state_.colorBy, positions_, values_);
  const std::size_t n = positions_.size();
  if (state_.autoRange && n > 0) {
    auto [mn, mx] = std::minmax_element(values_.begin(), values_.end());
    float lo = *mn, hi = *mx;
    if (state_.colorBy == ColorField::Speed || state_.colorBy == ColorField::Pressure) lo = std::min(lo, 0.0f);
    if (hi - lo < 1e-6f * std::max(1.0f, std::abs(hi))) hi = lo + std::max(1e-6f, 1e-3f * std::abs(lo));
    state_.rangeLo = lo;
    state_.rangeHi = hi;
  }
  const float lo = state_.rangeLo, inv = 1.0f / std::max(state_.rangeHi - state_.rangeLo, 1e-12f);
  instances_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    instances_[i] = {positions_[i], colorMapPacked(state_.colorMap, (values_[i] - lo) * inv)};
}

void ViewerApp::render() {
  const auto t0 = Clock::now();
  if (fbo_) glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, fbWidth_, fbHeight_);
  glEnable(GL_DEPTH_TEST);
  glClearColor(kBackground.x, kBackground.y, kBackground.z, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  buildInstances();
  renderer_->upload(instances_);
  // the solids where they are now (moving ones move), one shade of grey per solid
  solidInstances_.clear();
  if (state_.showSolids) {
    sim_->gatherSolids(solidPositions_, solidOwners_);
    for (std::size_t w = 0; w < solidPositions_.size(); ++w) {
      const std::uint32_t shade = 0x28u * (solidOwners_[w] % 3);  // neighbouring solids told apart
      const std::uint32_t c = kSolidColor - (shade | shade << 8 | shade << 16);
      solidInstances_.push_back({solidPositions_[w], c});
    }
  }
  renderer_->uploadSolids(solidInstances_);
  const float aspect = static_cast<float>(std::max(fbWidth_, 1)) / static_cast<float>(std::max(fbHeight_, 1));
  renderer_->draw(camera_.view(), camera_.projection(aspect), 0.5f * sim_->spacing(), fbHeight_, camera_.orthographic);
  if (imguiReady_) drawUi();
  glFinish();  // so drawSeconds is the real cost of the frame, not just the queueing
  stats_.drawSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
}

Image ViewerApp::readPixels() const {
  if (fbo_)
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  else
    glReadBuffer(GL_BACK);
  return readFramebuffer(fbWidth_, fbHeight_);
}

void ViewerApp::swap() {
  if (config_.visible && window_) glfwSwapBuffers(window_->handle());
}

void ViewerApp::onKey(int key, int action, int mods) {
  shift_ = (mods & GLFW_MOD_SHIFT) != 0;
  if (key == GLFW_KEY_LEFT_SHIFT || key == GLFW_KEY_RIGHT_SHIFT) shift_ = action != GLFW_RELEASE;
  if (key >= 0 && key < static_cast<int>(keys_.size())) keys_[key] = action != GLFW_RELEASE;
  if (action != GLFW_PRESS) return;
  switch (key) {
    case GLFW_KEY_ESCAPE:
      if (window_) glfwSetWindowShouldClose(window_->handle(), GLFW_TRUE);
      break;
    case GLFW_KEY_SPACE:
      state_.paused = !state_.paused;
      break;
    case GLFW_KEY_N:
      state_.paused = true, singleStep();
      break;
    case GLFW_KEY_R:
      resetSimulation();
      break;
    case GLFW_KEY_F:
      resetCamera();
      break;
    case GLFW_KEY_H:
      state_.showPanel = !state_.showPanel;
      break;
    case GLFW_KEY_B:
      state_.showSolids = !state_.showSolids;
      break;
    case GLFW_KEY_P: {  // screenshot of the next frame's picture, into the working folder
      render();
      const std::string name = "sphkit_screenshot_" + std::to_string(++screenshots_) + ".png";
      try {
        writePng(name, readPixels());
        state_.message = "wrote " + name;
      } catch (const std::exception& e) {
        state_.message = e.what();
      }
      break;
    }
    case GLFW_KEY_C:
      state_.colorBy = static_cast<ColorField>((static_cast<int>(state_.colorBy) + 1) % 4);
      break;
    case GLFW_KEY_X: {
      if (auto p = pick(cursorX_, cursorY_)) {
        const std::size_t removed = sim_->removeSphere(*p, state_.removeRadius);
        state_.message = "removed " + std::to_string(removed) + " particles";
      } else {
        state_.message = "X: the cursor is not over the domain";
      }
      break;
    }
    default:
      break;
  }
}

void ViewerApp::onCursor(double x, double y) {
  const double dx = x - cursorX_, dy = y - cursorY_;
  cursorX_ = x;
  cursorY_ = y;
  if (leftDown_ || rightDown_) {
    if (std::hypot(x - pressX_, y - pressY_) > 3) dragging_ = true;
    if (dragging_) camera_.look(static_cast<float>(dx), static_cast<float>(dy), static_cast<float>(fbHeight_));
  }
}

void ViewerApp::onMouseButton(int button, int action, int) {
  if (button != GLFW_MOUSE_BUTTON_LEFT && button != GLFW_MOUSE_BUTTON_RIGHT) return;
  bool& down = button == GLFW_MOUSE_BUTTON_LEFT ? leftDown_ : rightDown_;
  if (action == GLFW_PRESS) {
    down = true;
    dragging_ = false;
    pressX_ = cursorX_;
    pressY_ = cursorY_;
    return;
  }
  if (!down) return;
  down = false;
  if (button == GLFW_MOUSE_BUTTON_LEFT && !dragging_) {
    // A click (no drag): the seed's runtime add, a small block of fluid at the cursor.
    if (auto p = pick(cursorX_, cursorY_)) {
      const std::size_t added = sim_->addBlock(*p, state_.addPerSide);
      state_.message = "added " + std::to_string(added) + " particles";
    }
  }
  dragging_ = false;
}

void ViewerApp::onScroll(double dy) {
  camera_.zoom(static_cast<float>(dy));
}

void ViewerApp::onFramebufferSize(int width, int height) {
  if (!config_.visible) return;  // the offscreen target keeps its size
  fbWidth_ = std::max(width, 0);
  fbHeight_ = std::max(height, 0);
  glViewport(0, 0, fbWidth_, fbHeight_);
}

std::optional<glm::vec3> ViewerApp::pick(double x, double y) const {
  int ww = 0, wh = 0;
  if (window_) glfwGetWindowSize(window_->handle(), &ww, &wh);
  if (!config_.visible || ww <= 0 || wh <= 0) ww = fbWidth_, wh = fbHeight_;
  if (ww <= 0 || wh <= 0) return std::nullopt;
  const float ndcX = static_cast<float>(2 * x / ww - 1), ndcY = static_cast<float>(1 - 2 * y / wh);
  const float aspect = static_cast<float>(std::max(fbWidth_, 1)) / static_cast<float>(std::max(fbHeight_, 1));
  const Ray r = camera_.rayThrough(ndcX, ndcY, aspect);
  glm::vec3 lo = sim_->boxMin(), hi = sim_->boxMax();
  if (sim_->dimension() == 2) {
    const glm::vec2 p(r.origin);
    if (p.x < lo.x || p.x > hi.x || p.y < lo.y || p.y > hi.y) return std::nullopt;
    return glm::vec3(p, 0.0f);
  }
  float tn = 0, tf = 0;
  if (!intersectBox(r, lo, hi, tn, tf)) return std::nullopt;
  return r.origin + r.direction * (0.5f * (tn + tf));  // the middle of the ray's run through the domain
}

}  // namespace sph::viewer
