#include "sonar/sim/furnisher.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "sonar/core/geometry.hpp"

namespace sonar::sim::detail {

namespace {

using core::OrientedBox;
using core::Rng;
using Eigen::Vector2d;
using Eigen::Vector3d;

double round4(double v) { return std::round(v * 1e4) * 1e-4; }
double round3(double v) { return std::round(v * 1e3) * 1e-3; }

// A part given by its extents in floor-based object coordinates (z from the envelope's
// bottom), converted to the centre-origin object frame.
ObjectPart box(const Vector3d& size, double x0, double x1, double y0, double y1, double z0,
               double z1) {
  ObjectPart part;
  part.center = {round4(0.5 * (x0 + x1)), round4(0.5 * (y0 + y1)),
                 round4(0.5 * (z0 + z1) - 0.5 * size.z())};
  part.size = {round4(x1 - x0), round4(y1 - y0), round4(z1 - z0)};
  return part;
}

/// A flat surface on top of an object: local x/y rectangle and height above its bottom.
struct Surface {
  double x0, x1, y0, y1, z;
};

double seatHeight(const std::string& shape, const Vector3d& s) {
  if (shape == "chair") return std::min(0.46, 0.55 * s.z());
  if (shape == "sofa") return std::min(0.42, 0.5 * s.z());
  if (shape == "bed") return std::min(0.52, 0.55 * s.z());
  return s.z();
}

std::optional<Surface> supportSurface(const std::string& shape, const Vector3d& s) {
  const double hx = 0.5 * s.x(), hy = 0.5 * s.y();
  if (shape == "box" || shape == "table" || shape == "stool")
    return Surface{-hx, hx, -hy, hy, s.z()};
  if (shape == "chair") return Surface{-hx + 0.05, hx, -hy, hy, seatHeight(shape, s)};
  if (shape == "sofa") {
    const double arm = std::min(0.18, 0.12 * s.y()), back = std::min(0.22, 0.25 * s.x());
    return Surface{-hx + back, hx, -hy + arm, hy - arm, seatHeight(shape, s)};
  }
  if (shape == "bed") return Surface{-hx + 0.08, hx, -hy, hy, seatHeight(shape, s)};
  return std::nullopt;
}

}  // namespace

std::vector<ObjectPart> shapeParts(const std::string& shape, const Vector3d& s) {
  const double hx = 0.5 * s.x(), hy = 0.5 * s.y(), h = s.z();
  auto b = [&](double x0, double x1, double y0, double y1, double z0, double z1) {
    return box(s, x0, x1, y0, y1, z0, z1);
  };
  std::vector<ObjectPart> parts;
  auto legs = [&](double z1, double inset, double leg) {
    for (double sx : {-1.0, 1.0}) {
      for (double sy : {-1.0, 1.0}) {
        const double cx = sx * (hx - inset - 0.5 * leg), cy = sy * (hy - inset - 0.5 * leg);
        parts.push_back(b(cx - 0.5 * leg, cx + 0.5 * leg, cy - 0.5 * leg, cy + 0.5 * leg, 0.0, z1));
      }
    }
  };
  if (shape == "table") {
    parts.push_back(b(-hx, hx, -hy, hy, h - 0.04, h));
    legs(h - 0.04, 0.03, 0.05);
  } else if (shape == "chair") {
    const double seat = seatHeight(shape, s);
    parts.push_back(b(-hx + 0.05, hx, -hy, hy, seat - 0.05, seat));
    parts.push_back(b(-hx, -hx + 0.05, -hy, hy, 0.0, h));
    for (double sy : {-1.0, 1.0}) {
      const double cy = sy * (hy - 0.02);
      parts.push_back(b(hx - 0.04, hx, cy - 0.02, cy + 0.02, 0.0, seat - 0.05));
    }
  } else if (shape == "stool") {
    parts.push_back(b(-hx, hx, -hy, hy, h - 0.05, h));
    parts.push_back(b(-0.03, 0.03, -0.03, 0.03, 0.03, h - 0.05));
    parts.push_back(b(-0.35 * s.x(), 0.35 * s.x(), -0.35 * s.y(), 0.35 * s.y(), 0.0, 0.03));
  } else if (shape == "sofa") {
    const double seat = seatHeight(shape, s);
    const double arm = std::min(0.18, 0.12 * s.y()), back = std::min(0.22, 0.25 * s.x());
    parts.push_back(b(-hx + back, hx, -hy + arm, hy - arm, 0.0, seat));
    parts.push_back(b(-hx, -hx + back, -hy, hy, 0.0, h));
    const double arm_top = std::min(h, seat + 0.2);
    parts.push_back(b(-hx + back, hx, hy - arm, hy, 0.0, arm_top));
    parts.push_back(b(-hx + back, hx, -hy, -hy + arm, 0.0, arm_top));
  } else if (shape == "bed") {
    parts.push_back(b(-hx, -hx + 0.08, -hy, hy, 0.0, h));
    parts.push_back(b(-hx + 0.08, hx, -hy, hy, 0.0, seatHeight(shape, s)));
  } else if (shape == "toilet") {
    parts.push_back(b(-hx, -hx + 0.2, -hy, hy, 0.0, h));
    parts.push_back(b(-hx + 0.2, hx, -0.42 * s.y(), 0.42 * s.y(), 0.0, std::min(0.42, h)));
  } else if (shape == "bathtub") {
    const double r = 0.08;
    parts.push_back(b(-hx, hx, -hy, hy, 0.0, 0.08));
    parts.push_back(b(-hx, hx, hy - r, hy, 0.08, h));
    parts.push_back(b(-hx, hx, -hy, -hy + r, 0.08, h));
    parts.push_back(b(hx - r, hx, -hy + r, hy - r, 0.08, h));
    parts.push_back(b(-hx, -hx + r, -hy + r, hy - r, 0.08, h));
  } else if (shape == "shower") {
    parts.push_back(b(-hx, hx, -hy, hy, 0.0, 0.06));
    parts.push_back(b(-hx, hx, hy - 0.02, hy, 0.06, h));
    parts.push_back(b(hx - 0.02, hx, 0.0, hy - 0.02, 0.06, h));
    parts.push_back(b(-hx, -hx + 0.1, -0.06, 0.06, h - 0.2, h - 0.08));
  } else if (shape == "pedestal_sink") {
    parts.push_back(b(-hx, hx, -hy, hy, h - 0.18, h));
    parts.push_back(b(-hx, -hx + 0.2, -0.1, 0.1, 0.0, h - 0.18));
  } else if (shape == "plant") {
    parts.push_back(b(-0.3 * s.x(), 0.3 * s.x(), -0.3 * s.y(), 0.3 * s.y(), 0.0, 0.35 * h));
    parts.push_back(b(-hx, hx, -hy, hy, 0.35 * h, h));
  } else if (shape == "tv") {
    parts.push_back(b(-hx, hx, -0.15 * s.y(), 0.15 * s.y(), 0.0, 0.03));
    parts.push_back(b(-0.02, 0.02, -0.03, 0.03, 0.03, 0.1));
    parts.push_back(b(-0.03, 0.03, -hy, hy, 0.1, h));
  } else if (shape == "fireplace") {
    parts.push_back(b(-hx, hx, -hy, hy, 0.0, 0.1));
    parts.push_back(b(-hx, -hx + 0.15, -hy, hy, 0.1, h - 0.12));
    parts.push_back(b(-hx + 0.15, hx, hy - 0.22, hy, 0.1, h - 0.12));
    parts.push_back(b(-hx + 0.15, hx, -hy, -hy + 0.22, 0.1, h - 0.12));
    parts.push_back(b(-hx, hx, -hy, hy, h - 0.12, h));
  } else if (shape == "treadmill") {
    parts.push_back(b(-hx, hx, -hy, hy, 0.0, 0.22));
    parts.push_back(b(hx - 0.08, hx, hy - 0.06, hy, 0.22, h - 0.1));
    parts.push_back(b(hx - 0.08, hx, -hy, -hy + 0.06, 0.22, h - 0.1));
    parts.push_back(b(hx - 0.3, hx, -hy, hy, h - 0.1, h));
  } else if (shape == "shelf") {
    parts.push_back(b(-hx, hx, hy - 0.02, hy, 0.0, h));
    parts.push_back(b(-hx, hx, -hy, -hy + 0.02, 0.0, h));
    parts.push_back(b(-hx, -hx + 0.02, -hy + 0.02, hy - 0.02, 0.0, h));
    const int boards = std::max(3, static_cast<int>(h / 0.38));
    for (int k = 0; k < boards; ++k) {
      const double z = k * (h - 0.02) / (boards - 1);
      parts.push_back(b(-hx + 0.02, hx, -hy + 0.02, hy - 0.02, z, z + 0.02));
    }
  } else if (shape == "lamp") {
    parts.push_back(b(-0.4 * s.x(), 0.4 * s.x(), -0.4 * s.y(), 0.4 * s.y(), 0.0, 0.03));
    parts.push_back(b(-0.015, 0.015, -0.015, 0.015, 0.03, 0.7 * h));
    parts.push_back(b(-hx, hx, -hy, hy, 0.7 * h, h));
  } else if (shape == "clothes_rack") {
    for (double sy : {-1.0, 1.0}) {
      const double cy = sy * (hy - 0.015);
      parts.push_back(b(-0.02, 0.02, cy - 0.015, cy + 0.015, 0.0, h));
    }
    parts.push_back(b(-0.015, 0.015, -hy + 0.03, hy - 0.03, h - 0.03, h));
    parts.push_back(b(-hx, hx, -hy + 0.05, hy - 0.05, std::max(0.2, h - 1.05), h - 0.05));
  } else {
    parts.push_back(b(-hx, hx, -hy, hy, 0.0, h));
  }
  return parts;
}

namespace {

// The inside face of one side of a room, walked counter-clockwise (room on the left).
struct Side {
  Vector2d a, dir, normal;  // start, unit direction, inward normal
  double length = 0.0;
  double depth = 0.0;                                     // free distance to the opposite side [m]
  std::vector<std::pair<double, double>> doors, windows;  // spans along the side [m]
};

struct RoomContext {
  const Room* room = nullptr;
  Vector2d lo, hi;  // interior (wall faces)
  std::vector<Side> sides;
  std::vector<OrientedBox> keep_out;  // in front of doors
};

RoomContext roomContext(const FloorPlan& plan, const ProgramPrior& program, int room_id) {
  RoomContext ctx;
  ctx.room = &plan.rooms[room_id];
  const RectCm& r = plan.rects[room_id];
  const RectCm& f = plan.footprint;
  // Interior faces sit half a wall thickness inside the room polygon; exterior walls are
  // the ones on the house footprint.
  auto half = [&](bool exterior) {
    return 0.5 * (exterior ? program.exterior_wall_thickness_m : program.interior_wall_thickness_m);
  };
  ctx.lo = {cmToM(r.x0) + half(r.x0 == f.x0), cmToM(r.y0) + half(r.y0 == f.y0)};
  ctx.hi = {cmToM(r.x1) - half(r.x1 == f.x1), cmToM(r.y1) - half(r.y1 == f.y1)};
  const Vector2d size = ctx.hi - ctx.lo;
  ctx.sides = {
      {ctx.lo, {1, 0}, {0, 1}, size.x(), size.y(), {}, {}},
      {{ctx.hi.x(), ctx.lo.y()}, {0, 1}, {-1, 0}, size.y(), size.x(), {}, {}},
      {ctx.hi, {-1, 0}, {0, -1}, size.x(), size.y(), {}, {}},
      {{ctx.lo.x(), ctx.hi.y()}, {0, -1}, {1, 0}, size.y(), size.x(), {}, {}},
  };
  for (const auto& wall : plan.walls) {
    if (wall.rooms[0] != room_id && wall.rooms[1] != room_id) continue;
    const Vector2d wdir = (wall.end - wall.start).normalized();
    for (const auto& o : wall.openings) {
      const Vector2d p0 = wall.start + o.start * wdir, p1 = wall.start + o.end * wdir;
      for (auto& side : ctx.sides) {
        // The opening is on this side when it lies on the side's line (within a wall).
        const double off0 = (p0 - side.a).dot(side.normal), off1 = (p1 - side.a).dot(side.normal);
        if (std::abs(off0) > 0.15 || std::abs(off1) > 0.15) continue;
        double u0 = (p0 - side.a).dot(side.dir), u1 = (p1 - side.a).dot(side.dir);
        if (u0 > u1) std::swap(u0, u1);
        if (u1 < 0.0 || u0 > side.length) continue;
        (o.type == OpeningType::kDoor ? side.doors : side.windows).emplace_back(u0, u1);
        if (o.type == OpeningType::kDoor && o.bottom < 0.5) {
          // Keep the floor in front of a door clear: door width + 0.2 m each side, 0.75 m deep.
          OrientedBox k;
          const double uc = 0.5 * (u0 + u1);
          const Vector2d c = side.a + uc * side.dir + 0.375 * side.normal;
          k.center = {c.x(), c.y(), 1.0};
          k.half_size = {0.375, 0.5 * (u1 - u0) + 0.2, 1.0};
          k.yaw_rad = std::atan2(side.normal.y(), side.normal.x());
          ctx.keep_out.push_back(k);
        }
      }
    }
  }
  return ctx;
}

bool spansOverlap(const std::vector<std::pair<double, double>>& spans, double u0, double u1,
                  double margin) {
  for (const auto& [a, b] : spans) {
    if (u1 + margin > a && u0 - margin < b) return true;
  }
  return false;
}

class RoomFurnisher {
 public:
  RoomFurnisher(const RoomContext& ctx, Rng& rng, std::vector<PlacedObject>& all, int& next_id)
      : ctx_(ctx), rng_(rng), all_(all), next_id_(next_id) {}

