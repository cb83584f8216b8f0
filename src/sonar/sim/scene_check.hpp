#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sonar/sim/geodesic.hpp"
#include "sonar/sim/navigability.hpp"
#include "sonar/sim/scene.hpp"
#include "sonar/sim/view_points.hpp"

namespace sonar::sim {

struct SceneCheckConfig {
  NavigabilityConfig navigability;
  ViewPointConfig view_points;
};

/// What `sonar scene check` verifies: every room reachable from every other (all rooms have
/// navigable floor in one connected component, across floors through the stairs), every flight
/// walkable, and every object has at least one view point (on its floor).
struct SceneCheckResult {
  bool valid = false;
  std::vector<std::string> problems;   ///< One line per failed condition.
  std::vector<int> view_point_counts;  ///< Per object, in scene.objects order.
  double navigable_area_m2 = 0.0;      ///< Area of the main connected component.
};

SceneCheckResult checkScene(const Scene& scene, const SceneCheckConfig& config = {});

/// Rooms whose floor has no cell in the grid's main component.
std::vector<int> unreachableRooms(const Scene& scene, const NavGrid& grid);
/// The same over a house's layers (the main component spans the floors its flights join).
std::vector<int> unreachableRooms(const Scene& scene, const LayeredNav& nav);

/// `sonar scene info`: rooms (type -> count), objects (category -> count), floor_area_m2,
/// navigable_area_m2 (of the house's main component, all floors), floors, stairs, plus counts of
/// walls, doors and windows.
nlohmann::json sceneInfo(const Scene& scene, const NavigabilityConfig& config = {});

}  // namespace sonar::sim
