// sphkit._core: the nanobind module under the Python package sphkit (python/sphkit, docs/python.md).
//
// It binds the runner (sph::SimulationBase) and nothing else: loading a scene, stepping along the
// frame schedule with the GIL released, the particle arrays as numpy views of the simulation's
// own memory, run-time particle edits, parameters through ParamRef, frames, checkpoints and the
// summary. The Python package adds the API's conveniences on top (python/sphkit/_simulation.py).
//
// Views never dangle. Each view's owner is a ViewToken that keeps the Python simulation alive
// and remembers the generation of the arrays it was taken from (ParticleSet::generation(), plus
// an epoch of this file's own). Before anything that may reallocate or shrink the arrays (adding
// or removing particles, a step of a scene with emitters or sinks) while views of the current
// arrays are alive, the arrays are moved into the "graveyard" of the views' epoch and the
// simulation continues on copies: the old views keep pointing at valid memory (holding the
// values from before the change) until the last of them is gone, and ViewToken::status() tells
// the Python side that they are stale, so that using one raises StaleViewError.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sph/io/atomic_file.hpp"
#include "sph/io/checkpoint.hpp"
#include "sph/parallel/parallel_for.hpp"
#include "sph/params/param.hpp"
#include "sph/scene/scene_loader.hpp"
#include "sph/scene/simulation.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace {

using sph::Real;

static_assert(sizeof(sph::Vec<2>) == 2 * sizeof(Real) && sizeof(sph::Vec<3>) == 3 * sizeof(Real),
              "particle vectors must be packed for the (N, D) numpy views");

/// Threads for the steps (0: the runtime's default, as `sphkit run` without --threads).
/// omp_set_num_threads is per calling thread, so each stepping thread applies it.
std::atomic<int> gThreads{0};

void applyThreads() {
  if (const int n = gThreads.load(); n > 0) sph::setNumThreads(n);
}

/// The arrays that views of one epoch point into, once they have been detached from the run.
struct Epoch {
  std::vector<std::shared_ptr<void>> graveyard;
};

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Throws the KeyboardInterrupt (or whatever a signal handler raised) at most every 0.1 s of
/// wall time; called between steps with the GIL released.
struct InterruptCheck {
  double last = now();
  void operator()() {
    const double t = now();
    if (t - last < 0.1) return;
    last = t;
    nb::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw nb::python_error();
  }
};

class PySimulation {
 public:
  explicit PySimulation(sph::AnySimulation sim) : sim_(std::move(sim)) {}

  /// The runner, unless a step is running in another thread.
  sph::SimulationBase& sim() {
    if (busy_)
      throw std::runtime_error(
          "the simulation is stepping in another thread: wait for that step (or run) to return first");
    return *sim_;
  }
  const sph::SimulationBase& base() const { return *sim_; }
  /// The runner without the check: for the thread that holds the Busy mark.
  sph::SimulationBase& raw() { return *sim_; }
  bool busy() const { return busy_; }
  std::uint64_t epochId() const { return epochId_; }
  const std::shared_ptr<Epoch>& epoch() const { return epoch_; }
  sph::RunStats& stats() { return stats_; }

  /// Moves the arrays that live views point into out of the run (see the top of this file).
  void detachViews() {
    if (epoch_.use_count() <= 1) return;  // no view of the current arrays is alive
    sph::withDimension(*sim_, [&](auto& s) {
      auto& P = s.particles();
      auto bury = [&](auto& v) {
        using V = std::decay_t<decltype(v)>;
        auto old = std::make_shared<V>(std::move(v));  // keeps the buffer the views point into
        v = *old;
        epoch_->graveyard.push_back(std::move(old));
      };
      P.forEachField([&](const char*, auto& v) { bury(v); });
      for (const auto& f : P.scalarFields())
        if (f->role == sph::FieldRole::Scratch) bury(f->data);
      for (const auto& f : P.vectorFields())
        if (f->role == sph::FieldRole::Scratch) bury(f->data);
    });
    epoch_ = std::make_shared<Epoch>();
    ++epochId_;
  }

  /// Before a step: emitters add (reallocate) and sinks remove (shrink) particles.
  void beforeSteps() {
    const auto& sc = sim_->scene();
    if (!sc.emitters.empty() || !sc.sinks.empty()) detachViews();
  }

