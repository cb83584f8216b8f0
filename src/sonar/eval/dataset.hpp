#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace sonar::eval {

/// One goal object of a scene, as Habitat's ObjectNav v1 lists it under goals_by_category.
/// Positions are world frame (z up) in memory, Habitat's y-up in files.
struct GoalObject {
  int object_id = -1;
  std::string object_category;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< Object centre, world [m].
  std::vector<Eigen::Vector2d> view_points;            ///< Floor positions, world x-y [m].
  double floor_height_m = 0.0;  ///< Height of the floor the view points stand on [m].
};

/// Floors of a multi-floor house's episode: the start's, and the nearest goal's (the goal whose
/// view points are geodesically closest to the start). Episode info: start_floor, goal_floor,
/// same_floor.
struct EpisodeFloors {
  int start_floor = 0;
  int goal_floor = 0;  ///< The floor of the goal whose view points are geodesically nearest.
  /// Some goal of the category is on the start's floor, so the episode can be solved without
  /// changing floor (unknown in datasets made before it was recorded).
  std::optional<bool> goal_on_start_floor;
  bool sameFloor() const { return start_floor == goal_floor; }
};

/// One ObjectNav episode.
struct Episode {
  std::string episode_id;
  std::string scene_id;         ///< Scene file relative to the dataset file's folder.
  std::string object_category;  ///< Goal category name.
  Eigen::Vector2d start_position = Eigen::Vector2d::Zero();  ///< World x-y [m].
  double start_yaw_rad = 0.0;                                ///< World yaw [rad].
  double start_height_m = 0.0;  ///< Height of the start's floor [m] (0 in one-floor houses).
  std::optional<EpisodeFloors> floors;  ///< Multi-floor houses only.
  double geodesic_distance_m = 0.0;     ///< Start to the nearest view point [m].
  double euclidean_distance_m = 0.0;    ///< Start to the nearest goal object's centre (x-y) [m].
};

/// An episode dataset in Habitat's ObjectNav v1 layout (DESIGN.md §6).
struct EpisodeDataset {
  std::vector<Episode> episodes;
  /// Keyed "<scene basename>_<category>", e.g. "house_1001.json_toilet".
  std::map<std::string, std::vector<GoalObject>> goals_by_category;
  nlohmann::json info = nlohmann::json::object();  ///< How it was made (split, seeds, ...).
  std::string base_dir;  ///< Folder of the dataset file (scene_id is relative to it).

  /// Goals of an episode (throws std::out_of_range if missing; loading guarantees presence).
  const std::vector<GoalObject>& goals(const Episode& episode) const;
  /// Path of an episode's scene file.
  std::string scenePath(const Episode& episode) const;
};

/// "<basename of scene_id>_<category>".
std::string goalsKey(const std::string& scene_id, const std::string& category);

/// Habitat's y-up [x, y, z] from a world floor point (z = height).
nlohmann::json toHabitatPosition(const Eigen::Vector3d& p_world);
Eigen::Vector3d fromHabitatPosition(const Eigen::Vector3d& p_habitat);
/// Habitat start_rotation [x, y, z, w] (rotation about +y) for a world yaw, and back.
nlohmann::json yawToHabitatRotation(double yaw_rad);
double habitatRotationToYaw(const Eigen::Vector4d& xyzw);

nlohmann::json datasetToJson(const EpisodeDataset& dataset);
/// Validates every field; throws core::InputError naming `source` and the first bad field.
EpisodeDataset datasetFromJson(const nlohmann::json& json, const std::string& source);

/// Loads a .json or .json.gz dataset (throws core::InputError on malformed or truncated files).
EpisodeDataset loadDataset(const std::string& path);
/// Writes gzip JSON (deterministic bytes) atomically.
void saveDataset(const EpisodeDataset& dataset, const std::string& path);

}  // namespace sonar::eval
