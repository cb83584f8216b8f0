#include "sonar/core/categories.hpp"

#include <gtest/gtest.h>

namespace sonar::core {
namespace {

TEST(Categories, GoalSetIsTheFixedTwentyOneInOrder) {
  const auto& goals = goalCategories();
  ASSERT_EQ(static_cast<int>(goals.size()), kNumGoalCategories);
  EXPECT_EQ(goals.front(), "chair");
  EXPECT_EQ(goals[6], "bed");
  EXPECT_EQ(goals[10], "toilet");
  EXPECT_EQ(goals.back(), "clothes");
  for (int i = 0; i < kNumGoalCategories; ++i) {
    EXPECT_EQ(labelId(goals[i]), i);
    EXPECT_TRUE(isGoalCategory(i));
  }
}

TEST(Categories, NonGoalLabelsFollowGoals) {
  const auto door = labelId("door");
  ASSERT_TRUE(door.has_value());
  EXPECT_FALSE(isGoalCategory(*door));
  EXPECT_FALSE(labelId("spaceship").has_value());
}

}  // namespace
}  // namespace sonar::core
