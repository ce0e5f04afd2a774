#include "simulation_view.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "sph/scene/builtin_scenes.hpp"
#include "sph/scene/simulation.hpp"

namespace sph::viewer {

namespace {

template <int D>
glm::vec3 to3(const Vec<D>& v) {
  if constexpr (D == 2)
    return glm::vec3(static_cast<float>(v.x), static_cast<float>(v.y), 0.0f);
  else
    return glm::vec3(static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z));
}

template <int D>
Vec<D> fromVec3(const glm::vec3& v) {
  Vec<D> r;
  for (int k = 0; k < D; ++k) r[k] = static_cast<Real>(v[k]);
  return r;
}

/// Holds a bare solver with the same face as sph::Simulation (step + wcsph()).
template <int D>
struct BareSolver {
  std::unique_ptr<WcsphSolver<D>> solver;
  StepInfo step(double dtCap) {
    return solver->step(static_cast<Real>(std::min(dtCap, static_cast<double>(std::numeric_limits<Real>::max()))));
  }
  WcsphSolver<D>& wcsph() { return *solver; }
  const WcsphSolver<D>& wcsph() const { return *solver; }
};

/// The adapter for anything with step(dtCap) and wcsph(): a bare solver or a scene's Simulation.
template <int D, class Sim>
class SimulationViewImpl final : public SimulationView {
 public:
  SimulationViewImpl(std::function<std::unique_ptr<Sim>()> factory, std::string name)
      : factory_(std::move(factory)), name_(std::move(name)) {
    reset();
  }

  int dimension() const override { return D; }
  std::string name() const override { return name_; }

  void step(int n, double untilTime) override {
    for (int i = 0; i < n; ++i) {
      const double left = untilTime - s().time();
      if (left <= 1e-12) break;
      sim_->step(left);
    }
  }

  void reset() override {
    sim_ = factory_();
    if (!sim_) throw std::runtime_error("viewer: the scene factory returned nothing");
    s().initialize();
    // Spacing of the initial lattice, for drawing and for blocks added later.
    const auto& p = s().particles();
    Real spacing = 0;  // from the mean mass: m = rho0 dx^D
    if (!p.empty()) {
      double m = 0;
      for (Real mi : p.mass) m += mi;
      m /= static_cast<double>(p.size());
      spacing = static_cast<Real>(std::pow(m / s().params().restDensity, 1.0 / D));
    }
    if (!(spacing > 0)) spacing = s().params().supportRadius / 2;
    spacing_ = static_cast<float>(spacing);
  }

  double time() const override { return s().time(); }
  std::uint64_t stepCount() const override { return s().stepCount(); }
  std::size_t particleCount() const override { return s().particles().size(); }
  glm::vec3 boxMin() const override { return to3<D>(s().boundary().params().min); }
  glm::vec3 boxMax() const override { return to3<D>(s().boundary().params().max); }
  float spacing() const override { return spacing_; }
  float restDensity() const override { return static_cast<float>(s().params().restDensity); }
  const StageTimer& timings() const override { return s().timings(); }

  void gather(ColorField field, std::vector<glm::vec3>& positions, std::vector<float>& values) const override {
    const auto& p = s().particles();
    const std::size_t n = p.size();
    positions.resize(n);
    values.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      positions[i] = to3<D>(p.position[i]);
      switch (field) {
        case ColorField::Speed: values[i] = static_cast<float>(glm::length(p.velocity[i])); break;
        case ColorField::Density: values[i] = static_cast<float>(p.density[i]); break;
        case ColorField::Pressure: values[i] = static_cast<float>(p.pressure[i]); break;
        case ColorField::Id: values[i] = static_cast<float>(p.id[i]); break;
      }
    }
  }

  LiveParams params() const override {
    const auto& p = s().params();
    LiveParams l;
    l.stiffness = static_cast<float>(p.stiffness > 0 ? p.stiffness : s().stiffness());
    l.viscosity = static_cast<float>(p.viscosity);
    l.alpha = static_cast<float>(p.alpha);
    l.cflFactor = static_cast<float>(p.cflFactor);
    l.gravity = to3<D>(p.gravity);
    return l;
  }

  void setParams(const LiveParams& l) override {
    auto p = s().params();
    p.stiffness = static_cast<Real>(l.stiffness);
    p.viscosity = static_cast<Real>(l.viscosity);
    p.alpha = static_cast<Real>(l.alpha);
    p.cflFactor = static_cast<Real>(l.cflFactor);
    p.gravity = fromVec3<D>(l.gravity);
    s().setParams(p);
  }

