#include "sonar/sim/house_generator.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "sonar/core/error.hpp"
#include "sonar/core/geometry.hpp"
#include "sonar/core/rng.hpp"
#include "sonar/sim/floor_plan.hpp"
#include "sonar/sim/furnisher.hpp"
#include "sonar/sim/scene_check.hpp"

namespace sonar::sim {

namespace {

// Removes objects and, transitively, everything resting on them.
void removeObjects(Scene& scene, std::set<int> doomed) {
  bool grew = true;
  while (grew) {
    grew = false;
    for (const auto& o : scene.objects) {
      if (o.support_id >= 0 && doomed.count(o.support_id) && !doomed.count(o.id)) {
        doomed.insert(o.id);
        grew = true;
      }
    }
  }
  scene.objects.erase(std::remove_if(scene.objects.begin(), scene.objects.end(),
                                     [&](const SceneObject& o) { return doomed.count(o.id) > 0; }),
                      scene.objects.end());
}

// A room that furniture cut off, or split so part of its floor is sealed away; -1 if none.
int blockedRoom(const Scene& scene, const NavGrid& grid) {
  const auto unreachable = unreachableRooms(scene, grid);
  if (!unreachable.empty()) return unreachable.front();
  std::map<int, int> sealed_cells;
  for (int r = 0; r < grid.geometry.rows(); ++r) {
    for (int c = 0; c < grid.geometry.cols(); ++c) {
      if (grid.navigable(r, c) && !grid.inMainComponent({r, c})) ++sealed_cells[grid.room(r, c)];
    }
  }
  const double cell_area = grid.geometry.resolution() * grid.geometry.resolution();
  for (const auto& [room, cells] : sealed_cells) {
    if (cells * cell_area > 0.5) return room;
  }
  return -1;
}

}  // namespace

HouseGeneratorConfig houseConfigForPriors(const HousePriors& priors) {
  HouseGeneratorConfig config;
  config.min_rooms = static_cast<int>(priors.program.room_count.lo);
  config.max_rooms = static_cast<int>(priors.program.room_count.hi);
  return config;
}

Scene generateHouse(std::uint64_t seed, const HouseGeneratorConfig& config,
                    const HousePriors& priors) {
  if (config.min_rooms < 1 || config.min_rooms > 30) {
    throw core::InputError("--min-rooms", "", "expected an integer in [1, 30]");
  }
  if (config.max_rooms < config.min_rooms || config.max_rooms > 30) {
    throw core::InputError("--max-rooms", "", "expected an integer in [min-rooms, 30]");
  }
  // A house asked for more rooms than the priors' room-type caps allow would quietly get fewer.
  const int most = detail::maxProgramRooms(priors.program);
  if (config.max_rooms > most) {
    throw core::InputError("--max-rooms", "",
                           "the room priors allow at most " + std::to_string(most) +
                               " rooms (hallway included), got " +
                               std::to_string(config.max_rooms));
  }
  const core::Rng base(seed);
  const int n_rooms = base.fork(0).uniformInt(config.min_rooms, config.max_rooms);
  for (int attempt = 0; attempt < config.max_attempts; ++attempt) {
    core::Rng rng = base.fork(1 + attempt);
    auto plan = detail::makeFloorPlan(n_rooms, rng, priors);
    if (!plan) continue;

    Scene scene;
    scene.name = "house_" + std::to_string(seed);
    // Houses of another profile say so in the generator's name (default houses unchanged).
    const std::string generator_name = priors.profile == "default"
                                           ? "sonar-house-generator-v1"
                                           : "sonar-house-generator-v1-" + priors.profile;
    scene.generator = {seed, config.min_rooms, config.max_rooms, generator_name};
    scene.rooms = plan->rooms;
    scene.walls = plan->walls;
    int next_id = 0;
    for (auto fixture : plan->fixtures) {
      fixture.id = next_id++;
      scene.objects.push_back(fixture);
    }
    std::set<int> floor_objects;
    for (auto& placed : detail::furnish(*plan, rng, priors, next_id)) {
      if (placed.on_floor) floor_objects.insert(placed.object.id);
      scene.objects.push_back(std::move(placed.object));
    }

    // Furniture must never cut a room off: drop the latest floor object of a blocked room
    // until every room is reachable and no room has sealed-off floor.
    bool repaired = false;
    for (int round = 0; round < 40; ++round) {
      const NavGrid grid = buildNavGrid(scene, config.navigability);
      const int room = blockedRoom(scene, grid);
      if (room < 0) {
        repaired = true;
        break;
      }
      int victim = -1;
      for (const auto& o : scene.objects) {
        if (o.room_id == room && floor_objects.count(o.id)) victim = o.id;
      }
      if (victim < 0) break;
      removeObjects(scene, {victim});
    }
    if (!repaired) continue;

    // Objects no camera can see from the floor are useless as goals: drop them.
    const NavGrid grid = buildNavGrid(scene, config.navigability);
    const auto view_points = computeViewPoints(scene, grid, config.view_points);
    std::set<int> unseen;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      if (view_points[i].empty()) unseen.insert(scene.objects[i].id);
    }
    // A window pane or front door that goes must take its opening along: no holes to nowhere.
    for (const auto& o : scene.objects) {
      if (!unseen.count(o.id) || (o.category != "window" && o.category != "door")) continue;
      for (auto& wall : scene.walls) {
        const Eigen::Vector2d dir = (wall.end - wall.start).normalized();
        auto& openings = wall.openings;
        openings.erase(std::remove_if(openings.begin(), openings.end(),
                                      [&](const Opening& op) {
                                        const Eigen::Vector2d mid =
                                            wall.start + 0.5 * (op.start + op.end) * dir;
                                        return (mid - o.position.head<2>()).norm() < 0.01;
                                      }),
                       openings.end());
      }
    }
    removeObjects(scene, unseen);
    return scene;
  }
  throw std::runtime_error("house generator: no valid house for seed " + std::to_string(seed) +
                           " within " + std::to_string(config.max_attempts) + " attempts");
}

