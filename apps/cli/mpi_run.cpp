#include "mpi_run.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>

#include <nlohmann/json.hpp>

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
  if (!s.emitters.empty()) p.push_back("/emitters: emitters" + later);
  if (!s.sinks.empty()) p.push_back("/sinks: sinks" + later);
  if (!s.probes.empty()) p.push_back("/probes: probes" + later);
  for (int k = 0; k < s.dimension; ++k)
    if (s.periodic[static_cast<std::size_t>(k)])
      p.push_back("/domain/periodic/" + std::to_string(k) + ": periodic axes" + later);
  // what the solver itself cannot run decomposed (WCSPH: particle shifting)
  sph::withDimension(sim, [&](auto& S) {
    // (periodic axes are reported above, at /domain/periodic)
    if (const std::string why = S.solver().decompositionProblem(); !why.empty() && why != "periodic axes")
      p.push_back("/" + s.solver + (why.find(':') != std::string::npos ? "/" : ": ") + why + later);
    const auto& P = S.particles();
    for (std::size_t i = 0; i < s.outputFields.size(); ++i) {
      bool scratch = false;
      for (const auto& f : P.scalarFields())
        scratch = scratch || (f->name == s.outputFields[i] && f->role == sph::FieldRole::Scratch);
      for (const auto& f : P.vectorFields())
        scratch = scratch || (f->name == s.outputFields[i] && f->role == sph::FieldRole::Scratch);
      if (scratch)
        p.push_back("/output/fields/" + std::to_string(i) + ": \"" + s.outputFields[i] +
                    "\" is a scratch array, not gathered" + later);
    }
  });
  return p;
}

std::string manifestName(const std::string& stem) {
  return stem + ".json";
}

std::string rankFileName(const std::string& stem, int r) {
  char b[32];
  std::snprintf(b, sizeof b, ".rank%04d.sphc", r);
  return stem + b;
}

struct Distributed::Impl {
  sph::SimulationBase* sim = nullptr;
  std::unique_ptr<sph::mpi::ZoltanDecomposition<2>> d2;
  std::unique_ptr<sph::mpi::ZoltanDecomposition<3>> d3;
};

namespace {

constexpr const char* kManifestFormat = "sphkit MPI checkpoint";
constexpr unsigned kManifestVersion = 1;

std::string broadcast(std::string s, int root) {
  unsigned long long n = s.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, root, MPI_COMM_WORLD);
  s.resize(static_cast<std::size_t>(n));
  if (n > 0) MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, root, MPI_COMM_WORLD);
  return s;
}

