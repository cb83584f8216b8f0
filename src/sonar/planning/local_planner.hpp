#pragma once

#include <Eigen/Core>

#include "sonar/core/action.hpp"
#include "sonar/core/camera.hpp"
#include "sonar/core/image.hpp"

namespace sonar::planning {

/// What a local planner sees each step: the agent's pose and its waypoint in the map frame,
/// the current depth frame and whether the last forward step collided.
struct LocalPlannerInput {
  core::Pose2 pose;  ///< Map frame.
  Eigen::Vector2d waypoint_m = Eigen::Vector2d::Zero();
  const core::ImageF32* depth = nullptr;  ///< Planar depth [m]; may be null (no depth check).
  bool collided = false;
};

/// Turns a waypoint into one discrete action. The paper uses the learned iPlanner here
/// (§3.5); implementations of this interface stand in for it.
class LocalPlanner {
 public:
  virtual ~LocalPlanner() = default;
  virtual void reset() = 0;
  /// Never kStop: stopping is the policy's decision.
  virtual core::Action next(const LocalPlannerInput& input) = 0;
};

struct GreedyLocalPlannerConfig {
  core::CameraConfig camera;
  double turn_tolerance_deg = 15.0;  ///< Move forward when the waypoint is within this bearing.
  double step_m = 0.25;              ///< Forward step length.
  double body_radius_m = 0.18;
  double clearance_margin_m = 0.05;     ///< Extra clearance beyond the body for the depth check.
  double obstacle_min_height_m = 0.10;  ///< Depth points in this height band block the step
  double obstacle_max_height_m = 1.00;  ///< (the map builder's obstacle band).
  int depth_stride_px = 4;
  int min_blocking_points = 3;         ///< This many points in the swept corridor block the step.
  double escape_tolerance_deg = 60.0;  ///< After a block, step on when clear within this bearing.
  int max_escape_turns = 6;            ///< Turns in one escape before the normal rule resumes.
};

/// The documented substitute for iPlanner: turn toward the waypoint in 30° steps, then step
/// forward if the current depth shows the corridor the body sweeps clear. If it is blocked (or
/// the last step collided) it turns toward the waypoint's side until a heading within
/// escape_tolerance_deg of the waypoint is clear, then steps. After an escape that found no
/// such heading, a blocked step toward the waypoint is taken anyway unless the last step
/// collided: depth is clipped at its minimum range (0.5 m), so "blocked" means only "something
/// within 0.5 m ahead", and the map the path was planned on saw that place from farther away
/// (a bump costs a step, the simulator does not slide). Deterministic.
class GreedyLocalPlanner : public LocalPlanner {
 public:
  explicit GreedyLocalPlanner(const GreedyLocalPlannerConfig& config = {});
  void reset() override {
    escape_left_ = true;
    escape_turns_ = 0;
    failed_escapes_ = 0;
  }
  core::Action next(const LocalPlannerInput& input) override;

  /// Number of depth points inside the corridor the body sweeps on one forward step (public
  /// for tests).
  int blockingPoints(const core::ImageF32& depth) const;

 private:
  /// Mean free depth of the left and right image halves, to pick an escape side.
  bool leftIsFreer(const core::ImageF32& depth) const;

  GreedyLocalPlannerConfig config_;
  core::CameraIntrinsics k_;
  bool escape_left_ = true;
  int escape_turns_ = 0;    // > 0 while recovering from a blocked step
  int failed_escapes_ = 0;  // escapes in a row that ended without a step
};

}  // namespace sonar::planning
