// Solids with prescribed motion (geometry/motion.hpp, issue 12 item 4), the wall velocity and
// acceleration entering the WCSPH wall model (Adami et al. 2012), each against a value worked out
// without the simulator:
//  - Galilean invariance: water at rest in a container that moves at constant velocity, started
//    with that velocity, stays at rest in the container's frame: it moves with it, keeps its
//    hydrostatic pressure, and presses on it with its weight;
//  - a piston wave maker makes waves of the height of linear wave-maker theory (Biesel 1951; Dean &
//    Dalrymple, Water Wave Mechanics, eq. 6.20): H / S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh),
//    S the stroke, k from the dispersion relation w^2 = g k tanh(kh); and a flap hinged at the
//    floor, turning, the height of Biesel's flap transfer function.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "physics_util.hpp"
#include "sph/parallel/parallel_for.hpp"
#include "sph/scene/probes.hpp"

namespace sph {
namespace {

// A box container 0.3 x 0.4 (fluid inside) filled 0.2 deep, moving at 0.2 m/s along x for 0.5 s in
// a domain long enough; the water starts with the container's velocity.
std::string movingContainerJson() {
  return R"({"name": "moving_container", "dimension": 2, "domain": {"min": [0, 0], "max": [0.6, 0.5]},
    "particle_spacing": 0.01,
    "fluids": [{"min": [0, 0], "max": [0.6, 0.25], "velocity": [0.2, 0]}],
    "solids": [{"shape": "box", "min": [0.05, 0.05], "max": [0.35, 0.45], "inside": "fluid",
                "motion": {"translation": {"type": "constant", "velocity": [0.2, 0]}}}],
    "initial_pressure": "hydrostatic", "time": {"end": 0.5}, "output": {"fps": 20, "formats": []}})";
}

TEST(MovingSolidTest, ContainerCarriesItsWaterAlongAtRest) {
  setNumThreads(1);
  auto s = test::simulationOf<2>(movingContainerJson());
  const auto& P = s->particles();
  double M = 0, x0 = 0;
  for (std::size_t i = 0; i < P.size(); ++i) M += P.mass[i], x0 += double(P.mass[i]) * double(P.position[i][0]);
  x0 /= M;
  ASSERT_EQ(P.size(), 30u * 20u);  // the container's inside below 0.25
  s->run();
  const auto& solver = dynamic_cast<const SolverBase<2>&>(s->solver());
  EXPECT_EQ(solver.solidPushbacks(), 0u);
  // the water moved with the container, 0.1 m, and is at rest relative to it
  double x1 = 0, vx = 0, dev = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    x1 += double(P.mass[i]) * double(P.position[i][0]);
    vx += double(P.mass[i]) * double(P.velocity[i][0]);
    dev = std::max(dev, double(glm::length(P.velocity[i] - Vec<2>(0.2f, 0))));
  }
  x1 /= M, vx /= M;
  // the container's wall pressure profile: p = rho0 g (H - y) at mid-depth, the probe at the
  // centre of the water (moved with it)
  const double pMid = probePressure<2>(P, Vec<2>(static_cast<Real>(0.2 + 0.1), 0.15f), 0.02f);
  // the weight on the container over the second half
  double fx = 0, fy = 0;
  int n = 0;
  for (const auto& r : s->solidForceSamples())
    if (r[0] > 0.25 + 1e-9) fx += r[2], fy += r[3], ++n;
  fx /= n, fy /= n;
  const double W = M * 9.81f, pEx = 1000 * 9.81 * (0.25 - 0.15);
  std::printf(
      "[ measured ] moving container: water moved %.5f m (container 0.1), mean vx %.5f m/s, largest |v - "
      "v_c| %.4f m/s; p at mid-depth %.2f Pa (rho0 g (H - y) = %.2f); force (%.4g, %.5g), weight %.5g\n",
      x1 - x0, vx, dev, pMid, pEx, fx, fy, W);
  EXPECT_NEAR(x1 - x0, 0.1, 0.001);
  EXPECT_NEAR(vx, 0.2, 0.002);
  // at rest relative to the container as much as the same water in the same container standing
  // still (its lattice settles with a few particles at 0.04-0.08 m/s in either): the relative
  // kinetic energy within twice the static run's
  auto still = test::simulationOf<2>(movingContainerJson(),
                                     {"fluids.0.velocity=[0, 0]", R"(solids.0={"shape": "box", "min": [0.05, 0.05],
                                      "max": [0.35, 0.45], "inside": "fluid"})"});
  still->run();
  double keMoving = 0, keStill = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const Vec<2> u = P.velocity[i] - Vec<2>(0.2f, 0), v = still->particles().velocity[i];
    keMoving += 0.5 * double(P.mass[i]) * double(glm::dot(u, u));
    keStill += 0.5 * double(still->particles().mass[i]) * double(glm::dot(v, v));
  }
  std::printf("[ measured ] relative kinetic energy %.3e J, the container standing still %.3e J (M g H = %.3g J)\n",
              keMoving, keStill, W * 0.2);
  EXPECT_LT(keMoving, 2 * keStill);
  EXPECT_LT(keMoving, 1e-4 * W * 0.2);
  EXPECT_NEAR(pMid, pEx, 0.05 * pEx);
  EXPECT_NEAR(fx, 0.0, 0.01 * W);
  EXPECT_NEAR(fy, -W, 0.01 * W);
  setNumThreads(0);
}

