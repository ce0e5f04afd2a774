// The water-height gauges (scene/probes.hpp): the top-down reading and the wetted length, on
// particle lattices whose continuum extent is known. A lattice of spacing dx stands for water
// filling its cells, so a block of rows 0..n-1 over a bed at 0 is water from 0 to n dx: there
// the colour function sum_j V_j W crosses 1/2 (a half-space's value at its boundary) within a
// quarter of a spacing.
#include <gtest/gtest.h>

#include <cmath>

#include "sph/scene/probes.hpp"

namespace sph {
namespace {

constexpr Real kDx = 0.01f, kH = 2 * kDx, kRho = 1000;

/// Rows [row0, row1) of a lattice over |x| <= half (every horizontal axis), cell centres.
template <int D>
void addRows(ParticleSet<D>& P, int row0, int row1, int half) {
  const Real m = kRho * static_cast<Real>(std::pow(double(kDx), D));
  const int across = D == 3 ? 2 * half : 1;
  for (int r = row0; r < row1; ++r)
    for (int i = -half; i < half; ++i)
      for (int k = 0; k < across; ++k) {
        ParticleInit<D> p;
        p.position[0] = (static_cast<Real>(i) + Real(0.5)) * kDx;
        if constexpr (D == 3) p.position[1] = (static_cast<Real>(k - half) + Real(0.5)) * kDx;
        p.position[D - 1] = (static_cast<Real>(r) + Real(0.5)) * kDx;
        p.mass = m;
        p.density = kRho;
        P.add(p);
      }
}

/// probeGauge's one scan gives both readings bit for bit as the two single readings do.
template <int D>
void expectOneScanReadsBoth(const ParticleSet<D>& P, const Vec<D>& foot) {
  const GaugeReadings both = probeGauge<D>(P, foot, kH, kDx);
  EXPECT_EQ(both.top, probeWaterHeight<D>(P, foot, kH, kDx));
  EXPECT_EQ(both.wetted, probeWettedHeight<D>(P, foot, kH, kDx));
}

template <int D>
void checkGauges() {
  const Vec<D> foot(0);  // the gauge's line through the middle, bed at 0
  ParticleSet<D> P;
  expectOneScanReadsBoth<D>(P, foot);
  EXPECT_EQ(probeWaterHeight<D>(P, foot, kH, kDx), 0.0);  // dry
  EXPECT_EQ(probeWettedHeight<D>(P, foot, kH, kDx), 0.0);
  // a column of water 20 rows deep: both read its height, and the same
  addRows<D>(P, 0, 20, 10);
  const double H = 20 * double(kDx);
  const double top = probeWaterHeight<D>(P, foot, kH, kDx), wet = probeWettedHeight<D>(P, foot, kH, kDx);
  EXPECT_NEAR(top, H, kDx / 4);
  EXPECT_NEAR(wet, top, 1e-12);
  expectOneScanReadsBoth<D>(P, foot);
  // a lone droplet above it counts for neither (its colour is m W(0) / rho < 1/2); the scan now
  // starts above the droplet, so its points, and the interpolated crossing, move a little
  // (1e-9 m here; counting the droplet would add centimetres)
  ParticleInit<D> drop;
  drop.position[D - 1] = Real(0.4);
  drop.mass = P.mass[0];
  drop.density = kRho;
  P.add(drop);
  EXPECT_NEAR(probeWaterHeight<D>(P, foot, kH, kDx), top, 1e-3 * kDx);
  EXPECT_NEAR(probeWettedHeight<D>(P, foot, kH, kDx), top, 1e-3 * kDx);
  expectOneScanReadsBoth<D>(P, foot);
  // a sheet 4 rows thick in the air, 0.3 m above the bed (30 rows: 10 above the column's top, far
  // beyond the support): the top-down gauge reads the sheet's top, the wetted length adds its
  // thickness to the column's
  addRows<D>(P, 30, 34, 10);
  EXPECT_NEAR(probeWaterHeight<D>(P, foot, kH, kDx), 34 * double(kDx), kDx / 4);
  EXPECT_NEAR(probeWettedHeight<D>(P, foot, kH, kDx), H + 4 * double(kDx), kDx / 2);
  expectOneScanReadsBoth<D>(P, foot);
  // the column removed: the sheet alone, which a wire gauge sees as 4 spacings of water
  ParticleSet<D> sheet;
  addRows<D>(sheet, 30, 34, 10);
  EXPECT_NEAR(probeWaterHeight<D>(sheet, foot, kH, kDx), 34 * double(kDx), kDx / 4);
  EXPECT_NEAR(probeWettedHeight<D>(sheet, foot, kH, kDx), 4 * double(kDx), kDx / 2);
  expectOneScanReadsBoth<D>(sheet, foot);
}

TEST(GaugeReading, TopDownAndWettedLengthOnColumnsAndSheets2D) {
  checkGauges<2>();
}
TEST(GaugeReading, TopDownAndWettedLengthOnColumnsAndSheets3D) {
  checkGauges<3>();
}

}  // namespace
}  // namespace sph