  void place(const FurnitureKind& kind) {
    switch (kind.place) {
      case PlaceMode::kWall:
      case PlaceMode::kCorner:
      case PlaceMode::kHung:
        placeAgainstWall(kind);
        break;
      case PlaceMode::kFree:
        placeFree(kind);
        break;
      case PlaceMode::kOn:
        placeOn(kind);
        break;
      case PlaceMode::kAround:
      case PlaceMode::kFront:
      case PlaceMode::kBeside:
        placeByParent(kind);
        break;
    }
  }

 private:
  Vector3d drawSize(const FurnitureKind& kind) {
    Vector3d s;
    for (int a = 0; a < 3; ++a) s[a] = round3(rng_.uniform(kind.size_m[a].lo, kind.size_m[a].hi));
    return s;
  }

  SceneObject makeObject(const FurnitureKind& kind, const Vector3d& size, const Vector3d& position,
                         double yaw) {
    SceneObject o;
    o.category = kind.category;
    o.room_id = ctx_.room->id;
    o.position = {round4(position.x()), round4(position.y()), round4(position.z())};
    o.yaw_rad = core::wrapAngle(yaw);
    o.size = size;
    o.parts = shapeParts(kind.shape, size);
    for (int c = 0; c < 3; ++c)
      o.color[c] = std::clamp(kind.color[c] + rng_.uniformInt(-14, 14), 0, 255);
    return o;
  }

