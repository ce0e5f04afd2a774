// The loads the fluid exerts on solids (Solver::solidLoads, SimulationBase::solidForceSamples,
// `solid_forces.csv`; issue 12, item 5), each against a value worked out without them:
//  - the impulse on a container equals what the fluid's momentum balance leaves for it,
//    M g T - (P(T) - P(0)), to rounding: the fluid's own pair forces cancel in pairs, so only
//    gravity and the walls change its momentum (a sloshing run, every term at work);
//  - the rows of solid_forces.csv are means over their frame intervals: rows x intervals add up
//    to the same impulse;
//  - water at rest presses on its container with its weight, and with the torque of its weight
//    about the container's reference point, (x_G - c) x M g, x_G the water's centre of mass (an
//    asymmetric container, so the torque is not zero);
//  - a submerged obstacle feels Archimedes' buoyancy rho0 g A.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "physics_util.hpp"
#include "sph/boundary/solid_walls.hpp"
#include "sph/parallel/parallel_for.hpp"

namespace sph {
namespace {

// A container with a vertical left wall and a slanted right one (x - y = 0.205, on the lattice's
// diagonal as the diamond's edges), filled to y = 0.5: its water's centre of mass is not below the
// centre of its bounding box, so its weight has a torque about it.
std::string slantedContainerJson() {
  return R"({"name": "slanted", "dimension": 2, "domain": {"min": [0, 0], "max": [1, 1]},
    "particle_spacing": 0.01,
    "fluids": [{"min": [0.2, 0.2], "max": [0.9, 0.5]}],
    "solids": [{"shape": "polygon", "points": [[0.3, 0.3], [0.505, 0.3], [0.805, 0.6], [0.3, 0.6]],
                "inside": "fluid"}],
    "initial_pressure": "hydrostatic", "time": {"end": 0.6}, "output": {"fps": 20, "formats": []}})";
}

// A tank of mirror walls, 0.6 wide, filled to 0.5, with a box obstacle of 0.2 x 0.1 held under
// water (its faces on the lattice's cell faces).
std::string submergedBoxJson() {
  return R"({"name": "submerged", "dimension": 2, "domain": {"min": [0, 0], "max": [0.6, 0.8]},
    "particle_spacing": 0.01,
    "fluids": [{"min": [0, 0], "max": [0.6, 0.5]}],
    "solids": [{"shape": "box", "min": [0.2, 0.2], "max": [0.4, 0.3], "inside": "solid"}],
    "initial_pressure": "hydrostatic", "time": {"end": 1.5}, "output": {"fps": 10, "formats": []}})";
}

struct Momentum {
  double mass = 0, px = 0, py = 0;
};
template <int D>
Momentum momentumOf(const Simulation<D>& s) {
  Momentum m;
  const auto& P = s.particles();
  for (std::size_t i = 0; i < P.size(); ++i) {
    m.mass += P.mass[i];
    m.px += double(P.mass[i]) * double(P.velocity[i][0]);
    m.py += double(P.mass[i]) * double(P.velocity[i][1]);
  }
  return m;
}

