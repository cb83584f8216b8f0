#include "sonar/sim/scene_io.hpp"

#include <cmath>
#include <set>

#include "sonar/core/categories.hpp"
#include "sonar/core/error.hpp"
#include "sonar/core/geometry.hpp"
#include "sonar/core/json_reader.hpp"

namespace sonar::sim {

using core::JsonReader;
using nlohmann::json;

namespace {

json vec(const Eigen::Vector2d& v) { return json::array({v.x(), v.y()}); }
json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

std::string_view openingTypeName(OpeningType type) {
  return type == OpeningType::kDoor ? "door" : "window";
}

Room readRoom(const JsonReader& r, int floors) {
  if (floors > 1) {
    r.rejectUnknownKeys({"id", "type", "polygon", "floor"});
  } else {
    r.rejectUnknownKeys({"id", "type", "polygon"});
  }
  Room room;
  room.id = r.field("id").integer();
  if (room.id < 0) r.field("id").fail("expected a non-negative integer");
  const auto type_reader = r.field("type");
  const auto type = roomTypeFromName(type_reader.string());
  if (!type) type_reader.fail("unknown room type '" + type_reader.string() + "'");
  room.type = *type;
  const auto poly = r.field("polygon");
  const std::size_t n = poly.arraySize(3);
  for (std::size_t i = 0; i < n; ++i) room.polygon.push_back(poly.at(i).point2());
  const double area = core::polygonArea(room.polygon);
  if (!(area > 1e-4)) poly.fail("expected a counter-clockwise polygon with positive area");
  if (floors > 1) {
    const auto floor = r.field("floor");
    room.floor = floor.integer();
    if (room.floor < 0 || room.floor >= floors)
      floor.fail("expected a floor index in [0, " + std::to_string(floors - 1) + "]");
  }
  return room;
}

/// Storeys are at least this far apart (a flight's rail hangs 0.1 m below the upper floor,
/// above a body on the lowest step) and at most this far [m].
constexpr double kMinStoreyM = 2.0, kMaxStoreyM = 6.0;

std::vector<Floor> readFloors(const JsonReader& r) {
  std::vector<Floor> floors;
  for (std::size_t i = 0, n = r.arraySize(2); i < n; ++i) {
    const auto f = r.at(i);
    f.rejectUnknownKeys({"elevation_m"});
    const auto e = f.field("elevation_m");
    Floor floor{e.coordinate()};
    if (i == 0 && floor.elevation_m != 0.0) e.fail("expected 0 (the ground floor)");
    if (i > 0) {
      const double storey = floor.elevation_m - floors.back().elevation_m;
      if (!(storey >= kMinStoreyM && storey <= kMaxStoreyM))
        e.fail("expected 2 to 6 m above the floor below");
    }
    floors.push_back(floor);
  }
  return floors;
}

Stair readStair(const JsonReader& r, const std::vector<Floor>& floors) {
  r.rejectUnknownKeys({"id", "floor", "bottom", "top", "width_m", "steps"});
  Stair stair;
  stair.id = r.field("id").integer();
  const auto floor = r.field("floor");
  stair.floor = floor.integer();
  if (stair.floor < 0 || stair.floor + 1 >= static_cast<int>(floors.size()))
    floor.fail("expected the index of a floor with one above it");
  stair.bottom = r.field("bottom").point2();
  stair.top = r.field("top").point2();
  if (!(stair.run() >= 0.5)) r.field("top").fail("expected a flight at least 0.5 m long");
  const auto width = r.field("width_m");
  stair.width_m = width.length();
  if (stair.width_m < 0.6 || stair.width_m > 4.0) width.fail("expected 0.6 to 4 m");
  const auto steps = r.field("steps");
  stair.steps = steps.integer();
  const double rise = floors[stair.floor + 1].elevation_m - floors[stair.floor].elevation_m;
  const int fewest = static_cast<int>(std::ceil(rise / kMaxStepRiseM - 1e-9));
  if (stair.steps < fewest || stair.steps > 100)
    steps.fail("expected " + std::to_string(fewest) + " to 100 steps (risers of at most 0.2 m)");
  return stair;
}

Wall readWall(const JsonReader& r, const std::set<int>& room_ids) {
  r.rejectUnknownKeys({"id", "start", "end", "thickness", "height", "rooms", "openings"});
  Wall wall;
  wall.id = r.field("id").integer();
  wall.start = r.field("start").point2();
  wall.end = r.field("end").point2();
  if (!((wall.end - wall.start).norm() > 1e-6)) r.field("end").fail("expected end != start");
  wall.thickness = r.field("thickness").length();
  wall.height = r.field("height").length();
  const auto rooms = r.field("rooms");
  if (rooms.arraySize() != 2) rooms.fail("expected 2 room ids (-1 for outside)");
  for (std::size_t k = 0; k < 2; ++k) {
    const int id = rooms.at(k).integer();
    if (id != -1 && room_ids.count(id) == 0)
      rooms.at(k).fail("unknown room id " + std::to_string(id));
    wall.rooms[k] = id;
  }
  const auto openings = r.field("openings");
  const std::size_t n = openings.arraySize();
  const double length = wall.length();
  for (std::size_t i = 0; i < n; ++i) {
    const auto o = openings.at(i);
    o.rejectUnknownKeys({"type", "start", "end", "bottom", "top"});
    Opening opening;
    const std::string type = o.field("type").string();
    if (type == "door") {
      opening.type = OpeningType::kDoor;
    } else if (type == "window") {
      opening.type = OpeningType::kWindow;
    } else {
      o.field("type").fail("expected \"door\" or \"window\"");
    }
    opening.start = o.field("start").number();
    opening.end = o.field("end").number();
    opening.bottom = o.field("bottom").nonNegativeNumber();
    opening.top = o.field("top").number();
    if (opening.start < 0.0 || opening.end > length + 1e-9 || !(opening.end > opening.start)) {
      o.fail("expected 0 <= start < end <= wall length (" + std::to_string(length) + " m)");
    }
    if (!(opening.top > opening.bottom) || opening.top > wall.height + 1e-9) {
      o.fail("expected bottom < top <= wall height");
    }
    wall.openings.push_back(opening);
  }
  return wall;
}

SceneObject readObject(const JsonReader& r, const std::set<int>& room_ids) {
  r.rejectUnknownKeys(
      {"id", "category", "room_id", "position", "yaw_rad", "size", "parts", "color", "support_id"});
  SceneObject object;
  object.id = r.field("id").integer();
  if (object.id < 0) r.field("id").fail("expected a non-negative integer");
  const auto category = r.field("category");
  object.category = category.string();
  if (!core::isSceneCategory(object.category))
    category.fail("unknown category '" + object.category + "'");
  const auto room = r.field("room_id");
  object.room_id = room.integer();
  if (room_ids.count(object.room_id) == 0) room.fail("unknown room id");
  object.position = r.field("position").point3();
  object.yaw_rad = r.field("yaw_rad").number();
  object.size = r.field("size").lengths3();
  const auto parts = r.field("parts");
  const std::size_t n = parts.arraySize(1);
  for (std::size_t i = 0; i < n; ++i) {
    const auto p = parts.at(i);
    p.rejectUnknownKeys({"center", "size"});
    ObjectPart part;
    part.center = p.field("center").point3();
    part.size = p.field("size").lengths3();
    // Parts must lie inside the envelope (1 mm tolerance for rounding).
    const Eigen::Vector3d lo = part.center - 0.5 * part.size;
    const Eigen::Vector3d hi = part.center + 0.5 * part.size;
    if ((lo.array() < -0.5 * object.size.array() - 1e-3).any() ||
        (hi.array() > 0.5 * object.size.array() + 1e-3).any()) {
      p.fail("part extends outside the object's size");
    }
    object.parts.push_back(part);
  }
  const auto color = r.field("color");
  if (color.arraySize() != 3) color.fail("expected 3 integers in [0, 255]");
  for (std::size_t k = 0; k < 3; ++k) {
    const auto c = color.at(k);
    const auto value = core::integerIn(c.value(), 0, 255);  // 4294967301 is not 5
    if (!value) color.fail("expected 3 integers in [0, 255]");
    object.color[k] = static_cast<int>(*value);
  }
  object.support_id = r.field("support_id").integer();
  return object;
}

}  // namespace

Scene sceneFromJson(const json& j, const std::string& source) {
  const JsonReader r(j, source);
  const auto version = r.field("format_version");
  const int v = version.integer();
  if (v != 1 && v != Scene::kFormatVersion) {
    version.fail("unsupported version (this build reads 1 and " +
                 std::to_string(Scene::kFormatVersion) + ")");
  }
  if (v == 1) {
    r.rejectUnknownKeys({"format_version", "name", "generator", "rooms", "walls", "objects"});
  } else {
    r.rejectUnknownKeys(
        {"format_version", "name", "generator", "rooms", "walls", "objects", "floors", "stairs"});
  }
  Scene scene;
  if (v == Scene::kFormatVersion) scene.floors = readFloors(r.field("floors"));
  const int floor_count = scene.floorCount();
  scene.name = r.field("name").string();
  const auto gen = r.field("generator");
  gen.rejectUnknownKeys({"name", "seed", "min_rooms", "max_rooms"});
  scene.generator.name = gen.field("name").string();
  const auto seed = gen.field("seed");
  if (!seed.value().is_number_unsigned()) seed.fail("expected a non-negative integer");
  scene.generator.seed = seed.value().get<std::uint64_t>();
  scene.generator.min_rooms = gen.field("min_rooms").integer();
  scene.generator.max_rooms = gen.field("max_rooms").integer();

  const auto rooms = r.field("rooms");
  std::set<int> room_ids;
  for (std::size_t i = 0, n = rooms.arraySize(1); i < n; ++i) {
    Room room = readRoom(rooms.at(i), floor_count);
    if (!room_ids.insert(room.id).second) rooms.at(i).field("id").fail("duplicate room id");
    scene.rooms.push_back(std::move(room));
  }
  const auto walls = r.field("walls");
  std::set<int> wall_ids;
  for (std::size_t i = 0, n = walls.arraySize(); i < n; ++i) {
    Wall wall = readWall(walls.at(i), room_ids);
    if (!wall_ids.insert(wall.id).second) walls.at(i).field("id").fail("duplicate wall id");
    if (wall.rooms[0] >= 0 && wall.rooms[1] >= 0 &&
        scene.roomFloor(wall.rooms[0]) != scene.roomFloor(wall.rooms[1]))
      walls.at(i).field("rooms").fail("expected two rooms of one floor");
    scene.walls.push_back(std::move(wall));
  }
  const auto objects = r.field("objects");
  std::set<int> object_ids;
  for (std::size_t i = 0, n = objects.arraySize(); i < n; ++i) {
    SceneObject object = readObject(objects.at(i), room_ids);
    if (!object_ids.insert(object.id).second) objects.at(i).field("id").fail("duplicate object id");
    scene.objects.push_back(std::move(object));
  }
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const int support = scene.objects[i].support_id;
    if (support != -1 && (object_ids.count(support) == 0 || support == scene.objects[i].id)) {
      objects.at(i).field("support_id").fail("expected -1 or the id of another object");
    }
  }
  if (v == Scene::kFormatVersion) {
    const auto stairs = r.field("stairs");
    std::set<int> stair_ids;
    for (std::size_t i = 0, n = stairs.arraySize(); i < n; ++i) {
      Stair stair = readStair(stairs.at(i), scene.floors);
      if (!stair_ids.insert(stair.id).second) stairs.at(i).field("id").fail("duplicate stair id");
      scene.stairs.push_back(stair);
    }
  }
  return scene;
}

