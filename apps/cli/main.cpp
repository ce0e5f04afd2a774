// sphkit: runs the built-in 2D dam break headless and prints a summary.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <string_view>

#include "sph/parallel/parallel_for.hpp"
#include "sph/scene/builtin_scenes.hpp"

namespace {

int usage(const char* why) {
  if (why) std::cerr << "sphkit: " << why << "\n";
  std::cerr << "usage: sphkit run [--end-time T] [--threads N] [--quiet]\n";
  return 2;
}

bool parseNumber(std::string_view s, double& out) {
  char* end = nullptr;
  const std::string str(s);
  out = std::strtod(str.c_str(), &end);
  return end && *end == '\0' && !str.empty();
}

}  // namespace

int main(int argc, char** argv) {
  double endTime = 1.0;
  int threads = 0;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "run" && i == 1) continue;
    if (arg == "--version") {
      std::cout << "sphkit " << SPH_VERSION << "\n";
      return 0;
    }
    if (arg == "--help" || arg == "-h") return usage(nullptr), 0;
    if (arg == "--quiet") {
      quiet = true;
      continue;
    }
    if ((arg == "--end-time" || arg == "--threads") && i + 1 < argc) {
      double v = 0;
      if (!parseNumber(argv[++i], v)) return usage(("bad number for " + std::string(arg)).c_str());
      if (arg == "--end-time") {
        if (!(v > 0)) return usage("--end-time must be > 0");
        endTime = v;
      } else {
        if (v < 1) return usage("--threads must be >= 1");
        threads = static_cast<int>(v);
      }
      continue;
    }
    return usage(("unknown argument '" + std::string(arg) + "'").c_str());
  }
  if (threads > 0) sph::setNumThreads(threads);

  try {
    auto solver = sph::makeDamBreak2D();
    solver->initialize();
    const std::size_t n = solver->particles().size();
    std::cerr << "sphkit: 2D dam break (Martin & Moyce), " << n << " particles, h = " << solver->params().supportRadius
              << " m, c0 = " << solver->soundSpeed() << " m/s, " << sph::numThreads() << " threads, to t = " << endTime
              << " s\n";
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    auto lastReport = start;
    double maxCompression = 0;
    while (solver->time() < endTime - 1e-12) {
      const auto info = solver->step(static_cast<sph::Real>(endTime - solver->time()));
      maxCompression = std::max(maxCompression, static_cast<double>(info.maxCompression));
      const auto now = Clock::now();
      if (!quiet && now - lastReport > std::chrono::milliseconds(500)) {
        lastReport = now;
        const double wall = std::chrono::duration<double>(now - start).count();
        const double frac = solver->time() / endTime;
        std::fprintf(stderr, "  t = %.4f s (%5.1f %%)  steps %llu  %.0f steps/s  ETA %.0f s\n", solver->time(),
                     100 * frac, static_cast<unsigned long long>(solver->stepCount()), solver->stepCount() / wall,
                     wall * (1 - frac) / std::max(frac, 1e-9));
      }
    }
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    const double particleSteps = static_cast<double>(n) * static_cast<double>(solver->stepCount());
    std::printf("particles             %zu\n", n);
    std::printf("steps                 %llu\n", static_cast<unsigned long long>(solver->stepCount()));
    std::printf("simulated time        %.4f s\n", solver->time());
    std::printf("wall time             %.3f s\n", wall);
    std::printf("particle-steps/s      %.4g\n", particleSteps / wall);
    std::printf("max compression       %.3f %%  (max (rho - rho0)/rho0 over the run)\n", 100 * maxCompression);
    std::printf("threads               %d\n", sph::numThreads());
    return 0;
  } catch (const sph::DivergenceError& e) {
    std::cerr << "sphkit: " << e.what() << "\n";
    return 3;
  } catch (const std::invalid_argument& e) {
    std::cerr << "sphkit: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sphkit: error: " << e.what() << "\n";
    return 1;
  }
}
