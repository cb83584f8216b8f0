#include "sonar/sim/scene_check.hpp"

#include <map>
#include <set>

#include "sonar/core/categories.hpp"
#include "sonar/sim/geodesic.hpp"

namespace sonar::sim {

namespace {
/// Rooms of the cells of a grid's main component, added to `reached`.
void addReachedRooms(const NavGrid& grid, std::set<int>& reached) {
  for (int r = 0; r < grid.geometry.rows(); ++r) {
    for (int c = 0; c < grid.geometry.cols(); ++c) {
      if (grid.inMainComponent({r, c})) reached.insert(grid.room(r, c));
    }
  }
}

std::vector<int> roomsNotIn(const Scene& scene, const std::set<int>& reached) {
  std::vector<int> out;
  for (const auto& room : scene.rooms) {
    if (!reached.count(room.id)) out.push_back(room.id);
  }
  return out;
}
}  // namespace

std::vector<int> unreachableRooms(const Scene& scene, const NavGrid& grid) {
  std::set<int> reached;
  addReachedRooms(grid, reached);
  return roomsNotIn(scene, reached);
}

std::vector<int> unreachableRooms(const Scene& scene, const LayeredNav& nav) {
  std::set<int> reached;
  for (int f = 0; f < scene.floorCount(); ++f) addReachedRooms(nav.layers[f], reached);
  return roomsNotIn(scene, reached);
}

SceneCheckResult checkScene(const Scene& scene, const SceneCheckConfig& config) {
  SceneCheckResult result;
  const LayeredNav nav = buildLayeredNav(scene, config.navigability);
  result.navigable_area_m2 = nav.layers.front().mainArea();
  for (int room : unreachableRooms(scene, nav)) {
    const Room* r = scene.findRoom(room);
    result.problems.push_back(
        "room " + std::to_string(room) + " (" + std::string(roomTypeName(r->type)) +
        (scene.floorCount() > 1 ? ", floor " + std::to_string(r->floor) : std::string()) +
        ") is not reachable from the rest of the house");
  }
  for (const auto& stair : scene.stairs) {
    // A flight whose cells are outside the main part joins nothing (blocked landing or foot).
    const NavGrid& flight = nav.layers[scene.floorCount() + (&stair - scene.stairs.data())];
    bool reached = false;
    for (int i = 0; i < flight.geometry.size() && !reached; ++i)
      reached = flight.inMainComponent(flight.geometry.fromLinear(i));
    if (!reached)
      result.problems.push_back("stair " + std::to_string(stair.id) +
                                " is not walkable from the rest of the house");
  }
  std::vector<const NavGrid*> floors;
  for (int f = 0; f < scene.floorCount(); ++f) floors.push_back(&nav.layers[f]);
  const auto view_points = computeViewPoints(scene, floors, config.view_points);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    result.view_point_counts.push_back(static_cast<int>(view_points[i].size()));
    // An unlabelled obstacle is never a goal nor detected: it needs no view point.
    if (view_points[i].empty() && scene.objects[i].category != core::kUnlabelledCategory) {
      result.problems.push_back("object " + std::to_string(scene.objects[i].id) + " (" +
                                scene.objects[i].category + ") has no view point");
    }
  }
  result.valid = result.problems.empty();
  return result;
}

nlohmann::json sceneInfo(const Scene& scene, const NavigabilityConfig& config) {
  std::map<std::string, int> rooms, objects;
  for (const auto& room : scene.rooms) ++rooms[std::string(roomTypeName(room.type))];
  for (const auto& object : scene.objects) ++objects[object.category];
  int doors = 0, windows = 0;
  for (const auto& wall : scene.walls) {
    for (const auto& o : wall.openings) ++(o.type == OpeningType::kDoor ? doors : windows);
  }
  const LayeredNav nav = buildLayeredNav(scene, config);
  nlohmann::json info;
  info["name"] = scene.name;
  info["rooms"] = rooms;
  info["objects"] = objects;
  info["room_count"] = scene.rooms.size();
  info["object_count"] = scene.objects.size();
  info["wall_count"] = scene.walls.size();
  info["door_openings"] = doors;
  info["window_openings"] = windows;
  info["floor_area_m2"] = scene.floorArea();
  info["navigable_area_m2"] = nav.layers.front().mainArea();
  info["floors"] = scene.floorCount();
  info["stairs"] = scene.stairs.size();
  return info;
}

}  // namespace sonar::sim
