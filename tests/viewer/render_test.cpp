// `sphkit render` (renderOffscreen): N PNGs of the requested size that show fluid.
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "viewer_app.hpp"
#include "viewer_test_util.hpp"

namespace sph::viewer {
namespace {

TEST(RenderOffscreen, WritesOnePngPerFrameShowingFluid) {
  SPH_REQUIRE_OFFSCREEN();
  const auto dir = std::filesystem::temp_directory_path() / ("sphkit_render_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  RenderOptions o;
  o.builtin = "dam-break-3d";
  o.builtinParticles = 3000;
  o.outDir = dir;
  o.width = 240;
  o.height = 160;
  o.fps = 20;
  o.endTime = 0.1;  // frames at t = 0, 0.05, 0.1
  o.quiet = true;
  o.video = false;
  o.overlay = false;  // only particles, box and background: the legend has its own test
  ASSERT_EQ(renderOffscreen(o), 0);
  std::vector<Image> frames;
  for (int k = 0; k < 3; ++k) {
    const auto f = dir / ("frame_0000" + std::to_string(k) + ".png");
    ASSERT_TRUE(std::filesystem::exists(f)) << f;
    EXPECT_GT(std::filesystem::file_size(f), 1000u);
    frames.push_back(readPng(f));
    EXPECT_EQ(frames.back().width, 240);
    EXPECT_EQ(frames.back().height, 160);
    const auto s = test::countParticlePixels(frames.back(), 0, 0, 240, 160, true);
    EXPECT_GT(s.fraction(), 0.02) << "frame " << k << " shows no fluid";
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "frame_00003.png"));
  EXPECT_NE(frames[0].rgb, frames[2].rgb) << "the fluid moves between frames";
  // The column starts at the -x wall (left of the picture) and spreads to the right.
  const auto left0 = test::countParticlePixels(frames[0], 0, 0, 120, 160, true);
  const auto right0 = test::countParticlePixels(frames[0], 120, 0, 240, 160, true);
  EXPECT_GT(left0.particle, 4 * right0.particle);
  // a shorter render into the same folder: the longer one's later frames go (they read as this
  // render's, and ffmpeg's frame_%05d.png sequence went on into them), others' files stay
  { std::ofstream(dir / "notes.txt") << "keep"; }
  o.endTime = 0.05;
  ASSERT_EQ(renderOffscreen(o), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "frame_00001.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "frame_00002.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "notes.txt"));
  std::filesystem::remove_all(dir);
}

TEST(RenderOffscreen, FramesAreAtTheirTimes) {
  SPH_REQUIRE_OFFSCREEN();
  // frame k shows the state at k / fps, as `sphkit run` writes it: the last one printed
  // t = 0.200068 s (the clock had reached 0.2 within the schedule's tolerance, the render loop
  // asked for one more step, and that step was not capped)
  const auto dir = std::filesystem::temp_directory_path() / ("sphkit_render_times_" + std::to_string(::getpid()));
  RenderOptions o;
  o.outDir = dir;
  o.width = 64;
  o.height = 48;
  o.fps = 10;
  o.endTime = 0.2;
  o.video = false;
  testing::internal::CaptureStderr();
  ASSERT_EQ(renderOffscreen(o), 0);
  const std::string err = testing::internal::GetCapturedStderr();
  for (const char* want : {"frame 2/3, t = 0.1 s", "frame 3/3, t = 0.2 s"})
    EXPECT_NE(err.find(want), std::string::npos) << want << " in:\n" << err;
  std::filesystem::remove_all(dir);
}

TEST(RenderOffscreen, BadOptionsAreErrors) {
  // bad input: exit 2, as every sphkit command's (these exited 1 before 2026-12-25)
  RenderOptions o;
  o.outDir = std::filesystem::temp_directory_path() / ("sphkit_render_bad_" + std::to_string(::getpid()));
  std::filesystem::remove_all(o.outDir);
  o.width = 4;
  testing::internal::CaptureStderr();
  EXPECT_EQ(renderOffscreen(o), 2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("--width"), std::string::npos);
  o.width = 64;
  o.fps = 0;
  EXPECT_EQ(renderOffscreen(o), 2);
  o.fps = 1e9;  // a billion frames: refused before any is written
  o.endTime = 1;
  testing::internal::CaptureStderr();
  EXPECT_EQ(renderOffscreen(o), 2);
  EXPECT_NE(
      testing::internal::GetCapturedStderr().find("--fps 1e+09 gives 1000000001 frames over 1 s, more than 1000000"),
      std::string::npos);
  o.fps = 10;
  // a scene that cannot be read: exit 2, and no output folder made for it
  o.scene = o.outDir / "missing.json";
  testing::internal::CaptureStderr();
  EXPECT_EQ(renderOffscreen(o), 2);
  testing::internal::GetCapturedStderr();
  EXPECT_FALSE(std::filesystem::exists(o.outDir));
  o.scene.clear();
  o.outDir.clear();
  EXPECT_EQ(renderOffscreen(o), 2);
}

TEST(RenderOffscreen, WithoutADisplayRendersThroughEglOrExitsWithCode2) {
  const char* d = std::getenv("DISPLAY");
  const std::string saved = d ? d : "";
  ::unsetenv("DISPLAY");
  RenderOptions o;
  o.builtin = "dam-break-3d";
  o.builtinParticles = 1000;
  o.outDir = std::filesystem::temp_directory_path() / ("sphkit_render_egl_" + std::to_string(::getpid()));
  o.width = 160;
  o.height = 120;
  o.endTime = 0;
  o.video = false;
  o.overlay = false;
  testing::internal::CaptureStderr();
  const int rc = renderOffscreen(o);
  const std::string err = testing::internal::GetCapturedStderr();
  if (!saved.empty()) ::setenv("DISPLAY", saved.c_str(), 1);
  if (rc == 2) {  // no EGL either: the message says what to do
    EXPECT_NE(err.find("xvfb-run"), std::string::npos) << err;
  } else {
    ASSERT_EQ(rc, 0) << err;
    EXPECT_NE(err.find("EGL"), std::string::npos) << err;
    const Image img = readPng(o.outDir / "frame_00000.png");
    EXPECT_EQ(img.width, 160);
    EXPECT_GT(test::countParticlePixels(img, 0, 0, 160, 120, true).fraction(), 0.02);
  }
  std::filesystem::remove_all(o.outDir);
}

}  // namespace
}  // namespace sph::viewer

