// Particle shifting of the WCSPH solver (`wcsph.shifting = "lind"`; Lind, Xu, Stansby & Rogers
// 2012, J. Comput. Phys. 231): dr_i = -A hs |v_i| dt grad C_i, tangential only at the free
// surface.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "../../physics/physics_util.hpp"
#include "../../unit/test_util.hpp"
#include "sph/kernels/cubic_spline.hpp"
#include "sph/parallel/parallel_for.hpp"
#include "sph/scene/fluid_block.hpp"
#include "sph/solvers/wcsph/wcsph_solver.hpp"

namespace sph {
namespace {

template <class T>
class ShiftingTest : public ::testing::Test {
 public:
  static constexpr int D = T::value;
};
TYPED_TEST_SUITE(ShiftingTest, test::Dims);

constexpr Real kDx = 0.01f, kRho0 = 1000;

/// A lattice of n^D particles filling a fully periodic box of side n dx, without gravity.
template <int D>
std::unique_ptr<WcsphSolver<D>> periodicLattice(int n, ShiftingMethod shifting, Real dt,
                                                ShiftingVelocity velocity = ShiftingVelocity::Particle) {
  SolverSetup<D> setup;
  setup.common.supportRadius = 2 * kDx;
  setup.common.gravity = {0, 0, 0};
  setup.common.fixedTimeStep = dt;
  setup.domain.min = Vec<D>(0);
  setup.domain.max = Vec<D>(static_cast<Real>(n) * kDx);
  setup.domain.periodic.fill(true);
  WcsphParams p;
  p.stiffness = 100;  // c0 = 10 m/s
  p.alpha = 0.1f;
  p.shifting = shifting;
  p.shiftingVelocity = velocity;
  auto s = std::make_unique<WcsphSolver<D>>(setup, p);
  addFluidBox<D>(s->particles(), setup.domain.min, setup.domain.max, kDx, kRho0);
  s->normalizeLatticeMass(kDx);
  s->initialize();
  return s;
}

// On a uniform lattice filling a periodic box every particle sees the same symmetric
// neighbourhood (seams included), so grad C_i = 0 exactly; in floating point each of the N
// terms V_j grad W_ij (each at most V max|W'| ~ 0.5/dx for the cubic spline with h = 2 dx)
// carries the rounding of r_ij, whose coordinates are up to L = n dx in size: a relative error
// of about eps L/dx = 16 eps per term, so |grad C| dx <= N x 16 eps x 0.5 ~ 1e-4 (N ~ 33 in 3D).
// A lattice moving uniformly (so that D = A hs |v| dt is not zero) therefore is not shifted.
TYPED_TEST(ShiftingTest, UniformLatticeIsNotShifted) {
  constexpr int D = TestFixture::D;
  const int n = D == 2 ? 16 : 8;
  const Real dt = 1e-4f, speed = 1;
  auto s = periodicLattice<D>(n, ShiftingMethod::Lind, dt);
  auto& P = s->particles();
  for (auto& v : P.velocity) v = Vec<D>(speed / std::sqrt(Real(D)));
  s->step();
  const auto* gradC = P.findVectorField("concentration_gradient");
  const auto* shift = P.findVectorField("shift");
  const auto* divR = P.findScalarField("position_divergence");
  ASSERT_TRUE(gradC && shift && divR);
  const Real tol = 1e-4f / kDx;
  const Real a = s->params().shiftingCoefficient * kDx * speed * dt;  // A hs |v| dt, hs = dx
  for (std::size_t i = 0; i < P.size(); ++i) {
    ASSERT_LT(glm::length((*gradC)[i]), tol) << "particle " << i;
    ASSERT_LE(glm::length((*shift)[i]), a * tol * (1 + 1e-5f)) << "particle " << i;
    // a full support: div r is the lattice sum of -r.grad W dx^D, D within the lattice's
    // quadrature error (a few per cent for h = 2 dx), far above the surface threshold 0.9 D
    ASSERT_GT((*divR)[i], 0.9f * D) << "particle " << i;
  }
}

/// Variance of the particle-number density sum_j W_ij / (sum W over the lattice) - 1.
template <int D>
double densityVariance(WcsphSolver<D>& s) {
  s.gridSearch();
  s.densityAndPressure();
  const auto& P = s.particles();
  double mean = 0, var = 0;
  for (Real rho : P.density) mean += rho;
  mean /= static_cast<double>(P.size());
  for (Real rho : P.density) var += (rho / mean - 1) * (rho / mean - 1);
  return var / static_cast<double>(P.size());
}

// A randomly perturbed lattice in a fully periodic box: the pressure forces set the particles
// moving and shifting spreads them towards uniformity, so after the same number of steps the
// particle-number density varies less than without shifting (and less than at the start).
TYPED_TEST(ShiftingTest, PerturbedLatticeBecomesMoreUniform) {
  constexpr int D = TestFixture::D;
  const int n = D == 2 ? 16 : 8;
  const Real dt = 2e-4f;  // CFL 0.1 h / c0 with c0 = 10 m/s, h = 2 dx
  auto run = [&](ShiftingMethod m, double* initial) {
    auto s = periodicLattice<D>(n, m, dt);
    std::mt19937 rng(11);
    for (auto& x : s->particles().position) x += test::randomVec<D>(rng, -0.15f * kDx, 0.15f * kDx);
    s->checkBoundary();  // wrap what left the box
    *initial = densityVariance(*s);
    for (int k = 0; k < 300; ++k) s->step();
    return densityVariance(*s);
  };
  double init0 = 0, init1 = 0;
  const double plain = run(ShiftingMethod::None, &init0);
  const double shifted = run(ShiftingMethod::Lind, &init1);
  EXPECT_EQ(init0, init1);
  this->RecordProperty("variance_initial", std::to_string(init0));
  this->RecordProperty("variance_unshifted", std::to_string(plain));
  this->RecordProperty("variance_shifted", std::to_string(shifted));
  EXPECT_LT(shifted, plain) << "initial " << init0;
  EXPECT_LT(shifted, init0);
}

// The velocity scale U in D = A hs U dt: "particle" takes each particle's own speed |v_i| (Lind
// et al. 2012), "max" the largest speed after the move for every particle (Sun et al. 2017), so a
// particle at rest is shifted as much as the fastest one. One particle of a perturbed periodic
// lattice is set moving; after one step each shift is compared with -A hs U dt grad C_i, grad C_i
// summed here by brute force over every particle's nearest periodic image at the positions before
// the shift (x - dr), V_j = m_j / rho_j with the step's summed densities.
TYPED_TEST(ShiftingTest, VelocityScaleIsTheParticlesOrTheFlowsLargest) {
  constexpr int D = TestFixture::D;
  const int n = D == 2 ? 12 : 6;
  const Real dt = 1e-4f, L = static_cast<Real>(n) * kDx;
  const CubicSplineKernel<D> W(2 * kDx);
  for (const ShiftingVelocity scale : {ShiftingVelocity::Particle, ShiftingVelocity::Max}) {
    auto s = periodicLattice<D>(n, ShiftingMethod::Lind, dt, scale);
    auto& P = s->particles();
    std::mt19937 rng(5);
    for (auto& x : P.position) x += test::randomVec<D>(rng, -0.1f * kDx, 0.1f * kDx);
    s->checkBoundary();
    P.velocity[0][0] = 1;
    s->step();
    const auto& shift = *P.findVectorField("shift");
    double umax = 0;
    for (const auto& v : P.velocity) umax = std::max(umax, static_cast<double>(glm::length(v)));
    std::size_t slow = 0;  // particles shifted as by less than a fifth of the fastest speed
    for (std::size_t i = 0; i < P.size(); ++i) {
      const Vec<D> xi = P.position[i] - shift[i];
      std::array<double, 3> g{0, 0, 0};
      for (std::size_t j = 0; j < P.size(); ++j) {
        if (j == i) continue;
        Vec<D> r = xi - (P.position[j] - shift[j]);
        for (int k = 0; k < D; ++k) r[k] -= L * std::round(r[k] / L);
        const Real d = glm::length(r);
        if (!(d < W.supportRadius())) continue;
        const Vec<D> gw = W.gradient(r, d);
        for (int k = 0; k < D; ++k) g[k] += static_cast<double>(P.mass[j] / P.density[j]) * gw[k];
      }
      const double u = scale == ShiftingVelocity::Max ? umax : glm::length(P.velocity[i]);
      if (u < 0.2 * umax) ++slow;
      const double a = s->params().shiftingCoefficient * kDx * u * dt;  // A hs U dt, hs = dx
      double err = 0, norm = 0;
      for (int k = 0; k < D; ++k) {
        err = std::max(err, std::abs(shift[i][k] + a * g[k]));
        norm = std::max(norm, std::abs(a * g[k]));
      }
      ASSERT_LE(err, 1e-3 * norm + 1e-9 * kDx) << "particle " << i << ", scale " << static_cast<int>(scale);
    }
    // the check means something: with "max" every particle is shifted by the full U, with
    // "particle" those the pressure forces of the perturbation set moving (a few cm/s after one
    // step, against the 1 m/s of the moving one) hardly
    if (scale == ShiftingVelocity::Particle) EXPECT_GT(slow, P.size() / 2);
    if (scale == ShiftingVelocity::Max) EXPECT_EQ(slow, 0u);
  }
}

TYPED_TEST(ShiftingTest, OneAndTwoThreadsGiveBitwiseSameState) {
  constexpr int D = TestFixture::D;
  const auto a = test::movingColumnPositions<D>(1, 60, {"wcsph.shifting=lind"});
  const auto b = test::movingColumnPositions<D>(2, 60, {"wcsph.shifting=lind"});
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])), 0);
}

