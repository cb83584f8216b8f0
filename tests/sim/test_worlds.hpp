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
