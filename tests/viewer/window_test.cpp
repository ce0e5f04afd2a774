// Real windows under X (Xvfb + llvmpipe in `make test`): draw, read the framebuffer back,
// check where the particles are; camera keys, resize, runtime edits, shader errors.
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <thread>

#include <gtest/gtest.h>

#include "viewer_app.hpp"
#include "viewer_test_util.hpp"

namespace sph::viewer {
namespace {

using test::countParticlePixels;
using test::makeCubeScene;

constexpr int kW = 320, kH = 240;

AppConfig testConfig() {
  AppConfig c;
  c.width = kW;
  c.height = kH;
  c.imgui = false;  // no panel or legend over the pixels the tests look at
  c.paused = true;
  return c;
}

struct Rect {
  int x0, y0, x1, y1;
};

/// The screen rectangle covering the box [lo, hi] as the app's camera sees it.
Rect projectBox(ViewerApp& app, glm::vec3 lo, glm::vec3 hi) {
  const float aspect = static_cast<float>(app.framebufferWidth()) / static_cast<float>(app.framebufferHeight());
  const glm::mat4 m = app.camera().projection(aspect) * app.camera().view();
  float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
  for (int k = 0; k < 8; ++k) {
    const glm::vec4 q = m * glm::vec4((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z, 1);
    const float x = (q.x / q.w + 1) * 0.5f * static_cast<float>(app.framebufferWidth());
    const float y = (1 - q.y / q.w) * 0.5f * static_cast<float>(app.framebufferHeight());
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  return {static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(std::ceil(x1)), static_cast<int>(std::ceil(y1))};
}

class ViewerStyles : public testing::TestWithParam<ParticleStyle> {};

TEST_P(ViewerStyles, ParticlesAppearWhereTheCameraMustSeeThem) {
  SPH_REQUIRE_DISPLAY();
  ViewerApp app(makeCubeScene(), testConfig());
  app.renderer().setStyle(GetParam());
  EXPECT_EQ(app.simulation().particleCount(), 1000u);
  app.render();
  const Image img = app.readPixels();
  if (const char* dump = std::getenv("SPH_VIEWER_TEST_DUMP")) writePng(std::string(dump) + "/cube.png", img);
  ASSERT_EQ(img.width, kW);
  ASSERT_EQ(img.height, kH);
  EXPECT_EQ(app.renderer().lastDrawCalls(), 2) << "all particles in one draw call (+ the box outline)";

  const float r = 0.5f * app.simulation().spacing();
  const Rect b = projectBox(app, glm::vec3(0.4f - r), glm::vec3(0.6f + r));
  ASSERT_GT(b.x1 - b.x0, 10) << "the cube should cover a fair part of the picture";
  // The core of the cube's image is all particles...
  const int cx = (b.x0 + b.x1) / 2, cy = (b.y0 + b.y1) / 2, hx = (b.x1 - b.x0) / 5, hy = (b.y1 - b.y0) / 5;
  const auto core = countParticlePixels(img, cx - hx, cy - hy, cx + hx, cy + hy, true);
  EXPECT_GT(core.fraction(), 0.97) << "core " << cx - hx << "," << cy - hy << " .. " << cx + hx << "," << cy + hy;
  // ... and outside its bounding rectangle there are none: background (and the grey box outline).
  const auto outside = countParticlePixels(img, b.x0 - 2, b.y0 - 2, b.x1 + 2, b.y1 + 2, false);
  EXPECT_LT(outside.fraction(), 0.001) << outside.particle << " particle pixels outside the cube";
  // The picture's corners are background.
  for (auto [x, y] : {std::pair{0, 0}, {kW - 1, 0}, {0, kH - 1}, {kW - 1, kH - 1}}) {
    const std::uint8_t* p = img.at(x, y);
    EXPECT_NEAR(p[0], test::kBgR, 2);
    EXPECT_NEAR(p[1], test::kBgG, 2);
    EXPECT_NEAR(p[2], test::kBgB, 2);
  }
}

INSTANTIATE_TEST_SUITE_P(Viewer, ViewerStyles, testing::Values(ParticleStyle::Mesh, ParticleStyle::Sprites),
                         [](const auto& info) { return info.param == ParticleStyle::Mesh ? "Mesh" : "Sprites"; });

TEST(ViewerWindow, KeyMovesTheCameraAndThePictureChanges) {
  SPH_REQUIRE_DISPLAY();
  ViewerApp app(makeCubeScene(), testConfig());
  app.render();
  const Image before = app.readPixels();
  const auto s0 = countParticlePixels(before, 0, 0, kW, kH, true);
  const glm::vec3 p0 = app.camera().position;

  app.onKey(GLFW_KEY_D, GLFW_PRESS, 0);  // strafe right for 0.25 s
  app.update(0.25);
  app.onKey(GLFW_KEY_D, GLFW_RELEASE, 0);
  app.update(0.25);  // released: no further movement
  EXPECT_NEAR(app.camera().position.x - p0.x, 0.25f * app.camera().speed, 1e-4f);
  app.render();
  const Image after = app.readPixels();
  const auto s1 = countParticlePixels(after, 0, 0, kW, kH, true);
  EXPECT_NE(before.rgb, after.rgb);
  EXPECT_LT(s1.meanX, s0.meanX - 10) << "moving right shifts the fluid left in the picture";
  EXPECT_NEAR(s1.meanY, s0.meanY, 3);

  // W moves towards the cube: it grows.
  app.onKey(GLFW_KEY_W, GLFW_PRESS, 0);
  app.update(0.3);
  app.onKey(GLFW_KEY_W, GLFW_RELEASE, 0);
  app.render();
  EXPECT_GT(countParticlePixels(app.readPixels(), 0, 0, kW, kH, true).particle, s1.particle * 1.2);
}

TEST(ViewerWindow, ResizeChangesTheViewport) {
  SPH_REQUIRE_DISPLAY();
  ViewerApp app(makeCubeScene(), testConfig());
  glfwSetWindowSize(app.window().handle(), 200, 150);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (app.framebufferWidth() != 200 && std::chrono::steady_clock::now() < deadline) {
    glfwPollEvents();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(app.framebufferWidth(), 200);
  ASSERT_EQ(app.framebufferHeight(), 150);
  app.render();
  GLint vp[4] = {};
  glGetIntegerv(GL_VIEWPORT, vp);
  EXPECT_EQ(vp[2], 200);
  EXPECT_EQ(vp[3], 150);
  const Image img = app.readPixels();
  EXPECT_EQ(img.width, 200);
  EXPECT_EQ(img.height, 150);
  // The projection follows the new aspect ratio: the cube stays centred.
  const auto s = countParticlePixels(img, 0, 0, 200, 150, true);
  EXPECT_GT(s.particle, 200);
  EXPECT_NEAR(s.meanX, 100, 6);
  EXPECT_NEAR(s.meanY, 75, 12);
}

TEST(ViewerWindow, ClickAddsFluidAndXRemovesARegion) {
  SPH_REQUIRE_DISPLAY();
  ViewerApp app(makeCubeScene(), testConfig());
  const std::size_t n0 = app.simulation().particleCount();
  // A click (press and release without moving) at the centre of the window.
  app.onCursor(kW / 2.0, kH / 2.0);
  app.onMouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, 0);
  app.onMouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, 0);
  const std::size_t n1 = app.simulation().particleCount();
  EXPECT_EQ(n1, n0 + 6 * 6 * 6);
  // A drag turns the camera instead of adding fluid.
  const float yaw = app.camera().yaw;
  app.onMouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, 0);
  app.onCursor(kW / 2.0 + 40, kH / 2.0);
  app.onMouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, 0);
  EXPECT_EQ(app.simulation().particleCount(), n1);
  EXPECT_NE(app.camera().yaw, yaw);
  app.resetCamera();
  // X removes the particles within the radius around the point under the cursor.
  app.onCursor(kW / 2.0, kH / 2.0);
  app.state().removeRadius = 0.15f;
  app.onKey(GLFW_KEY_X, GLFW_PRESS, 0);
  const std::size_t n2 = app.simulation().particleCount();
  EXPECT_LT(n2, n1);
  EXPECT_GT(n2, 0u);
  // The solver still steps after the edits.
  app.state().paused = false;
  app.state().stepsPerFrame = 3;
  const auto steps = app.simulation().stepCount();
  app.advance();
  EXPECT_EQ(app.simulation().stepCount(), steps + 3) << "a frame runs whole steps";
}

TEST(ViewerWindow, TwoDimensionalSceneUsesAnOrthographicCameraAndDiscs) {
  SPH_REQUIRE_DISPLAY();
  ViewerApp app(loadSimulationView({}), testConfig());  // the built-in 2D dam break
  ASSERT_EQ(app.simulation().dimension(), 2);
  EXPECT_TRUE(app.camera().orthographic);
  app.render();
  const Image img = app.readPixels();
  // The water column stands at the left wall: particles left of the middle, none at the right.
  const auto left = countParticlePixels(img, 0, 0, kW / 2, kH, true);
  const auto right = countParticlePixels(img, kW * 2 / 3, 0, kW, kH, true);
  EXPECT_GT(left.particle, 500);
  EXPECT_EQ(right.particle, 0);
  EXPECT_GT(left.meanY, kH / 2.0) << "the column is in the lower half";
}

// A scene's solids are drawn as their boundary particles, semi-transparent grey over the
// background: a disc obstacle's shell (one support radius thick) shows the blend of kSolidColor
// at kSolidAlpha where a boundary particle sits, its hollow middle and the space around it stay
// background, and B hides them (one draw call fewer).
TEST(ViewerWindow, SolidsAreDrawnSemiTransparentAndBHidesThem) {
  SPH_REQUIRE_DISPLAY();
  ViewerApp app(sceneTextView(R"({"dimension": 2, "domain": {"min": [0, 0], "max": [1, 1]},
      "particle_spacing": 0.02, "fluids": [{"min": [0, 0], "max": [0.3, 0.3]}],
      "solids": [{"shape": "sphere", "center": [0.7, 0.5], "radius": 0.1}], "output": {"fps": 0, "formats": []}})",
                              "disc"),
                testConfig());
  app.render();
  EXPECT_EQ(app.renderer().lastDrawCalls(), 3) << "fluid, solids, box outline";
  const Image img = app.readPixels();
  if (const char* dump = std::getenv("SPH_VIEWER_TEST_DUMP")) writePng(std::string(dump) + "/solids.png", img);
  auto pixelAt = [&](const Image& im, float x, float y) {
    const Rect r = projectBox(app, glm::vec3(x, y, 0), glm::vec3(x, y, 0));
    return im.at(r.x0, r.y0);
  };
  // a boundary particle of the disc's shell: on the lattice (0.01 + 0.02 k), 0.029 m inside the rim
  const std::uint8_t* shell = pixelAt(img, 0.77f, 0.51f);
  const int bg[3] = {test::kBgR, test::kBgG, test::kBgB};
  for (int c = 0; c < 3; ++c) {
    const double grey = static_cast<double>((kSolidColor >> (8 * c)) & 0xffu);
    const double blend = kSolidAlpha * grey + (1 - kSolidAlpha) * bg[c];
    EXPECT_NEAR(shell[c], blend, 3) << "channel " << c;
  }
  for (const auto& [x, y] : {std::pair{0.7f, 0.5f}, std::pair{0.85f, 0.5f}}) {
    const std::uint8_t* p = pixelAt(img, x, y);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[c], bg[c], 2) << "at " << x << ", " << y;
  }
  app.onKey(GLFW_KEY_B, GLFW_PRESS, 0);
  app.render();
  EXPECT_EQ(app.renderer().lastDrawCalls(), 2);
  const Image hidden = app.readPixels();
  const std::uint8_t* gone = pixelAt(hidden, 0.77f, 0.51f);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(gone[c], bg[c], 2);
}

