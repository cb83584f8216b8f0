#include "sonar/sim/house_generator.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <map>
#include <set>

#include "sonar/core/categories.hpp"
#include "sonar/core/error.hpp"
#include "sonar/sim/floor_plan.hpp"
#include "sonar/sim/scene_check.hpp"
#include "sonar/sim/scene_io.hpp"
#include "test_util.hpp"

namespace sonar::sim {
namespace {

TEST(HouseGenerator, SameSeedGivesByteIdenticalJson) {
  EXPECT_EQ(sceneToText(generateHouse(17, {})), sceneToText(generateHouse(17, {})));
  EXPECT_NE(sceneToText(generateHouse(17, {})), sceneToText(generateHouse(18, {})));
}

TEST(HouseGenerator, HousesPassTheCheckAndRespectTheProgramme) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Scene house = generateHouse(seed, {});
    const auto check = checkScene(house);
    EXPECT_TRUE(check.valid) << (check.problems.empty() ? "" : check.problems.front());
    EXPECT_GE(house.rooms.size(), 4u);
    EXPECT_LE(house.rooms.size(), 14u);
    EXPECT_GE(house.floorArea(), 40.0);
    EXPECT_LE(house.floorArea(), 300.0);
    std::set<RoomType> types;
    for (const auto& r : house.rooms) types.insert(r.type);
    if (house.rooms.size() >= 6) {
      EXPECT_TRUE(types.count(RoomType::kHallway));
    }
    double height = house.walls.front().height;
    EXPECT_GE(height, 2.5);
    EXPECT_LE(height, 3.0);
    for (const auto& w : house.walls) {
      for (const auto& o : w.openings) {
        if (o.type != OpeningType::kDoor) continue;
        EXPECT_GE(o.end - o.start, 0.8 - 1e-9);
        EXPECT_LE(o.end - o.start, 1.0 + 1e-9);
      }
    }
  }
}

TEST(HouseGenerator, MultiFloorHousesJoinTheirFloorsByStairs) {
  EXPECT_EQ(sceneToText(generateMultiFloorHouse(3, 1, {})), sceneToText(generateHouse(3, {})));
  for (std::uint64_t seed : {2u, 3u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Scene house = generateMultiFloorHouse(seed, 2 + static_cast<int>(seed % 2), {});
    EXPECT_EQ(sceneToText(house),
              sceneToText(generateMultiFloorHouse(seed, 2 + static_cast<int>(seed % 2), {})));
    ASSERT_EQ(house.floorCount(), 2 + static_cast<int>(seed % 2));
    ASSERT_EQ(static_cast<int>(house.stairs.size()), house.floorCount() - 1);
    const auto check = checkScene(house);
    EXPECT_TRUE(check.valid) << (check.problems.empty() ? "" : check.problems.front());
    const auto [lo0, hi0] = house.bounds();
    for (int f = 0; f < house.floorCount(); ++f) {
      EXPECT_DOUBLE_EQ(house.elevation(f), f * kGeneratedStoreyM);
      int rooms = 0;
      for (const auto& room : house.rooms) rooms += room.floor == f ? 1 : 0;
      EXPECT_GT(rooms, 0) << "floor " << f;
    }
    // Objects stand on their room's floor (door leaves reach 1 cm into it); only the ground
    // floor has a way outside.
    for (const auto& o : house.objects) {
      const double z0 = house.elevation(house.roomFloor(o.room_id));
      EXPECT_GE(o.position.z() - 0.5 * o.size.z(), z0 - 0.0101) << o.category << " " << o.id;
      EXPECT_LE(o.position.z() + 0.5 * o.size.z(), z0 + 3.0) << o.category << " " << o.id;
    }
    for (const auto& w : house.walls) {
      if (house.wallFloor(w) == 0 || (w.rooms[0] >= 0 && w.rooms[1] >= 0)) continue;
      for (const auto& o : w.openings) EXPECT_NE(o.type, OpeningType::kDoor) << "wall " << w.id;
    }
    // The risers stay within the climb limit.
    for (const auto& stair : house.stairs) {
      EXPECT_LE((house.elevation(stair.floor + 1) - house.elevation(stair.floor)) / stair.steps,
                kMaxStepRiseM);
    }
  }
  EXPECT_THROW(generateMultiFloorHouse(1, 4, {}), core::InputError);
}

TEST(HouseGenerator, ObjectsNeverInterpenetrate) {
  for (std::uint64_t seed : {4u, 9u, 23u}) {
    const Scene house = generateHouse(seed, {});
    const auto solids = sceneSolids(house);
    for (std::size_t i = 0; i < solids.size(); ++i) {
      if (solids[i].kind != SolidKind::kObject) continue;
      for (std::size_t j = i + 1; j < solids.size(); ++j) {
        if (solids[j].kind != SolidKind::kObject || solids[j].owner_id == solids[i].owner_id)
          continue;
        ASSERT_FALSE(core::boxesOverlap(solids[i].box, solids[j].box, -1e-4))
            << "seed " << seed << ": objects " << solids[i].owner_id << " and "
            << solids[j].owner_id;
      }
    }
  }
}

TEST(HouseGenerator, RoomFlagsAreHonoured) {
  HouseGeneratorConfig config;
  config.min_rooms = 9;
  config.max_rooms = 9;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Scene house = generateHouse(seed, config);
    EXPECT_EQ(house.rooms.size(), 9u);
  }
  config.min_rooms = 10;
  config.max_rooms = 5;
  EXPECT_THROW(generateHouse(1, config), core::InputError);
}