// The impulse on the container over a sloshing run is what the fluid's momentum balance leaves,
// and the CSV rows are its means over their frame intervals.
TEST(SolidForceTest, ImpulseOnTheContainerIsWhatTheFluidsMomentumLeaves) {
  setNumThreads(1);
  auto s = test::simulationOf<2>(test::diamondContainerJson(), {"output.fps=200"});  // frames every 5 ms
  for (auto& v : s->particles().velocity) v[0] = 0.3f;  // sloshing: pressure and viscous terms at work
  const Momentum m0 = momentumOf(*s);
  const double g = -9.81f;
  double Jx = 0, Jy = 0, Tz = 0;
  while (s->time() < 0.05 - 1e-9) {
    const double before = s->time();
    s->advance();
    const double dt = s->time() - before;
    const auto loads = s->solver().solidLoads();
    ASSERT_EQ(loads.size(), 1u);
    Jx += dt * loads[0].force[0], Jy += dt * loads[0].force[1], Tz += dt * loads[0].torque[2];
    EXPECT_EQ(loads[0].force[2], 0.0);  // 2D: x, y and the torque about z only
  }
  const auto& solver = dynamic_cast<const SolverBase<2>&>(s->solver());
  ASSERT_EQ(solver.solidPushbacks(), 0u);  // the safety net would change the momentum too
  const Momentum m1 = momentumOf(*s);
  const double T = s->time();
  // the walls' impulse on the fluid is -J: P(T) - P(0) = M g T - J
  const double expectX = -(m1.px - m0.px), expectY = m0.mass * g * T - (m1.py - m0.py);
  std::printf(
      "[ measured ] impulse on the container (%.6g, %.6g) N s vs momentum balance (%.6g, %.6g); "
      "M g T = %.6g, the fluid's x momentum %.6g -> %.6g\n",
      Jx, Jy, expectX, expectY, m0.mass * g * T, m0.px, m1.px);
  const double scale = std::abs(m0.mass * g * T);
  EXPECT_GT(std::abs(expectX), 0.1 * m0.px);  // the walls did turn the flow
  EXPECT_NEAR(Jx, expectX, 1e-4 * scale);
  EXPECT_NEAR(Jy, expectY, 1e-4 * scale);
  // the rows: one per frame after t = 0 (5 ms apart), each the mean over its interval
  const auto& rows = s->solidForceSamples();
  ASSERT_EQ(rows.size(), 10u);
  double Rx = 0, Ry = 0, Rt = 0, prev = 0;
  for (const auto& r : rows) {
    ASSERT_EQ(r.size(), 5u);  // t, solid, fx, fy, tz
    EXPECT_EQ(r[1], 0.0);
    Rx += (r[0] - prev) * r[2], Ry += (r[0] - prev) * r[3], Rt += (r[0] - prev) * r[4];
    prev = r[0];
  }
  EXPECT_NEAR(prev, T, 1e-12);
  EXPECT_NEAR(Rx, Jx, 1e-9 * scale);
  EXPECT_NEAR(Ry, Jy, 1e-9 * scale);
  EXPECT_NEAR(Rt, Tz, 1e-9 * std::abs(Tz) + 1e-12);
  const std::string csv = s->solidForceCsv();
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,solid,fx,fy,tz");
  setNumThreads(0);
}

/// Means of the rows of solid `solid` with t in [t0, t1]: fx, fy, tz.
std::vector<double> meanRow(const std::vector<std::vector<double>>& rows, double solid, double t0, double t1) {
  std::vector<double> m(3, 0);
  int n = 0;
  for (const auto& r : rows) {
    if (r[1] != solid || r[0] < t0 - 1e-9 || r[0] > t1 + 1e-9) continue;
    for (int k = 0; k < 3; ++k) m[k] += r[2 + k];
    ++n;
  }
  EXPECT_GT(n, 0);
  for (auto& v : m) v /= n;
  return m;
}

// Water at rest in an asymmetric container: the container carries its weight, and the torque
// of that weight about the container's reference point (the centre of its bounding box).
TEST(SolidForceTest, WaterAtRestPressesWithItsWeightAndItsTorque) {
  setNumThreads(1);
  auto s = test::simulationOf<2>(slantedContainerJson());
  const auto& solver = dynamic_cast<const SolverBase<2>&>(s->solver());
  const Vec<2> c = solver.solidWalls().referencePoint(0);
  EXPECT_NEAR(c[0], (0.3 + 0.805) / 2, 1e-6);
  EXPECT_NEAR(c[1], 0.45, 1e-6);
  double M = 0, Mx = 0;
  for (std::size_t i = 0; i < s->particles().size(); ++i)
    M += s->particles().mass[i], Mx += double(s->particles().mass[i]) * double(s->particles().position[i][0]);
  const double g = 9.81f, xG = Mx / M;
  s->run();
  // over 0.2 - 0.6 s, when the start-up waves have settled
  const auto m = meanRow(s->solidForceSamples(), 0, 0.25, 0.6);
  const double weight = M * g, torque = (xG - c[0]) * (-weight);
  std::printf(
      "[ measured ] at rest: force (%.5g, %.5g) N/m, weight %.5g; torque %.5g N, (x_G - c) x M g = %.5g "
      "(x_G - c_x = %.4g m)\n",
      m[0], m[1], weight, m[2], torque, xG - c[0]);
  EXPECT_NEAR(m[0], 0.0, 0.01 * weight);
  EXPECT_NEAR(m[1], -weight, 0.01 * weight);
  EXPECT_NEAR(m[2], torque, 0.02 * std::abs(torque));
  EXPECT_EQ(solver.solidPushbacks(), 0u);
  setNumThreads(0);
}

