#include "sph/io/checkpoint.hpp"

#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

#include "sph/io/atomic_file.hpp"

namespace sph {

namespace {

constexpr char kMagic[8] = {'S', 'P', 'H', 'K', 'C', 'K', 'P', 'T'};
constexpr std::size_t kHeaderSize = 8 + 4 * 4 + 8 + 8;

// FNV-1a 64 (offset basis 14695981039346656037). Versions up to 2 were written with the basis
// 1469598103934665603 (a digit short), which reading them still accepts.
constexpr std::uint64_t kFnvBasis = 14695981039346656037ull, kLegacyFnvBasis = 1469598103934665603ull;

std::uint64_t fnv1a(const char* p, std::size_t n, std::uint64_t basis = kFnvBasis) {
  std::uint64_t h = basis;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(p[i]);
    h *= 1099511628211ull;
  }
  return h;
}

template <class T>
void put(std::string& s, const T& v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

/// The scene as far as the physics goes: the resolved JSON without the end time, the output
/// settings, the name, the description and the MPI build's rebalancing threshold, which a
/// resumed run may change.
std::string physicsOf(const SceneDesc& scene) {
  auto j = nlohmann::json::parse(scene.resolvedJson);
  j.erase("output");
  j.erase("name");
  j.erase("description");
  if (j.contains("time")) j["time"].erase("end");
  if (j.contains("numerics")) j["numerics"].erase("rebalance_imbalance");
  return j.dump();
}

class Reader {
 public:
  Reader(const std::string& data, std::size_t pos, std::string file) : d_(data), pos_(pos), file_(std::move(file)) {}
  template <class T>
  T get(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, d_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  void need(std::size_t n, const char* what) const {
    if (n > d_.size() - pos_) throw CheckpointError(file_ + ": truncated checkpoint (ends inside " + what + ")");
  }
  std::string bytes(std::size_t n, const char* what) {
    need(n, what);
    std::string s = d_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  template <class T>
  void array(std::vector<T>& v, std::size_t n, const char* what) {
    // size check before allocating, so a corrupt count cannot ask for terabytes
    if (n > (d_.size() - pos_) / sizeof(T))
      throw CheckpointError(file_ + ": truncated checkpoint (ends inside " + what + ")");
    v.resize(n);
    std::memcpy(v.data(), d_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  std::size_t left() const { return d_.size() - pos_; }

 private:
  const std::string& d_;
  std::size_t pos_;
  std::string file_;
};

// The values per row of the scene's series: a probe sample (t and one per probe) and a solid-load
// row (t, solid, force, torque: SimulationBase::solidForceSamples); 0 without probes or solids.
std::size_t probeRowWidth(const SceneDesc& s) {
  return s.probes.empty() ? 0 : 1 + s.probes.size();
}
std::size_t loadRowWidth(const SceneDesc& s) {
  return s.solids.empty() ? 0 : (s.dimension == 2 ? 5 : 8);
}

template <class T>
bool allFinite(const std::vector<T>& v) {
  if constexpr (std::is_floating_point_v<T>) {
    for (const T& x : v)
      if (!std::isfinite(x)) return false;
  } else if constexpr (!std::is_integral_v<T>) {
    for (const T& x : v)
      for (int k = 0; k < T::length(); ++k)
        if (!std::isfinite(x[k])) return false;
  }
  return true;
}

template <int D>
void restore(const std::string& data, const std::string& file, std::uint32_t version, Simulation<D>& sim) {
  Reader r(data, kHeaderSize, file);
  const auto sceneLen = r.get<std::uint64_t>("the scene length");
  if (sceneLen > r.left()) throw CheckpointError(file + ": truncated checkpoint (ends inside the scene)");
  const std::string scene = r.bytes(static_cast<std::size_t>(sceneLen), "the scene");
  if (scene != physicsOf(sim.scene()))
    throw CheckpointError(file +
                          ": the checkpoint was written for a different scene (or different --set values) than \"" +
                          sim.scene().name + "\"; resume it with the scene and settings it was written with");
  const std::string solverName =
      r.bytes(static_cast<std::size_t>(r.get<std::uint64_t>("the solver name")), "the solver name");
  if (solverName != sim.solver().name())
    throw CheckpointError(file + ": the checkpoint is of solver \"" + solverName + "\", the scene's is \"" +
                          std::string(sim.solver().name()) + "\"");
  const auto stateLen = r.get<std::uint64_t>("the solver state");
  if (stateLen > r.left()) throw CheckpointError(file + ": truncated checkpoint (ends inside the solver state)");
  const std::string state = r.bytes(static_cast<std::size_t>(stateLen), "the solver state");
  const auto time = r.get<double>("the clock");
  const auto steps = r.get<std::uint64_t>("the clock");
  const auto nextId = r.get<std::uint64_t>("the particle ids");
  RunProgress progress;
  // (the frame count the run had reported; the schedule resumes from the clock instead, which
  // gives the same count unless the end time changed: a run that ended at 0.05 s, off the frame
  // grid, wrote that end as frame 2, and resumed to 0.1 s its frame 2 is the grid's 0.0667 s)
  (void)r.get<std::uint64_t>("the run counters");
  progress.checkpointsWritten = r.get<std::uint64_t>("the run counters");
  SimulationCounters c;
  const auto emitters = r.get<std::uint64_t>("the emitter counters");
  if (emitters != sim.scene().emitters.size())
    throw CheckpointError(file + ": the checkpoint has " + std::to_string(emitters) + " emitters, the scene " +
                          std::to_string(sim.scene().emitters.size()));
  for (std::uint64_t i = 0; i < emitters; ++i) c.layersEmitted.push_back(r.get<std::uint64_t>("the emitter counters"));
  c.particlesEmitted = r.get<std::uint64_t>("the emitter counters");
  c.particlesRemoved = r.get<std::uint64_t>("the emitter counters");
  c.maxCompression = r.get<double>("the run counters");
  c.maxMeanCompression = r.get<double>("the run counters");
  c.maxP99Compression = r.get<double>("the run counters");
  // the series so far (version 3 on; a version 2 checkpoint resumes them empty)
  SimulationBase::SeriesState series;
  if (version >= 3) {
    const auto rows = [&](std::vector<std::vector<double>>& out, std::size_t width, const char* what) {
      const auto count = r.get<std::uint64_t>(what);
      if (r.get<std::uint64_t>(what) != width)
        throw CheckpointError(file + ": corrupt checkpoint (" + what + " are not " + std::to_string(width) +
                              " values wide)");
      std::vector<double> all;
      if (width > 0 && count > r.left() / (width * sizeof(double)))
        throw CheckpointError(file + ": truncated checkpoint (ends inside " + what + ")");
      r.array(all, static_cast<std::size_t>(count * width), what);
      for (std::size_t i = 0; i < all.size(); i += width) out.emplace_back(all.begin() + i, all.begin() + i + width);
    };
    const auto& sc = sim.scene();
    rows(series.probeRows, probeRowWidth(sc), "the probe samples");
    rows(series.solidForceRows, loadRowWidth(sc), "the solid loads");
    const auto solids = r.get<std::uint64_t>("the solid loads");
    if (solids != 0 && solids != sc.solids.size())
      throw CheckpointError(file + ": corrupt checkpoint (loads of " + std::to_string(solids) +
                            " solids, the scene has " + std::to_string(sc.solids.size()) + ")");
    series.solidImpulse.resize(static_cast<std::size_t>(solids));
    for (auto& l : series.solidImpulse) {
      for (auto& v : l.force) v = r.get<double>("the solid loads");
      for (auto& v : l.torque) v = r.get<double>("the solid loads");
    }
    series.solidSpan = r.get<double>("the solid loads");
  }
  const auto n = r.get<std::uint64_t>("the particle count");
  // Into a copy of the simulation's set, so that its registered fields are there to fill.
  ParticleSet<D> P = sim.particles();
  if (n > r.left()) throw CheckpointError(file + ": truncated checkpoint (ends inside the particle data)");
  P.resize(static_cast<std::size_t>(n));
  bool finite = true;
  P.forEachField([&](const char* name, auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    const std::string stored = r.bytes(static_cast<std::size_t>(r.get<std::uint64_t>("a field name")), "a field name");
    if (stored != name)
      throw CheckpointError(file + ": the checkpoint's field \"" + stored + "\" is not the solver's \"" + name +
                            "\" (written by another version of the solver?)");
    if (r.get<std::uint64_t>("a field") != sizeof(T))
      throw CheckpointError(file + ": corrupt checkpoint (field " + stored + " has another element size)");
    r.array(v, static_cast<std::size_t>(n), name);
    finite = finite && allFinite(v);
  });
  if (r.left() != 0)
    throw CheckpointError(file + ": corrupt checkpoint (" + std::to_string(r.left()) + " unexpected bytes at the end)");
  P.setNextId(nextId);
  if (!finite || !P.consistent() || !std::isfinite(time) || time < 0)
    throw CheckpointError(file + ": corrupt checkpoint (inconsistent or non-finite particle data)");
  try {
    sim.solver().restoreState(state);
  } catch (const std::invalid_argument& e) {
    throw CheckpointError(file + ": corrupt checkpoint (" + e.what() + ")");
  }
  sim.particles() = std::move(P);
  sim.solver().setClock(time, steps);
  sim.setCounters(c);
  sim.setSeriesState(std::move(series));
  progress.nextFrame = sim.framesReachedBy(time);
  sim.setProgress(progress);
}

template <int D>
std::string encode(const Simulation<D>& sim) {
  std::string payload;
  const std::string scene = physicsOf(sim.scene());
  put<std::uint64_t>(payload, scene.size());
  payload += scene;
  const auto& solver = sim.solver();
  const std::string name(solver.name()), state = solver.saveState();
  put<std::uint64_t>(payload, name.size());
  payload += name;
  put<std::uint64_t>(payload, state.size());
  payload += state;
  put<double>(payload, solver.time());
  put<std::uint64_t>(payload, solver.stepCount());
  const auto& P = solver.particles();
  put<std::uint64_t>(payload, P.nextId());
  put<std::uint64_t>(payload, sim.progress().nextFrame);
  put<std::uint64_t>(payload, sim.progress().checkpointsWritten);
  const auto& c = sim.counters();
  put<std::uint64_t>(payload, c.layersEmitted.size());
  for (auto k : c.layersEmitted) put<std::uint64_t>(payload, k);
  put<std::uint64_t>(payload, c.particlesEmitted);
  put<std::uint64_t>(payload, c.particlesRemoved);
  put<double>(payload, c.maxCompression);
  put<double>(payload, c.maxMeanCompression);
  put<double>(payload, c.maxP99Compression);
  const auto series = sim.seriesState();
  const auto rows = [&](const std::vector<std::vector<double>>& v, std::size_t width) {
    put<std::uint64_t>(payload, v.size());
    put<std::uint64_t>(payload, width);
    for (const auto& row : v)
      for (double x : row) put<double>(payload, x);
  };
  rows(series.probeRows, probeRowWidth(sim.scene()));
  rows(series.solidForceRows, loadRowWidth(sim.scene()));
  put<std::uint64_t>(payload, series.solidImpulse.size());
  for (const auto& l : series.solidImpulse) {
    for (double v : l.force) put<double>(payload, v);
    for (double v : l.torque) put<double>(payload, v);
  }
  put<double>(payload, series.solidSpan);
  put<std::uint64_t>(payload, P.size());
  P.forEachField([&](const char* field, const auto& v) {
    const std::string fieldName(field);
    put<std::uint64_t>(payload, fieldName.size());
    payload += fieldName;
    put<std::uint64_t>(payload, sizeof(v[0]));
    payload.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0]));
  });
  std::string out(kMagic, 8);
  put<std::uint32_t>(out, kCheckpointVersion);
  put<std::uint32_t>(out, D);
  put<std::uint32_t>(out, sizeof(Real));
  put<std::uint32_t>(out, 0);
  put<std::uint64_t>(out, payload.size());
  put<std::uint64_t>(out, fnv1a(payload.data(), payload.size()));
  out += payload;
  return out;
}

}  // namespace

std::string encodeCheckpoint(const SimulationBase& sim) {
  return withDimension(sim, [](const auto& s) { return encode(s); });
}

void writeCheckpoint(const std::filesystem::path& file, const SimulationBase& sim) {
  writeFileAtomic(file, encodeCheckpoint(sim));
}

void readCheckpoint(const std::filesystem::path& file, SimulationBase& sim) {
  std::string data;
  try {
    data = readFile(file);
  } catch (const IoError& e) {
    throw CheckpointError(e.what());
  }
  const std::string f = file.string();
  if (data.size() < 8 || std::memcmp(data.data(), kMagic, 8) != 0)
    throw CheckpointError(f + ": not a sphkit checkpoint (bad magic)");
  Reader r(data, 8, f);
  const auto version = r.get<std::uint32_t>("the header");
  const auto dim = r.get<std::uint32_t>("the header");
  const auto realSize = r.get<std::uint32_t>("the header");
  r.get<std::uint32_t>("the header");
  const auto payload = r.get<std::uint64_t>("the header");
  const auto checksum = r.get<std::uint64_t>("the header");
  if (version < kOldestCheckpointVersion || version > kCheckpointVersion)
    throw CheckpointError(f + ": checkpoint version " + std::to_string(version) +
                          " is not supported (this sphkit reads versions " + std::to_string(kOldestCheckpointVersion) +
                          " to " + std::to_string(kCheckpointVersion) + ")");
  if (dim != 2 && dim != 3) throw CheckpointError(f + ": corrupt checkpoint (dimension " + std::to_string(dim) + ")");
  if (realSize != sizeof(Real))
    throw CheckpointError(f + ": the checkpoint stores " + std::to_string(realSize * 8) + "-bit reals, this sphkit " +
                          std::to_string(sizeof(Real) * 8) + "-bit (SPH_USE_DOUBLE)");
  if (payload != data.size() - kHeaderSize)
    throw CheckpointError(
        f + (payload > data.size() - kHeaderSize ? ": truncated checkpoint (" : ": corrupt checkpoint (") +
        std::to_string(data.size() - kHeaderSize) + " payload bytes, the header says " + std::to_string(payload) + ")");
  if (fnv1a(data.data() + kHeaderSize, data.size() - kHeaderSize, version >= 3 ? kFnvBasis : kLegacyFnvBasis) !=
      checksum)
    throw CheckpointError(f + ": corrupt checkpoint (checksum mismatch)");
  const int want = sim.dimension();
  if (static_cast<int>(dim) != want)
    throw CheckpointError(f + ": the checkpoint is " + std::to_string(dim) + "D, the scene " + std::to_string(want) +
                          "D");
  withDimension(sim, [&](auto& s) { restore(data, f, version, s); });
}

}  // namespace sph
