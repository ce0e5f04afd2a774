#include "sph/kernels/cubic_spline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_util.hpp"

namespace sph {
namespace {

template <class T>
class KernelTest : public ::testing::Test {
 public:
  static constexpr int D = T::value;
};
TYPED_TEST_SUITE(KernelTest, test::Dims);

// Calls f(x, dV) on a lattice of step delta covering [-h, h]^D, shifted by `shift` steps so the
// lattice is not symmetric about the kernel centre.
template <int D, class F>
void overLattice(Real h, int perHalf, double shift, F&& f) {
  const double delta = h / perHalf;
  const double dV = std::pow(delta, D);
  const int n = 2 * perHalf + 2;
  IVec<D> idx(0);
  long total = 1;
  for (int k = 0; k < D; ++k) total *= n;
  for (long m = 0; m < total; ++m) {
    long rest = m;
    Vec<D> x;
    for (int k = 0; k < D; ++k) {
      const int i = static_cast<int>(rest % n) - perHalf - 1;
      rest /= n;
      x[k] = static_cast<Real>((i + shift) * delta);
    }
    f(x, dV);
  }
}

TYPED_TEST(KernelTest, IntegratesToOne) {
  constexpr int D = TestFixture::D;
  const Real h = 0.37f;
  const CubicSplineKernel<D> W(h);
  double sum = 0;
  overLattice<D>(h, D == 2 ? 400 : 100, 0.31, [&](const Vec<D>& x, double dV) { sum += W.value(glm::length(x)) * dV; });
  EXPECT_NEAR(sum, 1.0, 1e-3);
}

TYPED_TEST(KernelTest, GradientIntegratesToZero) {
  constexpr int D = TestFixture::D;
  const Real h = 0.37f;
  const CubicSplineKernel<D> W(h);
  glm::vec<D, double> sum(0);
  double absSum = 0;
  overLattice<D>(h, D == 2 ? 400 : 100, 0.31, [&](const Vec<D>& x, double dV) {
    const Vec<D> g = W.gradient(x, glm::length(x));
    sum += glm::vec<D, double>(g) * dV;
    absSum += glm::length(glm::vec<D, double>(g)) * dV;
  });
  ASSERT_GT(absSum, 1.0 / h);  // the integral of |grad W| is of order 1/h: the check is not empty
  for (int k = 0; k < D; ++k) EXPECT_LT(std::abs(sum[k]), 1e-3 * absSum) << "axis " << k;
}

TYPED_TEST(KernelTest, GradientIsOdd) {
  constexpr int D = TestFixture::D;
  const CubicSplineKernel<D> W(0.5f);
  std::mt19937 rng(7);
  for (int t = 0; t < 1000; ++t) {
    const Vec<D> r = test::randomVec<D>(rng, -0.5f, 0.5f);
    const Real d = glm::length(r);
    const Vec<D> a = W.gradient(r, d), b = W.gradient(-r, d);
    for (int k = 0; k < D; ++k) EXPECT_EQ(a[k], -b[k]);
  }
}

TYPED_TEST(KernelTest, CompactSupport) {
  constexpr int D = TestFixture::D;
  const Real h = 0.2f;
  const CubicSplineKernel<D> W(h);
  for (Real r : {h, h * 1.0001f, 2 * h, 100 * h}) {
    EXPECT_EQ(W.value(r), 0) << r;
    EXPECT_EQ(W.derivative(r), 0) << r;
  }
  for (Real q : {0.0f, 0.1f, 0.5f, 0.9f, 0.999f}) EXPECT_GT(W.value(q * h), 0) << q;
  // Continuous at the branch point q = 1/2: both branches give sigma/4.
  EXPECT_NEAR(W.value(0.5f * h * (1 - 1e-6f)), W.value(0.5f * h), 1e-4f * W.selfValue());
}

TYPED_TEST(KernelTest, NormalisationMatchesSeed) {
  constexpr int D = TestFixture::D;
  const Real h = 0.3f;
  const CubicSplineKernel<D> W(h);
  const double sigma = D == 2 ? 40.0 / (7.0 * M_PI * h * h) : 8.0 / (M_PI * h * h * h);
  EXPECT_NEAR(W.value(0), sigma, 1e-5 * sigma);
  // q = 3/4: 2 (1 - q)^3 = 1/32
  EXPECT_NEAR(W.value(0.75f * h), sigma / 32, 1e-5 * sigma);
}

TYPED_TEST(KernelTest, GradientMatchesFiniteDifferences) {
  constexpr int D = TestFixture::D;
  const Real h = 1.0f;
  const CubicSplineKernel<D> W(h);
  std::mt19937 rng(11);
  const double step = 1e-3;
  for (int t = 0; t < 500; ++t) {
    Vec<D> r = test::randomVec<D>(rng, -0.7f, 0.7f);
    const Real d = glm::length(r);
    if (d < 0.02f || d > 0.98f) continue;
    const Vec<D> g = W.gradient(r, d);
    for (int k = 0; k < D; ++k) {
      Vec<D> a = r, b = r;
      a[k] += static_cast<Real>(step);
      b[k] -= static_cast<Real>(step);
      const double fd = (W.value(glm::length(a)) - W.value(glm::length(b))) / (2 * step);
      EXPECT_NEAR(g[k], fd, 2e-3 * W.selfValue()) << "r = " << d << " axis " << k;
    }
  }
}

}  // namespace
}  // namespace sph
