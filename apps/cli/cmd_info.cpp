// sphkit info SCENE: what a scene would run (particles, h, masses, time step, memory) and
// whether it is valid; runs nothing.
#include <cmath>
#include <cstdio>
#include <memory>

#include <algorithm>
#include <span>
#include <string>
#include <type_traits>
#include "commands.hpp"
#include "scene_input.hpp"

#include "sph/math/vec.hpp"
#include "sph/scene/param_docs.hpp"
#include "sph/scene/scene_loader.hpp"
#include "sph/scene/simulation.hpp"
#include "sph/solvers/solver_base.hpp"

namespace sphkit {

namespace {

/// "a, b[, c]": the n components get(0), get(1), ... as formatNumber writes them.
template <class Get>
std::string components(int n, Get&& get) {
  std::string s;
  for (int k = 0; k < n; ++k) s += (k ? ", " : "") + sph::formatNumber(get(k));
  return s;
}

struct InfoOptions {
  std::string scene;
  std::vector<std::string> sets;
  bool params = false;
  int dimension = 3;
};

/// The key tables of the parameters (docs/scene-format.md holds the same rows).
int printParamTables(int dimension) {
  for (const auto& t : sph::sceneParamTables(dimension)) {
    std::printf("### %s\n\n%s", t.title.c_str(), sph::paramTableHeader().c_str());
    for (const auto& r : t.rows) std::printf("%s\n", r.c_str());
    std::printf("\n");
  }
  return kOk;
}

int info(const InfoOptions& o) {
  if (o.params) {
    // the table is of the defaults: a scene or --set would be silently ignored
    if (!o.scene.empty() || !o.sets.empty()) {
      error(
          "info --params prints every parameter's default and takes no scene or --set (--dimension 2 for a 2D "
          "scene's defaults); without --params, info describes a scene");
      return kBadInput;
    }
    return printParamTables(o.dimension);
  }
  auto scene = loadScene(o.scene, o.sets);
  if (!scene) {
    std::printf("validation            FAILED (see the problems above)\n");
    return kBadInput;
  }
  const auto& s = *scene;
  const int D = s.dimension;
  std::printf("scene                 %s (%dD)%s%s\n", s.name.c_str(), D, s.description.empty() ? "" : ": ",
              s.description.c_str());
  std::printf("domain                [");
  for (int k = 0; k < D; ++k) std::printf("%s%g", k ? ", " : "", s.domainMin[static_cast<std::size_t>(k)]);
  std::printf("] .. [");
  for (int k = 0; k < D; ++k) std::printf("%s%g", k ? ", " : "", s.domainMax[static_cast<std::size_t>(k)]);
  std::printf("] m\n");
  const auto counts = sph::countBlockParticles(s);
  double total = 0;
  for (std::size_t i = 0; i < s.fluids.size(); ++i) {
    const auto& b = s.fluids[i];
    // as Simulation builds it: rho0 dx^D over the lattice's kernel sum
    const sph::KernelType kt = s.common.kernel;
    const double sum = D == 2 ? sph::latticeDensitySum<2>(kt, s.common.supportRadius, sph::Real(b.spacing))
                              : sph::latticeDensitySum<3>(kt, s.common.supportRadius, sph::Real(b.spacing));
    const double mass = b.restDensity * std::pow(b.spacing, D) / sum;
    std::printf("fluid %-3zu             %zu particles (%s, spacing %g m, particle mass %.6g kg%s)\n", i, counts[i],
                b.shapeName.c_str(), b.spacing, mass, D == 2 ? " per m of depth" : "");
    if (!s.solids.empty() && s.blockParticlesInSolids[i] > 0)
      std::printf("  in solids           %zu particles start inside solids and are dropped\n",
                  s.blockParticlesInSolids[i]);
    total += static_cast<double>(counts[i]) - static_cast<double>(s.solids.empty() ? 0 : s.blockParticlesInSolids[i]);
  }
  for (std::size_t i = 0; i < s.solids.size(); ++i) {
    const auto& d = s.solids[i];
    const bool container = (D == 2 ? d.solid2->interior() : d.solid3->interior()) == sph::Interior::Fluid;
    const double enclosed = D == 2 ? d.solid2->enclosedVolume() : d.solid3->enclosedVolume();
    std::printf("solid %-3zu             %s%s%s, %s, enclosed %s %.6g m%s\n", i, d.shape.c_str(),
                d.file.empty() ? "" : " ", d.file.c_str(),
                container ? "container (fluid inside)" : "obstacle (fluid outside)", D == 2 ? "area" : "volume",
                enclosed, D == 2 ? "²" : "³");
    {
      // the surface's bounding box (a plane's is unbounded)
      auto bounds = [&]<int DD>(const sph::Solid<DD>& solid) {
        const auto bb = solid.surfaceBounds();
        if (!bb.bounded()) return std::string("unbounded (a plane)");
        return "[" + components(DD, [&](int k) { return bb.min[k]; }) + "] .. [" +
               components(DD, [&](int k) { return bb.max[k]; }) + "] m";
      };
      std::printf("  bounds              %s\n", (D == 2 ? bounds(*d.solid2) : bounds(*d.solid3)).c_str());
    }
    if (d.moves()) {
      auto kind = [](const sph::Signal& g) {
        using K = sph::Signal::Kind;
        return g.kind == K::Constant ? "constant" : g.kind == K::Sinusoid ? "sinusoid" : "keyframes";
      };
      std::string what;
      if (d.translation.active()) what += std::string("translation ") + kind(d.translation);
      if (d.rotation.active()) what += std::string(what.empty() ? "" : ", ") + "rotation " + kind(d.rotation);
      // a bound on the material's speed: from its bounds' farthest corner to the centre
      auto line = [&]<int DD>(const sph::Solid<DD>& solid) {
        const auto m = d.template motion<DD>();
        const auto bb = solid.surfaceBounds();
        double r = 0;
        for (int c = 0; c < (1 << DD); ++c) {
          double r2 = 0;
          for (int k = 0; k < DD; ++k) {
            const double x = (c >> k) & 1 ? bb.max[k] : bb.min[k];
            r2 += (x - m.center[static_cast<std::size_t>(k)]) * (x - m.center[static_cast<std::size_t>(k)]);
          }
          r = std::max(r, std::sqrt(r2));
        }
        const std::string c = components(DD, [&](int k) { return m.center[static_cast<std::size_t>(k)]; });
        std::printf("  motion              %s about [%s], wall speed up to %.4g m/s\n", what.c_str(), c.c_str(),
                    std::isfinite(r) ? m.maxSpeed(r) : m.maxSpeed(0));
      };
      if (D == 2)
        line(*d.solid2);
      else
        line(*d.solid3);
    }
  }
  double emitted = 0;
  for (std::size_t i = 0; i < s.emitters.size(); ++i) {
    const auto& e = s.emitters[i];
    const auto layer = sph::emitterLayerSize(s, e);
    const auto all = sph::emitterTotalParticles(s, e);
    const double rate = e.rate > 0 ? e.rate : static_cast<double>(layer) * e.speed / s.particleSpacing;
    std::printf(
        "emitter %-3zu           %zu particles per layer, %.6g particles/s, up to %zu particles from t = %g to %g s\n",
        i, layer, rate, all, e.start, std::min(e.stop, s.endTime));
    emitted += static_cast<double>(all);
  }
  std::printf("sinks                 %zu\n", s.sinks.size());
  std::printf("particles             %.0f at the start, at most %.0f\n", total, total + emitted);
  const double h = s.common.supportRadius;
  std::printf("support radius h      %g m (%.3g x spacing)\n", h, h / s.particleSpacing);
  std::printf("kernel                %s\n", std::string(sph::kernelName(s.common.kernel)).c_str());
  std::string axes;
  for (int k = 0; k < D; ++k)
    if (s.periodic[static_cast<std::size_t>(k)]) {
      if (!axes.empty()) axes += ", ";
      axes += "xyz"[k];
    }
  std::printf("walls                 %s%s%s\n",
              !s.walls.ghostWalls                     ? "reflective only (no ghosts)"
              : s.walls.slip == sph::WallSlip::NoSlip ? "no-slip"
                                                      : "free-slip",
              axes.empty() ? "" : "; periodic along ", axes.c_str());
  std::printf("solver                %s: %s\n", s.solver.c_str(), s.solverEntry().title.c_str());
  {
    // the solver's own parameters, as the scene resolved them
    struct Printer final : sph::ParamVisitor {
      void line(const sph::ParamInfo& i, const std::string& v) {
        std::printf("  %-19s %s%s%s\n", std::string(i.key).c_str(), v.c_str(), i.unit.empty() ? "" : " ",
                    std::string(i.unit).c_str());
      }
      void real(const sph::ParamInfo& i, sph::Real& v) override { line(i, sph::formatNumber(v)); }
      void integer(const sph::ParamInfo& i, int& v) override { line(i, std::to_string(v)); }
      void boolean(const sph::ParamInfo& i, bool& v) override { line(i, v ? "true" : "false"); }
      void choice(const sph::ParamInfo& i, int& v, std::span<const sph::Choice> c) override {
        line(i, std::string(sph::choiceName(c, v)));
      }
      void vector(const sph::ParamInfo& i, std::span<sph::Real, 3> v) override {
        std::string t;
        for (int k = 0; k < dimension(); ++k) t += (k ? ", " : "") + sph::formatNumber(v[static_cast<std::size_t>(k)]);
        line(i, "(" + t + ")");
      }
      void flags(const sph::ParamInfo&, std::span<bool, 3>) override {}
    } printer;
    printer.setDimension(D);
    auto params = s.solverParams->clone();
    params->describe(printer);
  }

  // Time step the solver would take at the start (builds the particles; steps nothing).
  const double need = sph::estimateMemoryBytes(D, total + emitted), avail = sph::availableMemoryBytes();
  std::printf("estimated memory      %.3g MB (available %.3g MB)\n", need / 1e6, avail / 1e6);
  try {
    sph::checkMemory(s, avail);
  } catch (const sph::SceneError& e) {
    error(e.what());
    std::printf("validation            FAILED: the particles would not fit in memory\n");
    return kBadInput;
  }
  try {
    auto sim = sph::makeSimulation(s);
    sph::withDimension(*sim, [&](auto& run) {
      auto& solver = run.solver();
      solver.initialize();
      for (const auto& d : solver.diagnostics()) {
        if (d.ofTheRun) continue;  // nothing has run: the run's summary reports those
        std::string label = d.key;
        std::replace(label.begin(), label.end(), '_', ' ');
        std::printf("%-21s %.4g %s (%s)\n", label.c_str(), d.value, d.unit.c_str(), d.doc.c_str());
      }
      // each solid's share of the boundary particles (its shell, and its mirror image beyond the
      // domain's walls where it is within h of one)
      constexpr int Dim = std::decay_t<decltype(run)>::kDimension;
      if (const auto* base = dynamic_cast<const sph::SolverBase<Dim>*>(&solver))
        for (std::size_t k = 0; k < base->solidWalls().countPerSolid().size(); ++k)
          std::printf("solid %-3zu boundary    %zu particles\n", k, base->solidWalls().countPerSolid()[k]);
      const double dt = solver.nextTimeStep();
      const bool fixed = s.common.fixedTimeStep > 0;
      std::printf("time step             %.4g s%s, about %.0f steps to t = %g s\n", dt,
                  fixed ? " (fixed)" : " (estimated at the start)", std::ceil(s.endTime / dt), s.endTime);
    });
  } catch (const sph::SceneError& e) {
    error(e.what());
    std::printf("validation            FAILED (see the problems above)\n");
    return kBadInput;
  } catch (const std::exception& e) {
    std::printf("validation            FAILED: %s\n", e.what());
    return kBadInput;
  }
  std::printf("output                %g fps", s.fps);
  for (const auto& f : s.formats) std::printf(" %s", f.c_str());
  std::printf("%s -> %s\n", s.formats.empty() ? " (no files)" : "",
              (s.outputFolder.empty() ? "out/" + s.name : s.outputFolder).c_str());
  std::printf("validation            ok\n");
  return kOk;
}

}  // namespace

Command addInfoCommand(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  auto* sub = app.add_subcommand("info", "Describe a scene and validate it; runs nothing");
  sub->add_option("scene", o->scene, "Scene file (JSON); default: the built-in 2D dam break");
  sub->add_option("--set", o->sets, "Override a scene key, e.g. --set wcsph.stiffness=2e5 (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub->add_flag("--params", o->params,
                "Print the table of every solver, kernel, time and wall parameter (key, unit, "
                "default, range, meaning) instead");
  sub->add_option("--dimension", o->dimension, "Dimension of the defaults --params shows")
      ->check(CLI::IsMember({2, 3}));
  return {sub, [o] { return info(*o); }};
}

}  // namespace sphkit
