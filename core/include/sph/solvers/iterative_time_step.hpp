#pragma once
// The time step of the iterative (incompressible) solvers, DFSPH and PBF: no sound speed bounds
// it, only the particles' motion. The CFL step
//
//   dt = lambda dx / max|v|,  clamped to [min_dt, max_dt]
//
// (lambda the common cfl_factor, dx the particle spacing; SPlisHSPlasH's cflMethod 1 with its
// factor 0.4 x diameter), optionally scaled by how hard the pressure solve had to work
// (`time_step: "iterations"`, in the manner of SPlisHSPlasH's cflMethod 2): a step that needed
// more than `iterations_high` iterations shrinks the next ones by 0.9, one that needed fewer
// than `iterations_low` lets them grow back by 1.1, never beyond the CFL step.
//
// A force bound caps both: dt <= force_factor sqrt(dx / max|a|), a the acceleration of the
// pressure-free forces (gravity, viscosity), i.e. in one step a resting particle falls at most
// force_factor^2 / 2 of a spacing. Measured with DFSPH on the resting 2D column of
// scenes/hydrostatic_2d.json (dx 5 mm, 2 s): g dt^2/dx = 0.0078 (dt 2 ms) holds the column
// (worst step's mean compression 0.10 %, max 1.6 %), 0.010 degrades it (0.26 %, 5.8 %), 0.018
// (3 ms) makes it boil (1.9 %, 61 %) and 0.049 (5 ms) blows up; the default 0.08 is g dt^2/dx =
// 0.0064.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sph/params/param.hpp"

namespace sph {

enum class TimeStepControl {
  Cfl,         ///< the CFL step
  Iterations,  ///< the CFL step scaled down while the pressure solve needs many iterations
};

inline constexpr Choice kTimeStepControlChoices[] = {{"cfl", static_cast<int>(TimeStepControl::Cfl)},
                                                     {"iterations", static_cast<int>(TimeStepControl::Iterations)}};

/// The time-step parameters of an iterative solver (keys in the solver's own section).
struct IterativeStepParams {
  Real minTimeStep = 1e-5f;  ///< s
  Real forceFactor = 0.08f;  ///< dt <= forceFactor sqrt(dx / max|a|)
  TimeStepControl control = TimeStepControl::Cfl;
  int iterationsHigh = 10;  ///< above: shrink dt (control "iterations")
  int iterationsLow = 4;    ///< below: let dt grow back

  void describe(ParamVisitor& v) {
    v.real({"min_dt", "s",
            "the adaptive step never goes below it (dt = cfl_factor x spacing / max|v|, clamped to "
            "[min_dt, /time/max_dt])",
            Range::positive()},
           minTimeStep);
    v.real({"force_factor", "",
            "dt <= force_factor x sqrt(spacing / max|a|), a the acceleration of gravity and "
            "viscosity (docs/solvers.md: larger steps let a resting column boil)",
            Range::positive()},
           forceFactor);
    v.enumeration({"time_step", "",
                   "cfl: the CFL step; iterations: the CFL step, shrunk by 0.9 after a step that "
                   "needed more than iterations_high pressure iterations, grown back by 1.1 after "
                   "one that needed fewer than iterations_low"},
                  control, kTimeStepControlChoices);
    v.integer({"iterations_high", "", "pressure iterations above which the next step shrinks (time_step iterations)",
               Range::atLeast(1)},
              iterationsHigh);
    v.integer({"iterations_low", "", "pressure iterations below which the next step grows back (time_step iterations)",
               Range::atLeast(0)},
              iterationsLow);
  }
  std::vector<std::string> crossProblems(Real maxTimeStep) const {
    std::vector<std::string> e;
    if (minTimeStep > maxTimeStep)
      e.push_back("min_dt: must be <= /time/max_dt (" + formatNumber(maxTimeStep) + "), got " +
                  formatNumber(minTimeStep));
    if (iterationsLow >= iterationsHigh)
      e.push_back("iterations_low: must be < iterations_high (" + std::to_string(iterationsHigh) + "), got " +
                  std::to_string(iterationsLow));
    return e;
  }
};

/// The CFL step lambda dx / vmax clamped to [minDt, maxDt] (maxDt when nothing moves).
inline Real cflTimeStep(Real lambda, Real spacing, Real vmax, Real minDt, Real maxDt) {
  const Real dt = vmax > 0 ? lambda * spacing / vmax : maxDt;
  return std::clamp(dt, minDt, maxDt);
}

/// The scale of the "iterations" control: updated after every pressure solve.
struct IterationScale {
  Real scale = 1;
  void update(const IterativeStepParams& p, int iterations) {
    if (p.control != TimeStepControl::Iterations) return;
    if (iterations > p.iterationsHigh)
      scale = std::max(Real(0.05), scale * Real(0.9));
    else if (iterations < p.iterationsLow)
      scale = std::min(Real(1), scale * Real(1.1));
  }
};

}  // namespace sph
