#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "sonar/core/geometry.hpp"

namespace sonar::sim {

/// Room types a house can have (string names at I/O only).
enum class RoomType {
  kBedroom,
  kBathroom,
  kKitchen,
  kLivingRoom,
  kDiningRoom,
  kOffice,
  kHallway,
  kLaundry,
  kGym,
  kCloset,
  // Types of the mp3d profile (data/priors/mp3d.yaml), after Matterport3D's region labels.
  kEntryway,    ///< entryway / foyer
  kFamilyRoom,  ///< family / TV room
  kToilet,      ///< a toilet room (no bath or shower)
  kUtility,     ///< utility / storage room
  kGarage,
  kPorch,    ///< porch / terrace / balcony
  kRecRoom,  ///< rec / game room
  kLibrary,
};
inline constexpr int kNumRoomTypes = 18;

std::string_view roomTypeName(RoomType type);
std::optional<RoomType> roomTypeFromName(std::string_view name);
const std::vector<RoomType>& allRoomTypes();

/// A room: a simple polygon on its floor (at the floor's elevation), counter-clockwise, world
/// frame [m]. The polygon runs along wall centre lines, so neighbouring rooms share edges.
/// Walls and objects belong to the floor of their rooms.
struct Room {
  int id = 0;
  RoomType type = RoomType::kLivingRoom;
  std::vector<Eigen::Vector2d> polygon;
  int floor = 0;  ///< Index into Scene::floors (0 in single-floor houses).
  bool operator==(const Room& o) const {
    return id == o.id && type == o.type && polygon == o.polygon && floor == o.floor;
  }
};

/// A storey of a multi-floor house: the height of its floor above the ground floor's [m].
struct Floor {
  double elevation_m = 0.0;
  bool operator==(const Floor& o) const { return elevation_m == o.elevation_m; }
};

/// A straight flight of stairs from floor `floor` up to floor `floor + 1`, `width_m` wide, its
/// centre line running from `bottom` (the front edge of the first step) to `top` (the edge of
/// the upper floor), in x-y. `steps` equal risers share the rise between the two floors. The
/// flight's footprint is the stairwell: it is cut from the upper floor and from the lower
/// floor's ceiling; the flight's side walls rise to the upper floor's railing height.
struct Stair {
  int id = 0;
  int floor = 0;
  Eigen::Vector2d bottom = Eigen::Vector2d::Zero();
  Eigen::Vector2d top = Eigen::Vector2d::Zero();
  double width_m = 1.0;
  int steps = 16;

  double run() const { return (top - bottom).norm(); }
  bool operator==(const Stair& o) const {
    return id == o.id && floor == o.floor && bottom == o.bottom && top == o.top &&
           width_m == o.width_m && steps == o.steps;
  }
};

enum class OpeningType { kDoor, kWindow };

/// A hole in a wall: [start, end] metres along the wall from its start point,
/// [bottom, top] metres above the floor. Doors have bottom = 0.
struct Opening {
  OpeningType type = OpeningType::kDoor;
  double start = 0.0;
  double end = 0.0;
  double bottom = 0.0;
  double top = 0.0;
  bool operator==(const Opening& o) const {
    return type == o.type && start == o.start && end == o.end && bottom == o.bottom && top == o.top;
  }
};

/// A straight wall: a box of `thickness` centred on the segment start→end, from the
/// floor to `height` (ends extended at corners, see sceneWallPieces).
/// `rooms` are the room ids on the left and right of start→end (-1: outside).
struct Wall {
  int id = 0;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  double thickness = 0.1;
  double height = 2.7;
  std::array<int, 2> rooms = {-1, -1};
  std::vector<Opening> openings;

  double length() const { return (end - start).norm(); }
  bool operator==(const Wall& o) const {
    return id == o.id && start == o.start && end == o.end && thickness == o.thickness &&
           height == o.height && rooms == o.rooms && openings == o.openings;
  }
};

/// One box of an object, in the object's frame (x forward, y left, z up; origin at the
/// centre of the object's envelope box).
struct ObjectPart {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  bool operator==(const ObjectPart& o) const { return center == o.center && size == o.size; }
};

/// A piece of furniture or fixture. `position` is the world centre of its envelope box
/// of `size` (local x, y, z extents), rotated by `yaw_rad` about +z. Its geometry is the
/// union of `parts`, each inside the envelope. `support_id` is the object it rests on
/// (-1: the floor or a wall).
struct SceneObject {
  int id = 0;
  std::string category;
  int room_id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  std::vector<ObjectPart> parts;
  std::array<int, 3> color = {128, 128, 128};
  int support_id = -1;

