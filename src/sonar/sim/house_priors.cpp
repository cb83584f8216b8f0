#include "sonar/sim/house_priors.hpp"

#include <cmath>

#include <yaml-cpp/yaml.h>

#include "sonar/core/categories.hpp"
#include "sonar/core/error.hpp"

namespace sonar::sim {

extern const char* const kEmbeddedRoomObjectsYaml;  // generated from data/priors at build time
extern const char* const kEmbeddedMp3dYaml;

namespace {

struct Reader {
  const std::string& source;
  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw core::InputError(source, path, what);
  }
  YAML::Node need(const YAML::Node& node, const std::string& key, const std::string& path) const {
    if (!node.IsMap()) fail(path, "expected a mapping");
    const YAML::Node child = node[key];
    if (!child) fail(path.empty() ? key : path + "." + key, "missing field");
    return child;
  }
  double number(const YAML::Node& node, const std::string& path) const {
    try {
      return node.as<double>();
    } catch (const YAML::Exception&) {
      fail(path, "expected a number");
    }
  }
  int integer(const YAML::Node& node, const std::string& path) const {
    try {
      return node.as<int>();
    } catch (const YAML::Exception&) {
      fail(path, "expected an integer");
    }
  }
  Range range(const YAML::Node& node, const std::string& path, double min_allowed = 0.0) const {
    if (!node.IsSequence() || node.size() != 2) fail(path, "expected [min, max]");
    Range r{number(node[0], path), number(node[1], path)};
    if (r.lo > r.hi || r.lo < min_allowed)
      fail(path, "expected min <= max, both >= " + std::to_string(min_allowed));
    return r;
  }
  RoomType roomType(const std::string& name, const std::string& path) const {
    const auto type = roomTypeFromName(name);
    if (!type) fail(path, "unknown room type '" + name + "'");
    return *type;
  }
  // An optional list of room types: `out` keeps its default when the key is absent.
  void roomTypes(const YAML::Node& parent, const std::string& key, const std::string& path,
                 std::vector<RoomType>& out) const {
    const YAML::Node node = parent[key];
    if (!node) return;
    if (!node.IsSequence()) fail(path + "." + key, "expected a list of room types");
    out.clear();
    for (std::size_t i = 0; i < node.size(); ++i) {
      out.push_back(roomType(node[i].as<std::string>(), path + "." + key));
    }
  }
};

/// The room mix of a programme: the rooms every house has, the extra rooms' weights and caps,
/// the room count, the floor area and the layout's room groups. In `program` every key but
/// room_count, kitchen_public_p and the groups is required; a storey's mix (`storeys.ground|upper`)
/// must give its room_count and always, and keeps the programme's value of any other key it omits.
void parseRoomMix(const Reader& rd, const YAML::Node& node, const std::string& path, bool storey,
                  ProgramPrior& pg) {
  const auto sub = [&](const char* key) { return path + "." + key; };
  const YAML::Node always = rd.need(node, "always", path);
  pg.always.clear();
  for (std::size_t i = 0; i < always.size(); ++i) {
    pg.always.push_back(rd.roomType(always[i].as<std::string>(), sub("always")));
  }
  if (!storey || node["extra_weights"]) {
    pg.extra_weights.clear();
    for (const auto& item : rd.need(node, "extra_weights", path)) {
      const std::string name = item.first.as<std::string>();
      pg.extra_weights[rd.roomType(name, sub("extra_weights.") + name)] =
          rd.number(item.second, sub("extra_weights.") + name);
    }
  }
  if (!storey || node["extra_caps"]) {
    pg.extra_caps.clear();
    for (const auto& item : rd.need(node, "extra_caps", path)) {
      const std::string name = item.first.as<std::string>();
      pg.extra_caps[rd.roomType(name, sub("extra_caps.") + name)] =
          rd.integer(item.second, sub("extra_caps.") + name);
    }
  }
  if (!storey || node["floor_area_m2"])
    pg.floor_area_m2 = rd.range(rd.need(node, "floor_area_m2", path), sub("floor_area_m2"), 1.0);
  // Optional in `program`: the defaults are the default profile's behaviour.
  if (storey || node["room_count"]) {
    const YAML::Node count = storey ? rd.need(node, "room_count", path) : node["room_count"];
    pg.room_count = rd.range(count, sub("room_count"), 1.0);
    if (pg.room_count.hi > 30 || pg.room_count.lo != std::floor(pg.room_count.lo) ||
        pg.room_count.hi != std::floor(pg.room_count.hi))
      rd.fail(sub("room_count"), "expected whole numbers in [1, 30]");
  }
  if (node["kitchen_public_p"]) {
    pg.kitchen_public_p = rd.number(node["kitchen_public_p"], sub("kitchen_public_p"));
    if (pg.kitchen_public_p < 0.0 || pg.kitchen_public_p > 1.0)
      rd.fail(sub("kitchen_public_p"), "expected a probability in [0, 1]");
  }
  rd.roomTypes(node, "public_rooms", path, pg.public_rooms);
  rd.roomTypes(node, "leaf_rooms", path, pg.leaf_rooms);
  rd.roomTypes(node, "entry_rooms", path, pg.entry_rooms);
}

PlaceMode parsePlace(const Reader& rd, const std::string& text, const std::string& path) {
  static const std::map<std::string, PlaceMode> kModes = {
      {"wall", PlaceMode::kWall},   {"corner", PlaceMode::kCorner}, {"free", PlaceMode::kFree},
      {"hung", PlaceMode::kHung},   {"on", PlaceMode::kOn},         {"around", PlaceMode::kAround},
      {"front", PlaceMode::kFront}, {"beside", PlaceMode::kBeside}};
  const auto it = kModes.find(text);
  if (it == kModes.end()) rd.fail(path, "unknown placement '" + text + "'");
  return it->second;
}

}  // namespace

