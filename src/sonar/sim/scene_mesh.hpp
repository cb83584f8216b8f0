#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sonar/sim/scene.hpp"

namespace sonar::sim {

enum class SurfaceKind : std::uint8_t { kFloor, kWall, kCeiling, kObject };

/// Surface pattern drawn by the renderer on top of the albedo.
enum class SurfacePattern : std::uint8_t { kPlain, kTiles, kPlanks, kSkirting };

/// What a triangle shows: its kind, the object or room it belongs to, and its material.
struct Surface {
  SurfaceKind kind = SurfaceKind::kWall;
  int object_id = -1;  ///< For objects.
  int room_id = -1;    ///< For floors, ceilings and the wall face towards a room.
  int label = -1;      ///< Object label id (core::objectLabels()) for objects.
  int room_type = -1;  ///< Room type id of room_id for floors, walls and ceilings.
  Eigen::Vector3f albedo = Eigen::Vector3f::Constant(0.8f);  ///< Linear RGB in [0, 1].
  SurfacePattern pattern = SurfacePattern::kPlain;
};

/// Triangle soup of a scene for ray casting: floors and ceilings (room polygons), wall pieces
/// around their openings, and every object part, each triangle tagged with its Surface.
struct SceneMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint32_t> triangle_surface;  ///< Index into `surfaces` per triangle.
  std::vector<Surface> surfaces;
};

SceneMesh buildSceneMesh(const Scene& scene);

/// Ear-clipping triangulation of a simple counter-clockwise polygon (indices into it).
std::vector<std::array<int, 3>> triangulatePolygon(const std::vector<Eigen::Vector2d>& polygon);

/// Room materials: floor and wall colours and patterns per room type, so a kitchen looks
/// unlike a bedroom (tiles in wet rooms, planks in living spaces).
Surface floorSurface(RoomType type, int room_id);
Surface wallSurface(RoomType type, int room_id);

}  // namespace sonar::sim
