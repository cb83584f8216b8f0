#include "sonar/sim/agent_body.hpp"

#include <gtest/gtest.h>

#include "sonar/core/rng.hpp"
#include "sonar/sim/house_generator.hpp"
#include "test_worlds.hpp"

namespace sonar::sim {
namespace {

TEST(AgentBody, TwelveTurnsGiveBackTheHeadingExactly) {
  const Scene room = test::boxRoom(6.0, 6.0);
  const CollisionWorld world(room, {});
  AgentBody body(world, {});
  core::Pose2 start;
  start.position_m = {3.0, 3.0};
  start.yaw_rad = 0.7312;
  ASSERT_TRUE(body.reset(start));
  for (Action a : {Action::kTurnLeft, Action::kTurnRight}) {
    for (int i = 0; i < 12; ++i) body.apply(a);
    EXPECT_EQ(body.pose().yaw_rad, start.yaw_rad);
    EXPECT_EQ(body.relativeYaw(), 0.0);
  }
  for (int i = 0; i < 1200; ++i) body.apply(i % 3 ? Action::kTurnLeft : Action::kTurnRight);
  // 800 left and 400 right turns: net 400 = 33 * 12 + 4 turns, i.e. 120° from the start.
  EXPECT_NEAR(body.relativeYaw(), 2.0 * M_PI / 3.0, 1e-12);
}

TEST(AgentBody, ForwardTurnAroundForwardReturnsToStart) {
  const Scene room = test::boxRoom(8.0, 8.0);
  const CollisionWorld world(room, {});
  AgentBody body(world, {});
  core::Rng rng(test::testSeed());
  for (int trial = 0; trial < 20; ++trial) {
    core::Pose2 start;
    start.position_m = {4.0, 4.0};
    start.yaw_rad = rng.uniform(-M_PI, M_PI);
    ASSERT_TRUE(body.reset(start));
    for (int i = 0; i < 4; ++i) ASSERT_FALSE(body.apply(Action::kMoveForward));
    EXPECT_NEAR((body.pose().position_m - start.position_m).norm(), 1.0, 1e-12);
    for (int i = 0; i < 6; ++i) body.apply(Action::kTurnLeft);
    for (int i = 0; i < 4; ++i) ASSERT_FALSE(body.apply(Action::kMoveForward));
    EXPECT_LT((body.pose().position_m - start.position_m).norm(), 1e-9);
  }
}

TEST(AgentBody, WalkingIntoAWallCollidesAndStays) {
  const Scene room = test::boxRoom(6.0, 6.0);
  const CollisionWorld world(room, {});
  AgentBody body(world, {});
  core::Pose2 start;
  start.position_m = {3.0, 3.0};
  start.yaw_rad = 0.0;  // facing the wall at x = 6
  ASSERT_TRUE(body.reset(start));
  int moves = 0;
  while (!body.apply(Action::kMoveForward)) ++moves;
  // Free space ends at 6 - 0.05 - 0.18 = 5.77: from 3.0, eleven steps of 0.25 reach 5.75.
  EXPECT_EQ(moves, 11);
  const auto before = body.pose().position_m;
  EXPECT_TRUE(body.apply(Action::kMoveForward));
  EXPECT_EQ(body.pose().position_m, before);
}

TEST(AgentBody, RandomActionsNeverPutTheBodyInsideAnything) {
  const auto seed = test::testSeed();
  SCOPED_TRACE("seed " + std::to_string(seed) + " (override with SONAR_TEST_SEED)");
  const Scene house = generateHouse(2, {});
  const CollisionWorld world(house, {});
  const NavGrid grid = buildNavGrid(house, {});
  std::vector<core::CellIndex> cells;
  for (int r = 0; r < grid.geometry.rows(); ++r) {
    for (int c = 0; c < grid.geometry.cols(); ++c) {
      if (grid.inMainComponent({r, c})) cells.push_back({r, c});
    }
  }
  core::Rng rng(seed);
  AgentBody body(world, {});
  int collisions = 0;
  for (int episode = 0; episode < 30; ++episode) {
    core::Pose2 start;
    start.position_m =
        grid.geometry.position(cells[rng.uniformInt(0, static_cast<int>(cells.size()) - 1)]);
    start.yaw_rad = rng.uniform(-M_PI, M_PI);
    ASSERT_TRUE(body.reset(start));
    for (int step = 0; step < 200; ++step) {
      const auto before = body.pose();
      const double u = rng.uniform01();
      const Action a =
          u < 0.6 ? Action::kMoveForward : (u < 0.8 ? Action::kTurnLeft : Action::kTurnRight);
      const bool collided = body.apply(a);
      const auto after = body.pose();
      ASSERT_TRUE(world.bodyFits(after.position_m));
      if (collided) {
        ++collisions;
        ASSERT_EQ(after.position_m, before.position_m);
      } else if (a == Action::kMoveForward) {
        ASSERT_NEAR((after.position_m - before.position_m).norm(), 0.25, 1e-12);
      }
    }
  }
  EXPECT_GT(collisions, 10);  // the walk really met walls and furniture
}

TEST(AgentBody, StartInsideAWallIsRefused) {
  const Scene room = test::boxRoom(6.0, 6.0);
  const CollisionWorld world(room, {});
  AgentBody body(world, {});
  core::Pose2 start;
  start.position_m = {0.1, 3.0};
  EXPECT_FALSE(body.reset(start));
}

}  // namespace
}  // namespace sonar::sim