HousePriors parseHousePriors(const std::string& yaml_text, const std::string& source) {
  const Reader rd{source};
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    rd.fail("", "invalid YAML at line " + std::to_string(e.mark.line + 1));
  }
  if (rd.integer(rd.need(root, "format_version", ""), "format_version") != 1) {
    rd.fail("format_version", "unsupported version");
  }
  HousePriors priors;
  const YAML::Node program = rd.need(root, "program", "");
  auto& pg = priors.program;
  parseRoomMix(rd, program, "program", /*storey=*/false, pg);
  pg.hallway_from_rooms =
      rd.integer(rd.need(program, "hallway_from_rooms", "program"), "program.hallway_from_rooms");
  pg.corridor_width_m =
      rd.range(rd.need(program, "corridor_width_m", "program"), "program.corridor_width_m", 0.9);
  pg.band_depth_m =
      rd.range(rd.need(program, "band_depth_m", "program"), "program.band_depth_m", 1.0);
  pg.wall_height_m =
      rd.range(rd.need(program, "wall_height_m", "program"), "program.wall_height_m", 2.2);
  pg.exterior_wall_thickness_m = rd.number(rd.need(program, "exterior_wall_thickness_m", "program"),
                                           "program.exterior_wall_thickness_m");
  pg.interior_wall_thickness_m = rd.number(rd.need(program, "interior_wall_thickness_m", "program"),
                                           "program.interior_wall_thickness_m");
  pg.door_width_m =
      rd.range(rd.need(program, "door_width_m", "program"), "program.door_width_m", 0.5);
  pg.door_height_m =
      rd.number(rd.need(program, "door_height_m", "program"), "program.door_height_m");
  if (program["rooms_per_corridor"]) {
    pg.rooms_per_corridor = rd.integer(program["rooms_per_corridor"], "program.rooms_per_corridor");
    if (pg.rooms_per_corridor < 0) rd.fail("program.rooms_per_corridor", "expected >= 0");
  }
  if (program["max_corridors"]) {
    pg.max_corridors = rd.integer(program["max_corridors"], "program.max_corridors");
    if (pg.max_corridors < 1 || pg.max_corridors > 3)
      rd.fail("program.max_corridors", "expected 1, 2 or 3");
  }
  if (program["band_max_aspect"]) {
    pg.band_max_aspect = rd.number(program["band_max_aspect"], "program.band_max_aspect");
    if (pg.band_max_aspect != 0.0 && pg.band_max_aspect < 1.0)
      rd.fail("program.band_max_aspect", "expected 0 (off) or a ratio >= 1");
  }
  rd.roomTypes(program, "windowless_rooms", "program", pg.windowless_rooms);
  rd.roomTypes(program, "high_sill_rooms", "program", pg.high_sill_rooms);
  // Houses of several storeys: a room mix for the ground floor and one for the floors above.
  if (const YAML::Node storeys = root["storeys"]) {
    StoreyPrograms sp{pg, pg};
    parseRoomMix(rd, rd.need(storeys, "ground", "storeys"), "storeys.ground", true, sp.ground);
    parseRoomMix(rd, rd.need(storeys, "upper", "storeys"), "storeys.upper", true, sp.upper);
    priors.storeys = sp;
  }
  if (root["profile"]) priors.profile = root["profile"].as<std::string>();

  for (const auto& item : rd.need(root, "room_types", "")) {
    const std::string name = item.first.as<std::string>();
    const std::string path = "room_types." + name;
    RoomTypePrior prior;
    prior.area_m2 = rd.range(rd.need(item.second, "area_m2", path), path + ".area_m2");
    prior.min_side_m = rd.number(rd.need(item.second, "min_side_m", path), path + ".min_side_m");
    priors.room_types[rd.roomType(name, path)] = prior;
  }
  // Every room type the programme can draw needs its sizes.
  std::vector<RoomType> drawn{RoomType::kHallway};
  std::vector<const ProgramPrior*> mixes{&pg};
  if (priors.storeys) mixes.insert(mixes.end(), {&priors.storeys->ground, &priors.storeys->upper});
  for (const ProgramPrior* mix : mixes) {
    drawn.insert(drawn.end(), mix->always.begin(), mix->always.end());
    for (const auto& [type, weight] : mix->extra_weights) drawn.push_back(type);
  }
  for (RoomType type : drawn) {
    if (!priors.room_types.count(type)) {
      rd.fail("room_types." + std::string(roomTypeName(type)), "missing room type");
    }
  }

  if (const YAML::Node from = root["kinds_from"]) {
    if (from.as<std::string>() != "room_objects.yaml")
      rd.fail("kinds_from", "expected room_objects.yaml (the default priors)");
    priors.kinds = defaultHousePriors().kinds;
  }
  for (const auto& item : rd.need(root, "kinds", "")) {
    FurnitureKind kind;
    kind.name = item.first.as<std::string>();
    const std::string path = "kinds." + kind.name;
    const YAML::Node& k = item.second;
    kind.category = rd.need(k, "category", path).as<std::string>();
    // "other": clutter the camera sees but no label names (a column, a partition, a car).
    if (!core::isSceneCategory(kind.category))
      rd.fail(path + ".category", "unknown category '" + kind.category + "'");
    kind.shape = rd.need(k, "shape", path).as<std::string>();
    const YAML::Node size = rd.need(k, "size_m", path);
    if (!size.IsSequence() || size.size() != 3)
      rd.fail(path + ".size_m", "expected 3 [min, max] ranges");
    for (std::size_t a = 0; a < 3; ++a) {
      kind.size_m[a] = rd.range(size[a], path + ".size_m[" + std::to_string(a) + "]", 0.005);
    }
    kind.place = parsePlace(rd, rd.need(k, "place", path).as<std::string>(), path + ".place");
    if (k["parent"]) {
      for (const auto& p : k["parent"]) kind.parents.push_back(p.as<std::string>());
    }
    const bool needs_parent = kind.place == PlaceMode::kOn || kind.place == PlaceMode::kAround ||
                              kind.place == PlaceMode::kFront || kind.place == PlaceMode::kBeside;
    if (needs_parent && kind.parents.empty())
      rd.fail(path + ".parent", "placement needs a parent list");
    if (kind.place == PlaceMode::kHung)
      kind.height_m = rd.range(rd.need(k, "height_m", path), path + ".height_m");
    if (k["clearance_m"]) kind.clearance_m = rd.number(k["clearance_m"], path + ".clearance_m");
    const YAML::Node color = rd.need(k, "color", path);
    if (!color.IsSequence() || color.size() != 3) rd.fail(path + ".color", "expected [r, g, b]");
    for (std::size_t c = 0; c < 3; ++c) kind.color[c] = rd.integer(color[c], path + ".color");
    priors.kinds[kind.name] = kind;
  }
  for (const auto& [name, kind] : priors.kinds) {
    for (const auto& parent : kind.parents) {
      if (!priors.kinds.count(parent))
        rd.fail("kinds." + name + ".parent", "unknown kind '" + parent + "'");
    }
  }

  for (const auto& item : rd.need(root, "rooms", "")) {
    const std::string room_name = item.first.as<std::string>();
    const RoomType type = rd.roomType(room_name, "rooms." + room_name);
    if (!priors.room_types.count(type))
      rd.fail("rooms." + room_name, "room type without an entry in room_types");
    for (const auto& entry : item.second) {
      RoomObjectPrior prior;
      prior.kind = entry.first.as<std::string>();
      const std::string path = "rooms." + room_name + "." + prior.kind;
      if (!priors.kinds.count(prior.kind)) rd.fail(path, "unknown kind");
      prior.p = rd.number(rd.need(entry.second, "p", path), path + ".p");
      if (prior.p < 0.0 || prior.p > 1.0) rd.fail(path + ".p", "expected a probability in [0, 1]");
      const Range count = rd.range(rd.need(entry.second, "count", path), path + ".count", 1.0);
      prior.count_min = static_cast<int>(count.lo);
      prior.count_max = static_cast<int>(count.hi);
      if (const YAML::Node unless = entry.second["unless"]) {
        for (const auto& k : unless) {
          const std::string other = k.as<std::string>();
          if (!priors.kinds.count(other)) rd.fail(path + ".unless", "unknown kind '" + other + "'");
          prior.unless.push_back(other);
        }
      }
      priors.room_types[type].objects.push_back(prior);
    }
  }
  return priors;
}