// 3D: a floor that is a plane solid (unbounded: the torque is about its translation, the origin)
// under water in the domain's mirror walls carries the water's weight, with its torque about the
// origin, r_G x (0, 0, -M g) = (-y_G M g, x_G M g, 0): the side walls' images push only sideways.
TEST(SolidForceTest, PlaneFloorCarriesTheWeightAndItsTorque3D) {
  setNumThreads(1);
  auto s = test::simulationOf<3>(R"({"name": "floor", "dimension": 3,
    "domain": {"min": [0, 0, 0], "max": [0.1, 0.06, 0.2]}, "particle_spacing": 0.01,
    "fluids": [{"min": [0, 0, 0], "max": [0.1, 0.06, 0.14]}],
    "solids": [{"shape": "plane", "point": [0, 0, 0.04], "normal": [0, 0, 1]}],
    "initial_pressure": "hydrostatic", "time": {"end": 0.4}, "output": {"fps": 20, "formats": []}})");
  double M = 0, Mx = 0, My = 0;
  const auto& P = s->particles();
  for (std::size_t i = 0; i < P.size(); ++i)
    M += P.mass[i], Mx += double(P.mass[i]) * double(P.position[i][0]),
        My += double(P.mass[i]) * double(P.position[i][1]);
  ASSERT_EQ(P.size(), 600u);  // 10 x 6 x 10 above the floor: the rest dropped
  s->run();
  std::vector<double> m(6, 0);
  int n = 0;
  for (const auto& r : s->solidForceSamples()) {
    ASSERT_EQ(r.size(), 8u);  // t, solid, fx, fy, fz, tx, ty, tz
    if (r[0] < 0.2 - 1e-9) continue;
    for (int k = 0; k < 6; ++k) m[k] += r[2 + k];
    ++n;
  }
  ASSERT_EQ(n, 5);
  for (auto& v : m) v /= n;
  // the safety net never acted (it did, 28,860 times in 1 s, when the floor's shell was clipped
  // at the domain: the particles along the side walls sank onto the plane and the net, not the
  // floor, carried 14 % of the weight)
  EXPECT_EQ(dynamic_cast<const SolverBase<3>&>(s->solver()).solidPushbacks(), 0u);
  const double W = M * 9.81f, xG = Mx / M, yG = My / M;
  std::printf(
      "[ measured ] 3D floor: force (%.4g, %.4g, %.5g) N, weight %.5g; torque (%.5g, %.5g, %.3g) N m, "
      "expected (%.5g, %.5g, 0)\n",
      m[0], m[1], m[2], W, m[3], m[4], m[5], -yG * W, xG * W);
  EXPECT_NEAR(m[0], 0.0, 0.01 * W);
  EXPECT_NEAR(m[1], 0.0, 0.01 * W);
  EXPECT_NEAR(m[2], -W, 0.01 * W);
  EXPECT_NEAR(m[3], -yG * W, 0.01 * std::abs(yG * W));
  EXPECT_NEAR(m[4], xG * W, 0.01 * std::abs(xG * W));
  EXPECT_NEAR(m[5], 0.0, 0.001 * std::abs(xG * W));
  setNumThreads(0);
}

// A box held under water feels the weight of the water it displaces, upwards, within the 3 % the
// issue asks of the wall pressures. The tank sloshes after the start (the rows swing by 3-5 % for
// the first 0.5 s), so the mean is over 0.6 - 1.5 s. Measured: +2.3 % (dx = 0.01, here), +1.2 %
// at dx = 0.005 (the wall model's pressure error: the resting columns of solid_wall_test.cpp read
// slopes 1-3 % steep); fx 0.5 %.
TEST(SolidForceTest, SubmergedBoxFeelsArchimedesBuoyancy) {
  setNumThreads(1);
  auto s = test::simulationOf<2>(submergedBoxJson());
  s->run();
  const auto m = meanRow(s->solidForceSamples(), 0, 0.6, 1.5);
  const double buoyancy = 1000 * 9.81 * 0.2 * 0.1;
  std::printf("[ measured ] submerged box: force (%.5g, %.5g) N/m, rho0 g A = %.5g; torque %.4g N\n", m[0], m[1],
              buoyancy, m[2]);
  EXPECT_NEAR(m[0], 0.0, 0.01 * buoyancy);
  EXPECT_NEAR(m[1], buoyancy, 0.03 * buoyancy);
  // symmetric about the box's centre: no torque beyond the noise (a lever of 1 % of the width)
  EXPECT_NEAR(m[2], 0.0, 0.01 * 0.2 * buoyancy);
  setNumThreads(0);
}

}  // namespace
}  // namespace sph