namespace {

void translate(Scene& scene, const Eigen::Vector2d& d) {
  for (auto& room : scene.rooms) {
    for (auto& p : room.polygon) p += d;
  }
  for (auto& wall : scene.walls) {
    wall.start += d;
    wall.end += d;
  }
  for (auto& object : scene.objects) object.position.head<2>() += d;
}

/// Turns a scene by 90° about the origin (counter-clockwise polygons stay so).
void quarterTurn(Scene& scene) {
  auto turn = [](Eigen::Vector2d& p) { p = Eigen::Vector2d(-p.y(), p.x()); };
  for (auto& room : scene.rooms) {
    for (auto& p : room.polygon) turn(p);
  }
  for (auto& wall : scene.walls) {
    turn(wall.start);
    turn(wall.end);
  }
  for (auto& object : scene.objects) {
    Eigen::Vector2d p = object.position.head<2>();
    turn(p);
    object.position.head<2>() = p;
    object.yaw_rad = core::wrapAngle(object.yaw_rad + 0.5 * M_PI);
  }
}

/// The ways to lay `upper` on the ground floor's footprint [lo0, hi0]: as it is or turned by
/// 90°, its lower corner at the footprint's, or shifted by half or all of the slack along each
/// axis; none when it fits neither way.
std::vector<Scene> placementsOnto(Scene upper, const Eigen::Vector2d& lo0,
                                  const Eigen::Vector2d& hi0) {
  std::vector<Scene> out;
  for (int turn = 0; turn < 2; ++turn) {
    if (turn == 1) quarterTurn(upper);
    const auto [lo, hi] = upper.bounds();
    const Eigen::Vector2d slack = (hi0 - lo0) - (hi - lo);
    if ((slack.array() < -1e-9).any()) continue;
    for (const double fx : {0.0, 0.5, 1.0}) {
      for (const double fy : {0.0, 0.5, 1.0}) {
        // Whole centimetres, so the shifted plan's shared edges stay exact.
        const Eigen::Vector2d shift(std::round(fx * std::max(0.0, slack.x()) * 100.0) / 100.0,
                                    std::round(fy * std::max(0.0, slack.y()) * 100.0) / 100.0);
        Scene placed = upper;
        translate(placed, lo0 - lo + shift);
        out.push_back(std::move(placed));
      }
    }
  }
  return out;
}

/// Drops the exterior doors of an upper floor (openings to the outside, and their leaves).
void dropExteriorDoors(Scene& scene) {
  std::set<int> leaves;
  for (auto& wall : scene.walls) {
    if (wall.rooms[0] >= 0 && wall.rooms[1] >= 0) continue;
    const Eigen::Vector2d dir = (wall.end - wall.start).normalized();
    auto& openings = wall.openings;
    for (const auto& op : openings) {
      if (op.type != OpeningType::kDoor) continue;
      const Eigen::Vector2d mid = wall.start + 0.5 * (op.start + op.end) * dir;
      for (const auto& o : scene.objects) {
        if (o.category == "door" && (o.position.head<2>() - mid).norm() < 0.01) leaves.insert(o.id);
      }
    }
    openings.erase(std::remove_if(openings.begin(), openings.end(),
                                  [](const Opening& op) { return op.type == OpeningType::kDoor; }),
                   openings.end());
  }
  removeObjects(scene, leaves);
}

/// The footprint of a flight's stretch [s0, s1] along it, `grow` wider on every side.
core::OrientedBox flightRegion(const Stair& stair, double s0, double s1, double grow) {
  const Eigen::Vector2d u = (stair.top - stair.bottom) / stair.run();
  const Eigen::Vector2d c = stair.bottom + 0.5 * (s0 + s1) * u;
  core::OrientedBox box;
  box.center = {c.x(), c.y(), 0.0};
  box.half_size = {0.5 * (s1 - s0) + grow, 0.5 * stair.width_m + grow, 1.0};
  box.yaw_rad = std::atan2(u.y(), u.x());
  return box;
}

/// Is a region inside one room of a floor, clear of its walls (corners inside, 6 cm in)?
bool insideOneRoom(const Scene& floor, const core::OrientedBox& region) {
  const double c = std::cos(region.yaw_rad), s = std::sin(region.yaw_rad);
  const double hx = region.half_size.x() + 0.06, hy = region.half_size.y() + 0.06;
  for (const auto& room : floor.rooms) {
    bool inside = true;
    for (const auto& [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}, {0, 0}}) {
      const Eigen::Vector2d p(region.center.x() + c * sx * hx - s * sy * hy,
                              region.center.y() + s * sx * hx + c * sy * hy);
      inside = inside && core::pointInPolygon(room.polygon, p);
    }
    if (inside) return true;
  }
  return false;
}