// A square container turning at 1 rad/s about its centre, full of water without gravity, the water
// started in the same rigid rotation: rigid rotation is then a steady solution (p = rho0 w^2 r^2 /
// 2), which only the turning walls can keep (a corner sweeps the water along), so after two
// seconds (a third of a turn) the water's angular momentum about the centre is still I w.
// Measured: 0.26017 against I w = 0.26624 (-2.3 %: the artificial viscosity and the wall model);
// the same water in the square standing still (c0 about the same, 1.5 m/s) falls to 0.15472
// (-42 %). 5 %.
TEST(MovingSolidTest, TurningSquareContainerKeepsItsWaterInRigidRotation) {
  setNumThreads(1);
  auto s = test::simulationOf<2>(
      R"({"name": "turning", "dimension": 2, "domain": {"min": [0, 0], "max": [0.4, 0.4]}, "gravity": [0, 0],
    "particle_spacing": 0.01, "fluids": [{"min": [0, 0], "max": [0.4, 0.4]}],
    "solids": [{"shape": "box", "min": [0.1, 0.1], "max": [0.3, 0.3], "inside": "fluid",
                "motion": {"rotation": {"type": "constant", "angular_velocity": 57.29577951308232}}}],
    "time": {"end": 2}, "output": {"fps": 10, "formats": []}})");
  auto& P = s->particles();
  const double w = 1, cx = 0.2, cy = 0.2;
  for (std::size_t i = 0; i < P.size(); ++i)
    P.velocity[i] =
        Vec<2>(static_cast<Real>(-w * (P.position[i][1] - cy)), static_cast<Real>(w * (P.position[i][0] - cx)));
  auto angular = [&](double& L, double& I) {
    L = 0, I = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      const double rx = P.position[i][0] - cx, ry = P.position[i][1] - cy;
      L += double(P.mass[i]) * (rx * P.velocity[i][1] - ry * P.velocity[i][0]);
      I += double(P.mass[i]) * (rx * rx + ry * ry);
    }
  };
  double L0, I0, L1, I1;
  angular(L0, I0);
  ASSERT_EQ(P.size(), 400u);
  s->run();
  angular(L1, I1);
  const auto& solver = dynamic_cast<const SolverBase<2>&>(s->solver());
  std::printf("[ measured ] turning square: angular momentum %.5g -> %.5g (I w %.5g -> %.5g), %llu pushbacks\n", L0, L1,
              I0 * w, I1 * w, static_cast<unsigned long long>(solver.solidPushbacks()));
  EXPECT_NEAR(L1, I1 * w, 0.05 * I1 * w);
  EXPECT_EQ(solver.solidPushbacks(), 0u);
  setNumThreads(0);
}

