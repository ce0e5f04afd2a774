// The PBF solver's wall model for solids (issue 12): the solids' boundary particles (the shell
// of SolidWalls, one support radius thick, on the fluid's lattice) as static samples of a lattice
// fluid particle's mass in the density constraint (Akinci et al. 2012, as for the domain's box),
// the solids as collision constraints for the predicted and corrected positions, the samples
// moving with a solid's prescribed motion, and the load on each solid as the reaction to the
// displacements its samples give the fluid. Each test against a value worked out without the
// simulator: the weight of the water held, the distance a container moved, the velocity it moves
// at; and bitwise the same for 1 and 2 threads and across a checkpoint.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "../../physics/physics_util.hpp"
#include "../../unit/test_util.hpp"
#include "sph/parallel/parallel_for.hpp"
#include "sph/solvers/pbf/pbf_solver.hpp"

namespace sph {
namespace {

const std::vector<std::string> kPbf = {"solver=pbf", "wcsph=null"};

/// The mean force on solid 0 over the frames at t > t0 (the rows of solidForceSamples()).
std::pair<double, double> meanForce(const SimulationBase& s, double t0) {
  double fx = 0, fy = 0;
  int n = 0;
  for (const auto& r : s.solidForceSamples())
    if (r[0] > t0 + 1e-9 && r[1] == 0) fx += r[2], fy += r[3], ++n;
  return {n ? fx / n : NAN, n ? fy / n : NAN};
}

// Water at rest in the 45-degree diamond container (a polygon, fluid inside; its edges on the
// lattice rows, see solid_wall_test.cpp) for 1 s: no particle is found inside the wall (the
// safety net never fires, every particle stays on the fluid side), the water stays at rest, and
// the container carries its weight M g (mean over the second half second).
// Measured: 0 pushbacks, min SDF 1.5e-7 m (particles at the free surface's corners slide down the
// sloping walls onto them and are held there by the collision constraint, 1e-3 dx outside: the
// samples repel only compressed fluid), kinetic energy 7.2e-5 M g H (a sloshing or leaking column
// reads 1e-2), force (-0.12, -411.66) against M g = 411.67 N/m; 24.5 iterations a step on average
// (the start: 2 a step at rest).
TEST(PbfSolids, WaterRestsInAPolygonContainerAndWeighsOnIt) {
  setNumThreads(1);
  auto s = test::simulationOf<2>(test::diamondContainerJson(), [] {
    auto o = kPbf;
    o.push_back("output.fps=10");
    o.push_back("time.end=1");
    return o;
  }());
  const auto& P = s->particles();
  double M = 0;
  for (const auto m : P.mass) M += m;
  double minWall = INFINITY;
  const auto& solid = s->scene().solids[0].solid<2>();
  while (s->time() < 1.0 - 1e-9) {
    s->advance();
    for (const auto& x : P.position) minWall = std::min(minWall, static_cast<double>(solid.distance(x)));
  }
  const auto& solver = dynamic_cast<const PbfSolver<2>&>(s->solver());
  double ke = 0, top = -INFINITY, low = INFINITY;
  for (std::size_t i = 0; i < P.size(); ++i) {
    ke += 0.5 * P.mass[i] * glm::dot(P.velocity[i], P.velocity[i]);
    top = std::max(top, double(P.position[i][1])), low = std::min(low, double(P.position[i][1]));
  }
  const auto [fx, fy] = meanForce(*s, 0.5);
  const double W = M * 9.81f, scale = W * (top - low);
  std::printf(
      "[ measured ] pbf diamond container: %llu pushbacks, min SDF %.4g m, kinetic energy %.3g M g H, force "
      "(%.4g, %.5g) against M g = %.5g N/m, mean iterations %.2f\n",
      static_cast<unsigned long long>(solver.solidPushbacks()), minWall, ke / scale, fx, fy, W,
      solver.meanIterations());
  EXPECT_EQ(solver.solidPushbacks(), 0u);
  EXPECT_GE(minWall, 0.0);
  EXPECT_LT(ke, 1e-4 * scale);
  EXPECT_NEAR(fy, -W, 0.01 * W);
  EXPECT_NEAR(fx, 0.0, 0.01 * W);
  setNumThreads(0);
}

// The moving container of moving_solid_test.cpp (a box 0.3 x 0.4, fluid inside, 0.2 m/s along x
// for 0.5 s, the water started with its velocity): with PBF too the water moves with it and is
// at rest relative to it, and the container carries its weight.
// Measured: moved 0.09997 m, mean vx 0.20077 m/s, force (-0.19, -588.25) against M g = 588.09 N/m.
TEST(PbfSolids, MovingContainerCarriesItsWaterAlong) {
  setNumThreads(1);
  auto s = test::simulationOf<2>(
      R"({"name": "moving_container", "dimension": 2, "domain": {"min": [0, 0], "max": [0.6, 0.5]},
    "particle_spacing": 0.01,
    "fluids": [{"min": [0, 0], "max": [0.6, 0.25], "velocity": [0.2, 0]}],
    "solids": [{"shape": "box", "min": [0.05, 0.05], "max": [0.35, 0.45], "inside": "fluid",
                "motion": {"translation": {"type": "constant", "velocity": [0.2, 0]}}}],
    "initial_pressure": "hydrostatic", "time": {"end": 0.5}, "output": {"fps": 20, "formats": []}})",
      kPbf);
  const auto& P = s->particles();
  ASSERT_EQ(P.size(), 30u * 20u);
  double M = 0, x0 = 0;
  for (std::size_t i = 0; i < P.size(); ++i) M += P.mass[i], x0 += double(P.mass[i]) * double(P.position[i][0]);
  x0 /= M;
  s->run();
  double x1 = 0, vx = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    x1 += double(P.mass[i]) * double(P.position[i][0]);
    vx += double(P.mass[i]) * double(P.velocity[i][0]);
  }
  x1 /= M, vx /= M;
  const auto [fx, fy] = meanForce(*s, 0.25);
  const double W = M * 9.81f;
  const auto& solver = dynamic_cast<const SolverBase<2>&>(s->solver());
  std::printf("[ measured ] pbf moving container: moved %.5f m (0.1), mean vx %.5f m/s, force (%.4g, %.5g), M g %.5g\n",
              x1 - x0, vx, fx, fy, W);
  EXPECT_EQ(solver.solidPushbacks(), 0u);
  EXPECT_NEAR(x1 - x0, 0.1, 0.001);
  EXPECT_NEAR(vx, 0.2, 0.002);
  EXPECT_NEAR(fy, -W, 0.01 * W);
  EXPECT_NEAR(fx, 0.0, 0.01 * W);
  setNumThreads(0);
}

