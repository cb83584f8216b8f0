#pragma once

#include <vector>

#include <Eigen/Core>

#include "sonar/sim/navigability.hpp"
#include "sonar/sim/scene.hpp"

namespace sonar::sim {

/// Definition of a view point (DESIGN.md §2): a navigable position within
/// `max_distance_m` of the object's footprint from which part of the object is visible at
/// camera height, inside the camera's vertical field of view (the agent may turn to any yaw).
struct ViewPointConfig {
  double max_distance_m = 1.0;      ///< From the object's footprint [m].
  double camera_height_m = 0.88;    ///< Eye height above the floor [m].
  double hfov_deg = 79.0;           ///< Horizontal field of view [deg].
  double aspect = 640.0 / 480.0;    ///< Image width / height; gives the vertical FOV.
  int stride_cells = 1;             ///< Test every n-th cell in x and y (1: all cells).
  bool main_component_only = true;  ///< Keep only cells reachable in the main component.
};

/// Occlusion queries against every solid of a scene (walls around openings, object parts).
class VisibilityOracle {
 public:
  explicit VisibilityOracle(const Scene& scene);
  /// True when the straight segment eye→target meets no solid of another object or a wall
  /// before it enters the target object's own part.
  bool visible(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, int target_object_id,
               const core::OrientedBox& target_part) const;

 private:
  std::vector<Solid> solids_;
  core::GridGeometry buckets_;
  std::vector<std::vector<int>> bucket_members_;
};

/// View points of every object of the scene, in scene.objects order, world x-y [m].
std::vector<std::vector<Eigen::Vector2d>> computeViewPoints(const Scene& scene, const NavGrid& grid,
                                                            const ViewPointConfig& config);
/// The same in a multi-floor house: an object's view points are on its floor (its layer of
/// `floor_grids`, the eye at camera height above that floor).
std::vector<std::vector<Eigen::Vector2d>> computeViewPoints(
    const Scene& scene, const std::vector<const NavGrid*>& floor_grids,
    const ViewPointConfig& config);

/// View points of one object, on `grid` whose floor is at height floor_z_m.
std::vector<Eigen::Vector2d> objectViewPoints(const SceneObject& object, const NavGrid& grid,
                                              const VisibilityOracle& oracle,
                                              const ViewPointConfig& config,
                                              double floor_z_m = 0.0);

}  // namespace sonar::sim