/// Appends the particles of `src` (every State array) to `dst`, which has the same arrays.
template <int D>
void append(sph::ParticleSet<D>& dst, const sph::ParticleSet<D>& src) {
  std::vector<std::pair<const char*, std::size_t>> from;
  src.forEachField(
      [&](const char*, const auto& v) { from.emplace_back(reinterpret_cast<const char*>(v.data()), sizeof(v[0])); });
  const std::size_t base = dst.size(), n = src.size();
  dst.resize(base + n);
  std::size_t f = 0;
  dst.forEachField([&](const char*, auto& v) {
    std::memcpy(reinterpret_cast<char*>(v.data() + base), from[f].first, n * from[f].second);
    ++f;
  });
  dst.setNextId(std::max(dst.nextId(), src.nextId()));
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
    const sph::ParticleSet<D> all = [&] {
      if constexpr (D == 2)
        return impl_->d2->gather(s.particles());
      else
        return impl_->d3->gather(s.particles());
    }();
    if (rank() != 0) return sph::FrameData{};
    return sph::frameOf(all, s.time(), sim.scene().outputFields);
  });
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
    nlohmann::json files = nlohmann::json::array();
    unsigned long long total = 0;
    for (int r = 0; r < size(); ++r) {
      files.push_back({{"file", rankFileName(stem, r)}, {"particles", counts[static_cast<std::size_t>(r)]}});
      total += counts[static_cast<std::size_t>(r)];
    }
    const nlohmann::json j = {{"format", kManifestFormat},
                              {"version", kManifestVersion},
                              {"scene", sim.scene().name},
                              {"dimension", sim.dimension()},
                              {"ranks", size()},
                              {"time", sim.time()},
                              {"step", sim.stepCount()},
                              {"particles", total},
                              {"files", files}};
    try {
      sph::writeFileAtomic(manifest, j.dump(2) + "\n");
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
  // rank 0 reads and checks the manifest; every rank gets its text (or, for a serial
  // checkpoint, which every rank reads itself, only its magic)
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
  std::vector<std::string> files;
  std::vector<unsigned long long> counts;
  double time = 0;
  unsigned long long step = 0, total = 0;
  const bool serial = text == kMagic;
  if (serial) files.push_back(manifest.filename().string());
  if (!serial) {
    try {
      const auto j = nlohmann::json::parse(text);
      // a member of an object, with the JSON path of what is wrong
      auto at = [](const nlohmann::json& o, const std::string& path, const char* key) -> const nlohmann::json& {
        if (!o.is_object() || !o.contains(key)) throw std::runtime_error(path + "/" + key + ": missing");
        return o[key];
      };
      auto count = [&](const nlohmann::json& o, const std::string& path, const char* key) {
        const auto& v = at(o, path, key);
        if (!v.is_number_unsigned()) throw std::runtime_error(path + "/" + key + ": not a count, " + v.dump());
        return v.get<unsigned long long>();
      };
      if (!j.is_object() || j.value("format", nlohmann::json()) != kManifestFormat)
        throw std::runtime_error("/format: not \"" + std::string(kManifestFormat) + "\"; under MPI, --resume takes " +
                                 "the manifest checkpoint_NNNNNN.json of an MPI run or a serial checkpoint (.sphc)");
      if (count(j, "", "version") != kManifestVersion)
        throw std::runtime_error("/version: manifest version " + j["version"].dump() + " is not supported (this " +
                                 "sphkit reads version " + std::to_string(kManifestVersion) + ")");
      const unsigned long long ranks = count(j, "", "ranks");
      if (!at(j, "", "time").is_number()) throw std::runtime_error("/time: not a number");
      time = j["time"].get<double>();
      step = count(j, "", "step");
      total = count(j, "", "particles");
      const auto& list = at(j, "", "files");
      if (!list.is_array() || list.size() != ranks)
        throw std::runtime_error("/files: not a list of " + std::to_string(ranks) + " files (/ranks)");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string path = "/files/" + std::to_string(i);
        const auto& name = at(list[i], path, "file");
        if (!name.is_string() || name.get<std::string>().empty() ||
            name.get<std::string>().find('/') != std::string::npos)
          throw std::runtime_error(path + "/file: " + name.dump() + " is not a file name in the manifest's folder");
        if (std::find(files.begin(), files.end(), name.get<std::string>()) != files.end())
          throw std::runtime_error(path + "/file: " + name.dump() + " is listed twice");
        files.push_back(name.get<std::string>());
        counts.push_back(count(list[i], path, "particles"));
      }
      if (ranks < 1) throw std::runtime_error("/ranks: 0");
    } catch (const std::exception& e) {
      return m + ": corrupt manifest (" + e.what() + ")";
    }
  }
  // rank r reads files r, r + size(), ...; a rank without a file reads the first one for the
  // run's state (clock, solver state, counters) and keeps none of its particles
  const std::filesystem::path dir = manifest.parent_path();
  std::string local;
  sph::withDimension(sim, [&](auto& s) {
    constexpr int D = std::decay_t<decltype(s)>::kDimension;
    try {
      sph::ParticleSet<D> mine;
      bool first = true;
      for (std::size_t f = static_cast<std::size_t>(rank()); f < files.size() || first;
           f += static_cast<std::size_t>(size())) {
        const bool keep = f < files.size();
        const std::filesystem::path file = dir / files[keep ? f : 0];
        sph::readCheckpoint(file, sim);
        if (serial) {
          // a whole run's particles (no emitters or sinks under MPI: ids 0 .. n-1), not the
          // rank file of an MPI checkpoint, which is in the same format
          const auto& P = s.particles();
          if (P.size() != P.nextId())
            throw sph::CheckpointError(file.string() + ": holds " + std::to_string(P.size()) + " of the run's " +
                                       std::to_string(P.nextId()) +
                                       " particles: the file of one rank of an MPI checkpoint? resume its manifest, "
                                       "checkpoint_NNNNNN.json");
          time = s.time(), step = s.stepCount(), total = P.size();
          counts.assign(1, total);
        }
        if (s.time() != time || s.stepCount() != step)
          throw sph::CheckpointError(file.string() + ": written at step " + std::to_string(s.stepCount()) +
                                     ", the manifest says step " + std::to_string(step) +
                                     " (a file of another checkpoint?)");
        if (keep && s.particles().size() != counts[f])
          throw sph::CheckpointError(file.string() + ": " + std::to_string(s.particles().size()) +
                                     " particles, the manifest says " + std::to_string(counts[f]));
        if (first) {
          mine = s.particles();
          if (!keep) mine.resize(0);
        } else {
          append(mine, s.particles());
        }
        first = false;
      }
      s.particles() = std::move(mine);
    } catch (const sph::CheckpointError& e) {
      local = e.what();
    }
  });
  if (std::string p = firstProblem(local); !p.empty()) return p;
  // the decomposition takes this rank's share; the first exchange partitions again
  const std::size_t global = impl_->d2 ? impl_->d2->adopt(static_cast<sph::Simulation<2>&>(sim).particles())
                                       : impl_->d3->adopt(static_cast<sph::Simulation<3>&>(sim).particles());
  if (global != total)
    return m + ": the ranks read " + std::to_string(global) + " particles, the manifest says " + std::to_string(total);
  return "";
}

}  // namespace sphkit::mpi