std::vector<std::vector<double>> labelGivenRoomType(const HousePriors& priors) {
  const auto& labels = core::objectLabels();
  std::vector<std::vector<double>> table(kNumRoomTypes, std::vector<double>(labels.size(), 0.0));
  for (const auto& [type, room] : priors.room_types) {
    std::vector<double> absent(labels.size(), 1.0);
    for (const auto& entry : room.objects) {
      const int label = core::labelId(priors.kind(entry.kind).category).value_or(-1);
      if (label >= 0) absent[label] *= 1.0 - entry.p;
    }
    for (std::size_t l = 0; l < labels.size(); ++l)
      table[static_cast<int>(type)][l] = 1.0 - absent[l];
  }
  return table;
}

const std::string& defaultHousePriorsText() {
  static const std::string kText = kEmbeddedRoomObjectsYaml;
  return kText;
}

const HousePriors& defaultHousePriors() {
  static const HousePriors kPriors =
      parseHousePriors(defaultHousePriorsText(), "data/priors/room_objects.yaml (embedded)");
  return kPriors;
}

const std::vector<std::string>& houseProfileNames() {
  static const std::vector<std::string> kNames = {"default", "mp3d"};
  return kNames;
}

const HousePriors& housePriorsForProfile(const std::string& name, const std::string& flag) {
  if (name == "default") return defaultHousePriors();
  if (name == "mp3d") {
    static const HousePriors kPriors =
        parseHousePriors(kEmbeddedMp3dYaml, "data/priors/mp3d.yaml (embedded)");
    return kPriors;
  }
  throw core::InputError(flag, "", "expected default or mp3d, got '" + name + "'");
}

}  // namespace sonar::sim
