#include "sonar/core/grid_geometry.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "sonar/core/rng.hpp"
#include "test_util.hpp"

namespace sonar::core {
namespace {

using sonar::test::testSeed;

TEST(GridGeometry, IndexOfPositionIsIdentity) {
  const auto seed = testSeed();
  SCOPED_TRACE("seed " + std::to_string(seed) + " (override with SONAR_TEST_SEED)");
  Rng rng(seed);
  const GridGeometry g({-3.2, 1.7}, 0.05, 300, 400);
  for (int i = 0; i < 2000; ++i) {
    const CellIndex c{rng.uniformInt(0, 299), rng.uniformInt(0, 399)};
    ASSERT_EQ(g.index(g.position(c)), c);
    ASSERT_EQ(g.fromLinear(g.linear(c)), c);
  }
}

TEST(GridGeometry, RowsRunAlongYColsAlongX) {
  const GridGeometry g({0.0, 0.0}, 0.5, 10, 20);
  EXPECT_EQ(g.index({1.2, 0.1}), (CellIndex{0, 2}));
  EXPECT_EQ(g.index({0.1, 1.2}), (CellIndex{2, 0}));
  EXPECT_FALSE(g.contains(g.index({-0.1, 0.0})));
}

TEST(GridGeometry, CoveringContainsBoundsWithMargin) {
  const auto g = GridGeometry::covering({-1.03, 2.0}, {4.0, 5.51}, 0.05, 0.2);
  EXPECT_LE(g.origin().x(), -1.23 + 1e-9);
  EXPECT_LE(g.origin().y(), 1.8 + 1e-9);
  EXPECT_GE(g.origin().x() + g.cols() * 0.05, 4.2 - 1e-9);
  EXPECT_GE(g.origin().y() + g.rows() * 0.05, 5.71 - 1e-9);
}

}  // namespace
}  // namespace sonar::core
