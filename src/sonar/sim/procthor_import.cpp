#include "sonar/sim/procthor_import.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <unordered_map>

#include <Eigen/Geometry>

#include "sonar/core/categories.hpp"
#include "sonar/core/error.hpp"
#include "sonar/core/geometry.hpp"
#include "sonar/core/gzip_io.hpp"
#include "sonar/core/json_reader.hpp"
#include "sonar/core/rng.hpp"
#include "sonar/sim/navigability.hpp"
#include "sonar/sim/scene_check.hpp"
#include "sonar/sim/view_points.hpp"

namespace sonar::sim {

extern const char* const kEmbeddedProcthorAssets;
extern const char* const kEmbeddedProcthorObjectTypes;

namespace {

using core::JsonReader;
using Vec2 = Eigen::Vector2d;

struct Asset {
  std::string object_type;
  Eigen::Vector3d box = Eigen::Vector3d::Zero();  ///< ProcTHOR x, y (up), z [m].
};

/// Rows of a shipped table: tab-separated, '#' comments, a header line first.
std::vector<std::vector<std::string>> tableRows(const char* text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<std::string> cells;
    std::istringstream cols(line);
    std::string cell;
    while (std::getline(cols, cell, '\t')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

const std::unordered_map<std::string, Asset>& assets() {
  static const auto table = [] {
    std::unordered_map<std::string, Asset> t;
    for (const auto& row : tableRows(kEmbeddedProcthorAssets)) {
      t[row.at(0)] = {row.at(1),
                      {std::stod(row.at(2)), std::stod(row.at(3)), std::stod(row.at(4))}};
    }
    return t;
  }();
  return table;
}

const std::unordered_map<std::string, std::string>& objectTypes() {
  static const auto table = [] {
    std::unordered_map<std::string, std::string> t;
    for (const auto& row : tableRows(kEmbeddedProcthorObjectTypes)) t[row.at(0)] = row.at(1);
    return t;
  }();
  return table;
}

/// ProcTHOR room types -> ours.
RoomType roomType(const JsonReader& r) {
  static const std::map<std::string, RoomType> kTypes = {{"Kitchen", RoomType::kKitchen},
                                                         {"LivingRoom", RoomType::kLivingRoom},
                                                         {"Bedroom", RoomType::kBedroom},
                                                         {"Bathroom", RoomType::kBathroom}};
  const std::string name = r.string();
  const auto it = kTypes.find(name);
  if (it == kTypes.end()) {
    r.fail("unknown room type '" + name + "' (expected Kitchen, LivingRoom, Bedroom or Bathroom)");
  }
  return it->second;
}

/// ProcTHOR point {x, y, z} (y up).
Eigen::Vector3d point3(const JsonReader& r) {
  return {r.field("x").coordinate(), r.field("y").coordinate(), r.field("z").coordinate()};
}

/// Floor position of a ProcTHOR point: (x, z), with our y = ProcTHOR z.
Vec2 floorPoint(const JsonReader& r) {
  return {r.field("x").coordinate(), r.field("z").coordinate()};
}

/// Positions are kept to 0.1 mm, which keeps scene files short and shared edges exact.
double tidy(double v) { return std::round(v * 1e4) * 1e-4; }
Vec2 tidy(const Vec2& p) { return {tidy(p.x()), tidy(p.y())}; }

bool selfIntersects(const std::vector<Vec2>& poly) {
  auto cross = [](const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); };
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a vertex
      const Vec2 &a = poly[i], &b = poly[(i + 1) % n], &c = poly[j], &d = poly[(j + 1) % n];
      const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
      const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
      if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 * d2 < 0 && d3 * d4 < 0)
        return true;
    }
  }
  return false;
}

struct RoomsRead {
  std::vector<Room> rooms;
  std::map<std::string, int> id_of;  ///< ProcTHOR room id ("room|3") -> ours (its index).
};