// A sloshing column in the rocking container of physics_util.hpp (a moving solid, so the samples
// move, collide and load every step): 1 and 2 threads give the same bits, and a run resumed from
// a checkpoint continues bitwise (the safety net's counter is in the solver's state).
TEST(PbfSolids, OneAndTwoThreadsAndAResumeGiveTheSameBits) {
  const auto a = test::rockingContainerRun(1, 60, kPbf), b = test::rockingContainerRun(2, 60, kPbf);
  const auto& A = a->particles();
  const auto& B = b->particles();
  ASSERT_EQ(A.size(), B.size());
  EXPECT_EQ(0, std::memcmp(A.position.data(), B.position.data(), A.size() * sizeof(Vec<2>)));
  EXPECT_EQ(0, std::memcmp(A.velocity.data(), B.velocity.data(), A.size() * sizeof(Vec<2>)));
  const auto la = a->solver().solidLoads(), lb = b->solver().solidLoads();
  ASSERT_EQ(la.size(), 1u);
  ASSERT_EQ(lb.size(), 1u);
  EXPECT_EQ(0, std::memcmp(&la[0], &lb[0], sizeof la[0]));
  const auto [ref, res] = test::resumedRun<2>(test::rockingContainerJson(), kPbf, "pbf_solid", 30);
  const auto& R = ref->particles();
  const auto& S = res->particles();
  ASSERT_EQ(R.size(), S.size());
  EXPECT_EQ(ref->time(), res->time());
  EXPECT_EQ(0, std::memcmp(R.position.data(), S.position.data(), R.size() * sizeof(Vec<2>)));
  EXPECT_EQ(0, std::memcmp(R.velocity.data(), S.velocity.data(), R.size() * sizeof(Vec<2>)));
  EXPECT_EQ(dynamic_cast<const SolverBase<2>&>(ref->solver()).solidPushbacks(),
            dynamic_cast<const SolverBase<2>&>(res->solver()).solidPushbacks());
}

}  // namespace
}  // namespace sph
