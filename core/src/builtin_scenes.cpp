#include "sph/scene/builtin_scenes.hpp"

#include <algorithm>
#include <cmath>

#include "sph/scene/fluid_block.hpp"

namespace sph {

std::unique_ptr<WcsphSolver<2>> makeDamBreak2D(const DamBreak2DOptions& o) {
  const double a = o.columnWidth;
  const double dx = a / o.particlesAcross;
  auto r = [](double v) { return static_cast<Real>(v); };
  WcsphParams<2> p;
  p.supportRadius = r(2 * dx);
  BoxBoundaryParams<2> box;
  box.min = Vec<2>(0, 0);
  box.max = Vec<2>(r(o.tankLength * a), r(o.tankHeight * a));
  auto solver = std::make_unique<WcsphSolver<2>>(p, box);
  addFluidBox<2>(solver->particles(), Vec<2>(0, 0), Vec<2>(r(a), r(2 * a)), r(dx), p.restDensity);
  solver->normalizeLatticeMass(r(dx));
  return solver;
}

template <int D>
std::unique_ptr<WcsphSolver<D>> makeHydrostaticColumn(Real width, Real height, Real spacing,
                                                      const WcsphParams<D>& params, WallSlip slip) {
  WcsphParams<D> p = params;
  if (!(p.supportRadius > 0)) p.supportRadius = 2 * spacing;
  BoxBoundaryParams<D> box;
  box.slip = slip;
  box.min = Vec<D>(0);
  box.max = Vec<D>(width);
  box.max[D - 1] = 1.5f * height;
  auto solver = std::make_unique<WcsphSolver<D>>(p, box);
  Vec<D> hi(width);
  hi[D - 1] = height;
  addFluidBox<D>(solver->particles(), Vec<D>(0), hi, spacing, p.restDensity);
  solver->normalizeLatticeMass(spacing);
  solver->applyHydrostaticInitialState(height);
  return solver;
}

template std::unique_ptr<WcsphSolver<2>> makeHydrostaticColumn<2>(Real, Real, Real, const WcsphParams<2>&, WallSlip);
template std::unique_ptr<WcsphSolver<3>> makeHydrostaticColumn<3>(Real, Real, Real, const WcsphParams<3>&, WallSlip);

}  // namespace sph

namespace sph {

template <int D>
std::unique_ptr<WcsphSolver<D>> makeBenchDamBreak(std::size_t particles) {
  const double n = std::max<double>(1.0, static_cast<double>(particles));
  const Real dx = static_cast<Real>(1.0 / std::round(std::pow(n, 1.0 / D)));
  WcsphParams<D> p;
  p.supportRadius = 2 * dx;
  p.equationOfState = EquationOfState::Tait;
  p.taitExponent = 7;
  p.stiffness = 7 * 50000.0f / p.restDensity;  // B = rho0 k / gamma = 50,000 Pa
  p.viscosity = 1e-6f;
  // The peer's fixed dt = 5e-4 s, shortened where the CFL bound 0.4 h / (c0 + sqrt(2 g H))
  // would be exceeded (fine resolutions): a fixed step above it is unstable.
  p.fixedTimeStep = std::min<Real>(5e-4f, 0.4f * p.supportRadius / (std::sqrt(p.stiffness) + std::sqrt(2 * 9.81f * 1.0f)));
  BoxBoundaryParams<D> box;
  Vec<D> lo(0), hi(1);
  if constexpr (D == 2) {
    box.min = Vec<2>(-2, 0);
    box.max = Vec<2>(2, 3);
    lo = Vec<2>(-1.95f, 0.05f);
    hi = Vec<2>(-0.95f, 1.05f);
  } else {
    box.min = Vec<3>(-2, 0, -0.75f);
    box.max = Vec<3>(2, 3, 0.75f);
    lo = Vec<3>(-1.95f, 0.05f, -0.5f);
    hi = Vec<3>(-0.95f, 1.05f, 0.5f);
  }
  auto solver = std::make_unique<WcsphSolver<D>>(p, box);
  addFluidBox<D>(solver->particles(), lo, hi, dx, p.restDensity);
  solver->normalizeLatticeMass(dx);
  return solver;
}

template std::unique_ptr<WcsphSolver<2>> makeBenchDamBreak<2>(std::size_t);
template std::unique_ptr<WcsphSolver<3>> makeBenchDamBreak<3>(std::size_t);

}  // namespace sph