RoomsRead readRooms(const JsonReader& house) {
  RoomsRead out;
  const JsonReader rooms = house.field("rooms");
  const std::size_t n = rooms.arraySize(1);
  for (std::size_t i = 0; i < n; ++i) {
    const JsonReader r = rooms.at(i);
    Room room;
    room.id = static_cast<int>(i);
    room.type = roomType(r.field("roomType"));
    const JsonReader poly = r.field("floorPolygon");
    const std::size_t m = poly.arraySize(3);
    for (std::size_t k = 0; k < m; ++k) {
      const Vec2 p = tidy(floorPoint(poly.at(k)));
      if (!room.polygon.empty() && (p - room.polygon.back()).norm() < 1e-3) continue;
      room.polygon.push_back(p);
    }
    if (room.polygon.size() >= 2 && (room.polygon.front() - room.polygon.back()).norm() < 1e-3)
      room.polygon.pop_back();
    // ProcTHOR's (x, z) floor is seen from below in our frame: its orientation flips.
    if (core::polygonArea(room.polygon) < 0) std::reverse(room.polygon.begin(), room.polygon.end());
    if (room.polygon.size() < 3 || std::abs(core::polygonArea(room.polygon)) < 0.1 ||
        selfIntersects(room.polygon)) {
      poly.fail("expected a simple polygon of at least 3 points enclosing at least 0.1 m^2");
    }
    const std::string pid = r.field("id").string();
    if (!out.id_of.emplace(pid, room.id).second) r.field("id").fail("duplicate room id");
    out.rooms.push_back(room);
  }
  return out;
}

// ---- Walls: room polygon edges, split where a vertex of another room lies on them, merged
// back into straight walls between the same two rooms.

struct Segment {
  Vec2 a, b;                         ///< a < b lexicographically (after tidy).
  std::array<int, 2> rooms{-1, -1};  ///< Left and right of a -> b.
};

bool lexLess(const Vec2& p, const Vec2& q) {
  return p.x() < q.x() - 1e-9 || (std::abs(p.x() - q.x()) <= 1e-9 && p.y() < q.y() - 1e-9);
}

std::pair<long long, long long> key(const Vec2& p) {
  return {std::llround(p.x() * 1e3), std::llround(p.y() * 1e3)};
}

std::vector<Segment> elementarySegments(const std::vector<Room>& rooms, const JsonReader& where) {
  std::vector<Vec2> vertices;
  for (const auto& room : rooms)
    vertices.insert(vertices.end(), room.polygon.begin(), room.polygon.end());
  std::map<std::pair<std::pair<long long, long long>, std::pair<long long, long long>>, Segment>
      by_key;
  for (const auto& room : rooms) {
    const std::size_t n = room.polygon.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = room.polygon[i], b = room.polygon[(i + 1) % n];
      const Vec2 u = (b - a).normalized();
      const double len = (b - a).norm();
      std::vector<double> cuts = {0.0, len};
      for (const auto& v : vertices) {
        const double t = u.dot(v - a);
        if (t > 1e-3 && t < len - 1e-3 && core::pointSegmentDistance(v, a, b) < 1e-3)
          cuts.push_back(t);
      }
      std::sort(cuts.begin(), cuts.end());
      for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
        if (cuts[k + 1] - cuts[k] < 1e-3) continue;
        const Vec2 p = tidy(a + cuts[k] * u), q = tidy(a + cuts[k + 1] * u);
        // The room is on the left of p -> q (its polygon is counter-clockwise).
        const bool forward = lexLess(p, q);
        Segment s{forward ? p : q, forward ? q : p, {-1, -1}};
        const auto it = by_key.emplace(std::make_pair(key(s.a), key(s.b)), s).first;
        int& side = it->second.rooms[forward ? 0 : 1];
        if (side >= 0) {
          where.fail("rooms " + std::to_string(side) + " and " + std::to_string(room.id) +
                     " overlap along the edge from (" + std::to_string(p.x()) + ", " +
                     std::to_string(p.y()) + ")");
        }
        side = room.id;
      }
    }
  }
  std::vector<Segment> out;
  for (auto& [k, s] : by_key) out.push_back(s);
  return out;
}

