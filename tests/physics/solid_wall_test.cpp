// Static solids as walls (boundary/solid_walls.hpp, the Adami et al. 2012 wall model of the WCSPH
// solver): resting columns in containers that are solids, not the domain box.
//
// STATE (issue 12, branch solids2): the three column tests FAIL their pressure criterion, which
// is kept as reasoned (the box column's 5 %), not loosened. What the test reads is one snapshot at
// t = 1 s, and what it fails on is acoustic noise, not the hydrostatic profile:
//   At t = 1 s (dx = 0.01, defaults; slope / (-rho0 g), p(lowest) / rho0 g (H - y)):
//     2D diamond 1.082, 1.059 (first slice: 0.837, 0.920); 2D box solid 1.059, 1.041 (1.074,
//     1.060); 3D box solid 0.959, 0.947 (0.969, 0.949). No particle reached a wall (min SDF
//     0.045, 0.133, 0.225 dx; 0 pushbacks), kinetic / m g H ~ 1e-5.
//   The snapshot slope swings with the column's sound waves (period ~ 4H/c0 = 0.04 s). Sampled
//   at 400 fps (sphkit run --format csv, the fit of this test per frame), 0.9-1.0 s: 2D box
//   solid 0.96..1.10, diamond 0.87..1.14; the domain's mirror walls around the same 0.4 x 0.2
//   column 1.00..1.04. The pressure averaged per particle over 0.5-1.0 s meets the issue's 3 %:
//   2D box solid slope 1.023, p(lowest) 1.017 (mirror walls, same column: 1.019, 1.015);
//   diamond 1.005, 1.009; 3D box solid 1.003, 1.002 (mirror walls, same column: 0.992, 0.996;
//   200 fps, 0.9-1.0 s: 0.93..1.08 against 0.97..1.01). (The mirror-wall column of the same 0.4 x 0.2 size also misses
//   5 % at some instants: 1.064 at t = 1 s in a run with 1 fps output; hydrostatic_test.cpp's 0.2 x 0.2 column
//   reads 1.048.) So the walls give the right mean pressure; what is wrong is that they let the column ring 3-7 times
//   louder than the mirror walls, and the ringing grows over the first second (diamond before the density fix below:
//   0.93..1.10 at 0.5 s, 0.76..1.27 at 0.9-1.0 s). The density sum now counts a wall particle with particle i's mass
//   times the hydrostatic factor 1 + g.(x_w - x_i)/k (as the mirror ghosts carry it): it halves the ringing (box solid
//   0.86..1.19 -> 0.96..1.10, diamond 0.76..1.27 -> 0.87..1.14 at 0.9-1.0 s) and leaves the mean
//   as it was (1.022 -> 1.023, 1.005 -> 1.005). Not found yet: what excites the rest (the
//   slope already swings 0.93..1.06 in the first 0.1 s with the solids, 0.98..1.00 with mirror
//   walls, so the initial state is not the walls' equilibrium).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "../unit/test_util.hpp"
#include "physics_util.hpp"
#include "sph/parallel/parallel_for.hpp"

namespace sph {
namespace {

// 2D: a square turned by 45 degrees (a polygon container, fluid inside: a V below its middle) in
// a domain of 1 x 1, filled from a lattice block up to y = 0.5. 3D: a box container 0.1 x 0.1
// wide inside a larger domain, filled to 0.1 above its floor. Both are on the walls' lattice (the
// domain's corner plus multiples of dx), so fluid and walls start without a gap. The diamond's
// edges x +- y = c have c = (k + 1/2) dx: the lattice rows parallel to them lie at d = +-0.354 dx,
// +-1.06 dx, ..., so the walls' outermost row and the fluid's first row are the lattice continued,
// and a fluid particle at d < 0 would have closed half the gap to a wall row, which takes a
// pressure far beyond the column's. (On walls at other angles the lattice's staircase puts the
// outermost wall particles at varying depths, and particles in contact may rest slightly below
// d = 0 without passing any wall particle: measured in the report of issue 12's first slice.)
std::string diamondJson() {
  return R"({"name": "diamond", "dimension": 2, "domain": {"min": [0, 0], "max": [1, 1]},
    "particle_spacing": 0.01,
    "fluids": [{"min": [0.2, 0.2], "max": [0.8, 0.5]}],
    "solids": [{"shape": "polygon", "points": [[0.5, 0.295], [0.705, 0.5], [0.5, 0.705], [0.295, 0.5]],
                "inside": "fluid"}],
    "initial_pressure": "hydrostatic", "time": {"end": 1000}, "output": {"fps": 0, "formats": []}})";
}

