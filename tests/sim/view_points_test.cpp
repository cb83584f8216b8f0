#include "sonar/sim/view_points.hpp"

#include <gtest/gtest.h>

#include "test_worlds.hpp"

namespace sonar::sim {
namespace {

TEST(ViewPoints, OpenRoomObjectSeenFromRingWithinOneMetre) {
  Scene room = test::boxRoom(6.0, 6.0);
  room.objects.push_back(test::boxObject(0, "bed", {3.0, 3.0, 0.3}, {2.0, 1.4, 0.6}));
  const NavGrid grid = buildNavGrid(room, {});
  const auto vps = computeViewPoints(room, grid, {});
  ASSERT_EQ(vps.size(), 1u);
  EXPECT_GT(vps[0].size(), 500u);
  for (const auto& p : vps[0]) {
    EXPECT_LE(room.objects[0].envelope().footprintDistance(p), 1.0 + 1e-9);
    EXPECT_TRUE(grid.inMainComponent(grid.geometry.index(p)));
  }
}

TEST(ViewPoints, HiddenBehindTallBoxAndSealedRoomGiveNone) {
  Scene s = test::boxRoom(6.0, 6.0);
  // A small sealed closet in the corner [0, 1.2] x [0, 1.2] with the object inside.
  Room closet;
  closet.id = 1;
  closet.type = RoomType::kCloset;
  closet.polygon = {{0.2, 0.2}, {1.4, 0.2}, {1.4, 1.4}, {0.2, 1.4}};
  s.rooms.push_back(closet);
  auto walls = test::wallsAround(closet.polygon, 1, 0.1, 10);
  s.walls.insert(s.walls.end(), walls.begin(), walls.end());
  s.objects.push_back(test::boxObject(0, "clothes", {0.8, 0.8, 0.3}, {0.3, 0.3, 0.3}, 0.0, 1));
  const NavGrid grid = buildNavGrid(s, {});
  const auto vps = computeViewPoints(s, grid, {});
  EXPECT_TRUE(vps[0].empty());
  // With a door, the object becomes visible from the main room.
  s.walls[4 + 1].openings.push_back({OpeningType::kDoor, 0.1, 1.1, 0.0, 2.0});  // east side
  const NavGrid open = buildNavGrid(s, {});
  EXPECT_FALSE(computeViewPoints(s, open, {})[0].empty());
}

TEST(ViewPoints, OcclusionByAnotherObject) {
  Scene s = test::boxRoom(6.0, 6.0);
  // A low box in a corner, fenced off by two tall boxes meeting in an L.
  s.objects.push_back(test::boxObject(0, "cushion", {0.3, 0.3, 0.1}, {0.2, 0.2, 0.2}));
  s.objects.push_back(test::boxObject(1, "wardrobe", {0.525, 0.7, 1.1}, {0.95, 0.2, 2.2}));
  s.objects.push_back(test::boxObject(2, "wardrobe", {0.7, 0.325, 1.1}, {0.2, 0.55, 2.2}));
  const NavGrid grid = buildNavGrid(s, {});
  const auto vps = computeViewPoints(s, grid, {});
  EXPECT_TRUE(vps[0].empty());
  EXPECT_FALSE(vps[1].empty());
  // Remove one fence and the cushion is seen.
  s.objects.pop_back();
  const NavGrid open = buildNavGrid(s, {});
  EXPECT_FALSE(computeViewPoints(s, open, {})[0].empty());
}

}  // namespace
}  // namespace sonar::sim
