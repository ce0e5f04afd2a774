#include "mpi_run.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <numeric>
#include <stdexcept>

#include "checkpoint_manifest.hpp"
#include "sph/io/atomic_file.hpp"
#include "sph/io/checkpoint.hpp"
#include "sph/mpi/zoltan_decomposition.hpp"

namespace sphkit::mpi {

namespace {
std::unique_ptr<sph::mpi::Session> gSession;
int gErrFd = 2;  // this rank's own stderr, kept for fatal errors
}  // namespace

int rank() {
  return gSession ? gSession->rank() : 0;
}
int size() {
  return gSession ? gSession->size() : 1;
}

void start(int& argc, char**& argv) {
  gSession = std::make_unique<sph::mpi::Session>(argc, argv);
  std::atexit(stop);
  if (gSession->rank() != 0) {
    gErrFd = ::dup(2);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) {
      std::fflush(stdout);
      std::fflush(stderr);
      ::dup2(null, 1);
      ::dup2(null, 2);
      ::close(null);
    }
  }
}

void stop() {
  gSession.reset();
}

void abort(const std::string& message, int code) {
  const std::string line = "sphkit (rank " + std::to_string(rank()) + "): " + message + "\n";
  if (::write(gErrFd, line.data(), line.size()) < 0) {
  }
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

std::vector<std::string> problems(sph::SimulationBase& sim) {
  const sph::SceneDesc& s = sim.scene();
  std::vector<std::string> p;
  const std::string later = " (not supported with MPI yet, docs/mpi.md)";
  // what the solver itself cannot run decomposed (Solver::decompositionProblem)
  sph::withDimension(sim, [&](auto& S) {
    if (const std::string why = S.solver().decompositionProblem(); !why.empty())
      p.push_back("/" + s.solver + (why.find(':') != std::string::npos ? "/" : ": ") + why + later);
  });
  return p;
}

struct Distributed::Impl {
  sph::SimulationBase* sim = nullptr;
  std::unique_ptr<sph::mpi::ZoltanDecomposition<2>> d2;
  std::unique_ptr<sph::mpi::ZoltanDecomposition<3>> d3;
};

namespace {

/// f's particles in id order (every array of the frame permuted alike).
sph::FrameData sortedById(const sph::FrameData& f) {
  std::vector<std::size_t> order(f.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return f.id[a] < f.id[b]; });
  auto permute = [&](const auto& v, std::size_t width) {
    std::remove_cvref_t<decltype(v)> out(v.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      std::copy_n(v.begin() + static_cast<std::ptrdiff_t>(order[k] * width), width,
                  out.begin() + static_cast<std::ptrdiff_t>(k * width));
    return out;
  };
  sph::FrameData g = f;
  g.position = permute(f.position, 3);
  g.velocity = permute(f.velocity, 3);
  g.density = permute(f.density, 1);
  g.pressure = permute(f.pressure, 1);
  g.id = permute(f.id, 1);
  for (auto& e : g.extra) e.values = permute(e.values, static_cast<std::size_t>(e.components));
  return g;
}

std::string broadcast(std::string s, int root) {
  unsigned long long n = s.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, root, MPI_COMM_WORLD);
  s.resize(static_cast<std::size_t>(n));
  if (n > 0) MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, root, MPI_COMM_WORLD);
  return s;
}

}  // namespace

Distributed::Distributed(sph::SimulationBase& sim) : impl_(std::make_unique<Impl>()) {
  impl_->sim = &sim;
  sph::withDimension(sim, [&](auto& s) {
    constexpr int D = std::decay_t<decltype(s)>::kDimension;
    auto d = std::make_unique<sph::mpi::ZoltanDecomposition<D>>(MPI_COMM_WORLD);
    d->setRebalanceImbalance(static_cast<double>(s.solver().common().rebalanceImbalance));
    s.solver().setDecomposition(d.get());
    if constexpr (D == 2)
      impl_->d2 = std::move(d);
    else
      impl_->d3 = std::move(d);
  });
}

Distributed::~Distributed() {
  sph::withDimension(*impl_->sim, [&](auto& s) { s.solver().setDecomposition(nullptr); });
}

sph::FrameData Distributed::frame() const {
  auto& sim = *impl_->sim;
  return sph::withDimension(sim, [&](auto& s) {
    constexpr int D = std::decay_t<decltype(s)>::kDimension;
    // with the scratch arrays output.fields names (the gather moves State arrays, and those)
    const auto& fields = sim.scene().outputFields;
    const sph::ParticleSet<D> all = [&] {
      if constexpr (D == 2)
        return impl_->d2->gather(s.particles(), 0, fields);
      else
        return impl_->d3->gather(s.particles(), 0, fields);
    }();
    if (rank() != 0) return sph::FrameData{};
    return sph::frameOf(all, s.time(), fields);
  });
}

sph::FrameData Distributed::ownFrame() const {
  auto& sim = *impl_->sim;
  // (every array, the scratch ones of output.fields too)
  return sph::withDimension(
      sim, [&](auto& s) { return sortedById(sph::frameOf(s.particles(), s.time(), sim.scene().outputFields)); });
}

