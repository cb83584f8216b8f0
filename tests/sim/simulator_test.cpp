#include "sonar/sim/simulator.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "sonar/core/error.hpp"
#include "test_worlds.hpp"

namespace sonar::sim {
namespace {

TEST(Simulator, GpsAndCompassAreRelativeToTheStart) {
  auto room = std::make_shared<const Scene>(test::boxRoom(8.0, 8.0));
  SimulatorConfig config;
  config.render = false;
  Simulator sim(config);
  core::Pose2 start;
  start.position_m = {4.0, 4.0};
  start.yaw_rad = 1.1;
  sim.reset(room, start);
  const auto& o1 = sim.step(Action::kMoveForward);
  EXPECT_NEAR(o1.gps_m.x(), 0.25, 1e-12);
  EXPECT_NEAR(o1.gps_m.y(), 0.0, 1e-12);
  sim.step(Action::kTurnLeft);
  sim.step(Action::kTurnLeft);
  sim.step(Action::kTurnLeft);  // now facing start-left (+90°)
  const auto& o2 = sim.step(Action::kMoveForward);
  EXPECT_NEAR(o2.gps_m.x(), 0.25, 1e-12);
  EXPECT_NEAR(o2.gps_m.y(), 0.25, 1e-12);
  EXPECT_NEAR(o2.compass_rad, M_PI / 2, 1e-12);
  EXPECT_EQ(o2.step, 5);
  EXPECT_NEAR(sim.pathLength(), 0.5, 1e-12);
  EXPECT_TRUE(o2.rgb.empty());
}

TEST(Simulator, RendersFramesAndStopEndsTheEpisode) {
  auto room = std::make_shared<const Scene>(test::boxRoom(6.0, 6.0));
  Simulator sim(SimulatorConfig{});
  core::Pose2 start;
  start.position_m = {3.0, 3.0};
  const auto& first = sim.reset(room, start);
  EXPECT_EQ(first.rgb.width, 640);
  EXPECT_EQ(first.depth.height, 480);
  EXPECT_EQ(first.ground_truth.room_id.at(240, 320), 0);
  sim.step(Action::kStop);
  EXPECT_TRUE(sim.stopped());
  const int steps = sim.steps();
  sim.step(Action::kMoveForward);
  EXPECT_EQ(sim.steps(), steps);
  EXPECT_EQ(sim.pose().position_m, start.position_m);
}

TEST(Simulator, StartInsideAnObstacleIsAnInputError) {
  auto room = std::make_shared<const Scene>(test::boxRoom(6.0, 6.0));
  SimulatorConfig config;
  config.render = false;
  Simulator sim(config);
  core::Pose2 start;
  start.position_m = {5.95, 3.0};
  EXPECT_THROW(sim.reset(room, start), core::InputError);
}

}  // namespace
}  // namespace sonar::sim
