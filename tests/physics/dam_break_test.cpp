#include <gtest/gtest.h>

#include <cmath>

#include "sph/scene/builtin_scenes.hpp"

namespace sph {
namespace {

TEST(DamBreak2D, RunsHalfASecondInsideTheBox) {
  DamBreak2DOptions o;
  o.particlesAcross = 20;
  auto s = makeDamBreak2D(o);
  // Before the surge reaches the far wall (at about t = 0.23 s) the flow is a gravity current
  // with speeds up to sqrt(2 g 2a) ~ 1.5 m/s = c0 / 10: compression stays near Mach^2 ~ 1 %.
  double collapseCompression = 0;
  while (s->time() < 0.2) collapseCompression = std::max(collapseCompression, static_cast<double>(s->step().maxCompression));
  while (s->time() < 0.5) s->step();
  const auto& P = s->particles();
  double front = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    ASSERT_TRUE(s->boundary().contains(P.position[i])) << "particle " << i;
    ASSERT_TRUE(std::isfinite(P.density[i]));
    front = std::max(front, static_cast<double>(P.position[i][0]));
  }
  // by t = 0.5 s (T = 14.7) the surge has crossed the 6a tank and hit the far wall
  EXPECT_GT(front, 5.5 * o.columnWidth);
  EXPECT_LT(collapseCompression, 0.03);
}

}  // namespace
}  // namespace sph
