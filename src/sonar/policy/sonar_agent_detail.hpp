#pragma once

// Small helpers shared by the SONAR agent's phase files; not part of the policy API.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "sonar/core/camera.hpp"
#include "sonar/core/geometry.hpp"

namespace sonar::policy::detail {

using Clock = std::chrono::steady_clock;

inline double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// Bearing of `p_m` from the pose, left of the heading positive [rad].
inline double bearingTo(const core::Pose2& pose, const Eigen::Vector2d& p_m) {
  const Eigen::Vector2d d = p_m - pose.position_m;
  return core::wrapAngle(std::atan2(d.y(), d.x()) - pose.yaw_rad);
}

inline double nearestDistance(const Eigen::Vector2d& p,
                              const std::vector<Eigen::Vector2d>& points) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& q : points) best = std::min(best, (p - q).norm());
  return best;
}

}  // namespace sonar::policy::detail
