#pragma once
// The interface every pressure solver implements, so the runner (scene/simulation.hpp), the
// command line, the viewer, the benchmarks and the bindings drive any of them the same way
// without knowing which one it is. Solvers live in solvers/<name>/ and are named in one table,
// solvers/registry.cpp; docs/adding-a-solver.md walks through adding one.
#include <chrono>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sph/boundary/domain.hpp"
#include "sph/boundary/solid_load.hpp"
#include "sph/params/param.hpp"
#include "sph/particles/particle_set.hpp"
#include "sph/solvers/common_params.hpp"
#include "sph/solvers/decomposition.hpp"

namespace sph {

/// Thrown by step() when a stage produced NaN or infinity (names the stage, the field and the
/// particle, so a blow-up is reported where it starts instead of being integrated onwards), or by
/// the runner when particles are flung out faster than the solver's speed limit.
class DivergenceError : public std::runtime_error {
 public:
  DivergenceError(std::string stage, std::string field, std::size_t index, ParticleId id, double time,
                  std::uint64_t step);
  /// A blow-up without one culprit field (e.g. "particles flung out (max speed ... )").
  DivergenceError(std::string stage, std::string reason, double time, std::uint64_t step);
  std::string stage, field;
  std::size_t particleIndex = 0;
  ParticleId particleId = 0;
  double time;         ///< s, simulated time of the failing step (its start for a stage failure)
  std::uint64_t step;  ///< number of the failing step (0-based)
};

/// A problem with a solver's setup found when it is initialised (an automatic choice that
/// cannot be made, a parameter that is out of range): `key` is the parameter's scene key in
/// the solver's section ("" for none), so the runner can report it with its JSON path; a key
/// starting with '/' is a JSON pointer into the whole scene ("/solids").
class SetupError : public std::invalid_argument {
 public:
  SetupError(std::string paramKey, const std::string& what)
      : std::invalid_argument(paramKey.empty() ? what : paramKey + ": " + what),
        key(std::move(paramKey)),
        message(what) {}
  /// Several problems, each "key: message" (a key that starts with '/' is a JSON pointer of the
  /// scene; another is the solver's own), `what` their summary.
  SetupError(const std::string& what, std::vector<std::string> list)
      : std::invalid_argument(what), message(what), problems(std::move(list)) {}
  std::string key, message;
  std::vector<std::string> problems;
};

/// Accumulated wall time per named stage.
class StageTimer {
 public:
  struct Entry {
    std::string name;
    double seconds = 0;
    std::uint64_t calls = 0;
  };
  std::size_t add(std::string name) {
    entries_.push_back({std::move(name), 0, 0});
    return entries_.size() - 1;
  }
  void record(std::size_t stage, double seconds) {
    entries_[stage].seconds += seconds;
    ++entries_[stage].calls;
  }
  const std::vector<Entry>& entries() const { return entries_; }
  double total() const {
    double t = 0;
    for (const auto& e : entries_) t += e.seconds;
    return t;
  }
  void reset() {
    for (auto& e : entries_) e.seconds = 0, e.calls = 0;
  }

 private:
  std::vector<Entry> entries_;
};

/// Times consecutive stages of one step: lap(stage) books the time since the previous lap.
class StageClock {
 public:
  explicit StageClock(StageTimer& t) : timer_(t), t0_(Clock::now()) {}
  void lap(std::size_t stage) {
    const auto t1 = Clock::now();
    timer_.record(stage, std::chrono::duration<double>(t1 - t0_).count());
    t0_ = t1;
  }

 private:
  using Clock = std::chrono::steady_clock;
  StageTimer& timer_;
  Clock::time_point t0_;
};

/// What one call to step() did.
struct StepInfo {
  Real dt = 0;        ///< s, time step taken
  Real maxSpeed = 0;  ///< m/s, after the step
  /// The density error of the step (solvers/density_error.hpp): over the particles of the
  /// step's density field, e_i = max(rho_i/rho0 - 1, 0): its maximum, mean and 99th percentile.
  Real maxCompression = 0;
  Real meanCompression = 0;
  Real p99Compression = 0;
};

/// A named figure a solver reports (the summary, `--json`, the viewer panel and `sphkit info`
/// show them without knowing the solver): "sound_speed" 14.8 "m/s".
struct Diagnostic {
  std::string key;  ///< machine name (JSON key of the summary)
  double value = 0;
  std::string unit;
  std::string doc;        ///< one line
  bool ofTheRun = false;  ///< a figure of the steps taken (0 before the first): `sphkit info` leaves it out
};

template <int D>
class Solver {
 public:
  virtual ~Solver() = default;
  /// The registry name ("wcsph"): the scene's `solver` value and the key of its section.
  virtual std::string_view name() const = 0;