  bool insideRoom(const SceneObject& o) const {
    const auto [lo, hi] = o.envelope().footprintBounds();
    return lo.x() >= ctx_.lo.x() - 1e-6 && lo.y() >= ctx_.lo.y() - 1e-6 &&
           hi.x() <= ctx_.hi.x() + 1e-6 && hi.y() <= ctx_.hi.y() + 1e-6;
  }

  // Collision rules: parts never interpenetrate; floor objects keep out of door zones and keep
  // the clearance free-standing neighbours ask for; `ignore_clearance_of` is a parent whose
  // reserved space the object may use (chairs around their table).
  bool fits(const SceneObject& o, bool on_floor, double clearance_m,
            int ignore_clearance_of) const {
    if (!insideRoom(o)) return false;
    const OrientedBox env = o.envelope();
    if (on_floor) {
      for (const auto& k : ctx_.keep_out) {
        if (core::footprintsOverlap(env, k)) return false;
      }
    }
    for (const auto& other : all_) {
      const OrientedBox oenv = other.object.envelope();
      if (!core::boxesOverlap(env, oenv, 0.01) &&
          !(on_floor && other.on_floor && other.object.room_id == o.room_id)) {
        continue;
      }
      for (const auto& p : o.parts) {
        const OrientedBox pb = o.partBox(p);
        for (const auto& q : other.object.parts) {
          if (core::boxesOverlap(pb, other.object.partBox(q), 0.0)) return false;
        }
      }
      if (on_floor && other.on_floor && other.object.room_id == o.room_id &&
          other.object.id != ignore_clearance_of) {
        const double need = std::max(
            clearance_m, other.kind->place == PlaceMode::kFree ? other.kind->clearance_m : 0.02);
        if (core::footprintsOverlap(env, oenv, need)) return false;
      }
    }
    return true;
  }

