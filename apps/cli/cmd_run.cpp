// sphkit run [SCENE]: runs a scene headless, writes frames and checkpoints, prints a summary.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "checkpoint_manifest.hpp"
#include "commands.hpp"
#ifdef SPH_HAVE_MPI
#include "mpi_run.hpp"
#endif
#include "scene_input.hpp"
#include "sph/io/atomic_file.hpp"
#include "sph/io/checkpoint.hpp"
#include "sph/io/frame_writers.hpp"
#include "sph/io/shell.hpp"
#include "sph/parallel/parallel_for.hpp"
#include "sph/scene/scene_loader.hpp"
#include "sph/scene/simulation.hpp"
#include "sph/solvers/solver_base.hpp"

namespace fs = std::filesystem;

namespace sphkit {

namespace {

struct RunOptions {
  std::string scene, out, format, resume;
  double endTime = 0, fps = -1, checkpointEvery = 0;
  int threads = 0;
  std::uint64_t maxSteps = 0;
  std::vector<std::string> sets;
  bool json = false, quiet = false, force = false;
};

std::atomic<bool> gInterrupted{false};
extern "C" void onSigint(int sig) {
  gInterrupted = true;
  std::signal(sig, SIG_DFL);  // a second Ctrl-C (or SIGTERM) stops at once
}

constexpr const char* kMarker = "sphkit_run.json";

std::string num(double v, const char* f = "%.6g") {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

/// True for the files a run writes (so that only those are ever deleted).
bool isRunFile(const std::string& n) {
  auto ends = [&](const char* s) {
    return n.size() >= std::strlen(s) && n.compare(n.size() - std::strlen(s), std::string::npos, s) == 0;
  };
  const bool checkpoint = n.rfind("checkpoint_", 0) == 0 || n.rfind("interrupted.", 0) == 0;
  if (n == kMarker || n == "probes.csv" || n == "solid_forces.csv") return true;
  // (an MPI run's frame_NNNNNN.pvtu and its pieces frame_NNNNNN.rankRRRR.vtu too)
  if (n.rfind("frame_", 0) == 0 && (ends(".vtu") || ends(".pvtu") || ends(".ply") || ends(".csv"))) return true;
  if (n.rfind("solids_", 0) == 0 && ends(".vtu")) return true;
  // the solids' surfaces: solid_surfaces.vtp, or solid_surfaces_NNNNNN.vtp for a moving solid
  if (n.rfind("solid_surfaces", 0) == 0 && ends(".vtp")) return true;
  // serial checkpoints; those of an MPI run: per rank .rankRRRR.sphc and the .json manifest
  if (checkpoint && (ends(".sphc") || ends(".json"))) return true;
  if (ends(".pvd")) return true;
  return n.find(".tmp.") != std::string::npos &&
         (n.rfind("frame_", 0) == 0 || n.rfind("solids_", 0) == 0 || n.rfind("solid_surfaces", 0) == 0 || checkpoint);
}

/// Makes `dir` ready for this run. Returns an exit code (0: ready).
int prepareFolder(const fs::path& dir, const std::string& scene, double fps, bool force, bool isDefault,
                  bool resuming) {
  std::error_code ec;
  if (const std::string why = sph::outputFolderProblem(dir); !why.empty()) {
    error(why);
    return kBadInput;
  }
  if (!fs::exists(dir, ec)) {
    fs::create_directories(dir, ec);
    if (ec) {
      error("cannot create the output folder " + dir.string() + ": " + ec.message());
      return kError;
    }
  }
  std::vector<fs::path> ours;
  std::size_t others = 0;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (isRunFile(e.path().filename().string()) && e.is_regular_file())
      ours.push_back(e.path());
    else
      ++others;
  }
  std::string markerScene;
  double markerFps = -1;  // the frame rate of the run that wrote the folder (-1: not recorded)
  if (fs::exists(dir / kMarker, ec)) {
    try {
      const auto m = nlohmann::json::parse(sph::readFile(dir / kMarker));
      markerScene = m.value("scene", "");
      if (m.contains("fps") && m["fps"].is_number()) markerFps = m["fps"].get<double>();
    } catch (const std::exception&) {
    }
  }
  if (ours.empty() && others == 0) return kOk;
  // no marker but only sphkit's files: a folder an interrupted --format none run made for its
  // checkpoint, or a checkpoint copied into an empty folder; a resume may use it
  const bool sameRun = others == 0 && (markerScene == scene || (markerScene.empty() && resuming));
  if (!force && !(sameRun && (isDefault || resuming))) {
    std::string what = !markerScene.empty() ? "a run of scene \"" + markerScene + "\""
                       : others == 0        ? "sphkit's files but no " + std::string(kMarker) + " saying which run"
                                            : "files sphkit did not write";
    if (others > 0 && !markerScene.empty()) what += " and " + std::to_string(others) + " other entries";
    error("output folder " + dir.string() + " is not empty (it holds " + what +
          "); pass --force to overwrite its sphkit files, or choose another --out");
    return kBadInput;
  }
  if (!resuming) {
    for (const auto& p : ours) fs::remove(p, ec);  // only files this program writes
    return kOk;
  }
  // A resume lists the folder's earlier frames in its .pvd at index / fps and numbers its own by
  // the same schedule: at another frame rate both would be wrong (frame 1 of 100 fps, t = 0.01 s,
  // listed at 1/30 s, and the new frames overwriting old ones).
  const bool framesThere = std::any_of(ours.begin(), ours.end(),
                                       [](const fs::path& p) { return p.filename().string().rfind("frame_", 0) == 0; });
  if (framesThere && markerFps >= 0 && markerFps != fps) {
    error("output folder " + dir.string() + " holds the frames of a run at " + num(markerFps, "%.9g") +
          " frames per simulated second, and this resume would write " + num(fps, "%.9g") + ": resume with --fps " +
          num(markerFps, "%.9g") + ", or into another --out folder");
    return kBadInput;
  }
  return kOk;
}

class Progress {
 public:
  Progress(bool quiet, double start, double end) : quiet_(quiet), tty_(::isatty(2) != 0), start_(start), end_(end) {}
  void update(double t, std::uint64_t steps, std::size_t particles, double wall, bool force = false) {
    if (quiet_) return;
    const double frac = std::clamp((t - start_) / std::max(end_ - start_, 1e-300), 0.0, 1.0);
    const double rate = wall > 0 ? static_cast<double>(steps) / wall : 0;
    const double eta = frac > 0 ? wall * (1 - frac) / frac : 0;
    if (tty_) {
      if (!force && wall - last_ < 0.2) return;
      last_ = wall;
      const int width = 30, fill = static_cast<int>(frac * width);
      std::string bar(static_cast<std::size_t>(fill), '=');
      if (fill < width) bar += '>' + std::string(static_cast<std::size_t>(width - fill - 1), ' ');
      std::fprintf(stderr, "\r[%s] %5.1f %%  t = %.4f s  %.0f steps/s  ETA %.0f s  %zu particles   ", bar.c_str(),
                   100 * frac, t, rate, eta, particles);
      std::fflush(stderr);
      drawn_ = true;
    } else {
      // Plain lines at every 10 % when stderr is a file or a pipe.
      const int decile = static_cast<int>(std::floor(frac * 10 + 1e-9));
      if (decile <= lastDecile_) return;  // the final forced update too: no repeated line
      lastDecile_ = decile;
      std::fprintf(stderr, "  t = %.4f s (%5.1f %%)  steps %llu  %.0f steps/s  ETA %.0f s  %zu particles\n", t,
                   100 * frac, static_cast<unsigned long long>(steps), rate, eta, particles);
    }
  }
  void done() {
    if (drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  bool quiet_, tty_;
  double start_, end_;
  double last_ = -1;
  int lastDecile_ = 0;
  bool drawn_ = false;
};

/// What `sphkit run` does at the points of the schedule: frames to files, checkpoints,
/// progress, Ctrl-C.
class CliObserver final : public sph::RunObserver {
 public:
  CliObserver(sph::SimulationBase& sim, const fs::path& outDir, Progress& bar, double start, const void* dist)
      : sim_(sim),
        dist_(dist),
        outDir_(outDir),
        bar_(bar),
        writer_(outDir, sim.scene().formats, sim.scene().name, sim.scene().fps),
        start_(start),
        steps0_(sim.stepCount()) {}
  void frame(std::uint64_t index) override {
    if (!writer_.enabled()) return;
    sph::withDimension(sim_, [&](auto& s) {
      constexpr int D = std::decay_t<decltype(s)>::kDimension;
      sph::FrameData frame;
      int pieces = 0;
#ifdef SPH_HAVE_MPI
      if (dist_) {
        // docs/mpi.md, "Output layout": with vtk every rank writes its own particles as its piece
        // of frame_NNNNNN.pvtu, which rank 0 writes once every piece is there; for csv and ply
        // every rank's particles are gathered on rank 0, which writes them (the solids' boundary
        // particles every rank holds, their values settled by the solver)
        const auto* d = static_cast<const mpi::Distributed*>(dist_);
        const auto& formats = sim_.scene().formats;
        const bool gathered =
            std::any_of(formats.begin(), formats.end(), [](const std::string& f) { return f != "vtk"; });
        if (gathered) frame = d->frame();
        if (writer_.writesVtk()) {
          const sph::FrameData mine = d->ownFrame();
          try {
            writer_.writePiece(index, mine, mpi::rank());
          } catch (const std::exception& e) {
            mpi::abort(std::string("cannot write the frame: ") + e.what(), 1);
          }
          mpi::Distributed::barrier();
          pieces = mpi::size();
          if (!gathered) frame = mine;  // rank 0's: the layout of the arrays
        }
        if (mpi::rank() != 0) {
          ++frames_;
          return;
        }
      } else
#endif
        frame = sph::frameOf(s.particles(), s.time(), sim_.scene().outputFields);
      // a scene's solids beside the particles: solids_NNNNNN.vtu, part 1 of the .pvd
      const auto* base = dynamic_cast<const sph::SolverBase<D>*>(&s.solver());
      if (base && !base->solidWalls().empty()) {
        const auto solids = sph::solidFrameOf(base->solidWalls(), s.time());
        // and their surfaces (solid_surfaces.vtp, or one per frame when a solid moves), part 2;
        // encoded only when the writer will write them (a static one once)
        sph::SurfaceOutput surfaces{{}, base->solidWalls().moving()};
        if (writer_.needsSurfaces(surfaces.moving)) surfaces.vtp = sph::encodeSurfaceVtp(base->solidWalls(), s.time());
        writer_.write(index, frame, &solids, &surfaces, pieces);
      } else {
        writer_.write(index, frame, nullptr, nullptr, pieces);
      }
    });
    ++frames_;
  }
  void checkpoint(std::uint64_t k) override {
    char b[40];
    std::snprintf(b, sizeof b, "checkpoint_%06llu", static_cast<unsigned long long>(k));
    writeCheckpoint(b);
  }
  /// Checkpoint `stem`: stem.sphc, or under MPI one file per rank and the manifest stem.json
  /// (docs/mpi.md). Returns the file to resume from.
  fs::path writeCheckpoint(const std::string& stem) {
#ifdef SPH_HAVE_MPI
    if (dist_) return static_cast<const mpi::Distributed*>(dist_)->checkpoint(outDir_, stem);
#endif
    const fs::path file = outDir_ / (stem + ".sphc");
    sph::writeCheckpoint(file, sim_);
    return file;
  }
  void stepped(const sph::StepInfo&) override {
    particleSteps_ += static_cast<double>(sim_.particleCount());
    bar_.update(sim_.time(), sim_.stepCount() - steps0_, sim_.particleCount(), elapsed());
  }
  bool stopRequested() override {
#ifdef SPH_HAVE_MPI
    if (dist_) return mpi::Distributed::any(gInterrupted);  // every rank stops after the same step
#endif
    return gInterrupted;
  }
  std::uint64_t frames() const {
    return frames_;
  }
  double particleSteps() const {
    return particleSteps_;
  }
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count() - start_;
  }

 private:
  sph::SimulationBase& sim_;
  const void* dist_;  // the mpi::Distributed of an MPI run, else nullptr
  fs::path outDir_;
  Progress& bar_;
  sph::FrameWriter writer_;
  double start_;
  std::uint64_t steps0_;
  std::uint64_t frames_ = 0;
  double particleSteps_ = 0;
};

/// How the run was started, before `sphkit`: "mpirun -n N " for an MPI run, else "".
std::string launcher() {
#ifdef SPH_HAVE_MPI
  return "mpirun -n " + std::to_string(mpi::size()) + " ";
#else
  return "";
#endif
}

/// The command that continues an interrupted run from checkpoint `cp`: this run's scene, output
/// folder, --set values and the options that shape its schedule and output, so that it resumes
/// the same run into the same folder.
std::string continueCommand(const RunOptions& o, const std::string& sceneArg, const fs::path& outDir,
                            const fs::path& cp) {
  std::string c = launcher() + "sphkit run";
  const auto add = [&](const std::string& a) { c += " " + sph::shellQuote(a); };
  if (!sceneArg.empty()) add(sceneArg);
  add("--out"), add(outDir.string());
  for (const auto& kv : o.sets) add("--set"), add(kv);
  if (o.endTime > 0) add("--end-time"), add(num(o.endTime, "%.17g"));
  if (o.fps >= 0) add("--fps"), add(num(o.fps, "%.17g"));
  if (!o.format.empty()) add("--format"), add(o.format);
  if (o.checkpointEvery > 0) add("--checkpoint-every"), add(num(o.checkpointEvery, "%.17g"));
  add("--resume"), add(cp.string());
  return c;
}

/// The folder's sphkit_run.json: which scene's run wrote it, at what frame rate (prepareFolder).
void writeMarker(const fs::path& dir, const sph::SceneDesc& scene, const std::string& sceneFile) {
  nlohmann::json marker = {
      {"scene", scene.name}, {"sphkit", SPH_VERSION}, {"scene_file", sceneFile}, {"fps", scene.fps}};
  sph::writeFileAtomic(dir / kMarker, marker.dump(2) + "\n");
}

/// probes.csv and solid_forces.csv (with the frames, not with --format none, checkpoints or not:
/// docs/scene-format.md), at the end of a run, an interrupted one or one that diverged.
void writeSeries(const sph::SimulationBase& sim, const RunOptions& o, bool outputNeeded, const fs::path& outDir) {
  if (!outputNeeded || o.format == "none") return;
  if (!sim.scene().probes.empty()) sph::writeFileAtomic(outDir / "probes.csv", sim.probeCsv());
  if (!sim.scene().solids.empty()) sph::writeFileAtomic(outDir / "solid_forces.csv", sim.solidForceCsv());
}

double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int runLoop(sph::SimulationBase& sim, const RunOptions& o, const std::string& sceneArg, const fs::path& outDir,
            bool outputNeeded, const void* dist) {
  const auto& scene = sim.scene();
  const double end = sim.endTime();
  if (!o.quiet) {
    std::cerr << "sphkit: " << scene.name << " (" << sim.dimension() << "D, " << sim.solverName() << "), "
              << sim.particleCount() << " particles, h = " << scene.common.supportRadius << " m, " << sph::numThreads()
              << " threads, t = " << num(sim.time()) << " -> " << num(end)
              << " s, output: " << (outputNeeded ? outDir.string() : std::string("none")) << "\n";
  }
  const double start = nowSeconds();
  const double t0 = sim.time();
  const std::uint64_t steps0 = sim.stepCount();
  Progress bar(o.quiet, t0, end);
  CliObserver obs(sim, outDir, bar, start, dist);
  gInterrupted = false;
  auto previous = std::signal(SIGINT, onSigint);
  struct Restore {
    decltype(previous) p;
    ~Restore() { std::signal(SIGINT, p); }
  } restore{previous};
  // SIGTERM (what `timeout`, `kill` and batch schedulers send) stops the run as Ctrl-C does: a
  // checkpoint, probes.csv and solid_forces.csv, exit 130
  auto previousTerm = std::signal(SIGTERM, onSigint);
  struct RestoreTerm {
    decltype(previousTerm) p;
    ~RestoreTerm() { std::signal(SIGTERM, p); }
  } restoreTerm{previousTerm};
#ifdef SPH_HAVE_MPI
  // mpirun does not pass Ctrl-C (SIGINT) on, it ends the job; it passes SIGUSR1 to every rank:
  // `kill -USR1 <mpirun's pid>` stops the run with a checkpoint, as Ctrl-C does a serial one
  auto previousUsr1 = std::signal(SIGUSR1, onSigint);
  struct RestoreUsr1 {
    decltype(previousUsr1) p;
    ~RestoreUsr1() { std::signal(SIGUSR1, p); }
  } restoreUsr1{previousUsr1};
#endif

  sim.setCheckpointInterval(o.checkpointEvery);
  sph::RunStatus status;
  try {
    status = sim.run(&obs, o.maxSteps);
  } catch (const sph::DivergenceError& e) {
    bar.done();
    error("simulation diverged at t = " + num(e.time) + " s, step " + std::to_string(e.step) + ": " + e.what());
    // the probes' and forces' rows up to the divergence are kept, as the frames are
    writeSeries(sim, o, outputNeeded, outDir);
    if (obs.frames())
      error("the " + std::to_string(obs.frames()) + " frames written so far in " + outDir.string() + " are intact");
    return kDiverged;
  }
  if (status == sph::RunStatus::Stopped) {
    bar.done();
    std::error_code ec;
    // with --format none the folder may not exist yet: made here, it says whose checkpoint it holds
    const bool made = !fs::exists(outDir, ec);
    fs::create_directories(outDir, ec);
#ifdef SPH_HAVE_MPI
    if (mpi::rank() == 0)
#endif
      if (made && !ec) writeMarker(outDir, sim.scene(), o.scene);
    const fs::path cp = obs.writeCheckpoint("interrupted");
    writeSeries(sim, o, outputNeeded, outDir);
    error("interrupted at t = " + num(sim.time()) + " s, step " + std::to_string(sim.stepCount()) +
          "; checkpoint written to " + cp.string() + "\n  continue with: " + continueCommand(o, sceneArg, outDir, cp));
    return kInterrupted;
  }
  if (o.checkpointEvery > 0) obs.writeCheckpoint("checkpoint_final");
  writeSeries(sim, o, outputNeeded, outDir);
  const double wall = nowSeconds() - start;
  bar.update(sim.time(), sim.stepCount() - steps0, sim.particleCount(), wall, true);
  bar.done();

  sph::RunStats stats;
  stats.steps = sim.stepCount() - steps0;
  stats.wallSeconds = wall;
  stats.particleSteps = obs.particleSteps();
  stats.frames = obs.frames();
  if (outputNeeded) stats.outputDir = outDir.string();
  if (o.json) {
#ifdef SPH_HAVE_MPI
    auto j = nlohmann::json::parse(sph::summaryJson(sim, stats));
    j["ranks"] = mpi::size();
    if (dist) {
      j["particles_migrated"] = static_cast<const mpi::Distributed*>(dist)->migrated();
      j["rebalances"] = static_cast<const mpi::Distributed*>(dist)->rebalances();
    }
    std::cout << j.dump() << "\n";
    return kOk;
#endif
    std::cout << sph::summaryJson(sim, stats) << "\n";
    return kOk;
  }
  const auto& c = sim.counters();
  std::printf("scene                 %s (%dD)\n", scene.name.c_str(), sim.dimension());
  std::printf("solver                %s\n", std::string(sim.solverName()).c_str());
  std::printf("particles             %zu\n", sim.particleCount());
  if (!scene.emitters.empty() || !scene.sinks.empty())
    std::printf("emitted / removed     %llu / %llu\n", static_cast<unsigned long long>(c.particlesEmitted),
                static_cast<unsigned long long>(c.particlesRemoved));
  if (!scene.solids.empty()) {  // as --json's particles_dropped_in_solids
    std::size_t dropped = 0;
    for (auto n : scene.blockParticlesInSolids) dropped += n;
    std::printf("dropped in solids     %zu (fluid particles that started inside solids)\n", dropped);
  }
  // what describes the fluid first: the worst step's mean and 99th percentile of the compression
  std::printf("density error         mean %.3f %%, 99th percentile %.3f %% (worst step); max %.3f %%\n",
              100 * c.maxMeanCompression, 100 * c.maxP99Compression, 100 * c.maxCompression);
  std::printf("steps                 %llu\n", static_cast<unsigned long long>(stats.steps));
  std::printf("simulated time        %.4f s\n", sim.time());
  std::printf("wall time             %.3f s\n", wall);
  std::printf("particle-steps/s      %.4g\n", wall > 0 ? stats.particleSteps / wall : 0.0);
  for (const auto& x : sim.diagnostics()) {
    std::string label = x.key;
    std::replace(label.begin(), label.end(), '_', ' ');
    std::printf("%-21s %.6g %s\n", label.c_str(), x.value, x.unit.c_str());
  }
  std::printf("threads               %d\n", sph::numThreads());
#ifdef SPH_HAVE_MPI
  if (dist) {
    const auto& d = *static_cast<const mpi::Distributed*>(dist);
    std::printf(
        "ranks                 %d (MPI, Zoltan RCB; %llu particles migrated after the first partition, %llu "
        "rebalances)\n",
        mpi::size(), static_cast<unsigned long long>(d.migrated()), static_cast<unsigned long long>(d.rebalances()));
  }
#endif
  if (outputNeeded) {
    std::string fm;
    for (const auto& f : scene.formats) fm += (fm.empty() ? "" : ",") + f;
    std::printf("output                %s (%llu frames%s%s)\n", outDir.string().c_str(),
                static_cast<unsigned long long>(obs.frames()), fm.empty() ? "" : ", ", fm.c_str());
  } else {
    std::printf("output                none\n");
  }
  return kOk;
}

int runScene(const RunOptions& o) {
  std::vector<std::string> overrides = o.sets;
  if (o.endTime > 0) overrides.push_back("time.end=" + num(o.endTime, "%.17g"));
  if (o.fps >= 0) overrides.push_back("output.fps=" + num(o.fps, "%.17g"));
  if (!o.format.empty()) {
    nlohmann::json list = nlohmann::json::array();
    std::stringstream ss(o.format);
    std::string item;
    while (std::getline(ss, item, ','))
      if (item != "none") list.push_back(item);
    overrides.push_back("output.formats=" + list.dump());
  }
  auto scene = loadScene(o.scene, overrides);
  if (!scene) return kBadInput;
  try {
    sph::checkMemory(*scene);
  } catch (const sph::SceneError& e) {
    error(e.what());
    return kBadInput;
  }
  if (o.threads > 0) sph::setNumThreads(o.threads);

  sph::AnySimulation sim;
  try {
    sim = sph::makeSimulation(*scene);
  } catch (const sph::SceneError& e) {
    error(e.what());
    return kBadInput;
  }
#ifdef SPH_HAVE_MPI
  // the MPI build always runs decomposed (also on one rank: the same canonical sums, docs/mpi.md)
  if (auto problems = mpi::problems(*sim); !problems.empty()) {
    std::string msg = scene->name + ": cannot run over MPI:";
    for (const auto& p : problems) msg += "\n  " + p;
    error(msg);
    return kBadInput;
  }
  mpi::Distributed dist(*sim);
  const void* distributed = &dist;
#else
  const void* distributed = nullptr;
#endif
  if (!o.resume.empty()) {
#ifdef SPH_HAVE_MPI
    // the manifest of an MPI checkpoint, on any number of ranks (docs/mpi.md)
    if (const std::string why = dist.resume(o.resume); !why.empty()) {
      error("cannot resume: " + why);
      return kBadInput;
    }
#else
    try {
      // the manifest of an MPI checkpoint: every rank's file into one set (docs/mpi.md)
      if (fs::path(o.resume).extension() == ".json")
        readManifestCheckpoint(o.resume, *sim);
      else
        sph::readCheckpoint(o.resume, *sim);
    } catch (const sph::CheckpointError& e) {
      error(std::string("cannot resume: ") + e.what());
      return kBadInput;
    }
#endif
    if (sim->finished()) {
      // nothing would run: say so rather than exit 0 with no step (the end is --end-time or /time/end)
      char b[200];
      std::snprintf(b, sizeof b, "nothing to resume: the checkpoint is at t = %.9g s, at or past the end time %.9g s",
                    sim->time(), sim->endTime());
      error(std::string(b) + " (give a later --end-time)");
      return kBadInput;
    }
  }
  // the folder the run picks itself (no --out): out/<name>, or the folder the scene names for its
  // own runs; a second run of the scene replaces the first there (only --out needs --force)
  const bool isDefault = o.out.empty();
  const fs::path outDir = !o.out.empty()                 ? fs::path(o.out)
                          : !scene->outputFolder.empty() ? fs::path(scene->outputFolder)
                                                         : fs::path("out") / scene->name;
  // `--format none` writes nothing at all (no frames, probes.csv or solid_forces.csv)
  const bool outputNeeded =
      o.checkpointEvery > 0 || (o.format != "none" && (!scene->formats.empty() || !scene->probes.empty()));
  if (outputNeeded) {
    int rc = kOk;
#ifdef SPH_HAVE_MPI
    // rank 0 alone prepares the folder and writes the files; every rank follows its verdict
    if (mpi::rank() == 0) rc = prepareFolder(outDir, scene->name, scene->fps, o.force, isDefault, !o.resume.empty());
    rc = mpi::Distributed::fromRoot(rc);
    if (rc) return rc;
    if (mpi::rank() == 0) {
#else
    rc = prepareFolder(outDir, scene->name, scene->fps, o.force, isDefault, !o.resume.empty());
    if (rc) return rc;
    {
#endif
      writeMarker(outDir, *scene, o.scene);
    }
  }
  return runLoop(*sim, o, o.scene, outDir, outputNeeded, distributed);
}

}  // namespace

Command addRunCommand(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  auto* sub = app.add_subcommand("run", "Run a scene headless: write frames, print a summary");
  sub->add_option(
      "scene", o->scene,
      "Scene file (JSON, docs/scene-format.md); default: the built-in 2D dam break (= scenes/dam_break_2d.json)");
  sub->add_option("--out", o->out, "Output folder (default: the scene's output.folder, else out/<scene name>)");
  sub->add_option("--end-time", o->endTime, "Simulated time to stop at, s (sets time.end)")
      ->check(sphkit::positiveNumber());
  sub->add_option("--fps", o->fps, "Frames per simulated second (sets output.fps; 0: only the last frame)")
      ->check(sphkit::nonNegativeNumber());
  sub->add_option("--format", o->format,
                  "Comma-separated frame formats: vtk, ply, csv (sets output.formats), or none: no files at all")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            // the formats themselves are the scene's check (/output/formats); here only the list
            if (v.empty()) return "must name formats (vtk, ply, csv) or none, got an empty value";
            std::stringstream ss(v);
            std::string item;
            int items = 0;
            bool none = false;
            while (std::getline(ss, item, ',')) {
              if (item.empty()) return "has an empty item, got " + v;
              ++items, none = none || item == "none";
            }
            if (v.back() == ',') return "has an empty item, got " + v;
            if (none && items > 1) return "none means no files and takes no other format, got " + v;
            return "";
          },
          "FORMATS"));
  sub->add_option("--threads", o->threads, "Worker threads (default: all cores)")->check(sphkit::threadCount());
  sub->add_option("--set", o->sets, "Override a scene key, e.g. --set wcsph.stiffness=2e5 (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub->add_option("--checkpoint-every", o->checkpointEvery,
                  "Write a checkpoint every T simulated seconds (and at the end)")
      ->check(sphkit::positiveNumber());
  sub->add_option("--resume", o->resume, "Continue from a checkpoint written with the same scene and --set values");
  sub->add_option("--max-steps", o->maxSteps, "Stop after this many steps (before the end time; for quick checks)")
      ->check(sphkit::positiveNumber());
  sub->add_flag("--force", o->force, "Overwrite the sphkit files in a non-empty output folder");
  sub->add_flag("--json", o->json, "Print the summary as one JSON object");
  sub->add_flag("--quiet", o->quiet, "No progress on stderr");
  return {sub, [o] { return runScene(*o); }};
}

}  // namespace sphkit
