// Multi-floor houses: the scene format's floors and stairs, walking layers, the body on a
// flight, geodesics across floors and the camera on an upper floor.
#include <gtest/gtest.h>

#include "sonar/sim/agent_body.hpp"
#include "sonar/sim/geodesic.hpp"
#include "sonar/sim/navigability.hpp"
#include "sonar/sim/renderer.hpp"
#include "sonar/sim/scene_check.hpp"
#include "sonar/sim/scene_io.hpp"
#include "sonar/sim/simulator.hpp"
#include "sonar/sim/topdown.hpp"
#include "test_worlds.hpp"

namespace sonar::sim {
namespace {

using sonar::test::errorOf;

constexpr int kUpper = 1, kFlight = 2;  // layers of twoFloorHouse: floors 0 and 1, then the flight

TEST(Floors, AMultiFloorSceneRoundTripsAndOldFilesStillLoad) {
  const Scene house = test::twoFloorHouse();
  const auto j = sceneToJson(house);
  EXPECT_EQ(j["format_version"], 2);
  EXPECT_EQ(j["floors"].size(), 2u);
  EXPECT_EQ(sceneFromJson(j, "two.json"), house);
  // A single-floor house is still written (and read) as version 1, without floor fields.
  const auto one = sceneToJson(test::boxRoom(4, 3));
  EXPECT_EQ(one["format_version"], 1);
  EXPECT_FALSE(one["rooms"][0].contains("floor"));
  EXPECT_EQ(sceneFromJson(one, "one.json"), test::boxRoom(4, 3));
}

TEST(Floors, BadFloorsAndStairsNameTheField) {
  const auto j = sceneToJson(test::twoFloorHouse());
  auto with = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json copy = j;
    edit(copy);
    return errorOf([&] { sceneFromJson(copy, "h.json"); });
  };
  EXPECT_EQ(with([](auto& c) { c["floors"][1]["elevation_m"] = 1.5; }),
            "h.json: floors[1].elevation_m: expected 2 to 6 m above the floor below");
  EXPECT_EQ(with([](auto& c) { c["floors"][0]["elevation_m"] = 0.5; }),
            "h.json: floors[0].elevation_m: expected 0 (the ground floor)");
  EXPECT_EQ(with([](auto& c) { c["rooms"][1]["floor"] = 2; }),
            "h.json: rooms[1].floor: expected a floor index in [0, 1]");
  EXPECT_EQ(with([](auto& c) { c["rooms"][1].erase("floor"); }),
            "h.json: rooms[1].floor: missing field");
  EXPECT_EQ(with([](auto& c) { c["stairs"][0]["steps"] = 14; }),
            "h.json: stairs[0].steps: expected 15 to 100 steps (risers of at most 0.2 m)");
  EXPECT_EQ(with([](auto& c) { c["stairs"][0]["floor"] = 1; }),
            "h.json: stairs[0].floor: expected the index of a floor with one above it");
  EXPECT_EQ(with([](auto& c) {
              c["walls"][0]["rooms"] = {0, 1};
            }),
            "h.json: walls[0].rooms: expected two rooms of one floor");
  EXPECT_EQ(with([](auto& c) { c["format_version"] = 1; }), "h.json: floors: unknown field");
}

TEST(Floors, EachFloorHasItsOwnNavigationAndTheStairwellIsOpen) {
  const Scene house = test::twoFloorHouse();
  const CollisionWorld world(house, {});
  ASSERT_EQ(world.layerCount(), 3);
  EXPECT_EQ(world.neighbourLayers(0), std::vector<int>({kFlight}));
  EXPECT_EQ(world.neighbourLayers(kFlight), std::vector<int>({0, kUpper}));
  // Under the flight (floor 0) and over it (the stairwell of floor 1) nobody stands.
  EXPECT_FALSE(world.bodyFits({4.0, 1.0}, 0));
  EXPECT_FALSE(world.bodyFits({4.0, 1.0}, kUpper));
  EXPECT_TRUE(world.bodyFits({4.0, 1.0}, kFlight));
  EXPECT_DOUBLE_EQ(world.surfaceHeight({4.0, 1.0}, kFlight), 1.5);
  // The wardrobe stands on floor 1 only: the maps of the two floors do not mix.
  EXPECT_TRUE(world.bodyFits({4.0, 3.0}, 0));
  EXPECT_FALSE(world.bodyFits({4.0, 3.0}, kUpper));
  const NavGrid lower = buildNavGrid(house, world, 0), upper = buildNavGrid(house, world, kUpper);
  const auto wardrobe = lower.geometry.index({4.0, 3.0});
  EXPECT_TRUE(lower.isNavigable(wardrobe));
  EXPECT_FALSE(upper.isNavigable(wardrobe));
  EXPECT_EQ(upper.room(wardrobe.row, wardrobe.col), 1);
  EXPECT_EQ(lower.room(wardrobe.row, wardrobe.col), 0);
  EXPECT_EQ(world.layerAt({7.0, 1.0}, 3.0), kUpper);
  EXPECT_EQ(world.layerAt({7.0, 1.0}, 0.0), 0);
  EXPECT_EQ(world.layerAt({4.0, 1.0}, 0.0), -1);
}

TEST(Floors, TheStairsAreWalkableUpAndDownWithTheDiscreteActions) {
  const Scene house = test::twoFloorHouse();
  const CollisionWorld world(house, {});
  AgentBody body(world, {});
  core::Pose2 start;
  start.position_m = {1.0, 1.0};
  ASSERT_TRUE(body.reset(start, 0.0));
  double previous = body.height();
  for (int i = 0; i < 24; ++i) {
    ASSERT_FALSE(body.apply(Action::kMoveForward)) << "step " << i;
    EXPECT_GE(body.height(), previous) << "step " << i;
    EXPECT_LE(body.height() - previous, kMaxStepRiseM + 1e-9) << "step " << i;
    previous = body.height();
  }
  EXPECT_NEAR(body.pose().position_m.x(), 7.0, 1e-9);
  EXPECT_EQ(body.layer(), kUpper);
  EXPECT_DOUBLE_EQ(body.height(), 3.0);
  for (int i = 0; i < 6; ++i) body.apply(Action::kTurnLeft);
  for (int i = 0; i < 24; ++i) {
    ASSERT_FALSE(body.apply(Action::kMoveForward)) << "step " << i;
    EXPECT_LE(body.height(), previous) << "step " << i;
    previous = body.height();
  }
  EXPECT_NEAR(body.pose().position_m.x(), 1.0, 1e-9);
  EXPECT_EQ(body.layer(), 0);
  EXPECT_DOUBLE_EQ(body.height(), 0.0);
  // Off the flight's side: the side wall stops the body, it does not fall or climb.
  core::Pose2 beside;
  beside.position_m = {4.0, 2.0};
  beside.yaw_rad = -M_PI / 2;
  ASSERT_TRUE(body.reset(beside, 0.0));
  int collisions = 0;
  for (int i = 0; i < 6; ++i) collisions += body.apply(Action::kMoveForward) ? 1 : 0;
  EXPECT_GT(collisions, 0);
  EXPECT_EQ(body.layer(), 0);
}

TEST(Floors, TheGeodesicAcrossFloorsIsTheHandComputedPath) {
  const Scene house = test::twoFloorHouse();
  const LayeredNav nav = buildLayeredNav(house, {});
  // Up the flight's centre line: 0.975 m of floor 0 to its foot, the 4 m run climbing 3 m
  // (5 m), then 0.975 m of floor 1 (points at cell centres).
  const Eigen::Vector2d a(1.025, 1.025), b(6.975, 1.025);
  const auto d = geodesicDistance(nav, {a, 0}, {b, kUpper});
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(*d, 0.975 + 5.0 + 0.975, 0.02);
  // The same two points are 5.95 m apart on floor 0 (beside the flight, which they pass
  // south of) ...
  const Eigen::Vector2d c(1.025, 3.025), e(6.975, 3.025);
  EXPECT_NEAR(*geodesicDistance(nav, {c, 0}, {e, 0}), 5.95, 0.02);
  // ... while on floor 1 the way from one end of the stairwell to the other goes round it,
  // between its side wall and the wardrobe: about 0.8 m up, 4.4 m along, 0.8 m down.
  const auto around = geodesicDistance(nav, {a, kUpper}, {b, kUpper});
  ASSERT_TRUE(around.has_value());
  EXPECT_GT(*around, 6.4);
  EXPECT_LT(*around, 6.9);
  // A single-layer field over one floor's grid gives what it gave before floors existed.
  const NavGrid lower = buildNavGrid(house, NavigabilityConfig{}, 0);
  EXPECT_EQ(geodesicDistance(lower, a, b), geodesicDistance(nav, {a, 0}, {b, 0}));
}

TEST(Floors, SceneCheckJoinsTheFloorsThroughTheStairs) {
  Scene house = test::twoFloorHouse();
  const auto result = checkScene(house);
  EXPECT_TRUE(result.valid) << (result.problems.empty() ? "" : result.problems.front());
  ASSERT_EQ(result.view_point_counts.size(), 1u);
  EXPECT_GT(result.view_point_counts[0], 0);
  // The main component spans both floors and the flight.
  const LayeredNav nav = buildLayeredNav(house, {});
  EXPECT_TRUE(nav.layers[0].inMainComponent(nav.geometry().index({1.0, 1.0})));
  EXPECT_TRUE(nav.layers[kUpper].inMainComponent(nav.geometry().index({7.0, 3.5})));
  EXPECT_TRUE(nav.layers[kFlight].inMainComponent(nav.geometry().index({4.0, 1.0})));
  const auto info = sceneInfo(house);
  EXPECT_EQ(info["floors"], 2);
  EXPECT_EQ(info["stairs"], 1);
  // Without the flight, floor 1 cannot be reached.
  house.stairs.clear();
  const auto cut = checkScene(house);
  EXPECT_FALSE(cut.valid);
  ASSERT_FALSE(cut.problems.empty());
  EXPECT_EQ(cut.problems.front(),
            "room 1 (bedroom, floor 1) is not reachable from the rest of the house");
  EXPECT_EQ(sceneInfo(test::boxRoom(4, 3))["floors"], 1);
}

TEST(Floors, TheCameraSeesTheUpperFloorFromItsHeight) {
  SimulatorConfig config;
  config.renderer.camera.width_px = 64;
  config.renderer.camera.height_px = 48;
  Simulator sim(config);
  auto house = std::make_shared<const Scene>(test::twoFloorHouse());
  core::Pose2 start;
  start.position_m = {7.5, 3.3};
  start.yaw_rad = M_PI;  // towards the wardrobe, along y = 3.3
  const auto& upper = sim.reset(house, start, -1, 3.0);
  EXPECT_EQ(sim.layer(), kUpper);
  const int centre = (48 / 2) * 64 + 32;
  // The wardrobe's near end is at x = 5, 2.5 m ahead: on floor 1 the camera sees it ...
  EXPECT_EQ(upper.ground_truth.object_id.data[centre], 1);
  EXPECT_NEAR(upper.depth.data[centre], 2.5, 0.01);
  // ... and from floor 0, at the same x-y, it does not.
  const auto& lower = sim.reset(house, start, -1, 0.0);
  EXPECT_EQ(sim.layer(), 0);
  EXPECT_NE(lower.ground_truth.object_id.data[centre], 1);
  // Walking the flight adds its climb to the path: 24 steps of 0.25 m, 3 m up on the way.
  core::Pose2 foot;
  foot.position_m = {1.0, 1.0};
  sim.reset(house, foot, -1, 0.0);
  for (int i = 0; i < 24; ++i) sim.step(Action::kMoveForward);
  EXPECT_EQ(sim.collisions(), 0);
  EXPECT_NEAR(sim.pathLength(), 2.0 + 5.0, 1e-6);
  EXPECT_DOUBLE_EQ(sim.height(), 3.0);
  // The 3-D GPS's height is the climb from the start.
  EXPECT_DOUBLE_EQ(sim.observation().gps_height_m, 3.0);
}

TEST(Floors, TheTopdownDrawsOneFloorAtATime) {
  const Scene house = test::twoFloorHouse();
  const LayeredNav nav = buildLayeredNav(house, {});
  TopdownConfig tc;
  tc.labels = false;
  tc.floor = 0;
  const cv::Mat ground = drawTopdown(house, nav.layers[0], tc);
  tc.floor = kUpper;
  const cv::Mat upper = drawTopdown(house, nav.layers[kUpper], tc);
  // The wardrobe upstairs is drawn on floor 1 only; downstairs its place is living-room floor.
  const cv::Point wardrobe = topdownPixel(house, tc, {4.0, 3.35});
  const cv::Scalar living = roomTypeColor(RoomType::kLivingRoom);
  const cv::Vec3b g = ground.at<cv::Vec3b>(wardrobe), u = upper.at<cv::Vec3b>(wardrobe);
  EXPECT_EQ(g, cv::Vec3b(living[0], living[1], living[2]));
  const cv::Scalar bedroom = roomTypeColor(RoomType::kBedroom);
  EXPECT_NE(u, cv::Vec3b(bedroom[0], bedroom[1], bedroom[2]));
  EXPECT_NE(u, g);
}

}  // namespace
}  // namespace sonar::sim
