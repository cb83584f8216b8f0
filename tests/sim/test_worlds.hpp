#pragma once

// Small analytic worlds for simulator tests.

#include <cstdlib>
#include <string>
#include <vector>

#include "sonar/sim/scene.hpp"
#include "test_util.hpp"

namespace sonar::sim::test {

using sonar::test::testSeed;

/// Walls along every edge of a counter-clockwise polygon (room on the left of each wall).
inline std::vector<Wall> wallsAround(const std::vector<Eigen::Vector2d>& poly, int room_id,
                                     double thickness, int first_id = 0) {
  std::vector<Wall> walls;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    Wall w;
    w.id = first_id + static_cast<int>(i);
    w.start = poly[i];
    w.end = poly[(i + 1) % poly.size()];
    w.thickness = thickness;
    w.height = 2.5;
    w.rooms = {room_id, -1};
    walls.push_back(w);
  }
  return walls;
}

inline Scene emptyScene(const std::string& name) {
  Scene s;
  s.name = name;
  s.generator.name = "test";
  return s;
}

/// One rectangular room [0, w] x [0, h] with walls of the given thickness.
inline Scene boxRoom(double w, double h, double thickness = 0.1) {
  Scene s = emptyScene("box_room");
  Room room;
  room.id = 0;
  room.type = RoomType::kLivingRoom;
  room.polygon = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  s.rooms.push_back(room);
  s.walls = wallsAround(room.polygon, 0, thickness);
  return s;
}

/// An L-shaped room: the 6 m x 6 m square minus its [2, 6] x [2, 6] quarter.
inline Scene lRoom(double thickness = 0.1) {
  Scene s = emptyScene("l_room");
  Room room;
  room.id = 0;
  room.type = RoomType::kHallway;
  room.polygon = {{0, 0}, {6, 0}, {6, 2}, {2, 2}, {2, 6}, {0, 6}};
  s.rooms.push_back(room);
  s.walls = wallsAround(room.polygon, 0, thickness);
  return s;
}

/// Two storeys 3 m apart, each one room [0, 8] x [0, 4] with walls 2.7 m high, joined by a
/// straight flight 1.2 m wide along y = 1 from (2, 1) up to (6, 1): 16 steps of 0.1875 m over a
/// 4 m run. A wardrobe 2 m long, 0.7 m deep and 2 m high stands against the upper floor's north
/// wall, over [3, 5] x [3, 3.7].
inline Scene twoFloorHouse() {
  Scene s = emptyScene("two_floors");
  s.floors = {{0.0}, {3.0}};
  const std::vector<Eigen::Vector2d> outline = {{0, 0}, {8, 0}, {8, 4}, {0, 4}};
  for (int f = 0; f < 2; ++f) {
    Room room;
    room.id = f;
    room.type = f == 0 ? RoomType::kLivingRoom : RoomType::kBedroom;
    room.polygon = outline;
    room.floor = f;
    s.rooms.push_back(room);
    for (Wall w : wallsAround(outline, f, 0.1, 4 * f)) {
      w.height = 2.7;
      s.walls.push_back(w);
    }
  }
  Stair stair;
  stair.id = 0;
  stair.floor = 0;
  stair.bottom = {2.0, 1.0};
  stair.top = {6.0, 1.0};
  stair.width_m = 1.2;
  stair.steps = 16;
  s.stairs.push_back(stair);
  SceneObject wardrobe;
  wardrobe.id = 1;
  wardrobe.category = "wardrobe";
  wardrobe.room_id = 1;
  wardrobe.position = {4.0, 3.35, 4.0};
  wardrobe.size = {2.0, 0.7, 2.0};
  wardrobe.parts = {{Eigen::Vector3d::Zero(), wardrobe.size}};
  s.objects.push_back(wardrobe);
  return s;
}

/// A box-shaped object standing on the floor.
inline SceneObject boxObject(int id, const std::string& category, const Eigen::Vector3d& center,
                             const Eigen::Vector3d& size, double yaw = 0.0, int room = 0) {
  SceneObject o;
  o.id = id;
  o.category = category;
  o.room_id = room;
  o.position = center;
  o.yaw_rad = yaw;
  o.size = size;
  o.parts = {{Eigen::Vector3d::Zero(), size}};
  return o;
}

}  // namespace sonar::sim::test
