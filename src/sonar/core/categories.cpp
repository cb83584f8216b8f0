#include "sonar/core/categories.hpp"

namespace sonar::core {

const std::vector<std::string>& goalCategories() {
  static const std::vector<std::string> kGoals = {
      "chair",   "table",      "picture",       "cabinet",
      "cushion", "sofa",       "bed",           "chest_of_drawers",
      "plant",   "sink",       "toilet",        "stool",
      "towel",   "tv_monitor", "shower",        "bathtub",
      "counter", "fireplace",  "gym_equipment", "seating",
      "clothes"};
  return kGoals;
}

const std::vector<std::string>& objectLabels() {
  static const std::vector<std::string> kLabels = [] {
    std::vector<std::string> labels = goalCategories();
    for (const char* extra : {"door", "window", "lamp", "shelf", "desk", "wardrobe", "appliance"}) {
      labels.emplace_back(extra);
    }
    return labels;
  }();
  return kLabels;
}

const std::vector<std::string>& roomTypeNames() {
  static const std::vector<std::string> kNames = {
      "bedroom",     "bathroom",     "kitchen", "living_room", "dining_room", "office",
      "hallway",     "laundry",      "gym",     "closet",      "entryway",    "family_room",
      "toilet_room", "utility_room", "garage",  "porch",       "rec_room",    "library"};
  return kNames;
}

std::vector<int> allLabelIds() {
  std::vector<int> ids(objectLabels().size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<int>(i);
  return ids;
}

std::optional<int> labelId(std::string_view name) {
  const auto& labels = objectLabels();
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] == name) return static_cast<int>(i);
  }
  return std::nullopt;
}

}  // namespace sonar::core