// The wave maker of scenes/wave_maker_2d.json at its own dx = 0.01: a piston of stroke S = 0.06 m
// and period 1 s in water 0.3 deep. The wave front travels at the group velocity (0.93 m/s) and
// reaches the gauge at 1 m after about 1.1 s; the reflection from the far wall comes back at
// about 3.2 s; between 1.6 and 2.6 s the gauge sees the maker's own waves. Their height from
// Biesel's transfer function is 0.0779 m; measured 0.0774 (-0.7 %). 10 %: linear theory for waves
// of steepness H / L = 0.057, and the numerical damping over 1 m. (At dx = 0.02, where this test
// ran before 2026-12-24: 0.0737, -5.4 %, with the paddle's first wall layer on its face, the
// lattice plane x = 0.15; with the layer at its depth dx/2 behind the face (Solid::ontoLayer)
// 0.0683, -12.3 %: 15 particles over the depth damp the wave over 1 m.)
/// The wave maker scene `file` (scenes/) at spacing dx (support 2 dx), run to 2.6 s: the wave
/// height (crest to trough) its gauge at 1 m saw over 1.6 - 2.6 s, and the run.
template <int D>
std::pair<double, std::unique_ptr<Simulation<D>>> waveHeightRun(const std::string& text, const std::string& dx = "0.02",
                                                                const std::string& h = "0.04") {
  auto s = test::simulationOf<D>(text, {"particle_spacing=" + dx, "kernel.support_radius=" + h,
                                        "fluids.0.spacing=" + dx, "time.end=2.6", "output.formats=[]"});
  s->run();
  const auto& rows = s->probeSamples();  // t, gauge_1m, p_paddle
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& r : rows)
    if (r[0] >= 1.6 && r[0] <= 2.6) lo = std::min(lo, r[1]), hi = std::max(hi, r[1]);
  return {hi - lo, std::move(s)};
}
std::pair<double, std::unique_ptr<Simulation<2>>> waveMakerRun(const std::string& file, const std::string& dx = "0.02",
                                                               const std::string& h = "0.04") {
  std::ifstream f(std::string(SPH_SCENES_DIR) + "/" + file);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_FALSE(text.empty()) << file;
  return waveHeightRun<2>(text, dx, h);
}

/// k of the linear dispersion relation w^2 = g k tanh(kh) (Newton from the deep-water k).
double waveNumber(double w, double h, double g = 9.81) {
  double k = w * w / g;
  for (int it = 0; it < 50; ++it)
    k -= (g * k * std::tanh(k * h) - w * w) / (g * std::tanh(k * h) + g * k * h / std::pow(std::cosh(k * h), 2));
  return k;
}

TEST(MovingSolidTest, PistonWaveMakerMakesBieselsWaveHeight) {
  setNumThreads(1);
  auto [height, s] = waveMakerRun("wave_maker_2d.json", "0.01", "0.02");
  const double h = 0.3, S = 0.06, k = waveNumber(2 * M_PI / 1.0, h);
  const double H = S * 2 * (std::cosh(2 * k * h) - 1) / (std::sinh(2 * k * h) + 2 * k * h);
  const auto& solver = dynamic_cast<const SolverBase<2>&>(s->solver());
  std::printf(
      "[ measured ] piston wave maker: wave height at 1 m %.4f m over 1.6-2.6 s, Biesel %.4f m (kh = %.3f); "
      "%llu pushbacks\n",
      height, H, k * h, static_cast<unsigned long long>(solver.solidPushbacks()));
  EXPECT_NEAR(height, H, 0.10 * H);
  EXPECT_EQ(solver.solidPushbacks(), 0u);
  setNumThreads(0);
}

// The flap of scenes/wave_paddle_2d.json at dx = 0.02 (the rotating paddle of the issue): hinged
// at the floor, 5.71 degrees either way with a period of 1 s, a stroke S = 2 h tan(5.71 deg) =
// 0.06 m at the still water line of h = 0.3 m. Biesel's flap transfer function (Biesel 1951;
// Dean & Dalrymple, Water Wave Mechanics, ch. 6, the flap-type wave maker):
// H / S = 4 (sinh kh / kh) (kh sinh kh - cosh kh + 1) / (sinh 2kh + 2kh).
// Over the same window as the piston's: measured 0.0434 m against 0.0441 (-1.6 %). 10 %, as there.
TEST(MovingSolidTest, FlapWaveMakerMakesBieselsWaveHeight) {
  setNumThreads(1);
  auto [height, s] = waveMakerRun("wave_paddle_2d.json");
  const double h = 0.3, S = 2 * h * std::tan(5.71 * M_PI / 180), k = waveNumber(2 * M_PI / 1.0, h), kh = k * h;
  const double H =
      S * 4 * (std::sinh(kh) / kh) * (kh * std::sinh(kh) - std::cosh(kh) + 1) / (std::sinh(2 * kh) + 2 * kh);
  const auto& solver = dynamic_cast<const SolverBase<2>&>(s->solver());
  std::printf(
      "[ measured ] flap wave maker: wave height at 1 m %.4f m over 1.6-2.6 s, Biesel (flap) %.4f m (kh = %.3f); "
      "%llu pushbacks\n",
      height, H, kh, static_cast<unsigned long long>(solver.solidPushbacks()));
  EXPECT_NEAR(height, H, 0.10 * H);
  EXPECT_EQ(solver.solidPushbacks(), 0u);
  setNumThreads(0);
}

