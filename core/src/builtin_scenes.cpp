#include "sph/scene/builtin_scenes.hpp"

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
std::unique_ptr<WcsphSolver<D>> makeHydrostaticColumn(Real width, Real height, Real spacing) {
  WcsphParams<D> p;
  p.supportRadius = 2 * spacing;
  BoxBoundaryParams<D> box;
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

template std::unique_ptr<WcsphSolver<2>> makeHydrostaticColumn<2>(Real, Real, Real);
template std::unique_ptr<WcsphSolver<3>> makeHydrostaticColumn<3>(Real, Real, Real);

}  // namespace sph