/// Generated flights have a landing as deep as the flight is wide at either end, inside one room
/// of that floor, as building codes ask of homes (IRC R311.7.6: at least the stair's width,
/// and 36 in in the direction of travel). The walkable landing of any flight (kStairLandingM,
/// the part of the floor its layer includes) is shorter.
constexpr double kGeneratedLandingM = kGeneratedStairWidthM;

/// Candidate flights along the walls of a floor's rooms: each axis direction, flush with
/// either side wall, starting at either end of the room; in a seeded order.
std::vector<Stair> stairCandidates(const Scene& floor, core::Rng& rng) {
  std::vector<Stair> out;
  const double run = kGeneratedStairRunM, half = 0.5 * kGeneratedStairWidthM;
  const double inset = 0.08 + half, landing = kGeneratedLandingM + 0.08;
  for (const auto& room : floor.rooms) {
    Eigen::Vector2d lo = room.polygon.front(), hi = lo;
    for (const auto& p : room.polygon) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    for (int axis = 0; axis < 2; ++axis) {
      const int other = 1 - axis;
      for (const double lateral : {lo[other] + inset, hi[other] - inset}) {
        for (const int sign : {1, -1}) {
          // From the room's near end (the foot's landing inside it), or ending at its far end.
          const double start = sign > 0 ? lo[axis] + landing : hi[axis] - landing;
          const double end_anchor = sign > 0 ? hi[axis] - 0.08 - run : lo[axis] + 0.08 + run;
          for (const double b : {start, end_anchor}) {
            Stair stair;
            stair.bottom[axis] = b;
            stair.bottom[other] = lateral;
            stair.top = stair.bottom;
            stair.top[axis] = b + sign * run;
            stair.width_m = kGeneratedStairWidthM;
            stair.steps = kGeneratedStairSteps;
            out.push_back(stair);
          }
        }
      }
    }
  }
  for (int i = static_cast<int>(out.size()) - 1; i > 0; --i)
    std::swap(out[i], out[rng.uniformInt(0, i)]);
  return out;
}