  /// Marks the simulation as stepping while the GIL is released (other threads are refused).
  class Busy {
   public:
    explicit Busy(PySimulation& s) : s_(s) {
      s_.sim();  // refuses when another thread steps
      s_.busy_ = true;
    }
    ~Busy() { s_.busy_ = false; }
    Busy(const Busy&) = delete;
    Busy& operator=(const Busy&) = delete;

   private:
    PySimulation& s_;
  };

 private:
  sph::AnySimulation sim_;
  std::shared_ptr<Epoch> epoch_ = std::make_shared<Epoch>();
  std::uint64_t epochId_ = 0;
  bool busy_ = false;
  sph::RunStats stats_;
};

/// The owner of one numpy view: keeps the simulation alive and knows the arrays' generation.
struct ViewToken {
  nb::object owner;  ///< the Python _Simulation
  PySimulation* sim = nullptr;
  std::shared_ptr<Epoch> epoch;
  std::uint64_t epochId = 0, generation = 0;
  std::string name;
  std::uintptr_t lo = 0, hi = 0;  ///< the viewed bytes [lo, hi)

  /// 0: current; 1: stale (the arrays moved, were resized or permuted since); 2: the simulation
  /// is stepping in another thread.
  int status() const {
    if (sim->busy()) return 2;
    return sim->epochId() == epochId && sim->base().particleGeneration() == generation ? 0 : 1;
  }
};

const sph::FieldView& findField(const std::vector<sph::FieldView>& fields, const std::string& name) {
  for (const auto& f : fields)
    if (f.name == name) return f;
  std::string list;
  for (const auto& f : fields) list += (list.empty() ? "" : ", ") + f.name;
  throw nb::key_error(("no particle array \"" + name + "\" (arrays: " + list + ")").c_str());
}

bool writableField(const std::string& name) {
  return name == "position" || name == "velocity";
}

nb::object makeView(nb::handle self, const std::string& name) {
  PySimulation& s = nb::cast<PySimulation&>(self);
  const auto fields = s.sim().fields();
  const sph::FieldView& f = findField(fields, name);
  ViewToken t;
  t.owner = nb::borrow(self);
  t.sim = &s;
  t.epoch = s.epoch();
  t.epochId = s.epochId();
  t.generation = s.base().particleGeneration();
  t.name = name;
  const std::size_t elem = f.type == sph::FieldView::Type::U64 ? sizeof(std::uint64_t) : sizeof(Real);
  static std::uint64_t empty[1];  // numpy wants a pointer even for no particles
  void* data = f.data ? f.data : empty;
  t.lo = reinterpret_cast<std::uintptr_t>(data);
  t.hi = t.lo + f.count * static_cast<std::size_t>(f.components) * elem;
  nb::object token = nb::cast(std::move(t));
  const std::size_t shape[2] = {f.count, static_cast<std::size_t>(f.components)};
  const std::size_t ndim = f.components == 1 ? 1 : 2;
  nb::object array;
  if (f.type == sph::FieldView::Type::U64)
    array = nb::cast(nb::ndarray<nb::numpy, const std::uint64_t>(data, ndim, shape, token));
  else if (writableField(name))
    array = nb::cast(nb::ndarray<nb::numpy, Real>(data, ndim, shape, token));
  else
    array = nb::cast(nb::ndarray<nb::numpy, const Real>(data, ndim, shape, token));
  return nb::make_tuple(array, token);
}

// --- the schedule -----------------------------------------------------------------------------

/// Changes the end time and the frame rate; the frames already reached stay reached, none is
/// skipped: the next frame is the first of the new schedule after the last one reported.
void reschedule(sph::SimulationBase& s, double end, double fps) {
  if (!(std::isfinite(end) && end > 0))
    throw std::invalid_argument("end time: must be a time > 0 s, got " + sph::formatNumber(end));
  if (!(std::isfinite(fps) && fps >= 0))
    throw std::invalid_argument("fps: must be a frame rate >= 0 (0: only the last frame), got " +
                                sph::formatNumber(fps));
  if (const std::string why = sph::tooManyFrames(fps, end); !why.empty())
    throw std::invalid_argument("fps: " + sph::formatNumber(fps) + " frames per second " + why +
                                " (every frame time also shortens a step): use a longer interval");
  if (end == s.endTime() && fps == s.scene().fps) return;
  sph::RunProgress p = s.progress();
  const bool any = p.nextFrame > 0 && s.frameCount() > 0;
  const double last = any ? s.frameTime(std::min(p.nextFrame, s.frameCount()) - 1) : 0;
  s.setEndTime(end);
  s.setFps(fps);
  p.nextFrame = any ? s.framesReachedBy(last) : 0;
  s.setProgress(p);
}