TEST(ViewerWindow, BrokenShaderIsAnErrorNamingTheFile) {
  SPH_REQUIRE_DISPLAY();
  const auto dir = std::filesystem::temp_directory_path() / ("sphkit_shader_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const char* f : {"particle.vert", "particle.frag", "sprite.vert", "sprite.frag", "line.vert", "line.frag"})
    std::filesystem::copy_file(defaultShaderDir() / f, dir / f, std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir / "particle.frag") << "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0) +; }\n";
  AppConfig c = testConfig();
  c.shaderDir = dir;
  try {
    ViewerApp app(makeCubeScene(), c);
    FAIL() << "a broken shader must throw";
  } catch (const ShaderError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((dir / "particle.frag").string()), std::string::npos) << what;
    EXPECT_NE(what.find("compilation failed"), std::string::npos) << what;
  }
  // A missing file is reported the same way.
  std::filesystem::remove(dir / "line.vert");
  std::ofstream(dir / "particle.frag") << "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n";
  try {
    ViewerApp app(makeCubeScene(), c);
    FAIL() << "a missing shader must throw";
  } catch (const ShaderError& e) {
    EXPECT_NE(std::string(e.what()).find("line.vert: cannot read"), std::string::npos) << e.what();
  }
  // runViewer turns it into exit code 1, and a window opens fine afterwards.
  ViewerOptions o;
  o.shaderDir = dir;
  o.maxFrames = 1;
  EXPECT_EQ(runViewer(o), 1);
  std::filesystem::remove_all(dir);
  ViewerApp ok(makeCubeScene(), testConfig());
  ok.render();
  EXPECT_GT(countParticlePixels(ok.readPixels(), 0, 0, kW, kH, true).particle, 100);
}