// The same square given unturned and placed with a rotation of 45 degrees about its centre.
std::string rotatedSquareJson() {
  return R"({"name": "diamond", "dimension": 2, "domain": {"min": [0, 0], "max": [1, 1]},
    "particle_spacing": 0.01,
    "fluids": [{"min": [0.2, 0.2], "max": [0.8, 0.5]}],
    "solids": [{"shape": "polygon", "points": [[-0.1025, -0.1025], [0.1025, -0.1025], [0.1025, 0.1025], [-0.1025, 0.1025]],
                "scale": 1.4142135623730951, "rotation": {"angle": 45}, "translation": [0.5, 0.5], "inside": "fluid"}],
    "initial_pressure": "hydrostatic", "time": {"end": 1000}, "output": {"fps": 0, "formats": []}})";
}

std::string boxContainerJson() {
  return R"({"name": "box_container", "dimension": 3, "domain": {"min": [0, 0, 0], "max": [0.18, 0.18, 0.2]},
    "particle_spacing": 0.01,
    "fluids": [{"min": [0, 0, 0], "max": [0.18, 0.18, 0.14]}],
    "solids": [{"shape": "box", "min": [0.04, 0.04, 0.04], "max": [0.14, 0.14, 0.2], "inside": "fluid"}],
    "initial_pressure": "hydrostatic", "time": {"end": 1000}, "output": {"fps": 0, "formats": []}})";
}

/// The smallest signed distance of any particle to any solid.
template <int D>
double minWallDistance(const Simulation<D>& s) {
  const auto& P = s.particles();
  double m = INFINITY;
  for (const auto& sd : s.scene().solids)
    for (const auto& x : P.position) m = std::min(m, static_cast<double>(sd.template solid<D>().distance(x)));
  return m;
}

/// Runs the column for 1 s. `strictWall`: also require that no particle ever reached a solid's
/// surface (SDF > 0 throughout) and that the safety net never acted.
template <int D>
void checkColumnAtRest(Simulation<D>& s, double H0, double dx, bool strictWall) {
  const Real rho0 = 1000, g = 9.81f;
  // the free surface: the top of the initial fluid (hydrostatic start), flat in any container
  double top = -INFINITY;
  for (const auto& x : s.particles().position) top = std::max(top, static_cast<double>(x[D - 1]));
  const double H = top + dx / 2;
  EXPECT_NEAR(H, H0, 1e-6);
  const std::size_t n0 = s.particles().size();
  ASSERT_GT(n0, 100u);
  double minD = INFINITY;
  int steps = 0;
  while (s.time() < 1.0) {
    s.step();
    ++steps;
    minD = std::min(minD, minWallDistance(s));
  }
  const auto& solver = dynamic_cast<const SolverBase<D>&>(s.solver());
  if (strictWall) {
    // no particle ever crossed a wall, and the safety net never had to act
    EXPECT_GT(minD, 0.0) << "closest approach to a wall over " << steps << " steps";
    EXPECT_EQ(solver.solidPushbacks(), 0u);
  }
  // and whatever the net did, no particle is inside a solid or lost
  EXPECT_GE(minWallDistance(s), -1e-6 * dx);
  EXPECT_EQ(s.particles().size(), n0);
  const auto& P = s.particles();
  // the profile: a least-squares line through the particles below the free-surface layers has
  // slope -rho0 g and meets p = 0 at the surface
  double sy = 0, sp = 0, syy = 0, syp = 0, kinetic = 0, potentialScale = 0, bottom = INFINITY;
  int n = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    kinetic += 0.5 * P.mass[i] * glm::dot(P.velocity[i], P.velocity[i]);
    potentialScale += P.mass[i] * g * H;
    const double y = P.position[i][D - 1];
    bottom = std::min(bottom, y);
    if (y > H - 3 * dx) continue;
    sy += y, sp += P.pressure[i], syy += y * y, syp += y * P.pressure[i], ++n;
  }
  const double slope = (n * syp - sy * sp) / (n * syy - sy * sy);
  const double intercept = (sp - slope * sy) / n;
  const double surface = -intercept / slope;  // where the line reaches p = 0
  const double pBottom = intercept + slope * bottom;
  std::printf(
      "[ measured ] %dD: slope / (-rho0 g) = %.4f, p = 0 at y = %.4f (H = %.4f), p(lowest particle) / rho0 g "
      "(H - y) = %.4f, min wall distance %.3g dx, pushbacks %llu, kinetic / (m g H) = %.2e, %zu particles\n",
      D, slope / (-rho0 * g), surface, H, pBottom / (rho0 * g * (H - bottom)), minD / dx,
      static_cast<unsigned long long>(solver.solidPushbacks()), kinetic / potentialScale, P.size());
  // 5 %: the lattice error of the cubic spline at h = 2 dx, the same fluid discretisation as the
  // box column (hydrostatic_test.cpp: 1.048 in 2D, 0.991 in 3D with mirror walls); a leaky or
  // mis-extrapolated wall shows as a surface that sinks or a slope far off, not as a few percent.
  EXPECT_NEAR(slope / (-rho0 * g), 1.0, 0.05) << "dp/dy = " << slope;
  // the line at the lowest particle within 5 % of rho0 g (H - y): the box column's criterion for
  // its bottom (there p(0)); a wall that leaked or drained the column would lower it
  EXPECT_NEAR(pBottom / (rho0 * g * (H - bottom)), 1.0, 0.05) << "p at y = " << bottom << ": " << pBottom;
  // at rest: the same bound as the box column
  EXPECT_LT(kinetic, 1e-3 * potentialScale);
}

