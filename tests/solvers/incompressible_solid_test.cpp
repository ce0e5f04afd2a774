// The wall models of the incompressible solvers for solids (issue 12): the solids' boundary
// particles (the shell of SolidWalls, one support radius thick, on the fluid's lattice) as static
// samples of a lattice fluid particle's mass (Akinci et al. 2012), moving with a solid's
// prescribed motion, and the load on each solid as the reaction to what its samples do to the
// fluid.
//  - PBF: the samples in the density constraint, the solids as collision constraints for the
//    predicted and corrected positions, the load the reaction to the samples' displacements.
//  - DFSPH: the samples in the density sums and rates, carrying the pressure of Adami et al.
//    (2012) extrapolated from the fluid around them, the load the reaction to their pressure
//    force.
// Each test against a value worked out without the simulator: the weight of the water held, the
// distance a container moved, the velocity it moves at, rho0 g (H - y); and bitwise the same for
// 1 and 2 threads and across a checkpoint.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "../physics/physics_util.hpp"
#include "../unit/test_util.hpp"
#include "sph/parallel/parallel_for.hpp"

namespace sph {
namespace {

/// The scene overrides that select a solver.
std::vector<std::string> solverOverrides(const std::string& solver, std::vector<std::string> more = {}) {
  more.insert(more.begin(), {"solver=" + solver, "wcsph=null"});
  return more;
}

/// The mean force on solid 0 over the frames at t > t0 (the rows of solidForceSamples()).
std::pair<double, double> meanForce(const SimulationBase& s, double t0) {
  double fx = 0, fy = 0;
  int n = 0;
  for (const auto& r : s.solidForceSamples())
    if (r[0] > t0 + 1e-9 && r[1] == 0) fx += r[2], fy += r[3], ++n;
  return {n ? fx / n : NAN, n ? fy / n : NAN};
}

double meanIterations(const SimulationBase& s) {
  for (const auto& d : s.diagnostics())
    if (d.key == "mean_iterations" || d.key == "mean_density_iterations") return d.value;
  return NAN;
}

class IncompressibleSolids : public ::testing::TestWithParam<std::string> {};

/// The kinetic energy of water at rest, / (M g H), each solver's bound: PBF's measured 7.2e-5 in
/// the diamond below; DFSPH's resting columns jitter more (the lattice rearranges from about
/// 0.2 s, in the domain's mirror walls as in solids) and hold the bound of its column test
/// (dfsph_test.cpp) and of hydrostatic_test.cpp's box column, 1e-3.
double restingKineticBound(const std::string& solver) {
  return solver == "pbf" ? 1e-4 : 1e-3;
}
INSTANTIATE_TEST_SUITE_P(Solvers, IncompressibleSolids, ::testing::Values("pbf", "dfsph"));

// Water at rest in the 45-degree diamond container (a polygon, fluid inside; its edges on the
// lattice rows, see solid_wall_test.cpp) for 1 s: no particle is found inside the wall (the
// safety net never fires, every particle stays on the fluid side), the water stays at rest, and
// the container carries its weight M g (mean over the second half second).
// Measured (one thread):
//  - pbf: 0 pushbacks, min SDF 1.5e-7 m (particles at the free surface's corners slide down the
//    sloping walls onto them and are held there by the collision constraint, 1e-3 dx outside:
//    the samples repel only compressed fluid), kinetic energy 7.2e-5 M g H (a sloshing or
//    leaking column reads 1e-2), force (-0.12, -411.66) against M g = 411.67 N/m; 24.5
//    iterations a step on average (the start: 2 a step at rest).
//  - dfsph: 0 pushbacks, min SDF 2.6e-4 m, kinetic energy 3.2e-4 M g H, force (-0.09, -411.78);
//    36.6 density iterations a step.
TEST_P(IncompressibleSolids, WaterRestsInAPolygonContainerAndWeighsOnIt) {
  setNumThreads(1);
  auto s =
      test::simulationOf<2>(test::diamondContainerJson(), solverOverrides(GetParam(), {"output.fps=10", "time.end=1"}));
  const auto& P = s->particles();
  double M = 0;
  for (const auto m : P.mass) M += m;
  double minWall = INFINITY;
  const auto& solid = s->scene().solids[0].solid<2>();
  while (s->time() < 1.0 - 1e-9) {
    s->advance();
    for (const auto& x : P.position) minWall = std::min(minWall, static_cast<double>(solid.distance(x)));
  }
  const auto& solver = dynamic_cast<const SolverBase<2>&>(s->solver());
  double ke = 0, top = -INFINITY, low = INFINITY;
  for (std::size_t i = 0; i < P.size(); ++i) {
    ke += 0.5 * P.mass[i] * glm::dot(P.velocity[i], P.velocity[i]);
    top = std::max(top, double(P.position[i][1])), low = std::min(low, double(P.position[i][1]));
  }
  const auto [fx, fy] = meanForce(*s, 0.5);
  const double W = M * 9.81f, scale = W * (top - low);
  std::printf(
      "[ measured ] %s diamond container: %llu pushbacks, min SDF %.4g m, kinetic energy %.3g M g H, force "
      "(%.4g, %.5g) against M g = %.5g N/m, mean iterations %.2f\n",
      GetParam().c_str(), static_cast<unsigned long long>(solver.solidPushbacks()), minWall, ke / scale, fx, fy, W,
      meanIterations(*s));
  EXPECT_EQ(solver.solidPushbacks(), 0u);
  EXPECT_GE(minWall, 0.0);
  EXPECT_LT(ke, restingKineticBound(GetParam()) * scale);
  EXPECT_NEAR(fy, -W, 0.01 * W);
  EXPECT_NEAR(fx, 0.0, 0.01 * W);
  setNumThreads(0);
}

// The moving container of moving_solid_test.cpp (a box 0.3 x 0.4, fluid inside, 0.2 m/s along x
// for 0.5 s, the water started with its velocity): the water moves with it and is at rest
// relative to it (its mean velocity over the second half, dt-weighted over the steps: DFSPH's
// water jitters by +-0.005 m/s about it from 0.2 s), and the container carries its weight.
// Measured: pbf moved 0.09997 m, mean vx 0.19989 m/s, force (-0.19, -588.25) against
// M g = 588.09 N/m; dfsph moved 0.09992 m, mean vx 0.19966 m/s, force (-0.34, -589.87).
TEST_P(IncompressibleSolids, MovingContainerCarriesItsWaterAlong) {
  setNumThreads(1);
  auto s = test::simulationOf<2>(
      R"({"name": "moving_container", "dimension": 2, "domain": {"min": [0, 0], "max": [0.6, 0.5]},
    "particle_spacing": 0.01,
    "fluids": [{"min": [0, 0], "max": [0.6, 0.25], "velocity": [0.2, 0]}],
    "solids": [{"shape": "box", "min": [0.05, 0.05], "max": [0.35, 0.45], "inside": "fluid",
                "motion": {"translation": {"type": "constant", "velocity": [0.2, 0]}}}],
    "initial_pressure": "hydrostatic", "time": {"end": 0.5}, "output": {"fps": 20, "formats": []}})",
      solverOverrides(GetParam()));
  const auto& P = s->particles();
  ASSERT_EQ(P.size(), 30u * 20u);
  double M = 0, x0 = 0;
  for (std::size_t i = 0; i < P.size(); ++i) M += P.mass[i], x0 += double(P.mass[i]) * double(P.position[i][0]);
  x0 /= M;
  double vx = 0, late = 0;
  while (s->time() < 0.5 - 1e-9) {
    const double before = s->time();
    s->advance();
    if (before < 0.25 - 1e-9) continue;
    double v = 0;
    for (std::size_t i = 0; i < P.size(); ++i) v += double(P.mass[i]) * double(P.velocity[i][0]);
    vx += v / M * (s->time() - before), late += s->time() - before;
  }
  vx /= late;
  double x1 = 0;
  for (std::size_t i = 0; i < P.size(); ++i) x1 += double(P.mass[i]) * double(P.position[i][0]);
  x1 /= M;
  const auto [fx, fy] = meanForce(*s, 0.25);
  const double W = M * 9.81f;
  const auto& solver = dynamic_cast<const SolverBase<2>&>(s->solver());
  std::printf("[ measured ] %s moving container: moved %.5f m (0.1), mean vx %.5f m/s, force (%.4g, %.5g), M g %.5g\n",
              GetParam().c_str(), x1 - x0, vx, fx, fy, W);
  EXPECT_EQ(solver.solidPushbacks(), 0u);
  EXPECT_NEAR(x1 - x0, 0.1, 0.001);
  EXPECT_NEAR(vx, 0.2, 0.002);
  EXPECT_NEAR(fy, -W, 0.01 * W);
  EXPECT_NEAR(fx, 0.0, 0.01 * W);
  setNumThreads(0);
}

