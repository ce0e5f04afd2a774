#include "sph/scene/builtin_scenes.hpp"

#include "sph/scene/fluid_block.hpp"

namespace sph {

std::unique_ptr<WcsphSolver<2>> makeDamBreak2D(const DamBreak2DOptions& o) {
  const Real a = o.columnWidth;
  const Real dx = a / static_cast<Real>(o.particlesAcross);
  WcsphParams<2> p;
  p.supportRadius = 2 * dx;
  BoxBoundaryParams<2> box;
  box.min = Vec<2>(0, 0);
  box.max = Vec<2>(o.tankLength * a, o.tankHeight * a);
  auto solver = std::make_unique<WcsphSolver<2>>(p, box);
  addFluidBox<2>(solver->particles(), Vec<2>(0, 0), Vec<2>(a, 2 * a), dx, p.restDensity);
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
  return solver;
}

template std::unique_ptr<WcsphSolver<2>> makeHydrostaticColumn<2>(Real, Real, Real);
template std::unique_ptr<WcsphSolver<3>> makeHydrostaticColumn<3>(Real, Real, Real);

}  // namespace sph