namespace sph::viewer {
namespace {

// ffmpeg is optional and not installed by install-deps.sh: a stand-in on the PATH records how
// it is called, so the MP4 step is checked without it.
TEST(RenderOffscreen, CallsFfmpegForAnMp4WhenItIsOnThePath) {
  SPH_REQUIRE_OFFSCREEN();
  const auto tmp = std::filesystem::temp_directory_path() / ("sphkit_ffmpeg_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(tmp);
  std::filesystem::create_directories(tmp / "bin");
  {
    std::ofstream f(tmp / "bin" / "ffmpeg");
    f << "#!/bin/sh\necho \"$@\" > \"" << (tmp / "args.txt").string() << "\"\n"
      << "for last; do :; done\n: > \"$last\"\n";
  }
  std::filesystem::permissions(tmp / "bin" / "ffmpeg", std::filesystem::perms::owner_all);
  const std::string oldPath = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", ((tmp / "bin").string() + ":" + oldPath).c_str(), 1);
  RenderOptions o;
  o.builtin = "dam-break-3d";
  o.builtinParticles = 1000;
  o.outDir = tmp / "frames";
  o.width = 64;
  o.height = 48;
  o.fps = 10;
  o.endTime = 0;  // one frame is enough to check the call
  o.quiet = true;
  const int rc = renderOffscreen(o);
  ::setenv("PATH", oldPath.c_str(), 1);
  ASSERT_EQ(rc, 0);
  EXPECT_TRUE(std::filesystem::exists(tmp / "frames" / "video.mp4"));
  std::ifstream in(tmp / "args.txt");
  std::string args((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(args.find("-framerate 10"), std::string::npos) << args;
  EXPECT_NE(args.find((tmp / "frames" / "frame_%05d.png").string()), std::string::npos) << args;
  EXPECT_NE(args.find("libx264"), std::string::npos) << args;
  std::filesystem::remove_all(tmp);
}

TEST(RenderOffscreen, LegendIsDrawnInTheImage) {
  SPH_REQUIRE_OFFSCREEN();
  const auto dir = std::filesystem::temp_directory_path() / ("sphkit_legend_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  RenderOptions o;
  o.builtin = "dam-break-3d";
  o.builtinParticles = 1000;
  o.outDir = dir;
  o.width = 400;
  o.height = 300;
  o.endTime = 0;
  o.quiet = true;
  o.video = false;
  ASSERT_EQ(renderOffscreen(o), 0);
  const Image img = readPng(dir / "frame_00000.png");
  // The legend's colour bar runs across the bottom-left corner, from viridis' purple to yellow.
  int yellowish = 0, purplish = 0;
  for (int y = img.height - 60; y < img.height; ++y)
    for (int x = 0; x < 280; ++x) {
      const std::uint8_t* p = img.at(x, y);
      if (p[0] > 200 && p[1] > 180 && p[2] < 80) ++yellowish;
      if (p[0] > 50 && p[0] < 90 && p[1] < 20 && p[2] > 65 && p[2] < 100) ++purplish;
    }
  EXPECT_GT(yellowish, 20);
  EXPECT_GT(purplish, 20);
  std::filesystem::remove_all(dir);
}

// Small 2D discs: at 640 x 360 the built-in dam break's particles are 2-3 pixels across.
// Drawn as triangle discs they covered different pixels from one particle to the next, and the
// column showed a moire of background pixels; the default style now draws them as whole points.
// The column at t = 0 is a solid block: inside its bounding box (2 pixels in from each side)
// every pixel is fluid.
TEST(RenderOffscreen, SmallTwoDimensionalDiscsFillTheColumn) {
  SPH_REQUIRE_OFFSCREEN();
  const auto dir = std::filesystem::temp_directory_path() / ("sphkit_small_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  RenderOptions o;
  o.builtin = "dam-break-2d";
  o.outDir = dir;
  o.width = 640;
  o.height = 360;
  o.endTime = 0;
  o.quiet = true;
  o.video = false;
  o.overlay = false;
  const auto filled = [&](const std::string& draw) {
    o.draw = draw;
    EXPECT_EQ(renderOffscreen(o), 0);
    const Image img = readPng(dir / "frame_00000.png");
    int x0 = img.width, x1 = -1, y0 = img.height, y1 = -1;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        if (test::isParticlePixel(img.at(x, y)))
          x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    EXPECT_GT(x1 - x0, 20);
    EXPECT_GT(y1 - y0, 40);
    return test::countParticlePixels(img, x0 + 2, y0 + 2, x1 - 1, y1 - 1, true).fraction();
  };
  EXPECT_GT(filled("auto"), 0.99);
  const double mesh = filled("mesh");  // the triangle discs, as before (measured 0.5-0.8)
  EXPECT_LT(mesh, filled("auto"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sph::viewer

#ifdef SPHKIT_EXE
namespace sph::viewer {
namespace {

std::string run(const std::string& cmd, int& rc) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  char buf[512];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  rc = p ? WEXITSTATUS(::pclose(p)) : -1;
  return out;
}

TEST(SphkitCommand, RenderWritesNPngsOfTheRequestedSizeShowingFluid) {
  SPH_REQUIRE_OFFSCREEN();
  const auto dir = std::filesystem::temp_directory_path() / ("sphkit_cli_render_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  int rc = 0;
  const std::string out = run(std::string(SPHKIT_EXE) + " render " + SPH_SCENES_DIR + "/dam_break_3d.json --out " +
                                  dir.string() + " --width 200 --height 120 --fps 20 --end-time 0.1 --no-video",
                              rc);
  ASSERT_EQ(rc, 0) << out;
  // its progress into a pipe (a log): a line a frame, no carriage returns that rewrite one line
  EXPECT_EQ(out.find('\r'), std::string::npos) << out;
  for (const char* line : {"sphkit render: frame 1/3, t = 0 s\n", "sphkit render: frame 3/3, t = 0.1 s\n"})
    EXPECT_NE(out.find(line), std::string::npos) << line << " in\n" << out;
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".png") continue;
    ++n;
    EXPECT_GT(e.file_size(), 500u);
    const Image img = readPng(e.path());
    EXPECT_EQ(img.width, 200);
    EXPECT_EQ(img.height, 120);
    EXPECT_GT(test::countParticlePixels(img, 0, 60, 100, 120, true).fraction(), 0.05) << e.path();
  }
  EXPECT_EQ(n, 3) << "t = 0, 0.05, 0.1";
  std::filesystem::remove_all(dir);
}

TEST(SphkitCommand, ViewWithoutADisplayExits2AndBadScenesToo) {
  int rc = 0;
  std::string out = run("env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(SPHKIT_EXE) + " view", rc);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("sphkit render"), std::string::npos) << out;
  out = run(std::string(SPHKIT_EXE) + " render /no/such/scene.json --out /tmp/sphkit_never", rc);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("/no/such/scene.json"), std::string::npos) << out;
}

}  // namespace
}  // namespace sph::viewer
#endif