// A sloshing column in the rocking container of physics_util.hpp (a moving solid, so the samples
// move, push and load every step): 1 and 2 threads give the same bits, and a run resumed from a
// checkpoint continues bitwise (the safety net's counter is in the solver's state).
TEST_P(IncompressibleSolids, OneAndTwoThreadsAndAResumeGiveTheSameBits) {
  const auto options = solverOverrides(GetParam());
  const auto a = test::rockingContainerRun(1, 60, options), b = test::rockingContainerRun(2, 60, options);
  const auto& A = a->particles();
  const auto& B = b->particles();
  ASSERT_EQ(A.size(), B.size());
  EXPECT_EQ(0, std::memcmp(A.position.data(), B.position.data(), A.size() * sizeof(Vec<2>)));
  EXPECT_EQ(0, std::memcmp(A.velocity.data(), B.velocity.data(), A.size() * sizeof(Vec<2>)));
  const auto la = a->solver().solidLoads(), lb = b->solver().solidLoads();
  ASSERT_EQ(la.size(), 1u);
  ASSERT_EQ(lb.size(), 1u);
  EXPECT_EQ(0, std::memcmp(&la[0], &lb[0], sizeof la[0]));
  const auto [ref, res] = test::resumedRun<2>(test::rockingContainerJson(), options, GetParam() + "_solid", 30);
  const auto& R = ref->particles();
  const auto& S = res->particles();
  ASSERT_EQ(R.size(), S.size());
  EXPECT_EQ(ref->time(), res->time());
  EXPECT_EQ(0, std::memcmp(R.position.data(), S.position.data(), R.size() * sizeof(Vec<2>)));
  EXPECT_EQ(0, std::memcmp(R.velocity.data(), S.velocity.data(), R.size() * sizeof(Vec<2>)));
  EXPECT_EQ(dynamic_cast<const SolverBase<2>&>(ref->solver()).solidPushbacks(),
            dynamic_cast<const SolverBase<2>&>(res->solver()).solidPushbacks());
}

