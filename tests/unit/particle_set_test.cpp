#include "sph/particles/particle_set.hpp"

#include <gtest/gtest.h>

#include <numeric>

#include "test_util.hpp"

namespace sph {
namespace {

template <class T>
class ParticleSetTest : public ::testing::Test {
 public:
  static constexpr int D = T::value;
};
TYPED_TEST_SUITE(ParticleSetTest, test::Dims);

template <int D>
ParticleSet<D> makeSet(int n) {
  ParticleSet<D> s;
  for (int i = 0; i < n; ++i) {
    ParticleInit<D> p;
    p.position = Vec<D>(static_cast<Real>(i));
    p.velocity = Vec<D>(static_cast<Real>(-i));
    p.mass = static_cast<Real>(1 + i);
    p.density = 1000;
    s.add(p);
  }
  return s;
}

TYPED_TEST(ParticleSetTest, AddAssignsUniqueIdsAndKeepsArraysInStep) {
  constexpr int D = TestFixture::D;
  auto s = makeSet<D>(10);
  EXPECT_EQ(s.size(), 10u);
  EXPECT_TRUE(s.consistent());
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_EQ(s.id[i], i);
  s.forEachField([&](const char* name, const auto& v) { EXPECT_EQ(v.size(), 10u) << name; });
}

TYPED_TEST(ParticleSetTest, RemoveKeepsOthersInOrderWithTheirData) {
  constexpr int D = TestFixture::D;
  auto s = makeSet<D>(10);
  const std::size_t removed = s.removeIf([&](std::size_t i) { return s.id[i] % 3 == 0; });
  EXPECT_EQ(removed, 4u);
  ASSERT_EQ(s.size(), 6u);
  EXPECT_TRUE(s.consistent());
  const ParticleId expect[] = {1, 2, 4, 5, 7, 8};
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s.id[i], expect[i]);
    EXPECT_EQ(s.position[i][0], static_cast<Real>(expect[i]));
    EXPECT_EQ(s.mass[i], static_cast<Real>(1 + expect[i]));
  }
  // new particles never reuse an id
  ParticleInit<D> p;
  p.mass = 1;
  EXPECT_EQ(s.add(p), 10u);
  std::vector<std::size_t> idx{0, 0, 5};
  EXPECT_EQ(s.removeIndices(idx), 2u);
  EXPECT_TRUE(s.consistent());
  EXPECT_EQ(s.size(), 5u);
  std::vector<std::size_t> bad{99};
  EXPECT_THROW(s.removeIndices(bad), std::out_of_range);
}

TYPED_TEST(ParticleSetTest, ReorderMovesEveryFieldTogether) {
  constexpr int D = TestFixture::D;
  auto s = makeSet<D>(6);
  std::vector<std::uint32_t> order{5, 3, 1, 0, 2, 4};
  s.reorder(order);
  EXPECT_TRUE(s.consistent());
  for (std::size_t k = 0; k < order.size(); ++k) {
    EXPECT_EQ(s.id[k], order[k]);
    EXPECT_EQ(s.position[k][D - 1], static_cast<Real>(order[k]));
    EXPECT_EQ(s.velocity[k][0], -static_cast<Real>(order[k]));
    EXPECT_EQ(s.mass[k], static_cast<Real>(1 + order[k]));
    EXPECT_EQ(s.indexOf(order[k]), k);
  }
}

}  // namespace
}  // namespace sph
