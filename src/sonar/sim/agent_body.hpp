#pragma once

#include <optional>
#include <string_view>

#include "sonar/core/action.hpp"
#include "sonar/core/camera.hpp"
#include "sonar/sim/navigability.hpp"

namespace sonar::sim {

using core::Action;
using core::actionFromName;
using core::actionName;

struct AgentConfig {
  double forward_step_m = 0.25;  ///< MOVE_FORWARD distance [m].
  double turn_angle_deg = 30.0;  ///< TURN_LEFT / TURN_RIGHT angle [deg].
};

/// The agent's body: a cylinder moved by discrete actions on the house's walking layers. A
/// forward step whose end pose would not fit (CollisionWorld::stepLayer) leaves the body where
/// it was and reports a collision: no sliding. Its feet follow the surface of its layer (a floor,
/// or a flight's ramp), as Habitat snaps the agent to its navmesh. The heading is kept as start yaw
/// + an integer number of turns, so turning never drifts (12 turns of 30° give back the start
/// heading exactly).
class AgentBody {
 public:
  AgentBody(const CollisionWorld& world, const AgentConfig& config);

  /// Places the body with its feet at `height_m`; returns false (and keeps the old pose) when
  /// it does not fit there.
  bool reset(const core::Pose2& start, double height_m = 0.0);
  /// Applies one action; returns true when a forward step collided. STOP does nothing here.
  bool apply(Action action);

  core::Pose2 pose() const;
  const core::Pose2& start() const { return start_; }
  /// Walking layer (CollisionWorld numbering) and the height of the feet [m].
  int layer() const { return layer_; }
  double height() const { return world_->surfaceHeight(position_, layer_); }
  /// Heading relative to the start, wrapped to (-pi, pi] [rad] (Habitat's compass).
  double relativeYaw() const;

 private:
  const CollisionWorld* world_;
  AgentConfig config_;
  core::Pose2 start_;
  Eigen::Vector2d position_ = Eigen::Vector2d::Zero();
  int layer_ = 0;
  int turns_ = 0;             ///< Net left turns since the start, modulo turns_per_circle_.
  int turns_per_circle_ = 0;  ///< 360 / turn angle when that is an integer, else 0.
};

}  // namespace sonar::sim