/// What a DFSPH column in a solid container reads over the last `window` seconds of `end`: the
/// profile of each particle's pressure averaged over the steps (by id, dt-weighted; one step's
/// fit moves with the particles' jitter), as a least-squares line through the particles below
/// the free-surface layers (deeper than 3 dx): slope / (-rho0 g) and its value at the lowest
/// particle over rho0 g (H - y) there, both 1 for p = rho0 g (H - y).
struct DfsphColumn {
  double slope = 0, bottom = 0, kinetic = 0, potentialScale = 0, minWall = INFINITY;
  std::uint64_t pushbacks = 0;
};
template <int D>
DfsphColumn runDfsphColumn(const std::string& json, const std::vector<std::string>& extra, double H, double dx,
                           double end, double window) {
  auto s = test::simulationOf<D>(json, solverOverrides("dfsph", extra));
  const auto& P = s->particles();
  std::size_t slots = 0;
  for (const auto id : P.id) slots = std::max<std::size_t>(slots, id + 1);
  std::vector<double> sumP(slots, 0), sumY(slots, 0);
  double sumDt = 0;
  DfsphColumn r;
  const auto& solid = s->scene().solids[0].template solid<D>();
  while (s->time() < end - 1e-9) {
    const double before = s->time();
    s->step();
    for (const auto& x : P.position) r.minWall = std::min(r.minWall, static_cast<double>(solid.distance(x)));
    if (before < end - window) continue;
    const double dt = s->time() - before;
    for (std::size_t i = 0; i < P.size(); ++i)
      sumP[P.id[i]] += P.pressure[i] * dt, sumY[P.id[i]] += P.position[i][D - 1] * dt;
    sumDt += dt;
  }
  double sy = 0, sp = 0, syy = 0, syp = 0, bottom = INFINITY;
  int n = 0;
  for (const auto id : P.id) {
    const double y = sumY[id] / sumDt, p = sumP[id] / sumDt;
    bottom = std::min(bottom, y);
    if (y > H - 3 * dx) continue;
    sy += y, sp += p, syy += y * y, syp += y * p, ++n;
  }
  const double slope = (n * syp - sy * sp) / (n * syy - sy * sy), intercept = (sp - slope * sy) / n;
  const double rho0g = 1000.0 * 9.81;
  r.slope = slope / -rho0g;
  r.bottom = (intercept + slope * bottom) / (rho0g * (H - bottom));
  for (std::size_t i = 0; i < P.size(); ++i) {
    r.kinetic += 0.5 * P.mass[i] * glm::dot(P.velocity[i], P.velocity[i]);
    r.potentialScale += P.mass[i] * 9.81 * (H - bottom);
  }
  r.pushbacks = dynamic_cast<const SolverBase<D>&>(s->solver()).solidPushbacks();
  return r;
}