  /// The envelope as a world-frame box.
  core::OrientedBox envelope() const;
  /// A part as a world-frame box.
  core::OrientedBox partBox(const ObjectPart& part) const;
  bool operator==(const SceneObject& o) const {
    return id == o.id && category == o.category && room_id == o.room_id && position == o.position &&
           yaw_rad == o.yaw_rad && size == o.size && parts == o.parts && color == o.color &&
           support_id == o.support_id;
  }
};

/// How a house was made (informational; echoed into files).
struct GeneratorInfo {
  std::uint64_t seed = 0;
  int min_rooms = 0;
  int max_rooms = 0;
  std::string name = "manual";
  bool operator==(const GeneratorInfo& o) const {
    return seed == o.seed && min_rooms == o.min_rooms && max_rooms == o.max_rooms && name == o.name;
  }
};

/// A house. World frame: z up, metres (docs/conventions.md). A single-floor house has no
/// `floors` (its one floor is at z = 0) and no stairs; a multi-floor house lists its floors
/// bottom up, the first at elevation 0, joined by stairs.
struct Scene {
  static constexpr int kFormatVersion = 2;  ///< Written for multi-floor houses; 1 otherwise.
  std::string name;
  GeneratorInfo generator;
  std::vector<Room> rooms;
  std::vector<Wall> walls;
  std::vector<SceneObject> objects;
  std::vector<Floor> floors;
  std::vector<Stair> stairs;

  const Room* findRoom(int id) const;
  const SceneObject* findObject(int id) const;
  /// Number of storeys (1 when `floors` is empty).
  int floorCount() const { return floors.empty() ? 1 : static_cast<int>(floors.size()); }
  /// Height of a floor above the ground floor [m] (0 for floor 0 of a single-floor house).
  double elevation(int floor) const { return floors.empty() ? 0.0 : floors.at(floor).elevation_m; }
  /// The floor of a room; of a wall (its rooms' floor) and of an object (its room's).
  int roomFloor(int room_id) const;
  int wallFloor(const Wall& wall) const;
  /// Axis-aligned bounds of all room polygons.
  std::pair<Eigen::Vector2d, Eigen::Vector2d> bounds() const;
  /// Sum of room polygon areas [m^2].
  double floorArea() const;
  bool operator==(const Scene& o) const {
    return name == o.name && generator == o.generator && rooms == o.rooms && walls == o.walls &&
           objects == o.objects && floors == o.floors && stairs == o.stairs;
  }
};

/// The closed door leaf or window pane filling an opening of a wall (category `door` or
/// `window`, id 0, in the room on the wall's inner side): a thin box across the wall reaching
/// 1 cm into the wall around the opening.
SceneObject openingFixture(const Wall& wall, const Opening& opening);

/// What a solid piece of the scene belongs to.
/// kStep: a flight's step (the surface a body on that flight walks on); kStair: the flight's
/// side walls and rail.
enum class SolidKind { kWall, kObject, kStep, kStair };

/// A solid box of the scene in the world frame, with its owner.
struct Solid {
  core::OrientedBox box;
  SolidKind kind = SolidKind::kWall;
  int owner_id = 0;  ///< Wall, object or stair id.
};

/// Every solid box of a scene: wall pieces around their openings, then object parts, then the
/// stairs' boxes (stairSolids).
std::vector<Solid> sceneSolids(const Scene& scene);

/// Railing height above the upper floor of a flight's side walls and of the rail across the
/// stairwell's lower end [m].
inline constexpr double kStairRailingM = 1.0;

/// The boxes of a flight: one per step (each from the lower floor up to its tread, so nothing
/// passes under the stairs), a side wall along each side from the lower floor to the railing
/// height above the upper floor, and on the upper floor a rail across the stairwell's lower
/// end. The side walls (kStairSideWallM thick) stand inside the flight's width. The first
/// `steps` boxes are the steps.
std::vector<core::OrientedBox> stairSolids(const Scene& scene, const Stair& stair);

/// Height of the flight's walking surface at p [m]: its treads seen as a ramp, from the lower
/// floor's elevation `lower_m` at `bottom` to the upper floor's at `top` (held constant beyond
/// the ends).
double stairHeightAt(const Stair& stair, double lower_m, double upper_m, const Eigen::Vector2d& p);
/// Position of p along the flight (0 at `bottom`, run() at `top`) and across it (left > 0).
Eigen::Vector2d stairCoordinates(const Stair& stair, const Eigen::Vector2d& p);
/// The flight's footprint (the stairwell), counter-clockwise.
std::vector<Eigen::Vector2d> stairFootprint(const Stair& stair);

/// Highest riser of a flight [m] (Habitat's agent_max_climb).
inline constexpr double kMaxStepRiseM = 0.2;

/// Thickness of a stair's side walls [m].
inline constexpr double kStairSideWallM = 0.04;

/// The solid pieces of one wall (the wall box minus its openings), extended past its start
/// and end by the given lengths [m].
std::vector<core::OrientedBox> wallPieces(const Wall& wall, double start_extension_m,
                                          double end_extension_m);

/// Pieces of every wall of a scene, in scene.walls order. A wall end is extended by
/// thickness/2 less 1 mm where it meets walls at an angle (so corners close and end caps sit
/// just inside the other wall), and not at all where another wall continues it in line (so
/// collinear walls of different rooms never overlap with coplanar faces).
std::vector<std::vector<core::OrientedBox>> sceneWallPieces(const Scene& scene);

}  // namespace sonar::sim