/// Joins collinear segments between the same rooms where nothing else meets their shared end.
std::vector<Segment> mergeSegments(std::vector<Segment> segs) {
  bool merged = true;
  while (merged) {
    merged = false;
    std::map<std::pair<long long, long long>, std::vector<std::size_t>> at;
    for (std::size_t i = 0; i < segs.size(); ++i) {
      at[key(segs[i].a)].push_back(i);
      at[key(segs[i].b)].push_back(i);
    }
    for (const auto& [k, ids] : at) {
      if (ids.size() != 2) continue;
      Segment &s = segs[ids[0]], &t = segs[ids[1]];
      if (s.rooms != t.rooms) continue;
      const Vec2 us = (s.b - s.a).normalized(), ut = (t.b - t.a).normalized();
      if (us.dot(ut) < 1.0 - 1e-9) continue;  // not collinear in the same direction
      // Both run a -> b in the same direction, so one ends where the other starts.
      Segment joined =
          key(s.b) == key(t.a) ? Segment{s.a, t.b, s.rooms} : Segment{t.a, s.b, s.rooms};
      const std::size_t lo = std::min(ids[0], ids[1]), hi = std::max(ids[0], ids[1]);
      segs[lo] = joined;
      segs.erase(segs.begin() + static_cast<std::ptrdiff_t>(hi));
      merged = true;
      break;
    }
  }
  return segs;
}

/// ProcTHOR wall planes by id: start and end on the floor, and height.
struct WallPlane {
  Vec2 start, end;
  double height = 0.0;
  bool empty = false;  ///< An open connection between two rooms (`"empty": true`).
  /// True when the plane covers the segment p-q (collinear, within 2 cm).
  bool covers(const Vec2& p, const Vec2& q) const {
    return core::pointSegmentDistance(p, start, end) < 0.02 &&
           core::pointSegmentDistance(q, start, end) < 0.02;
  }
};

std::map<std::string, WallPlane> readWallPlanes(const JsonReader& house) {
  std::map<std::string, WallPlane> planes;
  const auto walls = house.optionalField("walls");
  if (!walls) return planes;
  const std::size_t n = walls->arraySize();
  for (std::size_t i = 0; i < n; ++i) {
    const JsonReader w = walls->at(i);
    const JsonReader poly = w.field("polygon");
    const std::size_t m = poly.arraySize(2);
    WallPlane plane;
    plane.start = floorPoint(poly.at(0));
    plane.end = floorPoint(poly.at(1));
    for (std::size_t k = 0; k < m; ++k)
      plane.height = std::max(plane.height, point3(poly.at(k)).y());
    if ((plane.end - plane.start).norm() < 1e-3) poly.fail("expected distinct end points");
    if (const auto empty = w.optionalField("empty")) {
      if (!empty->value().is_boolean()) empty->fail("expected true or false");
      plane.empty = empty->value().get<bool>();
    }
    planes[w.field("id").string()] = plane;
  }
  return planes;
}

/// The hole of a door or window as a world segment and a height range.
struct Hole {
  Vec2 a, b;
  double bottom = 0.0, top = 0.0;
};

Hole readHole(const JsonReader& r, const std::map<std::string, WallPlane>& planes) {
  const JsonReader wall0 = r.field("wall0");
  const auto it = planes.find(wall0.string());
  if (it == planes.end()) wall0.fail("unknown wall '" + wall0.string() + "'");
  const JsonReader poly = r.field("holePolygon");
  if (poly.arraySize(2) != 2) poly.fail("expected 2 corner points");
  const Eigen::Vector3d lo = point3(poly.at(0)), hi = point3(poly.at(1));
  const Vec2 u = (it->second.end - it->second.start).normalized();
  Hole h;
  h.a = it->second.start + std::min(lo.x(), hi.x()) * u;
  h.b = it->second.start + std::max(lo.x(), hi.x()) * u;
  h.bottom = std::min(lo.y(), hi.y());
  h.top = std::max(lo.y(), hi.y());
  if (h.top - h.bottom < 0.05 || (h.b - h.a).norm() < 0.05)
    poly.fail("expected a hole of at least 5 cm");
  return h;
}