/// The issue's no-leak criteria for a column at rest in a solid container: no particle crosses
/// the wall, the safety net never acts, the column stays at rest (the bound of
/// hydrostatic_test.cpp's box column: kinetic energy below 1e-3 M g H) and its pressure profile
/// is rho0 g (H - y) within 3 %.
void checkDfsphColumn(const char* what, const DfsphColumn& r, double dx) {
  std::printf(
      "[ measured ] dfsph %s: slope of the mean pressure / (-rho0 g) %.4f, at the lowest particle / rho0 g (H - y) "
      "%.4f, kinetic / (M g H) %.2e, min SDF %.3g dx, %llu pushbacks\n",
      what, r.slope, r.bottom, r.kinetic / r.potentialScale, r.minWall / dx,
      static_cast<unsigned long long>(r.pushbacks));
  EXPECT_GT(r.minWall, 0.0);
  EXPECT_EQ(r.pushbacks, 0u);
  EXPECT_LT(r.kinetic, 1e-3 * r.potentialScale);
  EXPECT_NEAR(r.slope, 1.0, 0.03);
  EXPECT_NEAR(r.bottom, 1.0, 0.03);
}

// DFSPH columns at rest for 1 s in solid containers, the profile averaged over the last 0.4 s:
// the diamond (a polygon), the 0.4 x 0.2 column in a 2D box solid and the 0.1 x 0.1 x 0.1 column
// in a 3D box solid (the containers of solid_wall_test.cpp). The same columns in the domain's
// mirror walls read (slope, bottom) 1.016, 1.014 (2D) and 0.992, 1.000 (3D).
TEST(DfsphSolids, ColumnsInSolidContainersHoldHydrostaticPressure) {
  setNumThreads(1);
  checkDfsphColumn("diamond", runDfsphColumn<2>(test::diamondContainerJson(), {}, 0.5, 0.01, 1.0, 0.4), 0.01);
  checkDfsphColumn("2D box",
                   runDfsphColumn<2>(test::diamondContainerJson(),
                                     {R"(solids.0={"shape": "box", "min": [0.3, 0.3], "max": [0.7, 0.9],
                                                   "inside": "fluid"})"},
                                     0.5, 0.01, 1.0, 0.4),
                   0.01);
  checkDfsphColumn(
      "3D box",
      runDfsphColumn<3>(
          R"({"name": "box_container", "dimension": 3, "domain": {"min": [0, 0, 0], "max": [0.18, 0.18, 0.2]},
    "particle_spacing": 0.01, "fluids": [{"min": [0, 0, 0], "max": [0.18, 0.18, 0.14]}],
    "solids": [{"shape": "box", "min": [0.04, 0.04, 0.04], "max": [0.14, 0.14, 0.2], "inside": "fluid"}],
    "initial_pressure": "hydrostatic", "time": {"end": 1000}, "output": {"fps": 0, "formats": []}})",
          {}, 0.14, 0.01, 1.0, 0.4),
      0.01);
  setNumThreads(0);
}

}  // namespace
}  // namespace sph