/// What a Python run sees of the schedule: counts frames, stops after the first when asked.
class FrameObserver final : public sph::RunObserver {
 public:
  FrameObserver(sph::SimulationBase& sim, sph::RunStats& stats, bool stopAtFrame)
      : sim_(sim), stats_(stats), stopAtFrame_(stopAtFrame) {}
  void frame(std::uint64_t) override { ++frames_; }
  void stepped(const sph::StepInfo& info) override {
    ++stats_.steps;
    stats_.particleSteps += static_cast<double>(sim_.particleCount());
    last_ = info;
    interrupt_();
  }
  bool stopRequested() override { return stopAtFrame_ && frames_ > 0; }
  std::uint64_t frames() const { return frames_; }
  const sph::StepInfo& last() const { return last_; }

 private:
  sph::SimulationBase& sim_;
  sph::RunStats& stats_;
  bool stopAtFrame_;
  std::uint64_t frames_ = 0;
  sph::StepInfo last_;
  InterruptCheck interrupt_;
};

nb::dict stepInfoDict(const sph::StepInfo& i) {
  nb::dict d;
  d["dt"] = static_cast<double>(i.dt);
  d["max_speed"] = static_cast<double>(i.maxSpeed);
  d["max_density_error"] = static_cast<double>(i.maxCompression);
  d["mean_density_error"] = static_cast<double>(i.meanCompression);
  d["p99_density_error"] = static_cast<double>(i.p99Compression);
  return d;
}

// --- parameters -------------------------------------------------------------------------------

/// The name of a parameter as `--set` and the overrides spell it: "wcsph.stiffness",
/// "kernel.support_radius", "gravity".
std::string paramName(const sph::ParamRef& r, std::string_view solver) {
  const std::string key(r.info.key);
  if (r.info.section.empty()) return std::string(solver) + "." + key;
  if (r.info.section == ".") return key;
  return std::string(r.info.section) + "." + key;
}

std::string jsonPath(std::string name) {
  for (char& c : name)
    if (c == '.') c = '/';
  return "/" + name;
}

const char* kindName(sph::ParamRef::Kind k) {
  switch (k) {
    case sph::ParamRef::Kind::Number:
      return "number";
    case sph::ParamRef::Kind::Integer:
      return "integer";
    case sph::ParamRef::Kind::Boolean:
      return "boolean";
    case sph::ParamRef::Kind::Choice:
      return "choice";
    case sph::ParamRef::Kind::Vector:
      return "vector";
    case sph::ParamRef::Kind::Flags:
      return "flags";
  }
  return "";
}

/// A parameter held as Real, as the shortest decimal that reads back to it (0.02f gives 0.02,
/// not 0.019999999552965164): what the scene file said.
double shortest(double v) {
  if (!std::isfinite(v)) return v;
  char b[64];
  const auto res = std::to_chars(b, b + sizeof b, static_cast<Real>(v));
  return std::strtod(std::string(b, res.ptr).c_str(), nullptr);
}

nb::object paramValue(const sph::ParamRef& r) {
  using K = sph::ParamRef::Kind;
  switch (r.kind) {
    case K::Number:
      return nb::float_(shortest(r.number()));
    case K::Integer:
      return nb::int_(static_cast<long long>(r.number()));
    case K::Boolean:
      return nb::bool_(r.number() != 0);
    case K::Choice:
      return nb::str(r.choiceName().c_str());
    case K::Vector: {
      nb::list l;
      for (int c = 0; c < r.components; ++c) l.append(nb::float_(shortest(r.number(c))));
      return nb::tuple(l);
    }
    case K::Flags: {
      nb::list l;
      for (int c = 0; c < r.components; ++c) l.append(nb::bool_(r.number(c) != 0));
      return nb::tuple(l);
    }
  }
  return nb::none();
}