// The flap's wave is 2D/3D consistent: the flume of wave_paddle_2d.json in 3D, 4 particles wide
// between the domain's free-slip mirror walls (every cross-section sees the 2D flume), the paddle
// as a box across the width turning about -y through the hinge (the 2D rotation about z: its top
// moves towards -x first), the gauge on the centre line. The 3D wave height at 1 m over the same
// window is the 2D run's within 5 %. Measured: 3D 0.0427 m against 2D 0.0434 (-1.5 %), 5,520 particles,
// 0 pushbacks, 40 s on 2 threads.
TEST(MovingSolidTest, FlapWaveIsTheSameIn2DAnd3D) {
  setNumThreads(0);
  const double h2 = waveMakerRun("wave_paddle_2d.json").first;
  auto [h3, s] = waveHeightRun<3>(R"({"name": "wave_paddle_3d", "dimension": 3,
    "domain": {"min": [0, 0, 0], "max": [2, 0.08, 0.6]}, "particle_spacing": 0.01, "gravity": [0, 0, -9.81],
    "initial_pressure": "hydrostatic",
    "fluids": [{"shape": "box", "min": [0.16, 0, 0], "max": [2, 0.08, 0.3]}],
    "solids": [{"shape": "box", "min": [0.12, 0, 0], "max": [0.16, 0.08, 0.55], "inside": "solid",
                "motion": {"rotation": {"type": "sinusoid", "amplitude": 5.71, "period": 1},
                           "center": [0.16, 0.04, 0], "axis": [0, -1, 0]}}],
    "probes": {"interval": 0.01, "points": [{"name": "gauge_1m", "type": "water_height", "position": [1.0, 0.04, 0]},
                                           {"name": "p_paddle", "type": "pressure", "position": [0.2, 0.04, 0.05]}]},
    "kernel": {"type": "cubic_spline", "support_radius": 0.02},
    "boundary": {"type": "box", "restitution": 0.5, "ghost_walls": true},
    "time": {"end": 5.0}, "output": {"fps": 20, "formats": []}})");
  const auto& solver = dynamic_cast<const SolverBase<3>&>(s->solver());
  std::printf(
      "[ measured ] flap wave maker: wave height at 1 m over 1.6-2.6 s, 2D %.4f m, 3D %.4f m (%+.1f %%); %zu "
      "particles in 3D, %llu pushbacks\n",
      h2, h3, 100 * (h3 - h2) / h2, s->particles().size(), static_cast<unsigned long long>(solver.solidPushbacks()));
  EXPECT_NEAR(h3, h2, 0.05 * h2);
  EXPECT_EQ(solver.solidPushbacks(), 0u);
}