TEST(HouseGenerator, AsksForMoreRoomsThanThePriorsAllowAreRejectedNotCutShort) {
  // The default priors cap every extra room type; their sum bounds a house.
  const int most = detail::maxProgramRooms(defaultHousePriors().program);
  ASSERT_GT(most, 14);  // the default range, 4-14, fits
  ASSERT_LT(most, 30);
  HouseGeneratorConfig config;
  config.min_rooms = most;
  config.max_rooms = most;
  EXPECT_EQ(generateHouse(2001, config).rooms.size(), static_cast<std::size_t>(most));
  config.max_rooms = most + 1;
  EXPECT_EQ(test::errorOf([&] { generateHouse(2001, config); }),
            "--max-rooms: the room priors allow at most " + std::to_string(most) +
                " rooms (hallway included), got " + std::to_string(most + 1));
  // A programme with an uncapped extra type has no bound.
  ProgramPrior open = defaultHousePriors().program;
  open.extra_caps.erase(open.extra_caps.begin());
  EXPECT_EQ(detail::maxProgramRooms(open), std::numeric_limits<int>::max());
}

TEST(HouseGenerator, FurnitureFollowsRoomTypes) {
  // Over many houses, the strongly room-bound categories sit in their rooms.
  std::map<std::string, std::map<RoomType, int>> where;
  for (std::uint64_t seed = 1; seed <= 15; ++seed) {
    const Scene house = generateHouse(seed, {});
    for (const auto& o : house.objects) ++where[o.category][house.findRoom(o.room_id)->type];
  }
  for (const auto& [cat, room] :
       std::vector<std::pair<std::string, RoomType>>{{"toilet", RoomType::kBathroom},
                                                     {"bed", RoomType::kBedroom},
                                                     {"shower", RoomType::kBathroom},
                                                     {"counter", RoomType::kKitchen}}) {
    int total = 0;
    for (const auto& [t, n] : where[cat]) total += n;
    ASSERT_GT(total, 0) << cat;
    EXPECT_GE(where[cat][room], 0.5 * total) << cat;
  }
}

TEST(HouseGenerator, CategoryCoverageOverHundredSeeds) {
  // Done-when of the houses issue: each goal category in >= 15 % of houses 1-100 and >= 10
  // distinct goal categories per house on average.
  std::map<std::string, int> houses_with;
  int distinct = 0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    std::set<std::string> cats;
    for (const auto& o : generateHouse(seed, {}).objects) {
      if (core::isGoalCategory(*core::labelId(o.category))) cats.insert(o.category);
    }
    for (const auto& c : cats) ++houses_with[c];
    distinct += static_cast<int>(cats.size());
  }
  for (const auto& c : core::goalCategories()) EXPECT_GE(houses_with[c], 15) << c;
  EXPECT_GE(distinct / 100.0, 10.0);
}

}  // namespace
}  // namespace sonar::sim

