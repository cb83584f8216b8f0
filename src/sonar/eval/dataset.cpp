#include "sonar/eval/dataset.hpp"

#include <cmath>
#include <filesystem>
#include <set>

#include "sonar/core/categories.hpp"
#include "sonar/core/error.hpp"
#include "sonar/core/geometry.hpp"
#include "sonar/core/gzip_io.hpp"
#include "sonar/core/json_reader.hpp"

namespace sonar::eval {

namespace fs = std::filesystem;
using core::JsonReader;
using nlohmann::json;

const std::vector<GoalObject>& EpisodeDataset::goals(const Episode& episode) const {
  return goals_by_category.at(goalsKey(episode.scene_id, episode.object_category));
}

std::string EpisodeDataset::scenePath(const Episode& episode) const {
  return (fs::path(base_dir) / episode.scene_id).string();
}

std::string goalsKey(const std::string& scene_id, const std::string& category) {
  return fs::path(scene_id).filename().string() + "_" + category;
}

// habitat [x, y, z] <-> world (x, -z, y)
json toHabitatPosition(const Eigen::Vector3d& p) { return json::array({p.x(), p.z(), -p.y()}); }
Eigen::Vector3d fromHabitatPosition(const Eigen::Vector3d& h) { return {h.x(), -h.z(), h.y()}; }

// Habitat's agent looks along -z (world +y) at zero rotation, so a rotation by phi about +y
// gives world yaw phi + 90°.
json yawToHabitatRotation(double yaw_rad) {
  const double phi = core::wrapAngle(yaw_rad - 0.5 * M_PI);
  return json::array({0.0, std::sin(0.5 * phi), 0.0, std::cos(0.5 * phi)});
}

double habitatRotationToYaw(const Eigen::Vector4d& q) {
  const double phi = 2.0 * std::atan2(q.y(), q.w());
  return core::wrapAngle(phi + 0.5 * M_PI);
}

json datasetToJson(const EpisodeDataset& dataset) {
  json episodes = json::array();
  for (const auto& e : dataset.episodes) {
    episodes.push_back(
        {{"episode_id", e.episode_id},
         {"scene_id", e.scene_id},
         {"start_position",
          toHabitatPosition({e.start_position.x(), e.start_position.y(), e.start_height_m})},
         {"start_rotation", yawToHabitatRotation(e.start_yaw_rad)},
         {"object_category", e.object_category},
         {"info",
          {{"geodesic_distance", e.geodesic_distance_m},
           {"euclidean_distance", e.euclidean_distance_m}}},
         {"goals", json::array()},
         {"start_room", nullptr},
         {"shortest_paths", nullptr}});
    if (e.floors) {
      auto& info = episodes.back()["info"];
      info["start_floor"] = e.floors->start_floor;
      info["goal_floor"] = e.floors->goal_floor;
      info["same_floor"] = e.floors->sameFloor();
      if (e.floors->goal_on_start_floor)
        info["goal_on_start_floor"] = *e.floors->goal_on_start_floor;
    }
  }
  json goals = json::object();
  for (const auto& [key, list] : dataset.goals_by_category) {
    json arr = json::array();
    for (const auto& g : list) {
      json vps = json::array();
      for (const auto& v : g.view_points) {
        vps.push_back({{"agent_state",
                        {{"position", toHabitatPosition({v.x(), v.y(), g.floor_height_m})},
                         {"rotation", json::array({0.0, 0.0, 0.0, 1.0})}}}});
      }
      arr.push_back({{"object_id", g.object_id},
                     {"object_name", g.object_category + "_" + std::to_string(g.object_id)},
                     {"object_category", g.object_category},
                     {"position", toHabitatPosition(g.position)},
                     {"radius", nullptr},
                     {"view_points", vps}});
    }
    goals[key] = arr;
  }
  json categories = json::object();
  for (int i = 0; i < core::kNumGoalCategories; ++i) categories[core::goalCategories()[i]] = i;
  return {{"episodes", episodes},
          {"goals_by_category", goals},
          {"category_to_task_category_id", categories},
          {"category_to_scene_annotation_category_id", categories},
          {"sonar", dataset.info}};
}

EpisodeDataset datasetFromJson(const json& j, const std::string& source) {
  const JsonReader r(j, source);
  EpisodeDataset ds;
  if (const auto info = r.optionalField("sonar")) ds.info = info->value();
  const auto goals = r.field("goals_by_category");
  goals.requireObject();
  for (const auto& item : goals.value().items()) {
    const JsonReader list(item.value(), source, "goals_by_category." + item.key());
    std::vector<GoalObject> objects;
    for (std::size_t i = 0, n = list.arraySize(1); i < n; ++i) {
      const auto g = list.at(i);
      GoalObject goal;
      goal.object_id = g.field("object_id").integer();
      goal.object_category = g.field("object_category").string();
      if (!core::labelId(goal.object_category) ||
          !core::isGoalCategory(*core::labelId(goal.object_category))) {
        g.field("object_category").fail("not a goal category");
      }
      goal.position = fromHabitatPosition(g.field("position").point3());
      const auto vps = g.field("view_points");
      for (std::size_t k = 0, m = vps.arraySize(1); k < m; ++k) {
        const Eigen::Vector3d p =
            fromHabitatPosition(vps.at(k).field("agent_state").field("position").point3());
        goal.view_points.emplace_back(p.x(), p.y());
        // An object's view points all stand on its floor.
        if (k == 0) goal.floor_height_m = p.z();
        if (p.z() != goal.floor_height_m)
          vps.at(k).fail("expected the height of the goal's other view points");
      }
      objects.push_back(std::move(goal));
    }
    ds.goals_by_category[item.key()] = std::move(objects);
  }
  const auto episodes = r.field("episodes");
  std::set<std::string> ids;
  for (std::size_t i = 0, n = episodes.arraySize(); i < n; ++i) {
    const auto e = episodes.at(i);
    Episode ep;
    ep.episode_id = e.field("episode_id").string();
    if (!ids.insert(ep.episode_id).second) e.field("episode_id").fail("duplicate episode id");
    ep.scene_id = e.field("scene_id").string();
    ep.object_category = e.field("object_category").string();
    const auto label = core::labelId(ep.object_category);
    if (!label || !core::isGoalCategory(*label))
      e.field("object_category").fail("not a goal category");
    const Eigen::Vector3d start = fromHabitatPosition(e.field("start_position").point3());
    ep.start_position = {start.x(), start.y()};
    ep.start_height_m = start.z();
    const auto rot = e.field("start_rotation");
    if (rot.arraySize() != 4) rot.fail("expected 4 numbers (x, y, z, w)");
    Eigen::Vector4d q;
    for (int k = 0; k < 4; ++k) q[k] = rot.at(k).number();
    if (std::abs(q.norm() - 1.0) > 1e-3) rot.fail("expected a unit quaternion");
    ep.start_yaw_rad = habitatRotationToYaw(q);
    const auto info = e.field("info");
    ep.geodesic_distance_m = info.field("geodesic_distance").nonNegativeNumber();
    if (const auto eu = info.optionalField("euclidean_distance"))
      ep.euclidean_distance_m = eu->nonNegativeNumber();
    if (const auto start_floor = info.optionalField("start_floor")) {
      EpisodeFloors floors;
      floors.start_floor = start_floor->integer();
      floors.goal_floor = info.field("goal_floor").integer();
      if (floors.start_floor < 0 || floors.goal_floor < 0)
        info.fail("expected floor indices of at least 0");
      if (const auto on_start = info.optionalField("goal_on_start_floor"))
        floors.goal_on_start_floor = on_start->boolean();
      ep.floors = floors;
    }
    if (!ds.goals_by_category.count(goalsKey(ep.scene_id, ep.object_category))) {
      e.field("object_category")
          .fail("no goals_by_category entry '" + goalsKey(ep.scene_id, ep.object_category) + "'");
    }
    ds.episodes.push_back(std::move(ep));
  }
  return ds;
}

EpisodeDataset loadDataset(const std::string& path) {
  EpisodeDataset ds =
      datasetFromJson(core::parseJsonText(core::readMaybeGzipFile(path), path), path);
  ds.base_dir = fs::path(path).parent_path().string();
  return ds;
}

void saveDataset(const EpisodeDataset& dataset, const std::string& path) {
  core::writeFileAtomic(path, core::gzipCompress(datasetToJson(dataset).dump()));
}

}  // namespace sonar::eval