/// Puts a hole into the wall that carries it (collinear, covering it, between the door's
/// rooms); returns that wall's index, or nullopt when no wall does (the rooms are joined by an
/// open connection there).
std::optional<std::size_t> placeHole(std::vector<Wall>& walls, const Hole& h, OpeningType type,
                                     int room0, int room1, const JsonReader& where) {
  for (std::size_t i = 0; i < walls.size(); ++i) {
    Wall& w = walls[i];
    const bool rooms_match = (w.rooms[0] == room0 || w.rooms[1] == room0) &&
                             (room0 == room1 || w.rooms[0] == room1 || w.rooms[1] == room1);
    if (!rooms_match) continue;
    if (core::pointSegmentDistance(h.a, w.start, w.end) > 0.02 ||
        core::pointSegmentDistance(h.b, w.start, w.end) > 0.02)
      continue;
    const Vec2 u = (w.end - w.start).normalized();
    const double len = w.length();
    double s0 = u.dot(h.a - w.start), s1 = u.dot(h.b - w.start);
    if (s0 > s1) std::swap(s0, s1);
    Opening o;
    o.type = type;
    o.start = tidy(std::clamp(s0, 0.0, len));
    o.end = tidy(std::clamp(s1, 0.0, len));
    o.bottom = type == OpeningType::kDoor ? 0.0 : tidy(std::clamp(h.bottom, 0.0, w.height));
    o.top = tidy(std::clamp(h.top, 0.0, w.height));
    if (o.end - o.start < 0.05 || o.top <= o.bottom) continue;
    for (const auto& other : w.openings) {
      if (o.start < other.end && other.start < o.end) where.fail("overlaps another opening");
    }
    w.openings.push_back(o);
    return i;
  }
  return std::nullopt;
}

int roomIdOf(const RoomsRead& rooms, const JsonReader& r) {
  const std::string id = r.string();
  const auto it = rooms.id_of.find(id);
  if (it == rooms.id_of.end()) r.fail("unknown room '" + id + "'");
  return it->second;
}

/// Doors (open holes between rooms, a closed front door in exterior walls) and windows
/// (holes with a pane).
void readOpenings(const JsonReader& house, const RoomsRead& rooms,
                  const std::map<std::string, WallPlane>& planes, std::vector<Wall>& walls,
                  std::vector<SceneObject>& fixtures, std::vector<std::string>& warnings) {
  for (const auto& [field, type] :
       {std::pair<const char*, OpeningType>{"doors", OpeningType::kDoor},
        {"windows", OpeningType::kWindow}}) {
    const auto list = house.optionalField(field);
    if (!list) continue;
    const std::size_t n = list->arraySize();
    for (std::size_t i = 0; i < n; ++i) {
      const JsonReader r = list->at(i);
      const int room0 = roomIdOf(rooms, r.field("room0"));
      const int room1 = roomIdOf(rooms, r.field("room1"));
      const auto placed = placeHole(walls, readHole(r, planes), type, room0, room1, r);
      if (!placed) {
        warnings.push_back(r.source() + ": " + r.path() +
                           ": no wall between its rooms carries it; left out");
        continue;
      }
      const std::size_t w = *placed;
      const bool exterior = walls[w].rooms[0] < 0 || walls[w].rooms[1] < 0;
      // Interior doors stand open (as in ProcTHOR ObjectNav); exterior holes are closed.
      if (exterior || type == OpeningType::kWindow)
        fixtures.push_back(openingFixture(walls[w], walls[w].openings.back()));
    }
  }
}

std::vector<Wall> buildWalls(const RoomsRead& rooms, const std::map<std::string, WallPlane>& planes,
                             const JsonReader& house, const ProcthorImportOptions& options) {
  double height = 0.0;
  for (const auto& [id, plane] : planes) height = std::max(height, plane.height);
  if (height <= 0.5) height = 2.7;  // no wall planes given
  // Room edges covered only by `empty` wall planes are open connections: no wall.
  std::vector<Segment> solid;
  for (const auto& s : elementarySegments(rooms.rooms, house.field("rooms"))) {
    bool open = false, closed = false;
    for (const auto& [id, plane] : planes) {
      if (!plane.covers(s.a, s.b)) continue;
      (plane.empty ? open : closed) = true;
    }
    if (closed || !open) solid.push_back(s);
  }
  std::vector<Wall> walls;
  for (const auto& s : mergeSegments(solid)) {
    Wall w;
    w.id = static_cast<int>(walls.size());
    w.start = s.a;
    w.end = s.b;
    w.thickness = options.wall_thickness_m;
    w.height = tidy(height);
    w.rooms = s.rooms;
    walls.push_back(w);
  }
  return walls;
}

