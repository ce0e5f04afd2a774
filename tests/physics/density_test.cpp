#include <gtest/gtest.h>

#include <random>

#include "../unit/test_util.hpp"
#include "sph/scene/fluid_block.hpp"
#include "sph/solvers/wcsph/wcsph_solver.hpp"

namespace sph {
namespace {

template <class T>
class DensityTest : public ::testing::Test {
 public:
  static constexpr int D = T::value;
};
TYPED_TEST_SUITE(DensityTest, test::Dims);

TYPED_TEST(DensityTest, RegularInteriorLatticeGivesRestDensity) {
  constexpr int D = TestFixture::D;
  const Real dx = 0.01f, rho0 = 1000;
  WcsphParams<D> p;
  p.supportRadius = 2 * dx;
  p.stiffness = 100;
  BoxBoundaryParams<D> box;
  box.min = Vec<D>(-1);
  box.max = Vec<D>(1);
  box.ghostWalls = false;
  WcsphSolver<D> s(p, box);
  const int n = D == 2 ? 30 : 12;
  addFluidBox<D>(s.particles(), Vec<D>(0), Vec<D>(n * dx), dx, rho0);
  s.initialize();
  s.gridSearch();
  s.densityAndPressure();
  int interior = 0;
  const auto& P = s.particles();
  for (std::size_t i = 0; i < P.size(); ++i) {
    bool inside = true;
    for (int k = 0; k < D; ++k) inside = inside && P.position[i][k] > 2 * dx && P.position[i][k] < (n - 2) * dx;
    if (!inside) continue;
    ++interior;
    EXPECT_NEAR(P.density[i], rho0, 0.01 * rho0) << "particle " << i;
  }
  EXPECT_GT(interior, 10);
}

TYPED_TEST(DensityTest, GhostWallsRestoreDensityAtWallsEdgesAndCorners) {
  constexpr int D = TestFixture::D;
  // A box filled to the lid: with ghost walls every particle, faces, edges and corners
  // included, sees rest density; without them the layer touching a wall sees about 85 %.
  const Real dx = 0.01f, rho0 = 1000;
  const int n = D == 2 ? 20 : 10;
  for (bool walls : {true, false}) {
    WcsphParams<D> p;
    p.supportRadius = 2 * dx;
    p.stiffness = 100;
    BoxBoundaryParams<D> box;
    box.min = Vec<D>(0);
    box.max = Vec<D>(n * dx);
    box.ghostWalls = walls;
    WcsphSolver<D> s(p, box);
    addFluidBox<D>(s.particles(), box.min, box.max, dx, rho0);
    s.initialize();
    s.gridSearch();
    s.densityAndPressure();
    const auto& P = s.particles();
    int touching = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      int nearWalls = 0;
      for (int k = 0; k < D; ++k) nearWalls += (P.position[i][k] < dx || P.position[i][k] > (n - 1) * dx) ? 1 : 0;
      touching += nearWalls > 0;
      if (walls)
        EXPECT_NEAR(P.density[i], rho0, 0.01 * rho0) << "particle " << i << " next to " << nearWalls << " walls";
      else if (nearWalls > 0)
        EXPECT_LT(P.density[i], 0.9 * rho0);
    }
    EXPECT_GT(touching, 10);
  }
}

}  // namespace
}  // namespace sph