TEST(ViewerWindow, NoDisplayExitsWithCode2) {
  const char* d = std::getenv("DISPLAY");
  const std::string saved = d ? d : "";
  ::unsetenv("DISPLAY");
  ViewerOptions o;
  o.maxFrames = 1;
  testing::internal::CaptureStderr();
  const int rc = runViewer(o);
  const std::string err = testing::internal::GetCapturedStderr();
  if (!saved.empty()) ::setenv("DISPLAY", saved.c_str(), 1);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(err.find("sphkit render"), std::string::npos) << err;
  EXPECT_NE(err.find("xvfb-run"), std::string::npos) << err;
}

TEST(ViewerWindow, RunViewerRunsFramesAndClosesCleanly) {
  SPH_REQUIRE_DISPLAY();
  ViewerOptions o;
  o.builtin = "dam-break-3d";
  o.builtinParticles = 2000;
  o.width = 320;
  o.height = 240;
  o.maxFrames = 5;
  o.stepsPerFrame = 2;
  EXPECT_EQ(runViewer(o), 0);
  o.builtin = "no-such-scene";
  EXPECT_EQ(runViewer(o), 1);
}

}  // namespace
}  // namespace sph::viewer

namespace sph::viewer {
namespace {

TEST(ViewerWindow, OpenGLTooOldNamesTheVersionFound) {
  SPH_REQUIRE_DISPLAY();
  // Mesa can be told to offer only OpenGL 3.0; other drivers ignore the variable.
  ::setenv("MESA_GL_VERSION_OVERRIDE", "3.0", 1);
  std::string what;
  try {
    GlWindow w(WindowConfig{});
  } catch (const GlError& e) {
    what = e.what();
  }
  ::unsetenv("MESA_GL_VERSION_OVERRIDE");
  if (what.empty()) GTEST_SKIP() << "the driver ignores MESA_GL_VERSION_OVERRIDE";
  EXPECT_NE(what.find("needs OpenGL >= 3.3"), std::string::npos) << what;
  EXPECT_NE(what.find("offers OpenGL 3.0"), std::string::npos) << what;
}

}  // namespace
}  // namespace sph::viewer