/// Is a door leaf of a floor within `region`? (A flight there would close the door or the way
/// to it.)
bool doorNear(const Scene& scene, int floor, const core::OrientedBox& region) {
  for (const auto& o : scene.objects) {
    if (o.category == "door" && scene.roomFloor(o.room_id) == floor &&
        core::footprintsOverlap(o.envelope(), region))
      return true;
  }
  return false;
}

/// Removes a floor's furniture in a region (and what rests on it); false when a door or window
/// leaf is in it (the flight would close an opening).
bool clearRegion(Scene& scene, int floor, const core::OrientedBox& region) {
  std::set<int> doomed;
  for (const auto& o : scene.objects) {
    if (scene.roomFloor(o.room_id) != floor || !core::footprintsOverlap(o.envelope(), region))
      continue;
    if (o.category == "door" || o.category == "window") return false;
    doomed.insert(o.id);
  }
  removeObjects(scene, doomed);
  return true;
}

}  // namespace

namespace {

/// Adds floor f (a house `upper`) on top of `house`, joined by a flight from floor f - 1; the
/// joined house, or nullopt when no candidate flight gives a valid house.
std::optional<Scene> addFloor(const Scene& house, int f, const Scene& upper, core::Rng& rng,
                              const HouseGeneratorConfig& config) {
  constexpr int kCheckedPerPlacement = 3;
  int checked = 0;
  Scene lower_floor;
  for (const auto& room : house.rooms) {
    if (room.floor == f - 1) lower_floor.rooms.push_back(room);
  }
  for (const Stair& candidate : stairCandidates(lower_floor, rng)) {
    // The flight and its foot in a room of the floor below; its stairwell and the upper
    // landing in a room of the new floor.
    const double run = candidate.run();
    if (!insideOneRoom(lower_floor, flightRegion(candidate, -kGeneratedLandingM, run, 0.0)) ||
        !insideOneRoom(upper, flightRegion(candidate, 0.0, run + kGeneratedLandingM, 0.0)))
      continue;
    // No door within 0.8 m of the flight on either floor, nor of a stairwell below it.
    if (doorNear(house, f - 1, flightRegion(candidate, -kGeneratedLandingM, run, 0.8)) ||
        doorNear(upper, 0, flightRegion(candidate, 0.0, run + kGeneratedLandingM, 0.8)))
      continue;
    bool over_stairwell = false;
    for (const auto& below : house.stairs) {
      over_stairwell =
          over_stairwell ||
          core::footprintsOverlap(flightRegion(below, 0.0, below.run(), 0.8),
                                  flightRegion(candidate, -kGeneratedLandingM, run, 0.0));
    }
    if (over_stairwell) continue;
    // The expensive checks, for a few candidates of this placement only.
    if (++checked > kCheckedPerPlacement) break;
    Scene merged = house;
    merged.floors.push_back({f * kGeneratedStoreyM});
    const int room_base = static_cast<int>(merged.rooms.size());
    int wall_base = 0, object_base = 0;
    for (const auto& w : merged.walls) wall_base = std::max(wall_base, w.id + 1);
    for (const auto& o : merged.objects) object_base = std::max(object_base, o.id + 1);
    for (Room room : upper.rooms) {
      room.id += room_base;
      room.floor = f;
      merged.rooms.push_back(room);
    }
    for (Wall wall : upper.walls) {
      wall.id += wall_base;
      for (int& r : wall.rooms) r = r >= 0 ? r + room_base : r;
      merged.walls.push_back(wall);
    }
    for (SceneObject o : upper.objects) {
      o.id += object_base;
      o.room_id += room_base;
      if (o.support_id >= 0) o.support_id += object_base;
      o.position.z() += f * kGeneratedStoreyM;
      merged.objects.push_back(o);
    }
    Stair stair = candidate;
    stair.id = f - 1;
    stair.floor = f - 1;
    merged.stairs.push_back(stair);
    // Room for the body at the foot and at the head (0.4 m beyond the landings).
    if (!clearRegion(merged, f - 1, flightRegion(stair, -kGeneratedLandingM - 0.4, run, 0.1)) ||
        !clearRegion(merged, f, flightRegion(stair, 0.0, run + kGeneratedLandingM + 0.4, 0.1)))
      continue;
    // Every room and the flight reachable (cheap), then the whole check (view points).
    const LayeredNav nav = buildLayeredNav(merged, config.navigability);
    if (!unreachableRooms(merged, nav).empty()) continue;
    SceneCheckConfig check;
    check.navigability = config.navigability;
    check.view_points = config.view_points;
    if (checkScene(merged, check).valid) return merged;
  }
  return std::nullopt;
}

/// generateHouse, or nullopt when that seed gives no house.
std::optional<Scene> tryHouse(std::uint64_t seed, const HouseGeneratorConfig& config,
                              const HousePriors& priors) {
  try {
    return generateHouse(seed, config, priors);
  } catch (const std::runtime_error&) {
    return std::nullopt;
  }
}

/// Does a flight with its foot fit in some room of the house?
bool flightFits(const Scene& house, core::Rng rng) {
  for (const Stair& candidate : stairCandidates(house, rng)) {
    if (insideOneRoom(house, flightRegion(candidate, -kGeneratedLandingM, candidate.run(), 0.0)))
      return true;
  }
  return false;
}

}  // namespace