// ---- Objects.

std::array<int, 3> assetColour(const std::string& asset_id) {
  const std::uint64_t h = core::hashString(asset_id);
  return {static_cast<int>(80 + h % 150), static_cast<int>(80 + (h >> 8) % 150),
          static_cast<int>(80 + (h >> 16) % 150)};
}

int roomContaining(const std::vector<Room>& rooms, const Vec2& p) {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& room : rooms) {
    if (core::pointInPolygon(room.polygon, p)) return room.id;
    const std::size_t n = room.polygon.size();
    for (std::size_t i = 0; i < n; ++i) {
      const double d = core::pointSegmentDistance(p, room.polygon[i], room.polygon[(i + 1) % n]);
      if (d < best_d) best_d = d, best = room.id;
    }
  }
  return best;
}

/// Furniture whose box hides what rests on it (seat cushions, bed pillows): its geometry
/// becomes a base up to the resting height and a back, our envelope's -x side, above it.
bool isSeat(const std::string& category) {
  return category == "sofa" || category == "chair" || category == "bed";
}

/// Whether `child` can rest on `parent` in our box model: on top of it, or on the seat of a
/// seat, which is then carved (base + back). A child inside any other box would be hidden.
bool restOn(SceneObject& parent, const SceneObject& child) {
  const double parent_bottom = parent.position.z() - 0.5 * parent.size.z();
  const double parent_top = parent.position.z() + 0.5 * parent.size.z();
  const double child_bottom = child.position.z() - 0.5 * child.size.z();
  if (child_bottom >= parent_top - 0.03) return true;
  if (!isSeat(parent.category)) return false;
  const double seat =
      std::clamp(child_bottom - parent_bottom, 0.15 * parent.size.z(), 0.8 * parent.size.z());
  const Eigen::Vector3d size = parent.size;
  // The lowest resting child sets the seat height.
  if (parent.parts.size() == 2 && parent.parts[0].size.z() <= seat + 1e-9) return true;
  const double back = tidy(std::min(0.25, 0.3 * size.x()));
  parent.parts = {
      {{0.0, 0.0, tidy(-0.5 * size.z() + 0.5 * seat)}, {size.x(), size.y(), tidy(seat)}},
      {{tidy(-0.5 * size.x() + 0.5 * back), 0.0, tidy(0.5 * seat)},
       {back, size.y(), tidy(size.z() - seat)}}};
  return true;
}

struct ObjectReader {
  const std::string& source;
  const std::vector<Room>& rooms;
  const ProcthorImportOptions& options;
  std::vector<std::string>& warnings;
  std::vector<SceneObject>& objects;

