// The density-error measure every solver reports (solvers/density_error.hpp) against a direct
// computation: sorting the compressions.
#include "sph/solvers/density_error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "sph/parallel/parallel_for.hpp"

namespace sph {
namespace {

TEST(DensityError, MeanPercentileAndMaxOfTheCompression) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<Real> u(970, 1030);  // a third of them below rho0: count as 0
  for (std::size_t n : {1u, 7u, 100u, 5000u}) {
    std::vector<Real> rho(n);
    for (auto& r : rho) r = u(rng);
    std::vector<double> e(n);
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) sum += e[i] = std::max(0.0, (double(rho[i]) - 1000.0) / 1000.0);
    std::sort(e.begin(), e.end());
    const std::size_t rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n))) - 1;  // nearest rank
    std::vector<Real> scratch;
    for (int threads : {1, 2}) {
      setNumThreads(threads);
      const DensityError d = densityError(rho, 1000, scratch);
      EXPECT_NEAR(d.mean, sum / static_cast<double>(n), 1e-6) << n;
      EXPECT_NEAR(d.p99, e[rank], 1e-6) << n;
      EXPECT_NEAR(d.max, e.back(), 1e-6) << n;
      EXPECT_LE(d.mean, d.p99 + 1e-7);
      EXPECT_LE(d.p99, d.max);
    }
    setNumThreads(0);
  }
  std::vector<Real> scratch;
  EXPECT_EQ(densityError(std::vector<Real>{}, 1000, scratch).max, 0);
  // all below rest density: no compression at all
  EXPECT_EQ(densityError(std::vector<Real>{900, 990, 999}, 1000, scratch).mean, 0);
}

}  // namespace
}  // namespace sph

namespace sph {
namespace {

// The exact sum (parallel/exact_sum.hpp): terms that are multiples of 2^-40 below 2^20 add
// without any rounding in 128-bit fixed point, so the sum equals the integer sum of their
// numerators (computed here in 64 bits), in every order and split; random floats give the same
// bits forwards, backwards, shuffled and in blocks (as the ranks' partial sums), where a double
// sum does not; a term out of range or NaN makes the value NaN.
TEST(ExactSum, IsExactAndIndependentOfTheOrder) {
  std::mt19937_64 rng(11);
  std::vector<std::uint64_t> numerators(10000);
  std::uint64_t exact = 0;
  for (auto& k : numerators) exact += k = rng() % (std::uint64_t(1) << 50);  // k 2^-40 < 2^10
  ExactSum s;
  for (auto k : numerators) s += ExactSum::of(std::ldexp(static_cast<double>(k), -40));
  EXPECT_EQ(s.fixed, static_cast<Int128>(exact) << 24);
  EXPECT_EQ(s.value(), std::ldexp(static_cast<double>(exact), -40));

  std::uniform_real_distribution<float> u(0, 0.02f);
  std::vector<float> e(100000);
  for (auto& x : e) x = u(rng) * (rng() % 7 == 0 ? 1e-4f : 1.0f);  // over seven orders of magnitude
  auto sumOf = [](const std::vector<float>& v) {
    ExactSum t;
    for (float x : v) t += ExactSum::of(x);
    return t;
  };
  const ExactSum forwards = sumOf(e);
  std::vector<float> r(e.rbegin(), e.rend()), shuffled = e;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  EXPECT_EQ(sumOf(r).fixed, forwards.fixed);
  EXPECT_EQ(sumOf(shuffled).fixed, forwards.fixed);
  ExactSum blocks;  // three "ranks" of unequal size, added in rank order
  const std::size_t cut[] = {0, 123, 70001, e.size()};
  for (int b = 0; b < 3; ++b) {
    ExactSum part;
    for (std::size_t i = cut[b]; i < cut[b + 1]; ++i) part += ExactSum::of(e[i]);
    blocks += part;
  }
  EXPECT_EQ(blocks.fixed, forwards.fixed);
  for (int threads : {1, 2}) {
    setNumThreads(threads);
    EXPECT_EQ(compressionSum(shuffled).fixed, forwards.fixed);
  }
  setNumThreads(0);
  // against a long double sum (64-bit mantissa): within its rounding
  long double ld = 0;
  for (float x : e) ld += x;
  EXPECT_NEAR(forwards.value(), static_cast<double>(ld), 1e-12 * static_cast<double>(ld));
  // the double sum of the same terms depends on the order (which is why it is not used)
  double fw = 0, bw = 0;
  for (float x : e) fw += x;
  for (float x : r) bw += x;
  EXPECT_NE(fw, bw) << "this set happens to sum alike both ways: the check above proves less";

  ExactSum bad = forwards;
  bad += ExactSum::of(std::nan(""));
  EXPECT_TRUE(std::isnan(bad.value()));
  EXPECT_TRUE(std::isnan(ExactSum::of(0x1p41).value()));
  EXPECT_TRUE(std::isnan(ExactSum::of(-1).value()));
  EXPECT_EQ(ExactSum::of(0).value(), 0.0);
}

TEST(ExactSum, ATermIsItsValueInUnitsOfTwoToTheMinus64Truncated) {
  // of(x) = trunc(x 2^64), against the conversion of the scaled double to a 128-bit integer
  // (libgcc's, exact): terms from 2^-100 to 2^40, doubles and floats, and the edges
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  auto expectExact = [](double x) {
    const ExactSum s = ExactSum::of(x);
    EXPECT_EQ(s.overflow, 0u) << x;
    EXPECT_TRUE(s.fixed == static_cast<Int128>(std::ldexp(x, 64))) << x;
  };
  for (int k = 0; k < 200000; ++k) {
    const double x = std::ldexp(u(rng), static_cast<int>(rng() % 140) - 100);
    expectExact(x);
    expectExact(static_cast<float>(x));
  }
  for (double x : {0.0, 0x1p-64, 0x1p-65, 0.5, 1.0 - 0x1p-53, 1.0, 3.0 + 0x1p-40, 0x1p40 - 0x1p-12}) expectExact(x);
  EXPECT_EQ(ExactSum::of(0x1p40).overflow, 1u);
}

}  // namespace
}  // namespace sph
