#include "sonar/sim/house_priors.hpp"

#include <gtest/gtest.h>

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
  EXPECT_EQ(errorOf([&] {
              parseHousePriors("format_version: 1\nprogram: [", "p.yaml");
            }).rfind("p.yaml: invalid YAML", 0),
            0u);
}

}  // namespace
}  // namespace sonar::sim