// A piston moving at constant speed displaces the volume it sweeps: a box paddle at the end of a
// tank 1.1 m long with water 0.3 m deep moves 0.05 m in at 0.05 m/s and stops; the water has
// 1.05 m left, so its level rises by 0.3 (1.1 / 1.05 - 1) = 0.01429 m. The level: the mean of five
// water-height gauges along the tank over 2-6 s (the sloshing after the stop averaged), less the
// same in the same tank with the piston standing still (the lattice's settling, the same in both,
// cancels). Every solver, dx = 0.02. Measured: rise +2.1 % (WCSPH), +3.0 % (DFSPH), -2.3 % (PBF)
// of the swept volume's, 0 pushbacks; 5 % allowed (the gauges read the colour function to a
// fraction of a spacing; the rise is 0.7 dx).
TEST(MovingSolidTest, PistonDisplacesTheVolumeItSweeps) {
  const std::string scene = R"({"name": "piston", "dimension": 2, "domain": {"min": [0, 0], "max": [1.2, 0.6]},
    "particle_spacing": 0.02, "initial_pressure": "hydrostatic",
    "fluids": [{"shape": "box", "min": [0.1, 0], "max": [1.2, 0.3]}],
    "solids": [{"shape": "box", "min": [0.0, 0], "max": [0.1, 0.6], "inside": "solid" MOTION}],
    "probes": {"interval": 0.01, "points": [
      {"name": "g3", "type": "water_height", "position": [0.3, 0]},
      {"name": "g5", "type": "water_height", "position": [0.5, 0]},
      {"name": "g7", "type": "water_height", "position": [0.7, 0]},
      {"name": "g9", "type": "water_height", "position": [0.9, 0]},
      {"name": "g11", "type": "water_height", "position": [1.1, 0]}]},
    "kernel": {"type": "cubic_spline", "support_radius": 0.04},
    "time": {"end": 6}, "output": {"fps": 10, "formats": []}})";
  const std::string motion =
      R"(, "motion": {"translation": {"type": "keyframes", "times": [0, 1], "positions": [[0, 0], [0.05, 0]]}})";
  // the mean gauge level over 2 <= t <= 6 s, and the run's pushbacks
  auto level = [&](const std::string& solver, bool moving) {
    std::string text = scene;
    text.replace(text.find("MOTION"), 6, moving ? motion : "");
    std::vector<std::string> o;
    if (solver != "wcsph") o = {"solver=" + solver, "wcsph=null"};
    auto s = test::simulationOf<2>(text, o);
    s->run();
    double sum = 0;
    int n = 0;
    for (const auto& r : s->probeSamples())
      if (r[0] >= 2 - 1e-9 && r[0] <= 6 + 1e-9)
        for (std::size_t k = 1; k <= 5; ++k) sum += r[k], ++n;
    return std::pair{sum / n, dynamic_cast<const SolverBase<2>&>(s->solver()).solidPushbacks()};
  };
  const double expected = 0.3 * (1.1 / 1.05 - 1);
  for (const std::string solver : {"wcsph", "dfsph", "pbf"}) {
    const auto [moved, pushbacks] = level(solver, true);
    const auto [still, ignored] = level(solver, false);
    const double rise = moved - still;
    std::printf("[ measured ] %s piston: level rise %.5f m against %.5f (%+.1f %%), %llu pushbacks\n", solver.c_str(),
                rise, expected, 100 * (rise / expected - 1), static_cast<unsigned long long>(pushbacks));
    EXPECT_NEAR(rise, expected, 0.05 * expected) << solver;
    EXPECT_EQ(pushbacks, 0u) << solver;
  }
}

// A moving solid keeps the stages' gathers: moveTo is serial, the wall passes write only their
// own boundary particle, the loads are summed in boundary-particle order. A sloshing column in a
// square container rocking by 10 degrees: 1 and 2 threads give the same bits (particles and the
// load on the container).
TEST(MovingSolidTest, OneAndTwoThreadsGiveTheSameBits) {
  const auto a = test::rockingContainerRun(1, 200), b = test::rockingContainerRun(2, 200);
  const auto& A = a->particles();
  const auto& B = b->particles();
  ASSERT_EQ(A.size(), B.size());
  EXPECT_GT(a->time(), 0.0);
  EXPECT_EQ(0, std::memcmp(A.position.data(), B.position.data(), A.size() * sizeof(Vec<2>)));
  EXPECT_EQ(0, std::memcmp(A.velocity.data(), B.velocity.data(), A.size() * sizeof(Vec<2>)));
  EXPECT_EQ(0, std::memcmp(A.density.data(), B.density.data(), A.size() * sizeof(Real)));
  const auto la = a->solver().solidLoads(), lb = b->solver().solidLoads();
  ASSERT_EQ(la.size(), 1u);
  ASSERT_EQ(lb.size(), 1u);
  EXPECT_EQ(0, std::memcmp(&la[0], &lb[0], sizeof la[0]));
}

}  // namespace
}  // namespace sph