Scene generateMultiFloorHouse(std::uint64_t seed, int floors, const HouseGeneratorConfig& config,
                              const HousePriors& priors) {
  if (floors < 1 || floors > 3) throw core::InputError("--floors", "", "expected 1, 2 or 3");
  if (floors == 1) return generateHouse(seed, config, priors);
  const core::Rng base(core::mixSeed(seed, 0x5354414952ULL));  // "STAIR"
  constexpr int kGroundAttempts = 16, kUpperAttempts = 48;
  // Storey programmes, when the priors have them, give each floor its own room mix and count.
  HousePriors ground_priors = priors, upper_priors = priors;
  HouseGeneratorConfig ground_config = config;
  if (priors.storeys) {
    ground_priors.program = priors.storeys->ground;
    upper_priors.program = priors.storeys->upper;
    ground_config.min_rooms = static_cast<int>(priors.storeys->ground.room_count.lo);
    ground_config.max_rooms = static_cast<int>(priors.storeys->ground.room_count.hi);
  }
  for (int ground = 0; ground < kGroundAttempts; ++ground) {
    auto ground_house =
        tryHouse(ground == 0 ? seed : core::mixSeed(seed, ground), ground_config, ground_priors);
    if (!ground_house || !flightFits(*ground_house, base.fork(ground))) continue;
    Scene house = std::move(*ground_house);
    const auto [lo0, hi0] = house.bounds();
    house.name = "house_" + std::to_string(seed);
    house.generator.seed = seed;
    house.generator.name += "-" + std::to_string(floors) + "floors";
    house.floors = {{0.0}};
    HouseGeneratorConfig upper_config = config;
    if (priors.storeys) {
      upper_config.min_rooms = static_cast<int>(priors.storeys->upper.room_count.lo);
      upper_config.max_rooms = static_cast<int>(priors.storeys->upper.room_count.hi);
    }
    upper_config.max_rooms =
        std::max(upper_config.min_rooms,
                 std::min(upper_config.max_rooms, static_cast<int>(house.rooms.size())));
    bool complete = true;
    for (int f = 1; f < floors && complete; ++f) {
      complete = false;
      for (int attempt = 0; attempt < kUpperAttempts && !complete; ++attempt) {
        const std::uint64_t stream = 1000 * (ground * 10 + f) + attempt;
        auto upper = tryHouse(core::mixSeed(seed, stream), upper_config, upper_priors);
        if (!upper) continue;
        dropExteriorDoors(*upper);
        core::Rng rng = base.fork(stream);
        for (const Scene& placed : placementsOnto(*upper, lo0, hi0)) {
          if (auto joined = addFloor(house, f, placed, rng, config)) {
            house = std::move(*joined);
            complete = true;
            break;
          }
        }
      }
    }
    if (complete) return house;
  }
  throw std::runtime_error("house generator: no " + std::to_string(floors) +
                           "-floor house with stairs for seed " + std::to_string(seed));
}

}  // namespace sonar::sim