  /// Reads an object and its children; `support` is our id of what it rests on (-1: floor).
  void read(const JsonReader& r, int support) {
    const JsonReader asset_field = r.field("assetId");
    const std::string asset_id = asset_field.string();
    const Eigen::Vector3d p = point3(r.field("position"));
    const double rot_deg =
        r.optionalField("rotation") ? r.field("rotation").field("y").number() : 0.0;
    std::string category;
    Eigen::Vector3d box;
    const auto it = assets().find(asset_id);
    if (it != assets().end()) {
      box = it->second.box;
      category = procthorCategory(it->second.object_type);
      if (category.empty()) category = std::string(core::kUnlabelledCategory);
    } else if (options.lenient) {
      warnings.push_back(source + ": " + asset_field.path() + ": unknown asset '" + asset_id +
                         "', imported as a 0.5 m wide obstacle");
      category = std::string(core::kUnlabelledCategory);
      box = {0.5, std::clamp(2.0 * p.y(), 0.1, 2.5), 0.5};
    } else {
      asset_field.fail("unknown asset '" + asset_id +
                       "' (use --lenient to import it as an obstacle)");
    }
    const bool large_enough = support < 0 || box.maxCoeff() >= options.min_child_size_m;
    int id = support;
    if (category != "-" && large_enough && (box.array() > 0).all()) {
      SceneObject o;
      o.id = static_cast<int>(objects.size());
      o.category = category;
      o.position = {tidy(p.x()), tidy(p.z()), tidy(p.y())};
      o.room_id = roomContaining(rooms, o.position.head<2>());
      // Our object frame has x forward: ProcTHOR's local +z, which a rotation of theta about
      // the (left-handed, y-up) vertical turns to (sin theta, cos theta) on our floor.
      o.yaw_rad = tidy(core::wrapAngle(0.5 * M_PI - core::degToRad(rot_deg)));
      o.size = {tidy(box.z()), tidy(box.x()), tidy(box.y())};
      o.size = o.size.cwiseMax(1e-3);
      o.parts = {{Eigen::Vector3d::Zero(), o.size}};
      o.color = assetColour(asset_id);
      o.support_id = support;
      if (support < 0 || restOn(objects[static_cast<std::size_t>(support)], o)) {
        objects.push_back(o);
        id = o.id;
      }
    }
    if (const auto children = r.optionalField("children")) {
      const std::size_t n = children->arraySize();
      for (std::size_t i = 0; i < n; ++i) read(children->at(i), id);
    }
  }
};

/// Walls in ProcTHOR are planes, ours have thickness: moves each floor-standing object (with
/// what rests on it) out of the walls it overlaps, along the wall's normal to its own side.
void clearWalls(const std::vector<Wall>& walls, std::vector<SceneObject>& objects) {
  std::map<int, std::vector<std::size_t>> resting_on;
  for (std::size_t i = 0; i < objects.size(); ++i) resting_on[objects[i].support_id].push_back(i);
  std::function<void(std::size_t, const Vec2&)> shift = [&](std::size_t i, const Vec2& d) {
    objects[i].position.head<2>() += d;
    for (std::size_t k : resting_on[objects[i].id]) shift(k, d);
  };
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i : resting_on[-1]) {
      const SceneObject& o = objects[i];
      if (o.category == "door" || o.category == "window") continue;
      for (const auto& w : walls) {
        const Vec2 u = (w.end - w.start).normalized(), n(-u.y(), u.x());
        double s_lo = 1e9, s_hi = -1e9, d_lo = 1e9, d_hi = -1e9;
        for (const Vec2& c : o.envelope().footprint()) {
          s_lo = std::min(s_lo, u.dot(c - w.start)), s_hi = std::max(s_hi, u.dot(c - w.start));
          d_lo = std::min(d_lo, n.dot(c - w.start)), d_hi = std::max(d_hi, n.dot(c - w.start));
        }
        const double half = 0.5 * w.thickness + 1e-3;
        if (s_hi <= 0.0 || s_lo >= w.length() || d_hi <= -half || d_lo >= half) continue;
        const double side = n.dot(o.position.head<2>() - w.start);
        const double move = side >= 0 ? half - d_lo : -(d_hi + half);
        if (std::abs(move) <= w.thickness) shift(i, tidy(move * n));
      }
    }
  }
}

