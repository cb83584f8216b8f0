#include "sonar/sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sonar::sim {

namespace {
constexpr std::array<std::pair<RoomType, std::string_view>, kNumRoomTypes> kRoomNames = {{
    {RoomType::kBedroom, "bedroom"},
    {RoomType::kBathroom, "bathroom"},
    {RoomType::kKitchen, "kitchen"},
    {RoomType::kLivingRoom, "living_room"},
    {RoomType::kDiningRoom, "dining_room"},
    {RoomType::kOffice, "office"},
    {RoomType::kHallway, "hallway"},
    {RoomType::kLaundry, "laundry"},
    {RoomType::kGym, "gym"},
    {RoomType::kCloset, "closet"},
    {RoomType::kEntryway, "entryway"},
    {RoomType::kFamilyRoom, "family_room"},
    {RoomType::kToilet, "toilet_room"},
    {RoomType::kUtility, "utility_room"},
    {RoomType::kGarage, "garage"},
    {RoomType::kPorch, "porch"},
    {RoomType::kRecRoom, "rec_room"},
    {RoomType::kLibrary, "library"},
}};
}  // namespace

std::string_view roomTypeName(RoomType type) {
  for (const auto& [t, name] : kRoomNames) {
    if (t == type) return name;
  }
  return "unknown";
}

std::optional<RoomType> roomTypeFromName(std::string_view name) {
  for (const auto& [t, n] : kRoomNames) {
    if (n == name) return t;
  }
  return std::nullopt;
}

const std::vector<RoomType>& allRoomTypes() {
  static const std::vector<RoomType> kTypes = [] {
    std::vector<RoomType> types;
    for (const auto& entry : kRoomNames) types.push_back(entry.first);
    return types;
  }();
  return kTypes;
}

SceneObject openingFixture(const Wall& wall, const Opening& opening) {
  const Eigen::Vector2d dir = (wall.end - wall.start).normalized();
  const double mid = 0.5 * (opening.start + opening.end);
  SceneObject fixture;
  const bool door = opening.type == OpeningType::kDoor;
  fixture.category = door ? "door" : "window";
  fixture.room_id = wall.rooms[0] >= 0 ? wall.rooms[0] : wall.rooms[1];
  const Eigen::Vector2d c = wall.start + mid * dir;
  fixture.position = {c.x(), c.y(), 0.5 * (opening.bottom + opening.top)};
  // Local x across the wall, y along it.
  fixture.yaw_rad = core::wrapAngle(std::atan2(dir.y(), dir.x()) + 0.5 * M_PI);
  // The pane (or door leaf) reaches 1 cm into the wall around its opening, so its edges are
  // hidden in the wall rather than coplanar with the opening's reveals.
  const double depth = door ? 0.05 : 0.03;
  fixture.size = {depth, std::round((opening.end - opening.start + 0.02) * 1e4) * 1e-4,
                  std::round((opening.top - opening.bottom + 0.02) * 1e4) * 1e-4};
  fixture.parts = {{Eigen::Vector3d::Zero(), fixture.size}};
  fixture.color = door ? std::array<int, 3>{120, 80, 50} : std::array<int, 3>{170, 210, 235};
  return fixture;
}

core::OrientedBox SceneObject::envelope() const {
  core::OrientedBox box;
  box.center = position;
  box.half_size = 0.5 * size;
  box.yaw_rad = yaw_rad;
  return box;
}

core::OrientedBox SceneObject::partBox(const ObjectPart& part) const {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  core::OrientedBox box;
  box.center =
      position + Eigen::Vector3d(c * part.center.x() - s * part.center.y(),
                                 s * part.center.x() + c * part.center.y(), part.center.z());
  box.half_size = 0.5 * part.size;
  box.yaw_rad = yaw_rad;
  return box;
}

const Room* Scene::findRoom(int id) const {
  for (const auto& room : rooms) {
    if (room.id == id) return &room;
  }
  return nullptr;
}

