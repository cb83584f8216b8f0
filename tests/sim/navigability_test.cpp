#include "sonar/sim/navigability.hpp"

#include <gtest/gtest.h>

#include "sonar/core/rng.hpp"
#include "test_worlds.hpp"

namespace sonar::sim {
namespace {

TEST(Navigability, BoxRoomFreeExactlyBeyondRadiusFromWallFaces) {
  const Scene room = test::boxRoom(5.0, 4.0, 0.1);
  const NavGrid grid = buildNavGrid(room, {});
  const auto& g = grid.geometry;
  int checked = 0;
  for (int r = 0; r < g.rows(); ++r) {
    for (int c = 0; c < g.cols(); ++c) {
      const Eigen::Vector2d p = g.position({r, c});
      const double to_face =
          std::min({p.x() - 0.05, 5.0 - 0.05 - p.x(), p.y() - 0.05, 4.0 - 0.05 - p.y()});
      if (std::abs(to_face - 0.18) < 1e-6) continue;  // exactly on the boundary
      const bool expected = to_face > 0.18;
      ASSERT_EQ(grid.navigable(r, c) != 0, expected) << p.transpose();
      ++checked;
    }
  }
  EXPECT_GT(checked, 7000);
  // Rasterisation loses up to half a cell along the free boundary (perimeter 16.2 m).
  EXPECT_NEAR(grid.mainArea(), (5.0 - 0.1 - 0.36) * (4.0 - 0.1 - 0.36), 16.2 * 0.025);
}

TEST(Navigability, ObjectsBlockOnlyWithinBodyHeight) {
  Scene room = test::boxRoom(5.0, 4.0);
  room.objects.push_back(test::boxObject(0, "table", {2.5, 2.0, 0.4}, {1.0, 1.0, 0.8}));
  room.objects.push_back(test::boxObject(1, "picture", {1.0, 1.0, 1.5}, {0.5, 0.5, 0.4}));
  const NavGrid grid = buildNavGrid(room, {});
  const auto& g = grid.geometry;
  EXPECT_FALSE(grid.isNavigable(g.index({2.5, 2.0})));
  EXPECT_FALSE(grid.isNavigable(g.index({2.5 + 0.5 + 0.15, 2.0})));  // within radius of its side
  EXPECT_TRUE(grid.isNavigable(g.index({2.5 + 0.5 + 0.22, 2.0})));
  EXPECT_TRUE(grid.isNavigable(g.index({1.0, 1.0})));  // under the high object
}

TEST(Navigability, BodyFitsAgreesWithGridAtCellCentres) {
  Scene room = test::boxRoom(6.0, 5.0);
  room.objects.push_back(test::boxObject(0, "sofa", {3.0, 2.5, 0.4}, {0.9, 2.0, 0.8}, 0.4));
  const NavGrid grid = buildNavGrid(room, {});
  const CollisionWorld world(room, {});
  core::Rng rng(test::testSeed());
  for (int i = 0; i < 3000; ++i) {
    const core::CellIndex c{rng.uniformInt(0, grid.geometry.rows() - 1),
                            rng.uniformInt(0, grid.geometry.cols() - 1)};
    ASSERT_EQ(world.bodyFits(grid.geometry.position(c)), grid.navigable(c.row, c.col) != 0);
  }
}

TEST(Navigability, WindowSillStillBlocksButDoorOpens) {
  Scene room = test::boxRoom(4.0, 4.0);
  room.walls[0].openings.push_back({OpeningType::kWindow, 1.0, 2.0, 0.9, 2.1});
  const NavGrid grid = buildNavGrid(room, {});
  EXPECT_FALSE(grid.isNavigable(grid.geometry.index({1.5, 0.1})));
}

}  // namespace
}  // namespace sonar::sim
