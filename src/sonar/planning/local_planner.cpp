#include "sonar/planning/local_planner.hpp"

#include <algorithm>
#include <cmath>

#include "sonar/core/geometry.hpp"

namespace sonar::planning {

GreedyLocalPlanner::GreedyLocalPlanner(const GreedyLocalPlannerConfig& config)
    : config_(config), k_(core::CameraIntrinsics::fromConfig(config.camera)) {}

int GreedyLocalPlanner::blockingPoints(const core::ImageF32& depth) const {
  // The body sweeps a rectangle: ahead up to step + radius + margin, sideways +-(radius +
  // margin). Anything nearer than the minimum range reads as that range, so the reach is at
  // least the minimum range.
  const double reach_m =
      std::max(config_.step_m + config_.body_radius_m + config_.clearance_margin_m,
               config_.camera.min_depth_m + 1e-3);
  const double half_width_m = config_.body_radius_m + config_.clearance_margin_m;
  const int stride = std::max(1, config_.depth_stride_px);
  int count = 0;
  for (int row = 0; row < depth.height; row += stride) {
    for (int col = 0; col < depth.width; col += stride) {
      const double z = depth.at(row, col);
      if (!(z > 0.0) || z > reach_m) continue;
      const Eigen::Vector3d ray = k_.ray(row, col);
      const double lateral = ray.x() * z;
      const double height = config_.camera.height_m - ray.y() * z;
      if (std::abs(lateral) <= half_width_m && height >= config_.obstacle_min_height_m &&
          height <= config_.obstacle_max_height_m) {
        ++count;
      }
    }
  }
  return count;
}

bool GreedyLocalPlanner::leftIsFreer(const core::ImageF32& depth) const {
  double left = 0.0, right = 0.0;
  for (int row = depth.height / 4; row < 3 * depth.height / 4; row += 8) {
    for (int col = 0; col < depth.width; col += 8) {
      (col < depth.width / 2 ? left : right) += depth.at(row, col);
    }
  }
  return left >= right;
}

core::Action GreedyLocalPlanner::next(const LocalPlannerInput& in) {
  const Eigen::Vector2d d = in.waypoint_m - in.pose.position_m;
  const double bearing = core::wrapAngle(std::atan2(d.y(), d.x()) - in.pose.yaw_rad);
  const bool clear = in.depth == nullptr || blockingPoints(*in.depth) < config_.min_blocking_points;
  const auto escape = escape_left_ ? core::Action::kTurnLeft : core::Action::kTurnRight;
  if (escape_turns_ > 0) {
    // Recovering from a blocked step: take the first clear heading that still leads roughly
    // toward the waypoint, turning the same way until then (at most half a turn).
    if (clear && !in.collided &&
        std::abs(bearing) <= core::degToRad(config_.escape_tolerance_deg)) {
      escape_turns_ = failed_escapes_ = 0;
      return core::Action::kMoveForward;
    }
    if (escape_turns_ < config_.max_escape_turns) {
      ++escape_turns_;
      return escape;
    }
    escape_turns_ = 0;
    ++failed_escapes_;
  }
  if (std::abs(bearing) > core::degToRad(config_.turn_tolerance_deg))
    return bearing > 0.0 ? core::Action::kTurnLeft : core::Action::kTurnRight;
  // Blocked but the last escape found nothing: trust the map (see the class comment).
  if (!in.collided && (clear || failed_escapes_ > 0)) {
    failed_escapes_ = 0;
    return core::Action::kMoveForward;
  }
  // Facing the waypoint but the step is not free: turn to the waypoint's side (or, straight
  // ahead, the side with more free depth).
  if (std::abs(bearing) > 1e-3) {
    escape_left_ = bearing > 0.0;
  } else if (in.depth != nullptr) {
    escape_left_ = leftIsFreer(*in.depth);
  }
  escape_turns_ = 1;
  return escape_left_ ? core::Action::kTurnLeft : core::Action::kTurnRight;
}

}  // namespace sonar::planning
