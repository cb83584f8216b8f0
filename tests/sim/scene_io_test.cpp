#include "sonar/sim/scene_io.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "sonar/core/error.hpp"
#include "sonar/sim/house_generator.hpp"
#include "test_util.hpp"
#include "test_worlds.hpp"

namespace sonar::sim {
namespace {

using sonar::test::errorOf;

const Scene& house() {
  static const Scene kHouse = generateHouse(3, {});
  return kHouse;
}

TEST(SceneIo, RoundTripIsExact) {
  const std::string text = sceneToText(house());
  const Scene back = sceneFromJson(nlohmann::json::parse(text), "mem");
  EXPECT_TRUE(back == house());
  EXPECT_EQ(sceneToText(back), text);
  const std::string path = ::testing::TempDir() + "/roundtrip.json";
  saveScene(house(), path);
  EXPECT_TRUE(loadScene(path) == house());
}

TEST(SceneIo, RejectsBadFieldsNamingTheFirst) {
  nlohmann::json j = sceneToJson(house());
  ASSERT_GE(j["objects"].size(), 4u);
  auto with = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json copy = j;
    edit(copy);
    return errorOf([&] { sceneFromJson(copy, "house.json"); });
  };
  EXPECT_EQ(with([](auto& c) {
              c["objects"][3]["size"] = {0.5, -1.0, 0.3};
            }),
            "house.json: objects[3].size: expected 3 positive numbers of at most 400 m");
  EXPECT_EQ(with([](auto& c) {
              c["objects"][3]["size"] = {0.5, 1.0};
            }),
            "house.json: objects[3].size: expected 3 positive numbers of at most 400 m");
  EXPECT_EQ(with([](auto& c) { c["rooms"][0]["type"] = "ballroom"; }),
            "house.json: rooms[0].type: unknown room type 'ballroom'");
  EXPECT_EQ(with([](auto& c) { c["objects"][1].erase("category"); }),
            "house.json: objects[1].category: missing field");
  EXPECT_EQ(with([](auto& c) { c["objects"][2]["category"] = "unicorn"; }),
            "house.json: objects[2].category: unknown category 'unicorn'");
  EXPECT_EQ(with([](auto& c) { c["walls"][0]["thickness"] = 0; }),
            "house.json: walls[0].thickness: expected a positive number");
  // Far points would overflow the navigation grid's cell count (the procthor fuzzer's finding,
  // here in our own format).
  EXPECT_EQ(with([](auto& c) {
              c["rooms"][0]["polygon"][1] = {1e25, 0.0};
            }),
            "house.json: rooms[0].polygon[1]: expected 2 numbers within 200 m of the origin");
  EXPECT_EQ(with([](auto& c) {
              c["walls"][0]["end"] = {0.0, -250.0};
            }),
            "house.json: walls[0].end: expected 2 numbers within 200 m of the origin");
  EXPECT_EQ(with([](auto& c) { c["walls"][0]["height"] = 1e30; }),
            "house.json: walls[0].height: expected a length of at most 400 m");
  EXPECT_EQ(with([](auto& c) { c["objects"][2]["position"][2] = -3e8; }),
            "house.json: objects[2].position: expected 3 numbers within 200 m of the origin");
  EXPECT_EQ(with([](auto& c) { c["format_version"] = 7; }),
            "house.json: format_version: unsupported version (this build reads 1 and 2)");
  EXPECT_EQ(with([](auto& c) { c["colour"] = 1; }), "house.json: colour: unknown field");
  // 2^32 + 5 would wrap to 5 read as an int.
  EXPECT_EQ(with([](auto& c) { c["objects"][0]["color"][1] = 4294967301LL; }),
            "house.json: objects[0].color: expected 3 integers in [0, 255]");
  EXPECT_EQ(with([](auto& c) { c["objects"][0]["room_id"] = 999; }),
            "house.json: objects[0].room_id: unknown room id");
  EXPECT_EQ(with([](auto& c) { c["rooms"][1]["id"] = c["rooms"][0]["id"]; }),
            "house.json: rooms[1].id: duplicate room id");
  EXPECT_EQ(
      with([](auto& c) {
        c["rooms"][0]["polygon"] = {{0, 0}, {0, 1}, {1, 1}};
      }),
      "house.json: rooms[0].polygon: expected a counter-clockwise polygon with positive area");
  EXPECT_EQ(with([](auto& c) {
              c["objects"][0]["parts"][0]["center"] = {5.0, 0.0, 0.0};
            }),
            "house.json: objects[0].parts[0]: part extends outside the object's size");
}

TEST(SceneIo, RejectsOpeningOutsideWall) {
  Scene s = test::boxRoom(4.0, 3.0);
  s.walls[0].openings.push_back({OpeningType::kDoor, 3.5, 4.5, 0.0, 2.0});
  EXPECT_NE(errorOf([&] {
              sceneFromJson(sceneToJson(s), "x.json");
            }).find("x.json: walls[0].openings[0]: expected 0 <= start < end <= wall length"),
            std::string::npos);
}

}  // namespace
}  // namespace sonar::sim
