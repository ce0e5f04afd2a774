// runViewer and renderOffscreen: the two entry points of the viewer library.
#include "sph/viewer/viewer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string_view>

#include <unistd.h>

#include "sph/io/atomic_file.hpp"
#include "sph/io/shell.hpp"
#include "sph/params/param.hpp"
#include "sph/scene/scene.hpp"
#include "viewer_app.hpp"

namespace sph::viewer {

bool parseColorField(const std::string& name, ColorField& out) {
  for (ColorField f : {ColorField::Speed, ColorField::Density, ColorField::Pressure, ColorField::Id})
    if (name == colorFieldName(f)) return out = f, true;
  return false;
}

const char* colorFieldName(ColorField f) {
  switch (f) {
    case ColorField::Speed:
      return "speed";
    case ColorField::Density:
      return "density";
    case ColorField::Pressure:
      return "pressure";
    case ColorField::Id:
      return "id";
  }
  return "speed";
}

namespace {

std::unique_ptr<SimulationView> openScene(const std::filesystem::path& scene, const std::vector<std::string>& overrides,
                                          const std::string& builtin, std::size_t particles) {
  if (builtin.empty()) return loadSimulationView(scene, overrides);
  if (builtin == "dam-break-3d")
    return sceneTextView(damBreak3DSceneJson(particles),
                         "3D dam break (built-in, " + std::to_string(particles) + " particles)");
  if (builtin == "dam-break-2d") return loadSimulationView({});
  throw std::runtime_error("unknown built-in scene '" + builtin + "' (known: dam-break-2d, dam-break-3d)");
}

StyleChoice parseStyle(const std::string& s) {
  if (s == "auto") return StyleChoice::Auto;
  if (s == "mesh") return StyleChoice::Mesh;
  if (s == "sprites") return StyleChoice::Sprites;
  throw std::runtime_error("unknown drawing style '" + s + "' (auto, mesh, sprites)");
}

/// An executable of this name on the PATH.
bool onPath(std::string_view name) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    std::error_code ec;
    const auto p = std::filesystem::path(dir.empty() ? "." : dir) / name;
    if (std::filesystem::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0) return true;
  }
  return false;
}

}  // namespace

int runViewer(const ViewerOptions& o) {
  try {
    auto sim = openScene(o.scene, o.overrides, o.builtin, o.builtinParticles);
    AppConfig c;
    c.width = o.width;
    c.height = o.height;
    c.colorBy = o.colorBy;
    c.stepsPerFrame = o.stepsPerFrame;
    c.paused = o.startPaused;
    c.sphereSectors = o.sphereSectors;
    c.sphereStacks = o.sphereStacks;
    c.style = parseStyle(o.draw);
    c.shaderDir = o.shaderDir;
    ViewerApp app(std::move(sim), c);
    std::cerr << "sphkit view: " << app.simulation().name() << ", " << app.simulation().particleCount()
              << " particles; OpenGL " << app.glVersion() << " on " << app.glRenderer() << "\n";
    int frames = 0;
    double simTotal = 0, drawTotal = 0, frameTotal = 0;
    while (!app.shouldClose() && (o.maxFrames <= 0 || frames < o.maxFrames)) {
      app.frame();
      ++frames;
      if (frames > 1) {  // the first frame includes start-up costs
        simTotal += app.stats().simSeconds;
        drawTotal += app.stats().drawSeconds;
        frameTotal += app.stats().frameSeconds;
      }
    }
    if (!o.screenshot.empty()) {
      app.render();
      writePng(o.screenshot, app.readPixels());
      std::cerr << "sphkit view: wrote " << o.screenshot.string() << "\n";
    }
    if (o.printStats && frames > 1) {
      const double n = frames - 1;
      std::printf(
          "frames %d, particles %zu, triangles/particle %zu: %.2f fps, frame %.1f ms = sim %.1f ms "
          "(%d steps/frame) + draw %.1f ms + other %.1f ms\n",
          frames, app.simulation().particleCount(), app.renderer().trianglesPerParticle(), n / frameTotal,
          1e3 * frameTotal / n, 1e3 * simTotal / n, app.state().stepsPerFrame, 1e3 * drawTotal / n,
          1e3 * (frameTotal - simTotal - drawTotal) / n);
    }
    return 0;
  } catch (const NoDisplayError& e) {
    std::cerr << "sphkit view: " << e.what() << "\n";
    return 2;
  } catch (const SceneError& e) {
    std::cerr << "sphkit view: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sphkit view: " << e.what() << "\n";
    return 1;
  }
}

