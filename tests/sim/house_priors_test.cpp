#include "sonar/sim/house_priors.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <set>

#include "sonar/core/categories.hpp"
#include "sonar/core/error.hpp"
#include "test_util.hpp"

namespace sonar::sim {
namespace {

using sonar::test::errorOf;

TEST(HousePriors, EmbeddedTableCoversEveryGoalCategoryAndRoomType) {
  const HousePriors& p = defaultHousePriors();
  std::set<std::string> categories;
  for (const auto& [type, room] : p.room_types) {
    for (const auto& entry : room.objects) categories.insert(p.kind(entry.kind).category);
  }
  for (const auto& goal : core::goalCategories()) EXPECT_TRUE(categories.count(goal)) << goal;
  EXPECT_EQ(p.room_types.size(), 10u);  // the default ten; the mp3d profile has all 18
  EXPECT_GT(p.room_types.at(RoomType::kBathroom).objects.size(), 5u);
  EXPECT_EQ(p.profile, "default");
  EXPECT_EQ(&housePriorsForProfile("default"), &p);
}

TEST(HousePriors, Mp3dProfileHasEveryRoomTypeFurnishedAndTheDefaultKinds) {
  const HousePriors& p = housePriorsForProfile("mp3d");
  EXPECT_EQ(p.profile, "mp3d");
  EXPECT_EQ(p.room_types.size(), static_cast<std::size_t>(kNumRoomTypes));
  for (RoomType type : allRoomTypes()) {
    SCOPED_TRACE(std::string(roomTypeName(type)));
    ASSERT_TRUE(p.room_types.count(type));
    EXPECT_FALSE(p.room_types.at(type).objects.empty());
  }
  std::set<std::string> categories;
  for (const auto& [type, room] : p.room_types) {
    for (const auto& entry : room.objects) categories.insert(p.kind(entry.kind).category);
  }
  for (const auto& goal : core::goalCategories()) EXPECT_TRUE(categories.count(goal)) << goal;
  EXPECT_TRUE(categories.count("other"));  // clutter no detector names
  // kinds_from: every default kind is there (bar stools redefined to also stand at a bar).
  for (const auto& [name, kind] : defaultHousePriors().kinds) EXPECT_TRUE(p.kinds.count(name));
  EXPECT_EQ(p.kind("bar_stool").parents.size(), 2u);
  EXPECT_DOUBLE_EQ(p.program.door_width_m.lo, 0.7);
  EXPECT_DOUBLE_EQ(p.program.door_width_m.hi, 0.9);
  EXPECT_DOUBLE_EQ(p.program.room_count.lo, 14.0);
  EXPECT_DOUBLE_EQ(p.program.room_count.hi, 30.0);
  EXPECT_EQ(errorOf([] { housePriorsForProfile("hm3d"); }),
            "--profile: expected default or mp3d, got 'hm3d'");
}

TEST(HousePriors, Mp3dStoreysShareTheRoomsOutAmongTheFloors) {
  const HousePriors& mp3d = housePriorsForProfile("mp3d");
  ASSERT_TRUE(mp3d.storeys);
  EXPECT_FALSE(defaultHousePriors().storeys);  // every storey drawn from the one programme
  const auto has = [](const std::vector<RoomType>& v, RoomType t) {
    return std::find(v.begin(), v.end(), t) != v.end();
  };
  const ProgramPrior& ground = mp3d.storeys->ground;
  const ProgramPrior& upper = mp3d.storeys->upper;
  EXPECT_TRUE(has(ground.always, RoomType::kKitchen));
  EXPECT_FALSE(has(upper.always, RoomType::kKitchen));
  EXPECT_FALSE(upper.extra_weights.count(RoomType::kKitchen));
  EXPECT_TRUE(has(upper.always, RoomType::kBedroom));
  EXPECT_FALSE(has(ground.always, RoomType::kBedroom));
  // Keys a storey does not give are the programme's.
  EXPECT_EQ(upper.corridor_width_m.lo, mp3d.program.corridor_width_m.lo);
  EXPECT_EQ(upper.rooms_per_corridor, mp3d.program.rooms_per_corridor);
  EXPECT_EQ(upper.windowless_rooms, mp3d.program.windowless_rooms);
  // About half a one-floor house's rooms per floor.
  EXPECT_LT(ground.room_count.hi, mp3d.program.room_count.hi);
  EXPECT_LT(upper.room_count.hi, mp3d.program.room_count.hi);
}

TEST(HousePriors, BadFieldsAreNamed) {
  std::string text = defaultHousePriorsText();
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  EXPECT_EQ(
      errorOf([&] { parseHousePriors(replaced("toilet: {p: 0.97", "toilet: {p: 1.7"), "p.yaml"); }),
      "p.yaml: rooms.bathroom.toilet.p: expected a probability in [0, 1]");
  EXPECT_EQ(
      errorOf([&] { parseHousePriors(replaced("category: toilet", "category: loo"), "p.yaml"); }),
      "p.yaml: kinds.toilet.category: unknown category 'loo'");
  EXPECT_EQ(errorOf([&] {
              parseHousePriors(replaced("floor_area_m2: [40, 300]",
                                        "floor_area_m2: [40, 300]\n  rooms_per_corridor: -2"),
                               "p.yaml");
            }),
            "p.yaml: program.rooms_per_corridor: expected >= 0");
  EXPECT_EQ(errorOf([&] {
              parseHousePriors(replaced("floor_area_m2: [40, 300]",
                                        "floor_area_m2: [40, 300]\n  band_max_aspect: 0.5"),
                               "p.yaml");
            }),
            "p.yaml: program.band_max_aspect: expected 0 (off) or a ratio >= 1");
  EXPECT_EQ(errorOf([&] {
              parseHousePriors(replaced("format_version: 1", "format_version: 1\nkinds_from: x"),
                               "p.yaml");
            }),
            "p.yaml: kinds_from: expected room_objects.yaml (the default priors)");
  EXPECT_EQ(errorOf([&] {
              parseHousePriors(
                  replaced("  closet:\n    clothes_rack", "  garage:\n    clothes_rack"), "p.yaml");
            }),
            "p.yaml: rooms.garage: room type without an entry in room_types");
  // A storey programme must say its rooms; its room types need sizes like the programme's.
  const std::string storeys =
      "\nstoreys:\n  ground: {room_count: [4, 8], always: [kitchen]}\n"
      "  upper: {always: [bedroom]}\n";
  EXPECT_EQ(errorOf([&] {
              parseHousePriors(replaced("format_version: 1", "format_version: 1" + storeys),
                               "p.yaml");
            }),
            "p.yaml: storeys.upper.room_count: missing field");
  EXPECT_EQ(errorOf([&] {
              parseHousePriors(replaced("format_version: 1",
                                        "format_version: 1\nstoreys:\n  ground: {room_count: "
                                        "[4, 8], always: [attic]}\n  upper: {}\n"),
                               "p.yaml");
            }),
            "p.yaml: storeys.ground.always: unknown room type 'attic'");
  EXPECT_EQ(errorOf([&] {
              parseHousePriors("format_version: 1\nprogram: [", "p.yaml");
            }).rfind("p.yaml: invalid YAML", 0),
            0u);
}

}  // namespace
}  // namespace sonar::sim