  void commit(SceneObject o, const FurnitureKind& kind, bool on_floor, int support_id) {
    o.id = next_id_++;
    o.support_id = support_id;
    all_.push_back({std::move(o), &kind, on_floor});
  }

  void placeAgainstWall(const FurnitureKind& kind) {
    const bool hung = kind.place == PlaceMode::kHung;
    const bool corner = kind.place == PlaceMode::kCorner;
    for (int attempt = 0; attempt < 40; ++attempt) {
      const Vector3d size = drawSize(kind);
      std::vector<double> weights;
      for (const auto& s : ctx_.sides) weights.push_back(std::max(0.0, s.length - size.y()));
      if (std::all_of(weights.begin(), weights.end(), [](double w) { return w <= 0.0; })) return;
      const Side& side = ctx_.sides[rng_.weightedIndex(weights)];
      // Leave a walkable strip in front of floor furniture.
      if (!hung && side.depth - size.x() < 0.7) continue;
      const double span = side.length - size.y();
      double u0 = corner ? (rng_.bernoulli(0.5) ? 0.0 : span) : rng_.uniform(0.0, span);
      u0 = round3(u0);
      const double u1 = u0 + size.y();
      if (spansOverlap(side.doors, u0, u1, hung ? 0.1 : 0.05)) continue;
      // Low furniture (beds, sofas, desks) may stand under a window; tall furniture may not.
      if ((hung || size.z() > 1.2) && spansOverlap(side.windows, u0, u1, 0.05)) continue;
      double z = 0.5 * size.z();
      if (hung) {
        z = rng_.uniform(kind.height_m.lo, kind.height_m.hi);
        if (z + 0.5 * size.z() > 2.4) z = 2.4 - 0.5 * size.z();
      }
      const Vector2d c =
          side.a + (0.5 * (u0 + u1)) * side.dir + (0.5 * size.x() + 0.005) * side.normal;
      const SceneObject o =
          makeObject(kind, size, {c.x(), c.y(), z}, std::atan2(side.normal.y(), side.normal.x()));
      if (!fits(o, !hung, 0.02, -1)) continue;
      commit(o, kind, !hung, -1);
      return;
    }
  }