nb::dict paramDict(const sph::ParamRef& r, std::string_view solver) {
  nb::dict d;
  d["name"] = paramName(r, solver);
  d["kind"] = kindName(r.kind);
  d["value"] = paramValue(r);
  d["unit"] = std::string(r.info.unit);
  d["doc"] = std::string(r.info.doc);
  std::string range;
  const bool numeric = r.kind == sph::ParamRef::Kind::Number || r.kind == sph::ParamRef::Kind::Integer ||
                       r.kind == sph::ParamRef::Kind::Vector;
  if (numeric) {
    range = r.info.range.text();
    if (!r.info.rangeNote.empty()) range += " " + std::string(r.info.rangeNote);
  }
  d["range"] = range;
  d["low"] = numeric ? r.info.range.lo : std::numeric_limits<double>::quiet_NaN();
  d["high"] = numeric ? r.info.range.hi : std::numeric_limits<double>::quiet_NaN();
  d["live"] = r.info.live;
  d["components"] = r.components;
  nb::list choices;
  for (const auto& c : r.choices) choices.append(std::string(c.name));
  d["choices"] = choices;
  return d;
}

sph::ParamRef* findParam(std::vector<sph::ParamRef>& refs, const std::string& name, std::string_view solver) {
  for (auto& r : refs)
    if (paramName(r, solver) == name) return &r;
  return nullptr;
}

/// Sets a parameter between steps with the scene's rules: its range, then the solver's rules
/// between parameters (applyParams); on any problem nothing changes and ValueError says why.
void setParam(PySimulation& ps, const std::string& name, const std::vector<double>& numbers,
              const std::string& choice) {
  sph::SimulationBase& s = ps.sim();
  const std::string solver(s.solverName());
  auto refs = s.params();
  sph::ParamRef* r = findParam(refs, name, solver);
  if (!r) throw nb::key_error(("no parameter \"" + name + "\"").c_str());
  const std::string path = jsonPath(name);
  if (!r->info.live)
    throw nb::value_error((path +
                           ": cannot change during a run (the solver reads it once); pass it in the "
                           "overrides of sphkit.load, e.g. {\"" +
                           name + "\": ...}")
                              .c_str());
  std::vector<double> old;
  for (int c = 0; c < r->components; ++c) old.push_back(r->number(c));
  const std::string oldChoice = r->choiceName();
  auto restore = [&] {
    if (r->kind == sph::ParamRef::Kind::Choice)
      r->setChoice(oldChoice);
    else
      for (int c = 0; c < r->components; ++c) r->setNumber(old[static_cast<std::size_t>(c)], c);
  };
  std::string problem;
  if (r->kind == sph::ParamRef::Kind::Choice) {
    problem = r->setChoice(choice);
  } else {
    if (static_cast<int>(numbers.size()) != r->components)
      throw nb::value_error((path + ": needs " + std::to_string(r->components) + " value" +
                             (r->components == 1 ? "" : "s") + ", got " + std::to_string(numbers.size()))
                                .c_str());
    for (int c = 0; c < r->components && problem.empty(); ++c) {
      problem = r->setNumber(numbers[static_cast<std::size_t>(c)], c);
      if (!problem.empty() && r->components > 1) problem = "/" + std::to_string(c) + ": " + problem;
    }
  }
  if (!problem.empty()) {
    restore();
    throw nb::value_error((path + (problem[0] == '/' ? "" : ": ") + problem).c_str());
  }
  const auto rules = s.applyParams();
  if (!rules.empty()) {
    restore();
    s.applyParams();
    std::string msg = path + ": not accepted:";
    for (const auto& p : rules) msg += "\n  " + p;
    throw nb::value_error(msg.c_str());
  }
}

// --- loading ----------------------------------------------------------------------------------

PySimulation finishLoad(const sph::SceneDesc& desc, const std::string& resume) {
  sph::checkMemory(desc);
  sph::AnySimulation sim = sph::makeSimulation(desc);
  if (!resume.empty()) sph::readCheckpoint(resume, *sim);
  return PySimulation(std::move(sim));
}

PySimulation loadFile(const std::string& path, const std::vector<std::string>& overrides, const std::string& resume) {
  nb::gil_scoped_release nogil;
  return finishLoad(sph::loadSceneFile(path, overrides), resume);
}

PySimulation loadText(const std::string& text, const std::string& source, const std::vector<std::string>& overrides,
                      const std::string& resume) {
  nb::gil_scoped_release nogil;
  return finishLoad(sph::parseScene(text, source, overrides, "scene"), resume);
}

PySimulation loadDefault(const std::vector<std::string>& overrides, const std::string& resume) {
  nb::gil_scoped_release nogil;
  return finishLoad(sph::parseScene(sph::defaultSceneText(), "built-in default scene (scenes/dam_break_2d.json)",
                                    overrides, "dam_break_2d"),
                    resume);
}