  std::size_t addBlock(const glm::vec3& center, int perSide) override {
    const Real dx = static_cast<Real>(spacing_);
    const Real half = dx * static_cast<Real>(perSide) / 2;
    const auto& box = s().boundary().params();
    Vec<D> c = fromVec3<D>(center), lo, hi;
    for (int k = 0; k < D; ++k) {
      // Keep the block half a spacing clear of the walls.
      const Real minC = box.min[k] + half + dx / 2, maxC = box.max[k] - half - dx / 2;
      if (minC > maxC) return 0;  // the box is too small for the block
      c[k] = std::clamp(c[k], minC, maxC);
      lo[k] = c[k] - half;
      hi[k] = c[k] + half;
    }
    return addFluidBox<D>(s().particles(), lo, hi, dx, s().params().restDensity);
  }

  std::size_t removeSphere(const glm::vec3& center, float radius) override {
    const Vec<D> c = fromVec3<D>(center);
    const Real r2 = static_cast<Real>(radius) * static_cast<Real>(radius);
    auto& p = s().particles();
    return p.removeIf([&](std::size_t i) { return lengthSquared<D>(p.position[i] - c) <= r2; });
  }

 private:
  WcsphSolver<D>& s() { return sim_->wcsph(); }
  const WcsphSolver<D>& s() const { return sim_->wcsph(); }

  std::function<std::unique_ptr<Sim>()> factory_;
  std::string name_;
  std::unique_ptr<Sim> sim_;
  float spacing_ = 0;
};

}  // namespace

template <int D>
std::unique_ptr<SimulationView> makeSolverView(std::function<std::unique_ptr<WcsphSolver<D>>()> factory,
                                               std::string name) {
  auto wrap = [f = std::move(factory)]() {
    auto b = std::make_unique<BareSolver<D>>();
    b->solver = f();
    if (!b->solver) b.reset();
    return b;
  };
  return std::make_unique<SimulationViewImpl<D, BareSolver<D>>>(wrap, std::move(name));
}

template std::unique_ptr<SimulationView> makeSolverView<2>(std::function<std::unique_ptr<WcsphSolver<2>>()>,
                                                           std::string);
template std::unique_ptr<SimulationView> makeSolverView<3>(std::function<std::unique_ptr<WcsphSolver<3>>()>,
                                                           std::string);

std::unique_ptr<WcsphSolver<3>> makeDamBreak3D(std::size_t particles) {
  // Tank 0.8 x 0.3 x 0.4 m; the water column fills x < 0.2 m, z < 0.2 m, the whole width.
  const Vec<3> tank(0.8f, 0.3f, 0.4f), column(0.2f, 0.3f, 0.2f);
  const double volume = static_cast<double>(column.x) * column.y * column.z;
  const Real dx = static_cast<Real>(std::cbrt(volume / static_cast<double>(std::max<std::size_t>(particles, 8))));
  WcsphParams<3> p;
  p.supportRadius = 2 * dx;
  BoxBoundaryParams<3> box;
  box.min = Vec<3>(0);
  box.max = tank;
  auto solver = std::make_unique<WcsphSolver<3>>(p, box);
  addFluidBox<3>(solver->particles(), Vec<3>(0), column, dx, p.restDensity);
  return solver;
}

std::unique_ptr<SimulationView> loadSimulationView(const std::filesystem::path& scene,
                                                   const std::vector<std::string>& overrides) {
  // Load once now, so a bad scene is reported before any window opens; reset() builds it again
  // from the scene description.
  AnySimulation first = scene.empty() ? defaultSimulation(overrides) : loadSimulation(scene, overrides);
  return std::visit(
      [&](auto& sim) -> std::unique_ptr<SimulationView> {
        using Sim = typename std::decay_t<decltype(sim)>::element_type;
        constexpr int D = std::is_same_v<Sim, Simulation<2>> ? 2 : 3;
        const SceneDesc desc = sim->scene();
        auto pending = std::make_shared<std::unique_ptr<Sim>>(std::move(sim));
        auto factory = [desc, pending]() -> std::unique_ptr<Sim> {
          if (*pending) return std::move(*pending);  // the first build, already made
          return std::make_unique<Sim>(desc);
        };
        std::string name = desc.name.empty() ? std::string("scene") : desc.name;
        if (scene.empty()) name += " (built-in default)";
        return std::make_unique<SimulationViewImpl<D, Sim>>(factory, name);
      },
      first);
}

}  // namespace sph::viewer
