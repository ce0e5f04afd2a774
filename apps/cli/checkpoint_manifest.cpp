#include "checkpoint_manifest.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "sph/io/atomic_file.hpp"
#include "sph/io/checkpoint.hpp"

namespace sphkit {

namespace {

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

std::string manifestName(const std::string& stem) {
  return stem + ".json";
}

std::string rankFileName(const std::string& stem, int r) {
  char b[32];
  std::snprintf(b, sizeof b, ".rank%04d.sphc", r);
  return stem + b;
}

std::string manifestText(const sph::SimulationBase& sim, const std::string& stem,
                         const std::vector<unsigned long long>& counts) {
  nlohmann::json files = nlohmann::json::array();
  unsigned long long total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    files.push_back({{"file", rankFileName(stem, static_cast<int>(r))}, {"particles", counts[r]}});
    total += counts[r];
  }
  const nlohmann::json j = {{"format", kManifestFormat},    {"version", kManifestVersion}, {"scene", sim.scene().name},
                            {"dimension", sim.dimension()}, {"ranks", counts.size()},      {"time", sim.time()},
                            {"step", sim.stepCount()},      {"particles", total},          {"files", files}};
  return j.dump(2) + "\n";
}

CheckpointManifest parseManifest(const std::string& text) {
  CheckpointManifest m;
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
    throw std::runtime_error("/format: not \"" + std::string(kManifestFormat) +
                             "\" (not the manifest of an MPI checkpoint, checkpoint_NNNNNN.json)");
  if (count(j, "", "version") != kManifestVersion)
    throw std::runtime_error("/version: manifest version " + j["version"].dump() + " is not supported (this " +
                             "sphkit reads version " + std::to_string(kManifestVersion) + ")");
  m.ranks = count(j, "", "ranks");
  if (!at(j, "", "time").is_number()) throw std::runtime_error("/time: not a number");
  m.time = j["time"].get<double>();
  m.step = count(j, "", "step");
  m.particles = count(j, "", "particles");
  const auto& list = at(j, "", "files");
  if (!list.is_array() || list.size() != m.ranks)
    throw std::runtime_error("/files: not a list of " + std::to_string(m.ranks) + " files (/ranks)");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "/files/" + std::to_string(i);
    const auto& name = at(list[i], path, "file");
    if (!name.is_string() || name.get<std::string>().empty() || name.get<std::string>().find('/') != std::string::npos)
      throw std::runtime_error(path + "/file: " + name.dump() + " is not a file name in the manifest's folder");
    if (std::find(m.files.begin(), m.files.end(), name.get<std::string>()) != m.files.end())
      throw std::runtime_error(path + "/file: " + name.dump() + " is listed twice");
    m.files.push_back(name.get<std::string>());
    m.counts.push_back(count(list[i], path, "particles"));
  }
  if (m.ranks < 1) throw std::runtime_error("/ranks: 0");
  return m;
}

void readShare(sph::SimulationBase& sim, const std::filesystem::path& dir, const CheckpointManifest& m,
               std::size_t first, std::size_t stride) {
  sph::withDimension(sim, [&](auto& s) {
    constexpr int D = std::decay_t<decltype(s)>::kDimension;
    sph::ParticleSet<D> mine;
    bool none = true;
    for (std::size_t f = first; f < m.files.size() || none; f += stride) {
      const bool keep = f < m.files.size();
      const std::filesystem::path file = dir / m.files[keep ? f : 0];
      sph::readCheckpoint(file, sim);
      if (s.time() != m.time || s.stepCount() != m.step)
        throw sph::CheckpointError(file.string() + ": written at step " + std::to_string(s.stepCount()) +
                                   ", the manifest says step " + std::to_string(m.step) +
                                   " (a file of another checkpoint?)");
      if (keep && s.particles().size() != m.counts[f])
        throw sph::CheckpointError(file.string() + ": " + std::to_string(s.particles().size()) +
                                   " particles, the manifest says " + std::to_string(m.counts[f]));
      if (none) {
        mine = s.particles();
        if (!keep) mine.resize(0);
      } else {
        append(mine, s.particles());
      }
      none = false;
    }
    s.particles() = std::move(mine);
  });
}

void readManifestCheckpoint(const std::filesystem::path& manifest, sph::SimulationBase& sim) {
  CheckpointManifest m;
  try {
    m = parseManifest(sph::readFile(manifest));
  } catch (const sph::IoError& e) {
    throw sph::CheckpointError(e.what());
  } catch (const std::exception& e) {
    throw sph::CheckpointError(manifest.string() + ": corrupt manifest (" + e.what() + ")");
  }
  readShare(sim, manifest.parent_path(), m, 0, 1);
  sph::withDimension(sim, [&](auto& s) {
    auto& P = s.particles();
    if (P.size() != m.particles)
      throw sph::CheckpointError(manifest.string() + ": the files hold " + std::to_string(P.size()) +
                                 " particles, the manifest says " + std::to_string(m.particles));
    if (!P.consistent())
      throw sph::CheckpointError(manifest.string() + ": corrupt checkpoint (the files share particle ids)");
    std::vector<std::uint32_t> order(P.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return P.id[a] < P.id[b]; });
    P.reorder(order);
  });
}

}  // namespace sphkit
