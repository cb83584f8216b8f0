#include "sonar/sim/house_generator.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "sonar/core/error.hpp"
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

}  // namespace sonar::sim
