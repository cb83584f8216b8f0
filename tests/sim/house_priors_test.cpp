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
  EXPECT_EQ(p.room_types.size(), static_cast<std::size_t>(kNumRoomTypes));
  EXPECT_GT(p.room_types.at(RoomType::kBathroom).objects.size(), 5u);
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
              parseHousePriors("format_version: 1\nprogram: [", "p.yaml");
            }).rfind("p.yaml: invalid YAML", 0),
            0u);
}

}  // namespace
}  // namespace sonar::sim
