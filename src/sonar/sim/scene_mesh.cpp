#include "sonar/sim/scene_mesh.hpp"

#include <cmath>

#include "sonar/core/categories.hpp"
#include "sonar/core/geometry.hpp"

namespace sonar::sim {

namespace {

Eigen::Vector3f rgb(int r, int g, int b) { return {r / 255.0f, g / 255.0f, b / 255.0f}; }

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

class MeshBuilder {
 public:
  explicit MeshBuilder(SceneMesh& mesh) : mesh_(mesh) {}

  std::uint32_t addSurface(const Surface& s) {
    mesh_.surfaces.push_back(s);
    return static_cast<std::uint32_t>(mesh_.surfaces.size() - 1);
  }

  void addTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   std::uint32_t surface) {
    const auto base = static_cast<std::uint32_t>(mesh_.vertices.size());
    mesh_.vertices.push_back(a.cast<float>());
    mesh_.vertices.push_back(b.cast<float>());
    mesh_.vertices.push_back(c.cast<float>());
    mesh_.triangles.push_back({base, base + 1, base + 2});
    mesh_.triangle_surface.push_back(surface);
  }

  void addQuad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
               const Eigen::Vector3d& d, std::uint32_t surface) {
    addTriangle(a, b, c, surface);
    addTriangle(a, c, d, surface);
  }

  /// Box faces; `face_surface(k)` picks the surface of face k: 0 -x, 1 +x, 2 -y, 3 +y, 4 -z, 5 +z
  /// (local axes of the box).
  template <typename FaceSurface>
  void addBox(const core::OrientedBox& box, FaceSurface face_surface) {
    const double c = std::cos(box.yaw_rad), s = std::sin(box.yaw_rad);
    const Eigen::Vector3d h = box.half_size;
    auto corner = [&](double sx, double sy, double sz) {
      const double lx = sx * h.x(), ly = sy * h.y();
      return Eigen::Vector3d(box.center.x() + c * lx - s * ly, box.center.y() + s * lx + c * ly,
                             box.center.z() + sz * h.z());
    };
    const auto p000 = corner(-1, -1, -1), p100 = corner(1, -1, -1), p110 = corner(1, 1, -1),
               p010 = corner(-1, 1, -1), p001 = corner(-1, -1, 1), p101 = corner(1, -1, 1),
               p111 = corner(1, 1, 1), p011 = corner(-1, 1, 1);
    addQuad(p000, p010, p011, p001, face_surface(0));
    addQuad(p100, p101, p111, p110, face_surface(1));
    addQuad(p000, p001, p101, p100, face_surface(2));
    addQuad(p010, p110, p111, p011, face_surface(3));
    addQuad(p000, p100, p110, p010, face_surface(4));
    addQuad(p001, p011, p111, p101, face_surface(5));
  }

 private:
  SceneMesh& mesh_;
};

using Polygon2 = std::vector<Eigen::Vector2d>;

/// The part of a convex polygon on one side of the line a→b (left: cross > 0), by
/// Sutherland–Hodgman.
Polygon2 clipToSide(const Polygon2& poly, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                    bool left) {
  auto side = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d d = b - a, q = p - a;
    const double cross = d.x() * q.y() - d.y() * q.x();
    return left ? cross : -cross;
  };
  Polygon2 out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& p = poly[i];
    const Eigen::Vector2d& q = poly[(i + 1) % poly.size()];
    const double sp = side(p), sq = side(q);
    if (sp >= 0.0) out.push_back(p);
    if ((sp > 0.0 && sq < 0.0) || (sp < 0.0 && sq > 0.0))
      out.push_back(p + (sp / (sp - sq)) * (q - p));
  }
  return out;
}

