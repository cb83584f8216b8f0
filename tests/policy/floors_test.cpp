// Floors: stair cues from depth, exits from cues, and the agent taking the stairs with a map per
// floor (docs/agent.md, "Floors").

#include <cmath>
#include <memory>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "policy/agent_test_util.hpp"
#include "sim/test_worlds.hpp"
#include "sonar/core/categories.hpp"
#include "sonar/mapping/fusion_map_builder.hpp"
#include "sonar/mapping/stair_cues.hpp"
#include "sonar/policy/floor_exits.hpp"
#include "sonar/policy/sonar_agent.hpp"
#include "sonar/sim/simulator.hpp"

namespace sonar::policy {
namespace {

/// The cues of one frame from `start` (world frame; the map frame is the start's, so cue
/// positions are relative to it, x along the heading).
mapping::StairCues cuesFrom(const sim::Scene& scene, const core::Pose2& start, double height_m) {
  sim::Simulator sim({});
  const core::Observation& obs =
      sim.reset(std::make_shared<const sim::Scene>(scene), start, -1, height_m);
  mapping::FusionMapBuilder builder;
  return mapping::detectStairCues(
      obs.depth, builder.projection(obs, mapping::FusionMapBuilder::agentPose(obs)));
}

/// Cues from `start` expressed in the frame of `frame` (world positions relative to its
/// position, along its heading), so that views from several poses share one map.
mapping::StairCues cuesIn(const sim::Scene& scene, const core::Pose2& start, double height_m,
                          const core::Pose2& frame) {
  mapping::StairCues cues = cuesFrom(scene, start, height_m);
  const Eigen::Rotation2Dd to_world(start.yaw_rad), to_frame(-frame.yaw_rad);
  for (mapping::StairPoint& p : cues.rising)
    p.position_m = to_frame * (to_world * p.position_m + start.position_m - frame.position_m);
  for (mapping::StairEdge& e : cues.drops) {
    e.position_m = to_frame * (to_world * e.position_m + start.position_m - frame.position_m);
    e.direction = to_frame * (to_world * e.direction);
  }
  return cues;
}

core::Pose2 pose(double x, double y, double yaw) {
  core::Pose2 p;
  p.position_m = {x, y};
  p.yaw_rad = yaw;
  return p;
}

// The test house: one 8 m x 4 m room per floor, a flight from (2, 1) up to (6, 1) (16 risers,
// 3 m), a wardrobe upstairs (the agent tests add a bed upstairs and a cabinet downstairs).
TEST(StairCues, AFlightRisesSeenFromItsFootAndItsTopEdgeDropsSeenFromAbove) {
  const sim::Scene house = sim::test::twoFloorHouse();
  // From the foot, 1.2 m before the first riser, looking up the flight (+x).
  const mapping::StairCues up = cuesFrom(house, pose(0.8, 1.0, 0.0), 0.0);
  ASSERT_GT(up.rising.size(), 20u);
  EXPECT_TRUE(up.drops.empty());
  double top = 0.0;
  for (const mapping::StairPoint& p : up.rising) {
    // Every point on the flight: 1.2 to 5.2 m ahead, within its 1.2 m width.
    EXPECT_GE(p.position_m.x(), 1.1);
    EXPECT_LE(p.position_m.x(), 5.3);
    EXPECT_LE(std::abs(p.position_m.y()), 0.65);
    // On the steps (16 risers of 0.1875 m over 4 m), or on the side walls (1 m railings, whose
    // top edge runs up to a riser higher) at the flight's edges.
    const double surface = std::clamp(p.position_m.x() - 1.2, 0.0, 4.0) * 0.75;
    if (std::abs(p.position_m.y()) <= 0.4) {
      EXPECT_NEAR(p.height_m, surface, 0.3);
    } else {
      EXPECT_GE(p.height_m, surface - 0.3);
      EXPECT_LE(p.height_m, surface + 1.4);
    }
    top = std::max(top, p.height_m);
  }
  EXPECT_GE(top, 1.5);

  // From the upper floor, 1.5 m beyond the top, looking down the flight (-x).
  const mapping::StairCues down = cuesFrom(house, pose(7.5, 1.0, M_PI), 3.0);
  EXPECT_TRUE(down.rising.empty());
  ASSERT_GE(down.drops.size(), 5u);
  for (const mapping::StairEdge& e : down.drops) {
    // The last floor before the drop: about 1.5 m ahead (x = 6 in the world), looking ahead.
    EXPECT_NEAR(e.position_m.x(), 1.5, 0.3);
    EXPECT_LE(std::abs(e.position_m.y()), 0.65);
    EXPECT_GT(e.direction.x(), 0.7);
  }
}

TEST(StairCues, WallsAndFurnitureAreNotStairs) {
  sim::Scene room = sim::test::boxRoom(8.0, 5.0);
  sim::SceneObject bed = sim::test::boxObject(1, "bed", {5.0, 1.5, 0.3}, {2.0, 1.6, 0.6});
  bed.parts.push_back({{0.95, 0.0, 0.25}, {0.1, 1.6, 1.1}});  // a headboard at the far end
  room.objects.push_back(bed);
  room.objects.push_back(sim::test::boxObject(2, "cabinet", {4.0, 4.2, 0.9}, {0.6, 1.0, 1.8}));
  room.objects.push_back(sim::test::boxObject(3, "table", {3.5, 2.8, 0.74}, {1.2, 0.8, 0.04}));
  room.objects.push_back(sim::test::boxObject(4, "chair", {2.8, 3.3, 0.23}, {0.45, 0.45, 0.45}));
  for (int turn = 0; turn < 12; ++turn) {
    // From afar, and so near the bed's foot (0.6 m) that the floor before it is not seen.
    for (const Eigen::Vector2d& p :
         {Eigen::Vector2d(1.0, 2.5), Eigen::Vector2d(7.0, 3.5), Eigen::Vector2d(3.4, 1.5)}) {
      const mapping::StairCues cues = cuesFrom(room, pose(p.x(), p.y(), turn * M_PI / 6), 0.0);
      EXPECT_TRUE(cues.rising.empty()) << "turn " << turn;
      EXPECT_TRUE(cues.drops.empty()) << "turn " << turn;
    }
  }
}

TEST(StairCues, ASofaSeenFromBesideItIsNotAFlight) {
  // A sofa 0.4 m out from the wall x = 0, facing +x: seat 0.62 m high and 0.3 m deep, then a
  // 0.85 m back. From under a metre the frame starts on its front (the floor before it is below the
  // view): front, seat, back rise like two big steps; a flight has three risers or more.
  sim::Scene room = sim::test::boxRoom(6.0, 5.0);
  sim::SceneObject sofa = sim::test::boxObject(1, "sofa", {0.65, 2.5, 0.425}, {0.4, 2.0, 0.85});
  sofa.parts = {{{0.05, 0.0, 0.31 - 0.425}, {0.3, 2.0, 0.62}},
                {{-0.15, 0.0, 0.0}, {0.1, 2.0, 0.85}}};
  room.objects.push_back(sofa);
  for (const double gap : {0.7, 0.8, 0.86, 0.95, 1.1, 1.5, 2.5}) {
    for (const double yaw : {M_PI - 0.3, M_PI, M_PI + 0.3}) {
      const mapping::StairCues cues = cuesFrom(room, pose(0.85 + gap, 2.5, yaw), 0.0);
      EXPECT_TRUE(cues.rising.empty()) << "gap " << gap << " yaw " << yaw;
    }
  }
}

TEST(StairMap, CuesBecomeOneExitUpAndOneDownAlongTheFlight) {
  const sim::Scene house = sim::test::twoFloorHouse();
  StairMap below;
  below.add(cuesFrom(house, pose(0.8, 1.0, 0.0), 0.0));
  below.add(cuesIn(house, pose(0.6, 1.5, -0.3), 0.0, pose(0.8, 1.0, 0.0)));
  const std::vector<StairExit> up = below.exits();
  ASSERT_EQ(up.size(), 1u);
  EXPECT_TRUE(up[0].up);
  EXPECT_GT(up[0].direction.x(), 0.95);
  // The first riser is 1.2 m ahead; the entry stands 0.4 m before it, on the flight's axis.
  EXPECT_NEAR(up[0].entry_m.x(), 0.8, 0.25);
  EXPECT_NEAR(up[0].entry_m.y(), 0.0, 0.25);

  StairMap above;
  above.add(cuesFrom(house, pose(7.5, 1.0, M_PI), 3.0));
  const std::vector<StairExit> down = above.exits();
  ASSERT_EQ(down.size(), 1u);
  EXPECT_FALSE(down[0].up);
  EXPECT_GT(down[0].direction.x(), 0.95);  // ahead of the start heading (the world's -x)
  EXPECT_NEAR(down[0].entry_m.x(), 1.1, 0.3);
}

struct FloorRun {
  bool stopped = false;
  double height_m = 0.0;
  double bed_distance_m = 1e9;  ///< From the upstairs bed's footprint.
  int steps = 0;
};

/// The agent in the test house from the ground floor, told to find a bed (a goal category; the
/// house's wardrobe is not one), which stands upstairs only.
FloorRun findBedUpstairs(SonarAgent& agent, int max_steps) {
  sim::Scene house = sim::test::twoFloorHouse();
  // A cabinet downstairs only, where upstairs is free floor.
  house.objects.push_back(sim::test::boxObject(2, "cabinet", {4.5, 2.5, 0.6}, {0.8, 0.6, 1.2}));
  sim::Simulator sim({});
  // Upstairs at the far (west) end: the way there from the stairs' top passes where the
  // cabinet stands downstairs.
  house.objects.push_back(
      sim::test::boxObject(3, "bed", {1.0, 3.2, 3.25}, {1.4, 1.2, 0.5}, 0.0, /*room=*/1));
  const int goal = *core::labelId("bed");
  const core::Observation* obs =
      &sim.reset(std::make_shared<const sim::Scene>(house), pose(0.6, 1.8, -M_PI / 2), goal);
  agent.reset(goal, 11);
  FloorRun out;
  for (; out.steps < max_steps; ++out.steps) {
    const core::Action a = agent.act(*obs);
    obs = &sim.step(a);
    if (a == core::Action::kStop) {
      out.stopped = true;
      break;
    }
  }
  out.height_m = sim.height();
  // Distance from the bed's footprint (x 0.3..1.7, y 2.6..3.8).
  const Eigen::Vector2d p = sim.pose().position_m;
  const Eigen::Vector2d nearest(std::clamp(p.x(), 0.3, 1.7), std::clamp(p.y(), 2.6, 3.8));
  out.bed_distance_m = (p - nearest).norm();
  return out;
}

TEST(SonarAgent, ClimbsTheStairsToATargetUpstairsWithAMapPerFloor) {
  for (const Exploration exploration : {Exploration::kDar, Exploration::kNearestFrontier}) {
    SonarAgentConfig config;
    config.exploration = exploration;
    auto agent = test::makeAgent(config);
    const FloorRun r = findBedUpstairs(*agent, 400);
    EXPECT_TRUE(r.stopped) << agent->name();
    EXPECT_NEAR(r.height_m, 3.0, 0.01) << agent->name();
    EXPECT_LE(r.bed_distance_m, 1.0) << agent->name();
    // Up once: the stairwell seen again from upstairs (its drop edge from another place than
    // where the body arrived) is the flight it came by, which leads back to a floor visited
    // already and is not taken while this floor has frontiers.
    EXPECT_EQ(agent->episodeInfo()["floor_changes"].get<int>(), 1) << agent->name();
    ASSERT_EQ(agent->floorCount(), 2);
    EXPECT_EQ(agent->currentFloor(), 1);

    // The maps do not mix floors: the cabinet downstairs (world (4.1..4.9, 2.2..2.8), the start
    // frame turned by -90° from (0.6, 1.8)) is in the ground floor's obstacles only, and upstairs
    // saw that place as free.
    const auto& ground = agent->floorMaps(0).maps();
    const auto& upper = agent->floorMaps(1).maps();
    const auto to_map = [](double x, double y) { return Eigen::Vector2d(1.8 - y, x - 0.6); };
    int ground_hits = 0, upper_hits = 0, upper_seen = 0;
    for (double x = 4.2; x <= 4.8; x += 0.05) {
      for (double y = 2.15; y <= 2.75; y += 0.05) {
        const core::CellIndex c = ground.geometry.index(to_map(x, y));
        ground_hits += ground.obstacle(c.row, c.col);
        upper_hits += upper.obstacle(c.row, c.col);
        upper_seen += upper.explored(c.row, c.col);
      }
    }
    EXPECT_GT(ground_hits, 0) << agent->name();
    EXPECT_EQ(upper_hits, 0) << agent->name();
    EXPECT_GT(upper_seen, 0) << agent->name();
  }
}

TEST(SonarAgent, WithFloorsDisabledItKeepsToItsFloor) {
  SonarAgentConfig config;
  config.components.floors = false;
  auto agent = test::makeAgent(config);
  const FloorRun r = findBedUpstairs(*agent, 400);
  EXPECT_NEAR(r.height_m, 0.0, 1e-9);
  EXPECT_EQ(agent->floorCount(), 1);
  EXPECT_FALSE(agent->episodeInfo().contains("floor_changes"));
}

}  // namespace
}  // namespace sonar::policy