void Distributed::barrier() {
  MPI_Barrier(MPI_COMM_WORLD);
}

std::uint64_t Distributed::migrated() const {
  unsigned long long local = impl_->d2 ? impl_->d2->exportedTotal() : impl_->d3->exportedTotal(), total = 0;
  MPI_Allreduce(&local, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  return total;
}

std::uint64_t Distributed::rebalances() const {
  return impl_->d2 ? impl_->d2->rebalances() : impl_->d3->rebalances();
}

bool Distributed::any(bool local) {
  int in = local ? 1 : 0, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return out != 0;
}

int Distributed::fromRoot(int value) {
  MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return value;
}

std::string Distributed::firstProblem(const std::string& local) {
  int in = local.empty() ? size() : rank(), first = 0;
  MPI_Allreduce(&in, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (first == size()) return "";
  return broadcast(local, first);
}

std::filesystem::path Distributed::checkpoint(const std::filesystem::path& dir, const std::string& stem) const {
  auto& sim = *impl_->sim;
  const std::string mine = rankFileName(stem, rank());
  const std::filesystem::path manifest = dir / manifestName(stem);
  // an older manifest of this name (a run resumed into its own folder) goes first, so that it
  // never lists a mix of old and new rank files
  if (rank() == 0) {
    std::error_code ec;
    std::filesystem::remove(manifest, ec);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  try {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);  // a rank on another node than rank 0
    sph::writeCheckpoint(dir / mine, sim);
  } catch (const std::exception& e) {
    abort(std::string("cannot write the checkpoint: ") + e.what(), 1);
  }
  // every rank's file is in place (a rank that failed aborted the job) before the manifest
  unsigned long long local = sph::withDimension(sim, [](auto& s) { return s.particles().size(); });
  std::vector<unsigned long long> counts(static_cast<std::size_t>(size()));
  MPI_Allgather(&local, 1, MPI_UNSIGNED_LONG_LONG, counts.data(), 1, MPI_UNSIGNED_LONG_LONG, MPI_COMM_WORLD);
  if (rank() == 0) {
    try {
      sph::writeFileAtomic(manifest, manifestText(sim, stem, counts));
    } catch (const std::exception& e) {
      abort(std::string("cannot write the checkpoint: ") + e.what(), 1);
    }
  }
  MPI_Barrier(MPI_COMM_WORLD);  // no rank goes on (and exits, after Ctrl-C) before the manifest is there
  return manifest;
}

std::string Distributed::resume(const std::filesystem::path& manifest) {
  auto& sim = *impl_->sim;
  const std::string m = manifest.string();
  // rank 0 reads the manifest; every rank gets its text (or, for a checkpoint of the serial
  // build, which every rank reads itself, only its magic)
  constexpr const char* kMagic = "SPHKCKPT";
  std::string text, problem;
  if (rank() == 0) {
    try {
      text = sph::readFile(manifest);
      if (text.rfind(kMagic, 0) == 0) text = kMagic;
    } catch (const std::exception& e) {
      problem = e.what();
    }
  }
  problem = firstProblem(problem);
  if (!problem.empty()) return problem;
  text = broadcast(text, 0);
  std::string local;
  unsigned long long total = 0;
  if (text == kMagic) {
    // a whole run's particles: rank 0 keeps them; the first exchange distributes them
    sph::withDimension(sim, [&](auto& s) {
      try {
        sph::readCheckpoint(manifest, sim);
        // a whole run holds every id it gave out (the fluid blocks' and the emitters') but the
        // ones its sinks removed; the rank file of an MPI checkpoint is in the same format, with
        // fewer
        const auto& P = s.particles();
        const std::uint64_t whole = P.nextId() - sim.counters().particlesRemoved;
        if (P.size() != whole)
          throw sph::CheckpointError(m + ": holds " + std::to_string(P.size()) + " of the run's " +
                                     std::to_string(whole) +
                                     " particles: the file of one rank of an MPI checkpoint? resume its manifest, "
                                     "checkpoint_NNNNNN.json");
        total = P.size();
        if (rank() != 0) s.particles().resize(0);
      } catch (const sph::CheckpointError& e) {
        local = e.what();
      }
    });
  } else {
    CheckpointManifest c;
    try {
      c = parseManifest(text);
    } catch (const std::exception& e) {
      return m + ": corrupt manifest (" + e.what() + ")";
    }
    total = c.particles;
    // rank r reads files r, r + size(), ...
    try {
      readShare(sim, manifest.parent_path(), c, static_cast<std::size_t>(rank()), static_cast<std::size_t>(size()));
    } catch (const sph::CheckpointError& e) {
      local = e.what();
    }
  }
  if (std::string p = firstProblem(local); !p.empty()) return p;
  // the decomposition takes this rank's share; the first exchange partitions again
  const std::size_t global = impl_->d2 ? impl_->d2->adopt(static_cast<sph::Simulation<2>&>(sim).particles())
                                       : impl_->d3->adopt(static_cast<sph::Simulation<3>&>(sim).particles());
  if (global != total)
    return m + ": the ranks read " + std::to_string(global) + " particles, the manifest says " + std::to_string(total);
  return "";
}

}  // namespace sphkit::mpi