namespace sph::viewer {
namespace {

TEST(ViewerWindow, PanelIsDrawnAndParametersChangeLive) {
  SPH_REQUIRE_DISPLAY();
  AppConfig c = testConfig();
  c.width = 640;
  c.height = 480;
  c.imgui = true;
  ViewerApp app(makeCubeScene(), c);
  app.render();
  app.render();  // ImGui lays its windows out on the first frame
  const Image img = app.readPixels();
  // The panel (top-left, from (10, 10)) covers the background there.
  int covered = 0;
  for (int y = 20; y < 120; ++y)
    for (int x = 20; x < 300; ++x) {
      const std::uint8_t* p = img.at(x, y);
      covered += std::abs(p[0] - test::kBgR) + std::abs(p[1] - test::kBgG) + std::abs(p[2] - test::kBgB) > 20;
    }
  EXPECT_GT(covered, 100 * 280 / 2);
  // What the panel's fields write goes to the solver between steps: the live parameters are the
  // solver's visitor's (viscosity, gravity, ...), the resolved stiffness is a diagnostic.
  auto value = [&](std::string_view key, int c = 0) {
    for (const auto& p : app.simulation().liveParams())
      if (p.info.key == key) return p.number(c);
    ADD_FAILURE() << key << " is not a live parameter";
    return 0.0;
  };
  double stiffness = 0;
  for (const auto& d : app.simulation().diagnostics())
    if (d.key == "stiffness") stiffness = d.value;
  EXPECT_GT(stiffness, 0) << "the automatic stiffness is shown resolved";
  EXPECT_EQ(app.simulation().setParam("viscosity", 1e-3), "");
  EXPECT_EQ(app.simulation().setParam("gravity", -1, 2), "");
  app.simulation().step(1);
  EXPECT_FLOAT_EQ(value("viscosity"), 1e-3f);
  EXPECT_FLOAT_EQ(value("gravity", 2), -1);
  // Reset goes back to the initial particles.
  app.simulation().addBlock(glm::vec3(0.5f, 0.5f, 0.9f));
  app.resetSimulation();
  EXPECT_EQ(app.simulation().particleCount(), 1000u);
  EXPECT_EQ(app.simulation().stepCount(), 0u);
}

}  // namespace
}  // namespace sph::viewer

