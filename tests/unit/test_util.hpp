#pragma once
#include <gtest/gtest.h>

#include <random>

#include "sph/math/vec.hpp"

namespace sph::test {

template <class T>
struct Dim;
template <int D>
struct Dim<std::integral_constant<int, D>> {
  static constexpr int value = D;
};

using Dims = ::testing::Types<std::integral_constant<int, 2>, std::integral_constant<int, 3>>;

template <int D>
Vec<D> randomVec(std::mt19937& rng, Real lo, Real hi) {
  std::uniform_real_distribution<Real> u(lo, hi);
  Vec<D> v;
  for (int k = 0; k < D; ++k) v[k] = u(rng);
  return v;
}

}  // namespace sph::test
