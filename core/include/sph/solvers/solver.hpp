#pragma once
// The small interface every pressure solver implements, so the command line, the viewer and
// the benchmarks drive any of them the same way. Solvers live in solvers/<name>/.
#include <array>
#include <chrono>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sph/boundary/box_boundary.hpp"
#include "sph/particles/particle_set.hpp"

namespace sph {

/// Thrown by step() when a stage produced NaN or infinity: names the stage, the field and the
/// particle, so a blow-up is reported where it starts instead of being integrated onwards.
class DivergenceError : public std::runtime_error {
 public:
  DivergenceError(std::string stage, std::string field, std::size_t index, ParticleId id, double time,
                  std::uint64_t step);
  std::string stage, field;
  std::size_t particleIndex;
  ParticleId particleId;
  double time;          ///< s, simulated time at the start of the failing step
  std::uint64_t step;   ///< number of the failing step (0-based)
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

/// What one call to step() did.
struct StepInfo {
  Real dt = 0;              ///< s, time step taken
  Real maxSpeed = 0;        ///< m/s, after the step
  Real maxCompression = 0;  ///< max over particles of (rho - rho0) / rho0 in this step (>= 0)
};

template <int D>
class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string_view name() const = 0;
  /// Checks parameters and prepares tables; called by the first step() if not before.
  virtual void initialize() = 0;
  /// Advances by one time step, no longer than dtCap seconds.
  virtual StepInfo step(Real dtCap = std::numeric_limits<Real>::infinity()) = 0;
  virtual ParticleSet<D>& particles() = 0;
  virtual const ParticleSet<D>& particles() const = 0;
  virtual const BoxBoundary<D>& boundary() const = 0;
  virtual double time() const = 0;
  virtual std::uint64_t stepCount() const = 0;
  virtual const StageTimer& timings() const = 0;
  /// Rest density, kg/m^3 (for density-error reports).
  virtual Real restDensity() const = 0;
};

}  // namespace sph