/// A convex polygon less a convex counter-clockwise hole, as convex pieces.
std::vector<Polygon2> subtractConvex(Polygon2 poly, const Polygon2& hole) {
  std::vector<Polygon2> pieces;
  for (std::size_t i = 0; i < hole.size() && poly.size() >= 3; ++i) {
    const Eigen::Vector2d& a = hole[i];
    const Eigen::Vector2d& b = hole[(i + 1) % hole.size()];
    Polygon2 outside = clipToSide(poly, a, b, false);
    if (outside.size() >= 3 && core::polygonArea(outside) > 1e-9)
      pieces.push_back(std::move(outside));
    poly = clipToSide(poly, a, b, true);
  }
  return pieces;  // what is left of `poly` lies inside the hole
}

/// Pieces of a triangle outside every hole; the triangle itself when no hole meets it.
std::vector<Polygon2> outsideHoles(const Polygon2& triangle, const std::vector<Polygon2>& holes) {
  std::vector<Polygon2> pieces = {triangle};
  for (const auto& hole : holes) {
    std::vector<Polygon2> next;
    for (auto& piece : pieces) {
      for (auto& c : subtractConvex(std::move(piece), hole)) next.push_back(std::move(c));
    }
    pieces = std::move(next);
  }
  return pieces;
}

}  // namespace