// --- exceptions -------------------------------------------------------------------------------

/// Raises sphkit's own exception class `cls` (python/sphkit/_errors.py) with these arguments.
void raise(const char* cls, const nb::tuple& args) {
  nb::object type = nb::module_::import_("sphkit._errors").attr(cls);
  nb::object inst = type(*args);
  PyErr_SetObject(type.ptr(), inst.ptr());
}

void translate(const std::exception_ptr& p, void*) {
  try {
    std::rethrow_exception(p);
  } catch (const sph::SceneError& e) {
    raise("SceneError", nb::make_tuple(e.what(), e.problems));
  } catch (const sph::DivergenceError& e) {
    const bool one = !e.field.empty();
    raise("DivergenceError", nb::make_tuple(e.what(), e.stage, e.field, one ? nb::cast(e.particleIndex) : nb::none(),
                                            one ? nb::cast(e.particleId) : nb::none(), e.time, e.step));
  } catch (const sph::CheckpointError& e) {
    raise("CheckpointError", nb::make_tuple(e.what()));
  } catch (const sph::IoError& e) {
    PyErr_SetString(PyExc_OSError, e.what());
  }
}

}  // namespace

NB_MODULE(_core, m) {
  m.doc() =
      "The compiled part of sphkit: the runner of sphkit run bound with nanobind. Use the package sphkit "
      "(sphkit.load), not this module.";
  nb::register_exception_translator(translate);

  m.attr("version") = SPH_VERSION;
  m.attr("real_size") = sizeof(Real);
  m.attr("max_threads") = sph::kMaxThreads;
  m.def(
      "set_threads",
      [](int n) {
        gThreads = n > 0 ? n : 0;
        sph::setNumThreads(gThreads);
      },
      "n"_a, "Threads of the steps (as sphkit run --threads); 0: the default (OMP_NUM_THREADS or every core).");
  m.def(
      "threads",
      [] {
        applyThreads();
        return sph::numThreads();
      },
      "Threads the steps use.");
  m.def("hardware_threads", &sph::hardwareThreads, "Hardware threads of this machine.");
  m.def("load_file", &loadFile, "path"_a, "overrides"_a, "resume"_a,
        "Loads a scene file (SceneError), applies the overrides (--set strings), resumes from a checkpoint when "
        "given.");
  m.def("load_text", &loadText, "text"_a, "source"_a, "overrides"_a, "resume"_a, "The same from scene JSON text.");
  m.def("load_default", &loadDefault, "overrides"_a, "resume"_a,
        "The built-in default scene (scenes/dam_break_2d.json).");
  m.def(
      "default_scene_text", [] { return std::string(sph::defaultSceneText()); },
      "The text of the built-in default scene.");

  nb::class_<ViewToken>(m, "ViewToken", "Owner of one numpy view of a particle array (see sphkit.ParticleArray).")
      .def("status", &ViewToken::status, "0: current, 1: stale, 2: the simulation is stepping in another thread.")
      .def_ro("name", &ViewToken::name)
      .def_ro("generation", &ViewToken::generation)
      .def_ro("low", &ViewToken::lo, "First byte address of the viewed array.")
      .def_ro("high", &ViewToken::hi, "One past the last byte address of the viewed array.");

  nb::class_<PySimulation>(m, "Simulation", "A loaded scene: the runner of sphkit run (use sphkit.Simulation).")
      .def_prop_ro("dimension", [](PySimulation& s) { return s.sim().dimension(); })
      .def_prop_ro("time", [](PySimulation& s) { return s.sim().time(); })
      .def_prop_ro("step_count", [](PySimulation& s) { return s.sim().stepCount(); })
      .def_prop_ro("particle_count", [](PySimulation& s) { return s.sim().particleCount(); })
      .def_prop_ro("end_time", [](PySimulation& s) { return s.sim().endTime(); })
      .def_prop_ro("fps", [](PySimulation& s) { return s.sim().scene().fps; })
      .def_prop_ro("finished", [](PySimulation& s) { return s.sim().finished(); })
      .def_prop_ro("name", [](PySimulation& s) { return s.sim().scene().name; })
      .def_prop_ro("solver", [](PySimulation& s) { return std::string(s.sim().solverName()); })
      .def_prop_ro("resolved_scene", [](PySimulation& s) { return s.sim().scene().resolvedJson; })
      .def_prop_ro("output_fields", [](PySimulation& s) { return s.sim().scene().outputFields; })
      .def_prop_ro("lattice_particle_mass",
                   [](PySimulation& s) {
                     return sph::withDimension(s.sim(),
                                               [](auto& x) { return static_cast<double>(x.latticeParticleMass()); });
                   })
      .def_prop_ro("domain",
                   [](PySimulation& s) {
                     return sph::withDimension(s.sim(), [](auto& x) {
                       const auto& d = x.solver().domain();
                       std::vector<double> lo, hi;
                       for (int k = 0; k < x.dimension(); ++k) {
                         lo.push_back(static_cast<double>(d.min[k]));
                         hi.push_back(static_cast<double>(d.max[k]));
                       }
                       return std::make_pair(lo, hi);
                     });
                   })
      .def_prop_ro("generation", [](PySimulation& s) { return s.sim().particleGeneration(); })
      .def_prop_ro("epoch", &PySimulation::epochId)
      .def_prop_ro("busy", &PySimulation::busy)
      .def(
          "reschedule",
          [](PySimulation& s, double end, double fps) {
            if (!(std::isfinite(end) && end > 0)) throw nb::value_error("the end time must be > 0 s");
            if (!(std::isfinite(fps) && fps >= 0)) throw nb::value_error("the frame rate must be >= 0");
            reschedule(s.sim(), end, fps);
          },
          "end"_a, "fps"_a, "Sets the end time (s) and the frame rate (1/s); reached frames stay reached.")
      .def(
          "step",
          [](PySimulation& s, std::uint64_t n) {
            s.sim();
            s.beforeSteps();
            sph::StepInfo info;
            PySimulation::Busy busy(s);
            {
              nb::gil_scoped_release nogil;
              applyThreads();
              InterruptCheck interrupt;
              auto& st = s.stats();
              const double t0 = now();
              try {
                for (std::uint64_t i = 0; i < n; ++i) {
                  info = s.raw().advance();
                  ++st.steps;
                  st.particleSteps += static_cast<double>(s.base().particleCount());
                  if (i + 1 < n) interrupt();
                }
              } catch (...) {
                st.wallSeconds += now() - t0;
                throw;
              }
              st.wallSeconds += now() - t0;
            }
            return stepInfoDict(info);
          },
          "n"_a, "n steps along the schedule (GIL released); returns the last step's figures.")
      .def(
          "run",
          [](PySimulation& s, bool stopAtFrame) {
            sph::SimulationBase& sim = s.sim();
            // frames due now (frame 0 at the start) are reported before any step (the frames
            // reached are a prefix of the schedule: its times rise)
            sph::RunProgress p = sim.progress();
            const std::uint64_t reached = std::max(p.nextFrame, sim.framesReachedBy(sim.time()));
            const std::uint64_t due = reached - p.nextFrame;
            p.nextFrame = reached;
            sim.setProgress(p);
            if ((stopAtFrame && due > 0) || sim.finished()) return std::make_pair(due, sim.finished());
            s.beforeSteps();
            FrameObserver obs(sim, s.stats(), stopAtFrame);
            sph::RunStatus status;
            PySimulation::Busy busy(s);
            {
              nb::gil_scoped_release nogil;
              applyThreads();
              const double t0 = now();
              try {
                status = s.raw().run(&obs);
              } catch (...) {
                s.stats().wallSeconds += now() - t0;
                throw;
              }
              s.stats().wallSeconds += now() - t0;
            }
            return std::make_pair(due + obs.frames(), status == sph::RunStatus::Finished);
          },
          "stop_at_frame"_a,
          "Runs along the schedule to the end time (GIL released); with stop_at_frame, returns after the first frame "
          "reached. Returns (frames reached, finished).")
      .def(
          "fields",
          [](PySimulation& s) {
            std::vector<std::tuple<std::string, int, bool, bool, bool>> out;
            for (const auto& f : s.sim().fields())
              out.emplace_back(f.name, f.components, f.type == sph::FieldView::Type::U64, f.state,
                               writableField(f.name));
            return out;
          },
          "(name, components, is_id, is_state, writable) of every particle array.")
      .def("view", &makeView, "name"_a, "(a numpy view of a particle array, its owner: a ViewToken).")
      .def(
          "address",
          [](PySimulation& s, const std::string& name) {
            const auto fields = s.sim().fields();
            return reinterpret_cast<std::uintptr_t>(findField(fields, name).data);
          },
          "name"_a, "Address of a particle array's first value in the simulation's memory.")
      .def(
          "add_particles",
          [](PySimulation& s, nb::ndarray<const Real, nb::ndim<2>, nb::c_contig, nb::device::cpu> x,
             nb::ndarray<const Real, nb::ndim<2>, nb::c_contig, nb::device::cpu> v) {
            s.sim();
            const std::span<const Real> xs(x.data(), x.size()), vs(v.data(), v.size());
            if (x.shape(1) != static_cast<std::size_t>(s.base().dimension()) || x.shape(0) != v.shape(0) ||
                v.shape(1) != x.shape(1))
              throw nb::value_error("add_particles: position and velocity must both be (n, dimension) arrays");
            s.detachViews();
            return s.raw().addParticles(xs, vs);
          },
          "position"_a, "velocity"_a, "Adds particles (m, m/s); returns their ids.")
      .def(
          "remove_particles",
          [](PySimulation& s, const std::vector<std::uint64_t>& ids) {
            sph::SimulationBase& sim = s.sim();
            // check first, so that a refused call does not detach the views
            std::vector<sph::ParticleId> have;
            sph::withDimension(sim, [&](auto& x) { have = x.particles().id; });
            std::sort(have.begin(), have.end());
            for (auto id : ids)
              if (!std::binary_search(have.begin(), have.end(), id))
                return sim.removeParticles(std::vector<sph::ParticleId>{id});  // throws, naming it
            s.detachViews();
            return s.raw().removeParticles(ids);
          },
          "ids"_a, "Removes the particles with these ids; returns how many.")
      .def(
          "write_frame",
          [](PySimulation& s, const std::string& path, const std::string& format) {
            sph::writeFrame(s.sim(), path, format);
            ++s.stats().frames;
            s.stats().outputDir = std::filesystem::absolute(path).parent_path().string();
          },
          "path"_a, "format"_a, "Writes one frame (vtk, ply or csv; '' : from the extension), atomically.")
      .def(
          "save_checkpoint", [](PySimulation& s, const std::string& path) { sph::writeCheckpoint(path, s.sim()); },
          "path"_a, "Writes a checkpoint (as sphkit run --checkpoint-every), atomically.")
      .def(
          "summary_json", [](PySimulation& s) { return sph::summaryJson(s.sim(), s.stats()); },
          "The summary of sphkit run --json, for the steps taken through this object.")
      .def(
          "params",
          [](PySimulation& s) {
            nb::list out;
            const std::string solver(s.sim().solverName());
            for (const auto& r : s.sim().params()) out.append(paramDict(r, solver));
            return out;
          },
          "Every parameter: name, kind, value, unit, doc, range, low, high, live, components, choices.")
      .def(
          "get_param",
          [](PySimulation& s, const std::string& name) {
            auto refs = s.sim().params();
            const sph::ParamRef* r = findParam(refs, name, s.sim().solverName());
            if (!r) throw nb::key_error(("no parameter \"" + name + "\"").c_str());
            return paramValue(*r);
          },
          "name"_a)
      .def("set_param", &setParam, "name"_a, "numbers"_a, "choice"_a,
           "Sets a live parameter (numbers: one per component; choice: a choice's name).")
      .def(
          "diagnostics",
          [](PySimulation& s) {
            std::vector<std::tuple<std::string, double, std::string, std::string>> out;
            for (const auto& d : s.sim().diagnostics()) out.emplace_back(d.key, d.value, d.unit, d.doc);
            return out;
          },
          "The solver's named figures: (key, value, unit, doc).")
      .def(
          "probes",
          [](PySimulation& s) {
            std::vector<std::string> names;
            for (const auto& p : s.sim().scene().probes) names.push_back(p.name);
            return std::make_pair(names, s.sim().probeSamples());
          },
          "The probe names and the samples so far (t first, one value per probe).")
      .def(
          "solid_forces",
          [](PySimulation& s) {
            std::vector<std::string> names{"t", "solid", "fx", "fy"};
            if (s.sim().dimension() == 3) names.insert(names.end(), {"fz", "tx", "ty"});
            names.push_back("tz");
            return std::make_pair(names, s.sim().solidForceSamples());
          },
          "The columns of solid_forces.csv and its rows so far (one per solid and frame).");
}
