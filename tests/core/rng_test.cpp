#include "sonar/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace sonar::core {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.nextU64();
    EXPECT_EQ(x, b.nextU64());
    differs = differs || x != c.nextU64();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, ForkDoesNotAdvanceParentAndStreamsDiffer) {
  Rng a(7), b(7);
  Rng f1 = a.fork(1), f2 = a.fork(2);
  EXPECT_EQ(a.nextU64(), b.nextU64());
  EXPECT_NE(f1.nextU64(), f2.nextU64());
  EXPECT_EQ(Rng(7).fork(1).nextU64(), Rng(7).fork(1).nextU64());
}

TEST(Rng, UniformIntCoversInclusiveRangeEvenly) {
  Rng rng(1);
  std::vector<int> counts(6, 0);
  const int n = 60000;
  for (int i = 0; i < n; ++i) {
    const int v = rng.uniformInt(3, 8);
    ASSERT_GE(v, 3);
    ASSERT_LE(v, 8);
    ++counts[v - 3];
  }
  for (int c : counts) EXPECT_NEAR(c, n / 6.0, 5 * std::sqrt(n / 6.0));
}

TEST(Rng, WeightedIndexNeverPicksZeroWeight) {
  Rng rng(3);
  int ones = 0;
  for (int i = 0; i < 10000; ++i) {
    const auto k = rng.weightedIndex({0.0, 1.0, 3.0, 0.0});
    ASSERT_TRUE(k == 1 || k == 2);
    ones += k == 1;
  }
  EXPECT_NEAR(ones / 10000.0, 0.25, 0.03);
}

TEST(Rng, Uniform01InUnitInterval) {
  Rng rng(5);
  double sum = 0.0;
  for (int i = 0; i < 10000; ++i) {
    const double u = rng.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 10000.0, 0.5, 0.02);
}

}  // namespace
}  // namespace sonar::core
