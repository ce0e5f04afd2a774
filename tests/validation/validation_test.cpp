// Validation at low resolution (the cases of docs/validation/report.md; the code is
// validation/src/validation.cpp, shared with `sphkit validate`). Every bound is a comparison with
// published measurements or an analytic solution; the values in the comments are what the runs
// measured when the tolerances were set (these runs at commit b9f471d; the high-resolution ones
// in docs/validation/report.md).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sph/validation/validation.hpp"

namespace sph::validation {
namespace {

void record(const RunResult& r) {
  for (const auto& m : r.metrics) ::testing::Test::RecordProperty(m.key, std::to_string(m.value));
}

// Martin & Moyce (1952), n^2 = 2, a/dx = 20, to T = 7.2 (tau = 5.1).
TEST(MartinMoyce, ResidualColumnHeightFollowsTheExperiment) {
  const RunResult r = runMartinMoyce({}, 20, 7.2);
  record(r);
  // H = h/2a at the back wall against Table 6 (15 points, tau <= 5.1): measured RMS 0.017,
  // max 0.033 (a/dx = 80 in the report: 0.012, 0.021).
  EXPECT_LT(r.metric("height_rms_dev"), 0.02);
  EXPECT_LT(r.metric("height_max_dev"), 0.04);
}

TEST(MartinMoyce, SurgeFrontFollowsTheExperimentAfterTheGateRelease) {
  // a/dx = 40, to T = 3.5 (the last data point is T = 3.33).
  const RunResult r = runMartinMoyce({}, 40, 3.5);
  record(r);
  // The simulated front runs ahead of Martin & Moyce's by about 0.2 in T from the start (their
  // gate took time to open; docs/validation/report.md): without a correction the deviation is
  // 18-19 % at T <= 2.5, which no test here hides. With the correction Lethe's validation uses
  // (+0.175 in T, fixed a priori) the front follows the data for 0.8 <= T <= 3.4: measured RMS
  // of the relative deviation 3.1 % (a/dx = 20) and 4.0 % (a/dx = 40), max 6.0 % and 7.9 %.
  EXPECT_LT(r.metric("front_gate_rms_rel"), 5.0);
  EXPECT_LT(r.metric("front_gate_max_rel"), 10.0);
  // Against the MPS computation of Koshizuka & Oka (1996), same geometry, no correction:
  // measured max 4.8 % (a/dx = 20) and 1.8 % (a/dx = 40) for 0.3 < T <= 3.
  EXPECT_LT(r.metric("front_mps_max_rel"), 5.0);
  // And the best-fitting delay itself is what a gate explains (measured 0.21 and 0.235).
  EXPECT_GT(r.metric("front_shift_T"), 0.1);
  EXPECT_LT(r.metric("front_shift_T"), 0.35);
}

// Hydrostatic tank, started at hydrostatic pressure, after 3 s. The square lattice the tank
// starts on is not stable under this scheme: at t ~ 0.3 s the particles rearrange (kinetic
// energy jumps from 1e-9 to 2e-4 M g H, then decays), and the pressure keeps a static noise of a
// few % of the local value (docs/validation/report.md).
void checkHydrostatic(const RunResult& r) {
  record(r);
  // The pressure profile: a least-squares line through the particles deeper than h has slope
  // -rho0 g and bottom value rho0 g H within 3 % (measured 2D H/dx = 40: 2.0 %, 1.6 %;
  // 3D H/dx = 10: 0.3 %, 0.4 %; 2D H/dx = 20 is at the edge: 2.4-3.1 %, 2.0-3.0 %).
  EXPECT_LT(std::abs(r.metric("pressure_fit_slope_dev")), 3.0);
  EXPECT_LT(std::abs(r.metric("pressure_fit_bottom_dev")), 3.0);
  // RMS of the layer means' error / rho0 g H (measured 0.9 % and 1.1 %)
  EXPECT_LT(r.metric("pressure_l2"), 2.0);
  // Local values: the SPH-interpolated pressure on the centre line deviates by up to 5.1 % (2D)
  // and 2.1 % (3D) from rho0 g (H - y): the 3 % is NOT reached in 2D (the lattice noise
  // above; 10.4 % at H/dx = 60). This bound only guards against it getting worse at H/dx = 40.
  EXPECT_LT(r.metric("pressure_probe_max_rel"), 8.0);
  // density consistent with the equation of state (measured max 0.09-0.12 %)
  EXPECT_LT(r.metric("density_max_dev"), 0.5);
  // at rest: kinetic energy / M g H (measured at the end 4e-7 to 2e-6, after 1.5 s at most 1.2e-5)
  EXPECT_LT(r.metric("ke_final"), 2e-5);
  EXPECT_LT(r.metric("ke_max_late"), 1e-4);
  // flat free surface (measured std 0.06-0.12 dx) that sank by the compression only (-0.2 to -0.3 dx)
  EXPECT_LT(r.metric("surface_std"), 0.25);
  EXPECT_GT(r.metric("surface_offset"), -0.6);
  EXPECT_LT(r.metric("surface_offset"), 0.1);
  // no particle reaches a wall (they start 0.5 dx from it; measured closest 0.17-0.33 dx)
  EXPECT_GT(r.metric("wall_min_gap"), 0.1);
}

TEST(Hydrostatic, Tank2D) { checkHydrostatic(runHydrostatic({}, 2, 40, 3.0)); }
TEST(Hydrostatic, Tank3D) { checkHydrostatic(runHydrostatic({}, 3, 10, 3.0)); }

// Lobovsky et al. (2014), H = 0.3 m, H/dx = 20, to T = t sqrt(g/H) = 6.
TEST(Lobovsky, SurgeArrivesAtTheWallSensorWhenMeasured) {
  const RunResult r = runLobovsky({}, 20, 6.0);
  record(r);
  // measured arrival at sensor 1: T = 2.444; simulated 2.457 (H/dx = 20)
  EXPECT_LT(std::abs(r.metric("p1_arrival_dev")), 0.1);
}

}  // namespace
}  // namespace sph::validation