  // --- setup ---
  /// Checks the parameters and the particles, resolves automatic choices; called by the first
  /// step() if not before. Throws SetupError.
  virtual void initialize() = 0;
  /// Divides the mass of particles [first, size()) by the kernel's lattice sum, so that a
  /// particle inside a block made on a lattice of this spacing sums to exactly rho0.
  virtual void normalizeLatticeMass(Real spacing, std::size_t first = 0) = 0;
  /// Starts the fluid at hydrostatic rest below a free surface at height `surface` (m, along
  /// -g), as the solver's equation of state needs it (calls initialize()).
  virtual void applyHydrostaticInitialState(Real surface) = 0;
  /// Density at which the solver holds gauge pressure p (its equation of state; rho0 for an
  /// incompressible solver), kg/m^3. Valid after initialize().
  virtual Real densityForPressure(Real p) const = 0;

  // --- stepping ---
  /// Advances by one time step, no longer than dtCap seconds.
  virtual StepInfo step(Real dtCap = std::numeric_limits<Real>::infinity()) = 0;
  /// m/s: a particle faster than this means the run has diverged (the runner stops it).
  virtual Real speedLimit() const = 0;
  /// The time step the current state allows (fixed or adaptive), s. Valid after initialize().
  virtual Real nextTimeStep() const = 0;

  // --- state ---
  virtual ParticleSet<D>& particles() = 0;
  virtual const ParticleSet<D>& particles() const = 0;
  virtual const Domain<D>& domain() const = 0;
  virtual const CommonParams& common() const = 0;
  virtual double time() const = 0;
  virtual std::uint64_t stepCount() const = 0;
  virtual void setClock(double time, std::uint64_t steps) = 0;
  /// Solver state that is not a particle field (resolved automatic choices, counters), for
  /// checkpoints: restoreState(saveState()) on a solver built from the same scene continues bit
  /// for bit. Throws std::invalid_argument on data it did not write.
  virtual std::string saveState() const = 0;
  virtual void restoreState(std::string_view data) = 0;

  // --- reporting ---
  virtual const StageTimer& timings() const = 0;
  virtual void resetTimings() = 0;
  /// Named figures of the current state and the last step.
  virtual std::vector<Diagnostic> diagnostics() const = 0;
  /// Mean number of neighbours per particle in the last neighbour search (the particle itself
  /// not counted).
  virtual double meanNeighbors() const = 0;
  /// The force and torque the fluid exerted on each solid in the last step, in the scene's order
  /// (the reaction to the boundary particles' pair forces on the fluid); empty without solids
  /// or before the first step.
  virtual std::vector<SolidLoad> solidLoads() const { return {}; }

  // --- domain decomposition (docs/mpi.md) ---
  /// Runs the following steps on this rank's share of the particles, with ghosts and reductions
  /// through `d` (which must outlive the solver's steps); nullptr detaches. Throws
  /// std::invalid_argument when the solver or its configuration does not support it.
  virtual void setDecomposition(Decomposition<D>* d) {
    if (d) throw std::invalid_argument("the " + std::string(name()) + " solver cannot run decomposed");
  }
  /// What keeps this solver's configuration from running decomposed ("" : nothing); solvers
  /// that support it override this (the default: not supported).
  virtual std::string decompositionProblem() const { return "the " + std::string(name()) + " solver"; }
  /// The decomposition attached (nullptr: none).
  virtual Decomposition<D>* decomposition() const { return nullptr; }
  /// Particles on all ranks (particles().size() without a decomposition).
  virtual std::size_t globalParticleCount() const { return particles().size(); }

  // --- parameters ---
  /// Visits the solver's parameters, common then its own (sections as in the scene). Values
  /// changed through the visitor take effect after paramsChanged().
  virtual void describeParams(ParamVisitor& v) = 0;
  /// Re-validates after a change through describeParams (viewer, Python); the next step
  /// re-initialises. Returns the problems ("key: ..."), empty when the change was accepted.
  virtual std::vector<std::string> paramsChanged() = 0;
};

}  // namespace sph