int renderOffscreen(const RenderOptions& o) {
  // bad options are bad input (exit 2), as the other commands' are
  if (o.outDir.empty()) return std::cerr << "sphkit render: --out DIR is required\n", 2;
  if (o.width < kMinImageSize || o.height < kMinImageSize || o.width > kMaxImageSize || o.height > kMaxImageSize) {
    std::cerr << "sphkit render: --width and --height must be in [" << kMinImageSize << ", " << kMaxImageSize
              << "], got " << o.width << " x " << o.height << "\n";
    return 2;
  }
  if (!(o.fps > 0) || !(o.endTime >= 0) || !std::isfinite(o.endTime)) {
    std::cerr << "sphkit render: --fps must be > 0 and --end-time >= 0\n";
    return 2;
  }
  if (const std::string why = tooManyFrames(o.fps, o.endTime); !why.empty()) {  // as sphkit run caps a scene's
    std::cerr << "sphkit render: --fps " << formatNumber(o.fps) << " " << why << " (--end-time); lower --fps\n";
    return 2;
  }
  if (const std::string why = outputFolderProblem(o.outDir); !why.empty()) {
    std::cerr << "sphkit render: " << why << "\n";
    return 2;
  }
  try {
    // the scene first: one that fails leaves no folder behind
    auto sim = openScene(o.scene, o.overrides, o.builtin, o.builtinParticles);
    std::filesystem::create_directories(o.outDir);
    AppConfig c;
    c.width = o.width;
    c.height = o.height;
    c.visible = false;
    c.panel = false;
    c.imgui = o.overlay;
    c.colorBy = o.colorBy;
    c.shaderDir = o.shaderDir;
    c.style = parseStyle(o.draw);
    ViewerApp app(std::move(sim), c);
    SimulationView& s = app.simulation();
    const long frames = std::lround(std::floor(o.endTime * o.fps + 1e-9)) + 1;
    // the runner's schedule is the images' times: every step lands on them
    s.run().setFps(o.fps);
    s.run().setEndTime(std::max(o.endTime, 1e-9));
    if (!o.quiet)
      std::cerr << "sphkit render: " << s.name() << ", " << s.particleCount() << " particles, " << frames
                << " frames of " << o.width << " x " << o.height << " to " << o.outDir.string() << " (OpenGL "
                << app.glVersion() << ", " << app.glRenderer() << ")\n";
    const bool tty = ::isatty(2) != 0;
    for (long k = 0; k < frames; ++k) {
      const double t = static_cast<double>(k) / o.fps;
      while (!s.run().reached(t)) s.step(1000, t);
      app.render();
      const Image img = app.readPixels();
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05ld.png", k);
      writePng(o.outDir / name, img);
      // on a terminal one line rewritten; into a log one line a frame (as sphkit run's progress)
      if (!o.quiet)
        std::cerr << (tty ? "\r" : "") << "sphkit render: frame " << k + 1 << "/" << frames << ", t = " << s.time()
                  << " s" << (tty ? "" : "\n") << std::flush;
    }
    if (!o.quiet && tty) std::cerr << "\n";
    // the frames of an earlier, longer render into this folder would read as this one's (and
    // ffmpeg's frame_%05d.png sequence would go on into them): removed
    std::error_code ec;
    for (long k = frames;; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05ld.png", k);
      if (!std::filesystem::remove(o.outDir / name, ec)) break;
    }
    if (o.video) {
      if (onPath("ffmpeg")) {
        const auto mp4 = o.outDir / "video.mp4";
        const std::string cmd = "ffmpeg -y -loglevel error -framerate " + std::to_string(o.fps) + " -i " +
                                shellQuote((o.outDir / "frame_%05d.png").string()) +
                                " -c:v libx264 -pix_fmt yuv420p -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' " +
                                shellQuote(mp4.string());
        if (std::system(cmd.c_str()) != 0) {
          std::cerr << "sphkit render: ffmpeg failed; the PNG frames are in " << o.outDir.string() << "\n";
          return 1;
        }
        if (!o.quiet) std::cerr << "sphkit render: wrote " << mp4.string() << "\n";
      } else if (!o.quiet) {
        std::cerr << "sphkit render: ffmpeg not found, no MP4 (the PNG frames are in " << o.outDir.string() << ")\n";
      }
    }
    return 0;
  } catch (const NoDisplayError& e) {
    std::cerr << "sphkit render: " << e.what()
              << "\n  Run it under a virtual X server:  xvfb-run -a sphkit render SCENE --out DIR\n";
    return 2;
  } catch (const SceneError& e) {
    std::cerr << "sphkit render: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "\nsphkit render: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace sph::viewer
