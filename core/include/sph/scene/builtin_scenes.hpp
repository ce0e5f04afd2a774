#pragma once
// Scenes built in code: the default the `sphkit` command runs without a scene file, and small
// setups for tests and benchmarks.
#include <memory>

#include "sph/solvers/wcsph/wcsph_solver.hpp"

namespace sph {

/// 2D dam break in the geometry of Martin & Moyce (1952), n^2 = 2: a water column of width a and
/// height 2a at the left wall of a tank 6a long and 4a high.
struct DamBreak2DOptions {
  double columnWidth = 0.05715;  ///< a, m (Martin & Moyce's experiment)
  int particlesAcross = 40;      ///< spacing = a / particlesAcross
  double tankLength = 6;         ///< in units of a
  double tankHeight = 4;         ///< in units of a
  double endTime = 1;            ///< s (used by the scene file and the command, not by the solver)
};

/// Lengths are computed in double and rounded once, as the scene loader does, so that this
/// solver and the one built from scenes/dam_break_2d.json (the command's default) hold the same
/// particles and parameters bit for bit (tests/cli checks it).

std::unique_ptr<WcsphSolver<2>> makeDamBreak2D(const DamBreak2DOptions& options = {});

/// A resting column of water of width w and height H (and depth w in 3D) filling the bottom
/// of a box of the same width; used to check hydrostatics. `params` sets the solver (its
/// support radius 0: 2 x spacing); `slip` the walls.
template <int D>
std::unique_ptr<WcsphSolver<D>> makeHydrostaticColumn(Real width, Real height, Real spacing,
                                                      const WcsphParams<D>& params = {},
                                                      WallSlip slip = WallSlip::FreeSlip);

}  // namespace sph

namespace sph {

/// The benchmark dam break of SPlisHSPlasH's comparison (shared/peers): a cube (3D) or square
/// (2D) of water, 1 m on a side, at the left end of a 4 x 3 (x 1.5) m box, spacing chosen so
/// the block holds about `particles` particles; support radius 2 spacing, Tait equation of state
/// with B = 50,000 Pa and gamma = 7 (k = gamma B / rho0), fixed dt = 5e-4 s (shorter where that
/// would break the CFL bound: above about 200k particles in 3D, 20k in 2D).
template <int D>
std::unique_ptr<WcsphSolver<D>> makeBenchDamBreak(std::size_t particles);

}  // namespace sph