  void placeFree(const FurnitureKind& kind) {
    for (int attempt = 0; attempt < 40; ++attempt) {
      const Vector3d size = drawSize(kind);
      const double yaw = 0.5 * M_PI * rng_.uniformInt(0, 3);
      const bool along_x = std::abs(std::cos(yaw)) > 0.5;
      // After half the attempts, settle for a narrower (still walkable) clearance.
      const double clearance = attempt < 20 ? kind.clearance_m : std::min(kind.clearance_m, 0.55);
      const double ex = 0.5 * (along_x ? size.x() : size.y()) + clearance;
      const double ey = 0.5 * (along_x ? size.y() : size.x()) + clearance;
      if (ctx_.lo.x() + ex > ctx_.hi.x() - ex || ctx_.lo.y() + ey > ctx_.hi.y() - ey) continue;
      // Drawn y first, then x: the order GCC gave the two arguments when they were drawn in
      // the call (unspecified in C++, and Clang's is the other), so houses stay as they were.
      const double cy = rng_.uniform(ctx_.lo.y() + ey, ctx_.hi.y() - ey);
      const double cx = rng_.uniform(ctx_.lo.x() + ex, ctx_.hi.x() - ex);
      const Vector2d c(cx, cy);
      const SceneObject o = makeObject(kind, size, {c.x(), c.y(), 0.5 * size.z()}, yaw);
      if (!fits(o, true, clearance, -1)) continue;
      commit(o, kind, true, -1);
      return;
    }
  }

  std::vector<const PlacedObject*> parentsInRoom(const FurnitureKind& kind) const {
    std::vector<const PlacedObject*> out;
    for (const auto& p : all_) {
      if (p.object.room_id != ctx_.room->id) continue;
      if (std::find(kind.parents.begin(), kind.parents.end(), p.kind->name) != kind.parents.end()) {
        out.push_back(&p);
      }
    }
    return out;
  }

  void placeOn(const FurnitureKind& kind) {
    const auto parents = parentsInRoom(kind);
    if (parents.empty()) return;
    for (int attempt = 0; attempt < 30; ++attempt) {
      const PlacedObject& parent =
          *parents[rng_.uniformInt(0, static_cast<int>(parents.size()) - 1)];
      const auto surface = supportSurface(parent.kind->shape, parent.object.size);
      if (!surface) return;
      const Vector3d size = drawSize(kind);
      const double room_x = surface->x1 - surface->x0 - size.x();
      const double room_y = surface->y1 - surface->y0 - size.y();
      if (room_x < 0.0 || room_y < 0.0) continue;
      // Cushions rest against the back, pillows at the head end, screens at the back.
      const bool at_back = kind.category == "cushion" || kind.category == "tv_monitor";
      const double lx = surface->x0 + 0.5 * size.x() + (at_back ? 0.01 : rng_.uniform(0.0, room_x));
      const double ly = surface->y0 + 0.5 * size.y() + rng_.uniform(0.0, room_y);
      const auto& po = parent.object;
      const double c = std::cos(po.yaw_rad), s = std::sin(po.yaw_rad);
      const double z = po.position.z() - 0.5 * po.size.z() + surface->z + 0.5 * size.z() + 0.002;
      const Vector3d p(po.position.x() + c * lx - s * ly, po.position.y() + s * lx + c * ly, z);
      const SceneObject o = makeObject(kind, size, p, po.yaw_rad);
      if (!fits(o, false, 0.0, -1)) continue;
      commit(o, kind, false, po.id);
      return;
    }
  }

