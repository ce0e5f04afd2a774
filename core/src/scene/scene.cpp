#include "sph/scene/scene.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sph/params/param.hpp"
#include "sph/scene/fluid_block.hpp"
#include "sph/scene/scene_loader.hpp"

namespace sph {

SceneError::SceneError(std::string what, std::vector<std::string> problems_)
    : std::runtime_error([&] {
        std::string m = std::move(what);
        for (const auto& p : problems_) m += "\n  " + p;
        return m;
      }()),
      problems(std::move(problems_)) {}

const SolverEntry& SceneDesc::solverEntry() const {
  const SolverEntry* e = findSolver(solver);
  if (!e) throw SceneError("unknown solver \"" + solver + "\" (known: " + knownSolverNames() + ")");
  return *e;
}

double SceneDesc::emittedSpeedBound() const {
  const auto D = static_cast<std::size_t>(dimension);
  double g2 = 0;
  for (std::size_t k = 0; k < D; ++k) g2 += double(common.gravity[k]) * double(common.gravity[k]);
  const double g = std::sqrt(g2);
  double fastest = 0;
  for (const auto& e : emitters) {
    double fall = 0;
    if (g > 0) {
      // height along up = -g / |g| above the domain's lowest corner along it
      double lowest = 0, at = 0;
      for (std::size_t k = 0; k < D; ++k) {
        const double up = -double(common.gravity[k]) / g;
        lowest += std::min(up * domainMin[k], up * domainMax[k]);
        at += up * e.position[k];
      }
      fall = std::max(0.0, at - lowest);
    }
    fastest = std::max(fastest, std::sqrt(e.speed * e.speed + 2 * g * fall));
  }
  return fastest;
}

double SceneDesc::number(const std::string& pointer) const {
  const auto j = nlohmann::json::parse(resolvedJson);
  const nlohmann::json::json_pointer ptr(pointer);
  if (!j.contains(ptr) || !j[ptr].is_number()) return std::numeric_limits<double>::quiet_NaN();
  return j[ptr].get<double>();
}

namespace {

template <int D>
std::size_t countSphere(const FluidBlockDesc& b) {
  std::size_t n = 0;
  forEachSpherePoint<D>(Vec<D>(0), static_cast<Real>(b.radius), static_cast<Real>(b.spacing),
                        [&](const Vec<D>&) { ++n; });
  return n;
}

/// A polygon's or mesh's points (forEachSolidPoint), or the lattice points of its bounds when
/// those are more than 2e8 (the memory check's estimate).
template <int D>
std::size_t countSolidShape(const SceneDesc& s, const FluidBlockDesc& b) {
  const Solid<D>* shape = b.solid<D>();
  if (!shape) return 0;
  const Aabb<D> a = shape->surfaceBounds();
  double cells = 1;
  for (int k = 0; k < D; ++k) cells *= (a.max[k] - a.min[k]) / b.spacing + 2;
  if (!(cells <= 2e8)) return static_cast<std::size_t>(std::min(cells, 1e18));
  Vec<D> origin;
  for (int k = 0; k < D; ++k) origin[k] = static_cast<Real>(s.domainMin[static_cast<std::size_t>(k)]);
  return forEachSolidPoint<D>(*shape, origin, static_cast<Real>(b.spacing), [](const Vec<D>&) {});
}

}  // namespace

std::vector<std::size_t> countBlockParticles(const SceneDesc& s) {
  std::vector<std::size_t> out;
  for (const auto& b : s.fluids) {
    double estimate = 1;
    if (b.shape == FluidBlockDesc::Shape::Solid) {
      out.push_back(s.dimension == 2 ? countSolidShape<2>(s, b) : countSolidShape<3>(s, b));
    } else if (b.shape == FluidBlockDesc::Shape::Box) {
      for (int k = 0; k < s.dimension; ++k) {
        const auto u = static_cast<std::size_t>(k);
        // the same float arithmetic as addFluidBox
        const Real lo = static_cast<Real>(b.min[u]), hi = static_cast<Real>(b.max[u]),
                   dx = static_cast<Real>(b.spacing);
        const double c = std::floor((hi - lo) / dx + Real(1e-4));
        estimate *= std::max(0.0, c);
      }
      out.push_back(estimate > 1e18 ? static_cast<std::size_t>(-1) : static_cast<std::size_t>(estimate));
    } else {
      const double r = b.radius / b.spacing;
      estimate = s.dimension == 2 ? M_PI * r * r : 4.0 / 3.0 * M_PI * r * r * r;
      if (estimate > 2e8)
        out.push_back(static_cast<std::size_t>(std::min(estimate, 1e18)));
      else
        out.push_back(s.dimension == 2 ? countSphere<2>(b) : countSphere<3>(b));
    }
  }
  return out;
}

std::size_t emitterLayerSize(const SceneDesc& s, const EmitterDesc& e) {
  const double r = e.radius / s.particleSpacing;
  if (r > 1e6) return static_cast<std::size_t>(-1);
  return s.dimension == 2
             ? nozzleLattice<2>(Vec<2>(0, 1), static_cast<Real>(e.radius), static_cast<Real>(s.particleSpacing)).size()
             : nozzleLattice<3>(Vec<3>(0, 0, 1), static_cast<Real>(e.radius), static_cast<Real>(s.particleSpacing))
                   .size();
}

std::size_t emitterTotalParticles(const SceneDesc& s, const EmitterDesc& e) {
  const double layer = static_cast<double>(emitterLayerSize(s, e));
  const double rate = e.rate > 0 ? e.rate : layer * e.speed / s.particleSpacing;
  const double duration = std::min(e.stop, s.endTime) - e.start;
  if (duration <= 0) return 0;
  const double layers = std::floor(duration * rate / layer) + 1;
  const double n = layers * layer;
  return n > 1e18 ? static_cast<std::size_t>(-1) : static_cast<std::size_t>(n);
}

double estimateMemoryBytes(int dimension, double particles) {
  // Per particle: the ParticleSet arrays (3 vectors, 3 scalars, a 64-bit id), the solver's
  // P/rho^2, the grid's keys and sorted indices, a reorder buffer for the largest field, and
  // vector growth headroom (x1.5); plus the largest output buffer (about 64 bytes a particle).
  const double fields = 3.0 * dimension * sizeof(Real) + 3.0 * sizeof(Real) + 8;
  const double perParticle = 1.5 * (fields + sizeof(Real) + 16 + dimension * sizeof(Real)) + 64;
  return particles * perParticle + 64.0 * 1024 * 1024;
}

double availableMemoryBytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024;
  const long pages = sysconf(_SC_AVPHYS_PAGES), size = sysconf(_SC_PAGESIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : 8e9;
}

void checkMemory(const SceneDesc& s, double available) {
  if (available <= 0) available = availableMemoryBytes();
  // the total, and the block or emitter that brings the most (the one to change)
  double n = 0, most = -1;
  std::string where = "/fluids";
  const auto count = [&](double c, const std::string& path) {
    n += c;
    if (c > most) most = c, where = path;
  };
  const auto blocks = countBlockParticles(s);
  for (std::size_t i = 0; i < blocks.size(); ++i) count(static_cast<double>(blocks[i]), "/fluids/" + std::to_string(i));
  for (std::size_t i = 0; i < s.emitters.size(); ++i)
    count(static_cast<double>(emitterTotalParticles(s, s.emitters[i])), "/emitters/" + std::to_string(i));
  const double need = estimateMemoryBytes(s.dimension, n);
  if (need > available) {
    std::ostringstream m;
    m.precision(3);
    m << where << ": too many particles: ";
    if (n >= 1e18)  // the counts saturate there
      m << "more than 1e18 particles";
    else
      m << n << " particles (" << most << " from " << where << ") need about " << need / 1e9 << " GB, but only "
        << available / 1e9 << " GB of memory are available";
    m << (where.rfind("/emitters", 0) == 0 ? " (use a larger spacing, or a lower rate, speed or radius)"
                                           : " (use a larger spacing)");
    throw SceneError(s.name + ": refused before building:", {m.str()});
  }
}

std::string tooManyFrames(double fps, double end) {
  if (!(std::isfinite(fps) && std::isfinite(end)) || !(fps * end > kMaxFrames)) return "";
  return "gives " + formatNumber(std::floor(fps * end) + 1) + " frames over " + formatNumber(end) + " s, more than " +
         std::to_string(static_cast<long long>(kMaxFrames));
}

}  // namespace sph