std::vector<std::array<int, 3>> triangulatePolygon(const std::vector<Eigen::Vector2d>& polygon) {
  std::vector<int> idx(polygon.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  std::vector<std::array<int, 3>> tris;
  std::size_t guard = 0;
  while (idx.size() > 3 && guard++ < 10 * polygon.size() * polygon.size()) {
    bool clipped = false;
    for (std::size_t i = 0; i < idx.size(); ++i) {
      const int a = idx[(i + idx.size() - 1) % idx.size()], b = idx[i],
                c = idx[(i + 1) % idx.size()];
      if (cross(polygon[a], polygon[b], polygon[c]) <= 1e-12) continue;  // reflex or flat
      bool contains = false;
      for (int k : idx) {
        if (k == a || k == b || k == c) continue;
        const auto& p = polygon[k];
        if (cross(polygon[a], polygon[b], p) >= 0 && cross(polygon[b], polygon[c], p) >= 0 &&
            cross(polygon[c], polygon[a], p) >= 0) {
          contains = true;
          break;
        }
      }
      if (contains) continue;
      tris.push_back({a, b, c});
      idx.erase(idx.begin() + static_cast<long>(i));
      clipped = true;
      break;
    }
    if (!clipped) break;  // degenerate input: keep what was clipped
  }
  if (idx.size() == 3) tris.push_back({idx[0], idx[1], idx[2]});
  return tris;
}

Surface floorSurface(RoomType type, int room_id) {
  Surface s;
  s.kind = SurfaceKind::kFloor;
  s.room_id = room_id;
  s.room_type = static_cast<int>(type);
  switch (type) {
    case RoomType::kBathroom:
      s.albedo = rgb(225, 230, 235);
      s.pattern = SurfacePattern::kTiles;
      break;
    case RoomType::kKitchen:
      s.albedo = rgb(200, 185, 160);
      s.pattern = SurfacePattern::kTiles;
      break;
    case RoomType::kLaundry:
      s.albedo = rgb(190, 195, 190);
      s.pattern = SurfacePattern::kTiles;
      break;
    case RoomType::kBedroom:
      s.albedo = rgb(165, 120, 85);
      s.pattern = SurfacePattern::kPlanks;
      break;
    case RoomType::kLivingRoom:
      s.albedo = rgb(150, 105, 70);
      s.pattern = SurfacePattern::kPlanks;
      break;
    case RoomType::kDiningRoom:
      s.albedo = rgb(135, 95, 65);
      s.pattern = SurfacePattern::kPlanks;
      break;
    case RoomType::kOffice:
      s.albedo = rgb(110, 110, 120);
      break;  // carpet
    case RoomType::kHallway:
      s.albedo = rgb(175, 140, 105);
      s.pattern = SurfacePattern::kPlanks;
      break;
    case RoomType::kGym:
      s.albedo = rgb(70, 75, 80);
      break;  // rubber floor
    case RoomType::kCloset:
      s.albedo = rgb(150, 140, 130);
      break;
    case RoomType::kEntryway:
      s.albedo = rgb(185, 175, 160);
      s.pattern = SurfacePattern::kTiles;
      break;
    case RoomType::kFamilyRoom:
      s.albedo = rgb(140, 110, 80);
      s.pattern = SurfacePattern::kPlanks;
      break;
    case RoomType::kToilet:
      s.albedo = rgb(215, 220, 228);
      s.pattern = SurfacePattern::kTiles;
      break;
    case RoomType::kUtility:
      s.albedo = rgb(160, 160, 158);
      break;  // sealed concrete
    case RoomType::kGarage:
      s.albedo = rgb(135, 135, 132);
      break;  // concrete
    case RoomType::kPorch:
      s.albedo = rgb(160, 130, 100);
      s.pattern = SurfacePattern::kPlanks;
      break;
    case RoomType::kRecRoom:
      s.albedo = rgb(95, 105, 130);
      break;  // carpet
    case RoomType::kLibrary:
      s.albedo = rgb(120, 80, 60);
      s.pattern = SurfacePattern::kPlanks;
      break;
  }
  return s;
}

Surface wallSurface(RoomType type, int room_id) {
  Surface s;
  s.kind = SurfaceKind::kWall;
  s.room_id = room_id;
  s.room_type = static_cast<int>(type);
  s.pattern = SurfacePattern::kSkirting;
  switch (type) {
    case RoomType::kBathroom:
      s.albedo = rgb(180, 215, 225);
      s.pattern = SurfacePattern::kTiles;
      break;
    case RoomType::kKitchen:
      s.albedo = rgb(240, 225, 170);
      break;
    case RoomType::kLaundry:
      s.albedo = rgb(210, 225, 205);
      break;
    case RoomType::kBedroom:
      s.albedo = rgb(200, 205, 235);
      break;
    case RoomType::kLivingRoom:
      s.albedo = rgb(235, 225, 205);
      break;
    case RoomType::kDiningRoom:
      s.albedo = rgb(230, 200, 175);
      break;
    case RoomType::kOffice:
      s.albedo = rgb(215, 225, 215);
      break;
    case RoomType::kHallway:
      s.albedo = rgb(225, 225, 220);
      break;
    case RoomType::kGym:
      s.albedo = rgb(235, 190, 185);
      break;
    case RoomType::kCloset:
      s.albedo = rgb(215, 210, 200);
      break;
    case RoomType::kEntryway:
      s.albedo = rgb(230, 220, 200);
      break;
    case RoomType::kFamilyRoom:
      s.albedo = rgb(220, 210, 190);
      break;
    case RoomType::kToilet:
      s.albedo = rgb(190, 210, 220);
      s.pattern = SurfacePattern::kTiles;
      break;
    case RoomType::kUtility:
      s.albedo = rgb(205, 205, 200);
      break;
    case RoomType::kGarage:
      s.albedo = rgb(190, 190, 185);
      break;
    case RoomType::kPorch:
      s.albedo = rgb(225, 215, 195);
      break;
    case RoomType::kRecRoom:
      s.albedo = rgb(200, 220, 200);
      break;
    case RoomType::kLibrary:
      s.albedo = rgb(195, 170, 140);
      break;
  }
  return s;
}

SceneMesh buildSceneMesh(const Scene& scene) {
  SceneMesh mesh;
  MeshBuilder builder(mesh);
  // Each floor's ceiling is as high as its highest wall.
  std::vector<double> ceiling(scene.floorCount(), 0.0);
  for (const auto& wall : scene.walls) {
    double& c = ceiling[scene.wallFloor(wall)];
    c = std::max(c, wall.height);
  }
  for (double& c : ceiling) c = c > 0.0 ? c : 2.7;
  // Stairwells: a flight's footprint is cut from the upper floor and the lower one's ceiling.
  std::vector<std::vector<Polygon2>> floor_holes(scene.floorCount()),
      ceiling_holes(scene.floorCount());
  for (const auto& stair : scene.stairs) {
    floor_holes[stair.floor + 1].push_back(stairFootprint(stair));
    ceiling_holes[stair.floor].push_back(stairFootprint(stair));
  }
  for (const auto& room : scene.rooms) {
    const auto floor = builder.addSurface(floorSurface(room.type, room.id));
    Surface ceil;
    ceil.kind = SurfaceKind::kCeiling;
    ceil.room_id = room.id;
    ceil.room_type = static_cast<int>(room.type);
    ceil.albedo = rgb(245, 245, 242);
    const auto ceiling_surface = builder.addSurface(ceil);
    const double z0 = scene.elevation(room.floor), z1 = z0 + ceiling[room.floor];
    auto lift = [](const Eigen::Vector2d& p, double z) { return Eigen::Vector3d(p.x(), p.y(), z); };
    for (const auto& t : triangulatePolygon(room.polygon)) {
      const Polygon2 triangle = {room.polygon[t[0]], room.polygon[t[1]], room.polygon[t[2]]};
      for (const auto& piece : outsideHoles(triangle, floor_holes[room.floor])) {
        for (std::size_t k = 1; k + 1 < piece.size(); ++k)
          builder.addTriangle(lift(piece[0], z0), lift(piece[k], z0), lift(piece[k + 1], z0),
                              floor);
      }
      for (const auto& piece : outsideHoles(triangle, ceiling_holes[room.floor])) {
        for (std::size_t k = 1; k + 1 < piece.size(); ++k)
          builder.addTriangle(lift(piece[0], z1), lift(piece[k + 1], z1), lift(piece[k], z1),
                              ceiling_surface);
      }
    }
  }
  auto room_type = [&](int id) {
    const Room* r = scene.findRoom(id);
    return r ? r->type : RoomType::kHallway;
  };
  const auto all_pieces = sceneWallPieces(scene);
  for (std::size_t w = 0; w < scene.walls.size(); ++w) {
    const Wall& wall = scene.walls[w];
    // Local +y of a wall piece points to the wall's left side (rooms[0]).
    const int left = wall.rooms[0], right = wall.rooms[1];
    const int any = left >= 0 ? left : right;
    const auto left_s =
        builder.addSurface(wallSurface(room_type(left >= 0 ? left : any), left >= 0 ? left : any));
    const auto right_s = builder.addSurface(
        wallSurface(room_type(right >= 0 ? right : any), right >= 0 ? right : any));
    for (const auto& piece : all_pieces[w]) {
      builder.addBox(piece,
                     [&](int face) { return face == 2 ? right_s : (face == 3 ? left_s : left_s); });
    }
  }
  // A flight: treads and risers are floor of the lower floor's room at its foot, the side walls
  // and the rail that room's wall.
  for (const auto& stair : scene.stairs) {
    int room_id = -1;
    for (const auto& room : scene.rooms) {
      if (room.floor == stair.floor && core::pointInPolygon(room.polygon, stair.bottom))
        room_id = room.id;
    }
    const auto tread = builder.addSurface(floorSurface(room_type(room_id), room_id));
    const auto side = builder.addSurface(wallSurface(room_type(room_id), room_id));
    const auto boxes = stairSolids(scene, stair);
    for (std::size_t k = 0; k < boxes.size(); ++k) {
      const bool step = static_cast<int>(k) < stair.steps;
      builder.addBox(boxes[k], [&](int) { return step ? tread : side; });
    }
  }
  for (const auto& object : scene.objects) {
    Surface s;
    s.kind = SurfaceKind::kObject;
    s.object_id = object.id;
    s.room_id = object.room_id;
    s.label = core::labelId(object.category).value_or(-1);
    s.albedo = rgb(object.color[0], object.color[1], object.color[2]);
    const auto surface = builder.addSurface(s);
    for (const auto& part : object.parts) {
      builder.addBox(object.partBox(part), [&](int) { return surface; });
    }
  }
  return mesh;
}

}  // namespace sonar::sim