json sceneToJson(const Scene& scene) {
  json j;
  const bool floors = !scene.floors.empty();
  j["format_version"] = floors ? Scene::kFormatVersion : 1;
  j["name"] = scene.name;
  j["generator"] = {{"name", scene.generator.name},
                    {"seed", scene.generator.seed},
                    {"min_rooms", scene.generator.min_rooms},
                    {"max_rooms", scene.generator.max_rooms}};
  json rooms = json::array();
  for (const auto& room : scene.rooms) {
    json polygon = json::array();
    for (const auto& p : room.polygon) polygon.push_back(vec(p));
    rooms.push_back({{"id", room.id}, {"type", roomTypeName(room.type)}, {"polygon", polygon}});
    if (floors) rooms.back()["floor"] = room.floor;
  }
  j["rooms"] = rooms;
  if (floors) {
    json list = json::array();
    for (const auto& f : scene.floors) list.push_back({{"elevation_m", f.elevation_m}});
    j["floors"] = list;
    json stairs = json::array();
    for (const auto& s : scene.stairs) {
      stairs.push_back({{"id", s.id},
                        {"floor", s.floor},
                        {"bottom", vec(s.bottom)},
                        {"top", vec(s.top)},
                        {"width_m", s.width_m},
                        {"steps", s.steps}});
    }
    j["stairs"] = stairs;
  }
  json walls = json::array();
  for (const auto& wall : scene.walls) {
    json openings = json::array();
    for (const auto& o : wall.openings) {
      openings.push_back({{"type", openingTypeName(o.type)},
                          {"start", o.start},
                          {"end", o.end},
                          {"bottom", o.bottom},
                          {"top", o.top}});
    }
    walls.push_back({{"id", wall.id},
                     {"start", vec(wall.start)},
                     {"end", vec(wall.end)},
                     {"thickness", wall.thickness},
                     {"height", wall.height},
                     {"rooms", json::array({wall.rooms[0], wall.rooms[1]})},
                     {"openings", openings}});
  }
  j["walls"] = walls;
  json objects = json::array();
  for (const auto& object : scene.objects) {
    json parts = json::array();
    for (const auto& part : object.parts) {
      parts.push_back({{"center", vec(part.center)}, {"size", vec(part.size)}});
    }
    objects.push_back({{"id", object.id},
                       {"category", object.category},
                       {"room_id", object.room_id},
                       {"position", vec(object.position)},
                       {"yaw_rad", object.yaw_rad},
                       {"size", vec(object.size)},
                       {"parts", parts},
                       {"color", json::array({object.color[0], object.color[1], object.color[2]})},
                       {"support_id", object.support_id}});
  }
  j["objects"] = objects;
  return j;
}

Scene loadScene(const std::string& path) { return sceneFromJson(core::readJsonFile(path), path); }

std::string sceneToText(const Scene& scene) { return sceneToJson(scene).dump(1) + "\n"; }

void saveScene(const Scene& scene, const std::string& path) {
  core::writeFileAtomic(path, sceneToText(scene));
}

}  // namespace sonar::sim
