#pragma once

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace sonar::core {

/// A box rotated about the world z axis only (furniture, wall pieces).
/// Frame: world, z up, metres. `yaw_rad` is counter-clockwise from +x.
struct OrientedBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();     ///< Box centre [m], world frame.
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();  ///< Half extents along local x, y, z [m].
  double yaw_rad = 0.0;                                 ///< Rotation about +z [rad].

  double zMin() const { return center.z() - half_size.z(); }
  double zMax() const { return center.z() + half_size.z(); }
  /// Point expressed in the box's local frame (origin at the centre).
  Eigen::Vector3d toLocal(const Eigen::Vector3d& p_world) const;
  /// The four footprint corners, counter-clockwise, world x-y.
  std::array<Eigen::Vector2d, 4> footprint() const;
  /// Euclidean distance in x-y from a point to the footprint rectangle (0 inside).
  double footprintDistance(const Eigen::Vector2d& p_world) const;
  /// Axis-aligned bounds of the footprint: min (x, y) and max (x, y).
  std::pair<Eigen::Vector2d, Eigen::Vector2d> footprintBounds() const;
  /// Entry parameter t in [0, 1] where the segment a→b first meets the box, if it does.
  std::optional<double> segmentEntry(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
};

/// True when the footprints of two boxes overlap with more than `margin_m` of separation
/// violated (separating-axis test on rectangles, inflated by margin_m).
bool footprintsOverlap(const OrientedBox& a, const OrientedBox& b, double margin_m = 0.0);

/// True when two boxes overlap in 3-D (footprints overlap and z ranges intersect).
bool boxesOverlap(const OrientedBox& a, const OrientedBox& b, double margin_m = 0.0);

/// Signed area of a polygon (positive when counter-clockwise) [m^2].
double polygonArea(const std::vector<Eigen::Vector2d>& polygon);

/// Even-odd point-in-polygon test.
bool pointInPolygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

/// Distance from p to the segment a-b.
double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b);

/// Wraps an angle to (-pi, pi].
double wrapAngle(double angle_rad);

inline double degToRad(double deg) { return deg * M_PI / 180.0; }
inline double radToDeg(double rad) { return rad * 180.0 / M_PI; }

}  // namespace sonar::core
