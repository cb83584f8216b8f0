#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sonar::core {

/// Number of ObjectNav goal categories (DESIGN.md §2); their ids are 0..20.
inline constexpr int kNumGoalCategories = 21;

/// Goal categories in their fixed order (id = index).
const std::vector<std::string>& goalCategories();

/// Every object label a scene may carry: the 21 goal categories (ids 0..20) followed
/// by non-goal furniture (door, window, lamp, ...). The id of a label is its index;
/// the multi-object semantic map uses these ids.
const std::vector<std::string>& objectLabels();

/// Every label id, 0..objectLabels().size()-1 (a detector prompt for everything).
std::vector<int> allLabelIds();

/// Id of an object label, or nullopt when the name is unknown.
std::optional<int> labelId(std::string_view name);

/// Category of a scene object that has no label of ours (an imported house's garbage can):
/// an obstacle the camera sees, with no semantic label, that no detector reports.
inline constexpr std::string_view kUnlabelledCategory = "other";

/// True for an object label or kUnlabelledCategory: the categories a scene object may have.
inline bool isSceneCategory(std::string_view name) {
  return name == kUnlabelledCategory || labelId(name).has_value();
}

/// Room type names in their fixed order (id = index; sim::RoomType uses the same order).
const std::vector<std::string>& roomTypeNames();
inline constexpr int kNumRoomTypeIds = 18;

/// True when the label id is one of the 21 goal categories.
inline bool isGoalCategory(int label_id) { return label_id >= 0 && label_id < kNumGoalCategories; }

}  // namespace sonar::core
