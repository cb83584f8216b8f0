#pragma once

// Internal to the house generator: floor plans (rooms, walls, doors, windows).

#include <optional>
#include <vector>

#include "sonar/core/rng.hpp"
#include "sonar/sim/house_priors.hpp"
#include "sonar/sim/scene.hpp"

namespace sonar::sim::detail {

/// Axis-aligned rectangle in integer centimetres, so neighbouring rooms share edges exactly.
struct RectCm {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  double areaM2() const { return 1e-4 * width() * height(); }
};

/// A house before furniture: rooms (index = room id), walls with door and window openings,
/// and the fixtures filling openings (front door, window panes; ids unassigned).
struct FloorPlan {
  std::vector<Room> rooms;
  std::vector<RectCm> rects;
  std::vector<Wall> walls;
  RectCm footprint;
  double wall_height_m = 2.7;
  std::vector<SceneObject> fixtures;
};

/// Draws a floor plan with `n_rooms` rooms; nullopt when this draw cannot satisfy the
/// constraints (too-thin rooms, rooms without a door), so the caller retries with a new seed.
std::optional<FloorPlan> makeFloorPlan(int n_rooms, core::Rng& rng, const HousePriors& priors);

/// The most rooms a programme can have: the rooms every house has, the hallway and every extra
/// room type up to its cap (a type without a cap makes it unbounded: INT_MAX).
int maxProgramRooms(const ProgramPrior& program);

/// Centimetres to metres.
inline double cmToM(int cm) { return cm / 100.0; }

}  // namespace sonar::sim::detail