const SceneObject* Scene::findObject(int id) const {
  for (const auto& object : objects) {
    if (object.id == id) return &object;
  }
  return nullptr;
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> Scene::bounds() const {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const auto& room : rooms) {
    for (const auto& p : room.polygon) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  return {lo, hi};
}

int Scene::roomFloor(int room_id) const {
  const Room* room = findRoom(room_id);
  return room ? room->floor : 0;
}

int Scene::wallFloor(const Wall& wall) const {
  return roomFloor(wall.rooms[0] >= 0 ? wall.rooms[0] : wall.rooms[1]);
}

double Scene::floorArea() const {
  double area = 0.0;
  for (const auto& room : rooms) area += std::abs(core::polygonArea(room.polygon));
  return area;
}

std::vector<core::OrientedBox> wallPieces(const Wall& wall, double start_extension_m,
                                          double end_extension_m) {
  const Eigen::Vector2d dir = (wall.end - wall.start).normalized();
  const double yaw = std::atan2(dir.y(), dir.x());
  const double half_t = 0.5 * wall.thickness;
  // Pieces are described in wall coordinates: u along the wall from start, z up.
  auto piece = [&](double u0, double u1, double z0, double z1) {
    core::OrientedBox box;
    const double uc = 0.5 * (u0 + u1);
    box.center = Eigen::Vector3d(wall.start.x() + dir.x() * uc, wall.start.y() + dir.y() * uc,
                                 0.5 * (z0 + z1));
    box.half_size = Eigen::Vector3d(0.5 * (u1 - u0), half_t, 0.5 * (z1 - z0));
    box.yaw_rad = yaw;
    return box;
  };
  std::vector<Opening> openings = wall.openings;
  std::sort(openings.begin(), openings.end(),
            [](const Opening& a, const Opening& b) { return a.start < b.start; });
  std::vector<core::OrientedBox> pieces;
  double u = -start_extension_m;
  for (const auto& o : openings) {
    if (o.start > u) pieces.push_back(piece(u, o.start, 0.0, wall.height));
    if (o.bottom > 0.0) pieces.push_back(piece(o.start, o.end, 0.0, o.bottom));
    if (o.top < wall.height) pieces.push_back(piece(o.start, o.end, o.top, wall.height));
    u = std::max(u, o.end);
  }
  const double u_end = wall.length() + end_extension_m;
  if (u_end > u) pieces.push_back(piece(u, u_end, 0.0, wall.height));
  return pieces;
}

std::vector<std::vector<core::OrientedBox>> sceneWallPieces(const Scene& scene) {
  // Does another wall continue this one in line through `point`?
  auto continued = [&](const Wall& w, const Eigen::Vector2d& point) {
    const Eigen::Vector2d dir = (w.end - w.start).normalized();
    for (const auto& other : scene.walls) {
      if (other.id == w.id) continue;
      if (scene.wallFloor(other) != scene.wallFloor(w)) continue;
      const bool touches = (other.start - point).norm() < 1e-6 || (other.end - point).norm() < 1e-6;
      const Eigen::Vector2d odir = (other.end - other.start).normalized();
      if (touches && std::abs(dir.x() * odir.y() - dir.y() * odir.x()) < 1e-9) return true;
    }
    return false;
  };
  std::vector<std::vector<core::OrientedBox>> out;
  out.reserve(scene.walls.size());
  for (const auto& wall : scene.walls) {
    const double corner = std::max(0.0, 0.5 * wall.thickness - 0.001);
    out.push_back(wallPieces(wall, continued(wall, wall.start) ? 0.0 : corner,
                             continued(wall, wall.end) ? 0.0 : corner));
    // A wall stands on its floor.
    const double base = scene.elevation(scene.wallFloor(wall));
    for (auto& box : out.back()) box.center.z() += base;
  }
  return out;
}

std::vector<Solid> sceneSolids(const Scene& scene) {
  std::vector<Solid> solids;
  const auto pieces = sceneWallPieces(scene);
  for (std::size_t i = 0; i < scene.walls.size(); ++i) {
    for (const auto& box : pieces[i]) solids.push_back({box, SolidKind::kWall, scene.walls[i].id});
  }
  for (const auto& object : scene.objects) {
    for (const auto& part : object.parts) {
      solids.push_back({object.partBox(part), SolidKind::kObject, object.id});
    }
  }
  for (const auto& stair : scene.stairs) {
    const auto boxes = stairSolids(scene, stair);
    for (std::size_t k = 0; k < boxes.size(); ++k) {
      const bool step = static_cast<int>(k) < stair.steps;
      solids.push_back({boxes[k], step ? SolidKind::kStep : SolidKind::kStair, stair.id});
    }
  }
  return solids;
}

Eigen::Vector2d stairCoordinates(const Stair& stair, const Eigen::Vector2d& p) {
  const Eigen::Vector2d u = (stair.top - stair.bottom) / stair.run();
  const Eigen::Vector2d d = p - stair.bottom;
  return {d.dot(u), u.x() * d.y() - u.y() * d.x()};
}

double stairHeightAt(const Stair& stair, double lo, double hi, const Eigen::Vector2d& p) {
  const double s = std::clamp(stairCoordinates(stair, p).x() / stair.run(), 0.0, 1.0);
  return lo + (hi - lo) * s;
}

std::vector<Eigen::Vector2d> stairFootprint(const Stair& stair) {
  const Eigen::Vector2d u = (stair.top - stair.bottom) / stair.run();
  const Eigen::Vector2d left(-u.y(), u.x());
  const Eigen::Vector2d half = 0.5 * stair.width_m * left;
  return {stair.bottom - half, stair.top - half, stair.top + half, stair.bottom + half};
}

std::vector<core::OrientedBox> stairSolids(const Scene& scene, const Stair& stair) {
  const double lo = scene.elevation(stair.floor), hi = scene.elevation(stair.floor + 1);
  const double run = stair.run();
  const Eigen::Vector2d u = (stair.top - stair.bottom) / run;
  const Eigen::Vector2d left(-u.y(), u.x());
  const double yaw = std::atan2(u.y(), u.x());
  // A box in flight coordinates: [s0, s1] along, [l0, l1] across, [z0, z1] up.
  auto box = [&](double s0, double s1, double l0, double l1, double z0, double z1) {
    core::OrientedBox b;
    const Eigen::Vector2d c = stair.bottom + 0.5 * (s0 + s1) * u + 0.5 * (l0 + l1) * left;
    b.center = {c.x(), c.y(), 0.5 * (z0 + z1)};
    b.half_size = {0.5 * (s1 - s0), 0.5 * (l1 - l0), 0.5 * (z1 - z0)};
    b.yaw_rad = yaw;
    return b;
  };
  const double half = 0.5 * stair.width_m, inner = half - kStairSideWallM;
  const double tread = run / stair.steps, riser = (hi - lo) / stair.steps;
  std::vector<core::OrientedBox> out;
  for (int i = 0; i < stair.steps; ++i)
    out.push_back(box(i * tread, (i + 1) * tread, -inner, inner, lo, lo + (i + 1) * riser));
  const double rail_top = hi + kStairRailingM;
  out.push_back(box(0.0, run, -half, -inner, lo, rail_top));
  out.push_back(box(0.0, run, inner, half, lo, rail_top));
  out.push_back(box(0.0, kStairSideWallM, -inner, inner, hi - 0.1, rail_top));
  return out;
}

}  // namespace sonar::sim