  void placeByParent(const FurnitureKind& kind) {
    const auto parents = parentsInRoom(kind);
    if (parents.empty()) return;
    for (int attempt = 0; attempt < 30; ++attempt) {
      const PlacedObject& parent =
          *parents[rng_.uniformInt(0, static_cast<int>(parents.size()) - 1)];
      const auto& po = parent.object;
      const Vector3d size = drawSize(kind);
      double lx = 0.0, ly = 0.0, yaw = po.yaw_rad;
      const double px = 0.5 * po.size.x(), py = 0.5 * po.size.y();
      if (kind.place == PlaceMode::kAround) {
        // Slots along the long sides, then one at each end, chairs facing the table.
        const int per_side = std::max(1, static_cast<int>(po.size.y() / 0.6));
        const int slot = rng_.uniformInt(0, 2 * per_side + 1);
        const double tuck = 0.08;
        if (slot < 2 * per_side) {
          const int side = slot / per_side, k = slot % per_side;
          ly = -py + (k + 0.5) * po.size.y() / per_side;
          lx = (side == 0 ? 1.0 : -1.0) * (px + 0.5 * size.x() - tuck);
          yaw = po.yaw_rad + (side == 0 ? M_PI : 0.0);
        } else {
          const double sign = slot == 2 * per_side ? 1.0 : -1.0;
          ly = sign * (py + 0.5 * size.x() - tuck);
          yaw = po.yaw_rad - sign * 0.5 * M_PI;
        }
      } else if (kind.place == PlaceMode::kFront) {
        // Chairs tuck under a desk or table top; stools stop short of a solid counter.
        const double tuck = parent.kind->shape == "table" ? 0.12 : -0.03;
        lx = px + 0.5 * size.x() - tuck;
        ly =
            rng_.uniform(-py + 0.5 * size.y(), std::max(-py + 0.5 * size.y(), py - 0.5 * size.y()));
        yaw = po.yaw_rad + M_PI;
      } else {  // beside: same wall, left or right of the parent, flush with its back
        const double sign = rng_.bernoulli(0.5) ? 1.0 : -1.0;
        lx = -px + 0.5 * size.x();
        ly = sign * (py + 0.5 * size.y() + 0.03);
      }
      const double c = std::cos(po.yaw_rad), s = std::sin(po.yaw_rad);
      const Vector3d p(po.position.x() + c * lx - s * ly, po.position.y() + s * lx + c * ly,
                       0.5 * size.z());
      const SceneObject o = makeObject(kind, size, p, yaw);
      if (!fits(o, true, 0.02, po.id)) continue;
      commit(o, kind, true, -1);
      return;
    }
  }

  const RoomContext& ctx_;
  Rng& rng_;
  std::vector<PlacedObject>& all_;
  int& next_id_;
};

}  // namespace

std::vector<PlacedObject> furnish(const FloorPlan& plan, Rng& rng, const HousePriors& priors,
                                  int first_id) {
  std::vector<PlacedObject> placed;
  int next_id = first_id;
  for (const auto& room : plan.rooms) {
    const RoomContext ctx = roomContext(plan, priors.program, room.id);
    RoomFurnisher furnisher(ctx, rng, placed, next_id);
    for (const auto& entry : priors.room_types.at(room.type).objects) {
      if (!rng.bernoulli(entry.p)) continue;
      const bool excluded = std::any_of(placed.begin(), placed.end(), [&](const PlacedObject& p) {
        return p.object.room_id == room.id && std::find(entry.unless.begin(), entry.unless.end(),
                                                        p.kind->name) != entry.unless.end();
      });
      if (excluded) continue;
      const int count = rng.uniformInt(entry.count_min, entry.count_max);
      for (int k = 0; k < count; ++k) furnisher.place(priors.kind(entry.kind));
    }
  }
  return placed;
}

}  // namespace sonar::sim::detail
