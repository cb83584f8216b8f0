#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sonar/core/geometry.hpp"
#include "sonar/sim/procthor_import.hpp"
#include "sonar/sim/scene_check.hpp"
#include "test_util.hpp"

namespace sonar::sim {
namespace {

using nlohmann::json;

json pt(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }

json wallPlane(const std::string& id, const std::string& room, double x0, double z0, double x1,
               double z1, bool empty = false) {
  json w = {{"id", id},
            {"roomId", room},
            {"polygon", {pt(x0, 0, z0), pt(x1, 0, z1), pt(x0, 2.5, z0), pt(x1, 2.5, z1)}}};
  if (empty) w["empty"] = true;
  return w;
}

/// Two rooms side by side in ProcTHOR's frame: a bedroom x in [0, 4], z in [0, 3] and a
/// bathroom x in [4, 6], z in [0, 3], a door between them, a window in the bedroom's z = 0
/// wall, a bed (rotated 90 degrees) with a pillow on it, and a toilet.
json handMadeHouse() {
  json house;
  house["rooms"] = {{{"id", "room|1"},
                     {"roomType", "Bedroom"},
                     {"floorPolygon", {pt(0, 0, 0), pt(0, 0, 3), pt(4, 0, 3), pt(4, 0, 0)}}},
                    {{"id", "room|2"},
                     {"roomType", "Bathroom"},
                     {"floorPolygon", {pt(4, 0, 0), pt(4, 0, 3), pt(6, 0, 3), pt(6, 0, 0)}}}};
  house["walls"] = {wallPlane("wall|1|0|0|4|0", "room|1", 4, 0, 0, 0),
                    wallPlane("wall|1|4|0|4|3", "room|1", 4, 0, 4, 3),
                    wallPlane("wall|2|4|0|4|3", "room|2", 4, 0, 4, 3),
                    wallPlane("wall|exterior|0|0|4|0", "room|1", 0, 0, 4, 0)};
  // Door: 1.0 .. 2.0 m from the plane's first point (4, 0) towards (4, 3): z in [1, 2].
  house["doors"] = {{{"id", "door|1|2"},
                     {"room0", "room|1"},
                     {"room1", "room|2"},
                     {"wall0", "wall|1|4|0|4|3"},
                     {"holePolygon", {pt(1.0, 0, 0), pt(2.0, 2.1, 0)}}}};
  // Window: 0.5 .. 1.5 m from (4, 0) towards (0, 0): x in [2.5, 3.5], 0.8 .. 1.8 m high.
  house["windows"] = {{{"id", "window|1|0"},
                       {"room0", "room|1"},
                       {"room1", "room|1"},
                       {"wall0", "wall|1|0|0|4|0"},
                       {"holePolygon", {pt(0.5, 0.8, 0), pt(1.5, 1.8, 0)}}}};
  json pillow = {
      {"assetId", "pillow_1"}, {"position", pt(1.0, 0.75, 1.5)}, {"rotation", pt(0, 90, 0)}};
  house["objects"] = {
      {{"assetId", "Bed_13"},
       {"position", pt(1.2, 0.42, 1.5)},
       {"rotation", pt(0, 90, 0)},
       {"children", {pillow}}},
      {{"assetId", "Toilet_2"}, {"position", pt(5.5, 0.47, 1.5)}, {"rotation", pt(0, 270, 0)}}};
  return house;
}

const SceneObject* find(const Scene& s, const std::string& category) {
  for (const auto& o : s.objects)
    if (o.category == category) return &o;
  return nullptr;
}

TEST(ProcthorImport, ConvertsYUpToZUp) {
  const ProcthorImport imp = importProcthorHouse(handMadeHouse(), "house.json", "hand_made");
  const Scene& s = imp.scene;
  ASSERT_EQ(s.rooms.size(), 2u);
  EXPECT_EQ(s.rooms[0].type, RoomType::kBedroom);
  EXPECT_EQ(s.rooms[1].type, RoomType::kBathroom);
  // ProcTHOR (x, z) is our floor (x, y); polygons come out counter-clockwise in our frame.
  for (const auto& r : s.rooms) EXPECT_GT(core::polygonArea(r.polygon), 0.0);
  EXPECT_NEAR(core::polygonArea(s.rooms[0].polygon), 12.0, 1e-9);

  // The bed: ProcTHOR position (1.2, 0.42, 1.5) -> ours (1.2, 1.5, 0.42); its box
  // (x 1.33, y 0.83, z 2.07 in ProcTHOR) -> ours (front = ProcTHOR z: 2.07, 1.33, height 0.83);
  // rotated 90 degrees about ProcTHOR's y, its front (ProcTHOR +z) points along ProcTHOR +x,
  // which is our +x: yaw 0.
  const SceneObject* bed = find(s, "bed");
  ASSERT_NE(bed, nullptr);
  EXPECT_NEAR(bed->position.x(), 1.2, 1e-4);
  EXPECT_NEAR(bed->position.y(), 1.5, 1e-4);
  EXPECT_NEAR(bed->position.z(), 0.42, 1e-4);
  EXPECT_NEAR(bed->size.x(), 2.07, 0.01);
  EXPECT_NEAR(bed->size.y(), 1.33, 0.01);
  EXPECT_NEAR(bed->size.z(), 0.83, 0.01);
  EXPECT_NEAR(bed->yaw_rad, 0.0, 1e-4);
  // Rotation 270 turns the toilet's front to ProcTHOR -x, our -x: yaw pi.
  const SceneObject* toilet = find(s, "toilet");
  ASSERT_NE(toilet, nullptr);
  EXPECT_NEAR(std::abs(toilet->yaw_rad), M_PI, 1e-4);
  EXPECT_EQ(toilet->room_id, 1);
  EXPECT_EQ(bed->room_id, 0);

  // The pillow rests on the bed, whose box is carved into a base and a headboard so that the
  // pillow is not buried in it.
  const SceneObject* pillow = find(s, "cushion");
  ASSERT_NE(pillow, nullptr);
  EXPECT_EQ(pillow->support_id, bed->id);
  ASSERT_EQ(bed->parts.size(), 2u);
  const double pillow_bottom = pillow->position.z() - 0.5 * pillow->size.z();
  EXPECT_LE(bed->position.z() + bed->parts[0].center.z() + 0.5 * bed->parts[0].size.z(),
            pillow_bottom + 1e-6);

  // One wall between the rooms at x = 4 with the door at y in [1, 2]; the window in the
  // bedroom's y = 0 wall at x in [2.5, 3.5], with a pane object.
  const Wall* between = nullptr;
  const Wall* south = nullptr;
  for (const auto& w : s.walls) {
    if (std::abs(w.start.x() - 4.0) < 1e-6 && std::abs(w.end.x() - 4.0) < 1e-6) between = &w;
    if (std::abs(w.start.y()) < 1e-6 && std::abs(w.end.y()) < 1e-6 && w.end.x() <= 4.0 + 1e-6)
      south = &w;
  }
  ASSERT_NE(between, nullptr);
  ASSERT_NE(south, nullptr);
  EXPECT_EQ(std::min(between->rooms[0], between->rooms[1]), 0);
  EXPECT_EQ(std::max(between->rooms[0], between->rooms[1]), 1);
  ASSERT_EQ(between->openings.size(), 1u);
  const Eigen::Vector2d u = (between->end - between->start).normalized();
  const Eigen::Vector2d d0 = between->start + between->openings[0].start * u;
  const Eigen::Vector2d d1 = between->start + between->openings[0].end * u;
  EXPECT_NEAR(std::min(d0.y(), d1.y()), 1.0, 1e-3);
  EXPECT_NEAR(std::max(d0.y(), d1.y()), 2.0, 1e-3);
  EXPECT_EQ(between->openings[0].type, OpeningType::kDoor);
  ASSERT_EQ(south->openings.size(), 1u);
  EXPECT_EQ(south->openings[0].type, OpeningType::kWindow);
  const Eigen::Vector2d us = (south->end - south->start).normalized();
  const Eigen::Vector2d w0 = south->start + south->openings[0].start * us;
  EXPECT_NEAR(std::min(w0.x(), (south->start + south->openings[0].end * us).x()), 2.5, 1e-3);
  EXPECT_NEAR(south->openings[0].bottom, 0.8, 1e-3);
  EXPECT_NEAR(south->openings[0].top, 1.8, 1e-3);
  EXPECT_NE(find(s, "window"), nullptr);
  EXPECT_EQ(find(s, "door"), nullptr);  // interior doors stand open
  EXPECT_TRUE(checkScene(s).valid);
}

TEST(ProcthorImport, AnEmptyWallIsAnOpenConnection) {
  json house = handMadeHouse();
  house["walls"][1]["empty"] = true;
  house["walls"][2]["empty"] = true;
  const ProcthorImport imp = importProcthorHouse(house, "house.json", "open");
  const Scene& s = imp.scene;
  // The door of the open connection has no wall to sit in: left out, with a warning.
  ASSERT_EQ(imp.warnings.size(), 1u);
  EXPECT_EQ(imp.warnings[0],
            "house.json: doors[0]: no wall between its rooms carries it; left out");
  for (const auto& w : s.walls) {
    EXPECT_FALSE(std::abs(w.start.x() - 4.0) < 1e-6 && std::abs(w.end.x() - 4.0) < 1e-6);
  }
  EXPECT_TRUE(checkScene(s).valid);  // the rooms still connect
}

TEST(ProcthorImport, MalformedHousesNameTheField) {
  json house = handMadeHouse();
  house.erase("rooms");
  EXPECT_EQ(test::errorOf([&] { importProcthorHouse(house, "h.json", "x"); }),
            "h.json: rooms: missing field");
  house = handMadeHouse();
  house["rooms"][1]["floorPolygon"] = {pt(4, 0, 0), pt(4, 0, 3)};
  EXPECT_NE(test::errorOf([&] {
              importProcthorHouse(house, "h.json", "x");
            }).find("h.json: rooms[1].floorPolygon: "),
            std::string::npos);
  house = handMadeHouse();  // a bow tie
  house["rooms"][1]["floorPolygon"] = {pt(4, 0, 0), pt(6, 0, 3), pt(6, 0, 0), pt(4, 0, 3)};
  EXPECT_NE(test::errorOf([&] {
              importProcthorHouse(house, "h.json", "x");
            }).find("rooms[1].floorPolygon: expected a simple polygon"),
            std::string::npos);
  house = handMadeHouse();
  house["rooms"][0]["roomType"] = "Garage";
  EXPECT_NE(test::errorOf([&] {
              importProcthorHouse(house, "h.json", "x");
            }).find("rooms[0].roomType: unknown room type 'Garage'"),
            std::string::npos);
  house = handMadeHouse();
  house["objects"][1]["assetId"] = "Toilet_9999";
  EXPECT_NE(test::errorOf([&] {
              importProcthorHouse(house, "h.json", "x");
            }).find("h.json: objects[1].assetId: unknown asset 'Toilet_9999'"),
            std::string::npos);
  house = handMadeHouse();
  house["doors"][0]["wall0"] = "wall|9";
  EXPECT_NE(test::errorOf([&] {
              importProcthorHouse(house, "h.json", "x");
            }).find("doors[0].wall0: unknown wall"),
            std::string::npos);
}

TEST(ProcthorImport, LenientTurnsAnUnknownAssetIntoAnObstacle) {
  json house = handMadeHouse();
  house["objects"][1]["assetId"] = "Toilet_9999";
  ProcthorImportOptions options;
  options.lenient = true;
  const ProcthorImport imp = importProcthorHouse(house, "h.json", "x", options);
  ASSERT_EQ(imp.warnings.size(), 1u);
  EXPECT_NE(imp.warnings[0].find("h.json: objects[1].assetId: unknown asset 'Toilet_9999'"),
            std::string::npos);
  EXPECT_EQ(find(imp.scene, "toilet"), nullptr);
  const SceneObject* other = find(imp.scene, "other");
  ASSERT_NE(other, nullptr);
  EXPECT_NEAR(other->position.x(), 5.5, 1e-4);
  EXPECT_NEAR(other->size.z(), 0.94, 1e-3);  // twice the centre height
}

TEST(ProcthorImport, MappingTableCoversTheGoalTypes) {
  EXPECT_EQ(procthorCategory("Television"), "tv_monitor");
  EXPECT_EQ(procthorCategory("Pillow"), "cushion");
  EXPECT_EQ(procthorCategory("Dresser"), "chest_of_drawers");
  EXPECT_EQ(procthorCategory("GarbageCan"), "other");
  EXPECT_EQ(procthorCategory("LightSwitch"), "-");
  EXPECT_EQ(procthorCategory("Spaceship"), "");
}

}  // namespace
}  // namespace sonar::sim