namespace sonar::sim {
namespace {

// The mp3d profile's houses (docs/benchmark.md), seeds 1-20: the statistics the hard benchmark
// is built on. Navigable area is the body-eroded area `sonar scene info` reports.
TEST(HouseGeneratorMp3d, SeedsOneToTwentyHaveMp3dScaleAreaRoomsDoorsAndClutter) {
  const HousePriors& priors = housePriorsForProfile("mp3d");
  const HouseGeneratorConfig config = houseConfigForPriors(priors);
  EXPECT_EQ(config.min_rooms, 14);
  EXPECT_EQ(config.max_rooms, 30);
  double navigable_sum = 0.0, rooms_sum = 0.0;
  int multi_wing = 0, clutter_houses = 0;
  std::set<RoomType> types_seen;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Scene house = generateHouse(seed, config, priors);
    EXPECT_EQ(house.generator.name, "sonar-house-generator-v1-mp3d");
    const auto check = checkScene(house);
    EXPECT_TRUE(check.valid) << (check.problems.empty() ? "" : check.problems.front());
    EXPECT_GE(house.rooms.size(), 14u);
    EXPECT_LE(house.rooms.size(), 30u);
    rooms_sum += static_cast<double>(house.rooms.size());
    EXPECT_GE(check.navigable_area_m2, 120.0);
    EXPECT_LE(check.navigable_area_m2, 450.0);
    navigable_sum += check.navigable_area_m2;
    int halls = 0;
    for (const auto& r : house.rooms) {
      types_seen.insert(r.type);
      halls += r.type == RoomType::kHallway;
    }
    multi_wing += halls >= 2;
    for (const auto& w : house.walls) {
      if (w.rooms[0] < 0 || w.rooms[1] < 0) continue;  // the front door is exterior, 0.95 m
      for (const auto& o : w.openings) {
        if (o.type != OpeningType::kDoor) continue;
        EXPECT_GE(o.end - o.start, 0.7 - 1e-9);
        EXPECT_LE(o.end - o.start, 0.9 + 1e-9);
      }
    }
    bool clutter = false;
    for (const auto& o : house.objects)
      clutter = clutter || o.category == core::kUnlabelledCategory;
    clutter_houses += clutter;
  }
  EXPECT_GE(navigable_sum / 20.0, 200.0);
  EXPECT_GE(rooms_sum / 20.0, 20.0);  // MP3D: about 23 regions per building
  EXPECT_GE(multi_wing, 10);          // most houses have two or three corridor wings
  EXPECT_GE(clutter_houses, 18);      // columns, partitions, boxes, floor clutter
  for (RoomType t : {RoomType::kEntryway, RoomType::kFamilyRoom, RoomType::kToilet,
                     RoomType::kGarage, RoomType::kPorch}) {
    EXPECT_TRUE(types_seen.count(t)) << roomTypeName(t);
  }
}

TEST(HouseGeneratorMp3d, StoreysShareTheRoomsOutKitchenDownstairsBedroomsUpstairs) {
  const HousePriors& priors = housePriorsForProfile("mp3d");
  const StoreyPrograms& storeys = *priors.storeys;
  for (std::uint64_t seed : {5002u, 5003u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Scene house = generateMultiFloorHouse(seed, 2, houseConfigForPriors(priors), priors);
    ASSERT_EQ(house.floorCount(), 2);
    const auto check = checkScene(house);
    EXPECT_TRUE(check.valid) << (check.problems.empty() ? "" : check.problems.front());
    std::map<int, std::map<RoomType, int>> types;  // floor -> room type -> count
    std::map<int, int> rooms;
    for (const auto& room : house.rooms) {
      ++types[room.floor][room.type];
      ++rooms[room.floor];
    }
    EXPECT_GE(rooms[0], storeys.ground.room_count.lo);
    EXPECT_LE(rooms[0], storeys.ground.room_count.hi);
    EXPECT_GE(rooms[1], storeys.upper.room_count.lo);
    EXPECT_LE(rooms[1], std::min(static_cast<double>(rooms[0]), storeys.upper.room_count.hi));
    for (RoomType t :
         {RoomType::kKitchen, RoomType::kLivingRoom, RoomType::kEntryway, RoomType::kToilet})
      EXPECT_GE(types[0][t], 1) << roomTypeName(t);
    EXPECT_EQ(types[1][RoomType::kKitchen], 0);
    EXPECT_EQ(types[1][RoomType::kLivingRoom], 0);
    EXPECT_GE(types[1][RoomType::kBedroom], 2);
    EXPECT_GE(types[1][RoomType::kFamilyRoom], 1);
    EXPECT_LE(types[0][RoomType::kBedroom], 1);  // a guest room at most
  }
}

TEST(HouseGeneratorMp3d, SameSeedGivesByteIdenticalJsonAndDiffersFromTheDefaultProfile) {
  const HousePriors& priors = housePriorsForProfile("mp3d");
  const HouseGeneratorConfig config = houseConfigForPriors(priors);
  const std::string a = sceneToText(generateHouse(5, config, priors));
  EXPECT_EQ(a, sceneToText(generateHouse(5, config, priors)));
  EXPECT_NE(a, sceneToText(generateHouse(5, {})));
}

}  // namespace
}  // namespace sonar::sim