namespace sph::viewer {
namespace {

TEST(ViewerWindow, AnInvalidLiveParameterIsRefusedWithAMessageInsteadOfClosing) {
  SPH_REQUIRE_DISPLAY();
  AppConfig c = testConfig();
  c.paused = false;
  ViewerApp app(makeCubeScene(), c);
  // The range of the parameter's visitor refuses it, naming the rule; the old value stays.
  const std::string problem = app.simulation().setParam("gravity", std::numeric_limits<double>::quiet_NaN(), 2);
  EXPECT_NE(problem.find("must be finite"), std::string::npos) << problem;
  EXPECT_NE(app.simulation().setParam("cfl_factor", 2).find("in (0, 1]"), std::string::npos);
  EXPECT_NE(app.simulation().setParam("viscosity", -1).find(">= 0"), std::string::npos);
  app.frame();
  EXPECT_FALSE(app.state().paused) << app.state().message;
  EXPECT_EQ(app.simulation().stepCount(), 1u);
  // A blow-up pauses with a message instead of closing: a particle's velocity made infinite.
  for (const auto& f : app.simulation().run().fields())
    if (f.name == "velocity") static_cast<float*>(f.data)[0] = std::numeric_limits<float>::infinity();
  app.frame();
  EXPECT_TRUE(app.state().paused);
  EXPECT_NE(app.state().message.find("paused"), std::string::npos) << app.state().message;
  app.frame();  // paused: drawing goes on
  EXPECT_FALSE(app.shouldClose());
}

}  // namespace
}  // namespace sph::viewer