// A resting column (hydrostatic start) that moves as a whole along a periodic axis at U, so the
// shifting diffusivity A hs U dt is that of a flow at U everywhere. At the free surface grad C
// points down with |grad C| ~ 0.5/dx, so a full shift would lift the top row by ~A U dt / 2 per
// step, about 0.03 dx, until gravity stops it; with the normal part removed the surface particles
// move only along the surface. The top may then rise only by the error of the estimated normal
// times the shift; the highest particle over the run may not rise more than 5 % of dx above the
// highest of the run without shifting (which bobs by hundredths of dx as well). Without the
// treatment (threshold 0) it rises by tenths of dx: the test can see a surface being pulled off.
TYPED_TEST(ShiftingTest, FreeSurfaceParticlesAreNotPulledOff) {
  constexpr int D = TestFixture::D;
  const Real dx = D == 2 ? 0.005f : 0.01f, H = 0.1f, U = 0.5f;
  auto run = [&](ShiftingMethod m, Real threshold) {
    SolverSetup<D> setup;
    setup.common.supportRadius = 2 * dx;
    setup.domain.min = Vec<D>(0);
    setup.domain.max = Vec<D>(0.1f);
    setup.domain.max[D - 1] = 1.5f * H;
    setup.domain.periodic[0] = true;
    WcsphParams p;
    p.shifting = m;
    p.shiftingSurfaceThreshold = threshold;
    auto s = std::make_unique<WcsphSolver<D>>(setup, p);
    Vec<D> hi = setup.domain.max;
    hi[D - 1] = H;
    addFluidBox<D>(s->particles(), setup.domain.min, hi, dx, kRho0);
    s->normalizeLatticeMass(dx);
    s->applyHydrostaticInitialState(H);
    for (auto& v : s->particles().velocity) v[0] = U;
    auto topOf = [&] {
      Real top = 0;
      for (const auto& x : s->particles().position) top = std::max(top, x[D - 1]);
      return top;
    };
    const Real top0 = topOf();
    Real highest = top0;
    for (int k = 0; k < 150; ++k) {
      s->step();
      highest = std::max(highest, topOf());
    }
    return highest - top0;
  };
  const Real plain = run(ShiftingMethod::None, 0.9f);
  const Real shifted = run(ShiftingMethod::Lind, 0.9f);
  EXPECT_LT(shifted - plain, 0.05f * dx) << "rise without shifting " << plain / dx << " dx";
  const Real untreated = run(ShiftingMethod::Lind, 0);
  this->RecordProperty("rise_unshifted_dx", std::to_string(plain / dx));
  this->RecordProperty("rise_shifted_dx", std::to_string(shifted / dx));
  this->RecordProperty("rise_untreated_dx", std::to_string(untreated / dx));
  EXPECT_GT(untreated - plain, 0.25f * dx);
}

}  // namespace
}  // namespace sph