/// Under our view-point rule (DESIGN.md §2) some ProcTHOR objects cannot be seen: a book
/// flat on a high counter, a picture hung above the camera's view. Objects on surfaces that
/// no navigable point sees are dropped (they do not matter); such top-level objects stay as
/// unlabelled obstacles (`other`), with a warning, as they can never be a goal.
void keepVisible(Scene& scene, std::vector<std::string>& warnings) {
  const SceneCheckConfig check;
  const NavGrid grid = buildNavGrid(scene, check.navigability);
  const auto view_points = computeViewPoints(scene, grid, check.view_points);
  std::vector<SceneObject> kept;
  std::map<int, int> new_id;  // old id -> new id; dropped objects -> their support's
  int dropped = 0;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    SceneObject o = scene.objects[i];
    const int support = o.support_id < 0 ? -1 : new_id.at(o.support_id);
    const bool unseen = view_points[i].empty() && o.category != core::kUnlabelledCategory;
    if (unseen && o.support_id >= 0) {
      new_id[o.id] = support;
      ++dropped;
      continue;
    }
    if (unseen) {
      warnings.push_back(scene.name + ": object " + std::to_string(o.id) + " (" + o.category +
                         " at " + std::to_string(o.position.z()).substr(0, 4) +
                         " m) has no view point: imported as an unlabelled obstacle");
      o.category = std::string(core::kUnlabelledCategory);
    }
    new_id[o.id] = static_cast<int>(kept.size());
    o.id = static_cast<int>(kept.size());
    o.support_id = support;
    kept.push_back(o);
  }
  if (dropped > 0) {
    warnings.push_back(scene.name + ": " + std::to_string(dropped) +
                       " objects on surfaces have no view point and were left out");
  }
  scene.objects = kept;
}

}  // namespace

std::string procthorCategory(const std::string& object_type) {
  const auto it = objectTypes().find(object_type);
  return it == objectTypes().end() ? std::string() : it->second;
}

ProcthorImport importProcthorHouse(const nlohmann::json& json, const std::string& source,
                                   const std::string& name, const ProcthorImportOptions& options) {
  const JsonReader house(json, source);
  house.requireObject();
  ProcthorImport out;
  Scene& scene = out.scene;
  scene.name = name;
  scene.generator.name = "procthor-import";
  const RoomsRead rooms = readRooms(house);
  scene.rooms = rooms.rooms;
  const auto planes = readWallPlanes(house);
  scene.walls = buildWalls(rooms, planes, house, options);
  std::vector<SceneObject> fixtures;
  readOpenings(house, rooms, planes, scene.walls, fixtures, out.warnings);
  if (const auto objects = house.optionalField("objects")) {
    ObjectReader reader{source, scene.rooms, options, out.warnings, scene.objects};
    const std::size_t n = objects->arraySize();
    for (std::size_t i = 0; i < n; ++i) reader.read(objects->at(i), -1);
  }
  clearWalls(scene.walls, scene.objects);
  for (auto& f : fixtures) {
    f.id = static_cast<int>(scene.objects.size());
    scene.objects.push_back(f);
  }
  keepVisible(scene, out.warnings);
  return out;
}

void forEachProcthorHouse(const std::string& path,
                          const std::function<bool(const ProcthorHouse&)>& visit) {
  const std::string text = core::readMaybeGzipFile(path);
  // A single house file parses as one object; a split file (.jsonl, or anything that does not
  // parse whole) is one house per line.
  const bool jsonl = path.find(".jsonl") != std::string::npos;
  const nlohmann::json whole =
      jsonl ? nlohmann::json() : nlohmann::json::parse(text, nullptr, false);
  if (!jsonl && !whole.is_discarded()) {
    if (!whole.is_object()) throw core::InputError(path, "", "expected a ProcTHOR house object");
    visit({0, &whole, path, false});
    return;
  }
  std::istringstream in(text);
  std::string line;
  std::size_t index = 0, line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path + ":" + std::to_string(line_no);
    const nlohmann::json house = nlohmann::json::parse(line, nullptr, false);
    if (house.is_discarded() || !house.is_object())
      throw core::InputError(where, "", "expected one ProcTHOR house (a JSON object) per line");
    if (!visit({index++, &house, where, true})) return;
  }
}

std::string procthorSceneName(const std::string& path, const ProcthorHouse& house) {
  std::string stem = std::filesystem::path(path).filename().string();
  for (const char* ext : {".gz", ".jsonl", ".json"}) {
    const std::string e(ext);
    if (stem.size() > e.size() && stem.compare(stem.size() - e.size(), e.size(), e) == 0)
      stem.resize(stem.size() - e.size());
  }
  return house.in_split ? stem + "_" + std::to_string(house.index) : stem;
}

}  // namespace sonar::sim