// 2D: a hydrostatic column in a tilted square container (a polygon) stays at rest, no particle
// reaches a wall, p = rho0 g (H - y).
TEST(SolidWallTest, ColumnInTiltedPolygonStaysAtRest2D) {
  setNumThreads(1);  // (any count gives the same result; one avoids spinning on a loaded machine)
  auto s = test::simulationOf<2>(diamondJson());
  // the surface y = 0.5 passes through the square's centre
  checkColumnAtRest<2>(*s, 0.5, 0.01, true);
  setNumThreads(0);
}

// The same column in an axis-aligned 2D box solid (walls on lattice faces, as the 3D box).
TEST(SolidWallTest, ColumnInBoxSolidStaysAtRest2D) {
  setNumThreads(1);
  auto s = test::simulationOf<2>(diamondJson(), {R"(solids.0={"shape": "box", "min": [0.3, 0.3], "max": [0.7, 0.9],
                                                      "inside": "fluid"})"});
  checkColumnAtRest<2>(*s, 0.5, 0.01, true);
  setNumThreads(0);
}

// The placement (scale, rotation, translation) gives the same solid as the corners written out.
TEST(SolidWallTest, PlacedPolygonEqualsWrittenCorners) {
  const auto a = test::simulationOf<2>(diamondJson()), b = test::simulationOf<2>(rotatedSquareJson());
  EXPECT_EQ(a->particles().size(), b->particles().size());
  const auto& sa = a->scene().solids[0].solid<2>();
  const auto& sb = b->scene().solids[0].solid<2>();
  for (const auto& x : a->particles().position) EXPECT_NEAR(sa.distance(x), sb.distance(x), 1e-5f);
}

// 3D: the same in a box solid (a container inside a larger domain).
TEST(SolidWallTest, ColumnInBoxSolidStaysAtRest3D) {
  setNumThreads(1);
  auto s = test::simulationOf<3>(boxContainerJson());
  checkColumnAtRest<3>(*s, 0.14, 0.01, true);
  setNumThreads(0);
}

// Bitwise the same state for 1 and 2 threads with a solid: every solid stage is a gather loop.
TEST(SolidWallTest, OneAndTwoThreadsGiveBitwiseSameStateWithSolid) {
  auto run = [](int threads) {
    setNumThreads(threads);
    auto s = test::simulationOf<2>(diamondJson());
    for (auto& v : s->particles().velocity) v[0] = 0.3f;  // moving, so every term is exercised
    for (int n = 0; n < 60; ++n) s->step();
    setNumThreads(0);
    return s->particles().position;
  };
  const auto a = run(1), b = run(2);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])), 0);
}

}  // namespace
}  // namespace sph
