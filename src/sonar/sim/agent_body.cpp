#include "sonar/sim/agent_body.hpp"

#include <cmath>

#include "sonar/core/geometry.hpp"

namespace sonar::sim {

AgentBody::AgentBody(const CollisionWorld& world, const AgentConfig& config)
    : world_(&world), config_(config) {
  const double per_circle = 360.0 / config.turn_angle_deg;
  if (std::abs(per_circle - std::round(per_circle)) < 1e-9) {
    turns_per_circle_ = static_cast<int>(std::round(per_circle));
  }
}

bool AgentBody::reset(const core::Pose2& start, double height_m) {
  const int layer = world_->layerAt(start.position_m, height_m);
  if (layer < 0) return false;
  layer_ = layer;
  start_ = start;
  start_.yaw_rad = core::wrapAngle(start.yaw_rad);
  position_ = start.position_m;
  turns_ = 0;
  return true;
}

double AgentBody::relativeYaw() const {
  return core::wrapAngle(turns_ * core::degToRad(config_.turn_angle_deg));
}

core::Pose2 AgentBody::pose() const {
  core::Pose2 p;
  p.position_m = position_;
  p.yaw_rad = turns_ == 0 ? start_.yaw_rad : core::wrapAngle(start_.yaw_rad + relativeYaw());
  return p;
}

bool AgentBody::apply(Action action) {
  switch (action) {
    case Action::kStop:
      return false;
    case Action::kTurnLeft:
    case Action::kTurnRight: {
      turns_ += action == Action::kTurnLeft ? 1 : -1;
      if (turns_per_circle_ > 0)
        turns_ = ((turns_ % turns_per_circle_) + turns_per_circle_) % turns_per_circle_;
      if (turns_per_circle_ > 0 && turns_ > turns_per_circle_ / 2) turns_ -= turns_per_circle_;
      return false;
    }
    case Action::kMoveForward: {
      const double yaw = pose().yaw_rad;
      const Eigen::Vector2d end =
          position_ + config_.forward_step_m * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
      // The end pose decides (Habitat without sliding); the midpoint is checked too so a
      // step can never hop over a thin obstacle.
      const int layer = world_->stepLayer(layer_, position_, end);
      if (layer < 0) return true;
      position_ = end;
      layer_ = layer;
      return false;
    }
  }
  return false;
}

}  // namespace sonar::sim
