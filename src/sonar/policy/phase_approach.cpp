// The approach phase: a path to the nearest reachable point of the explored area to the lock,
// STOP in range while the target is in the frame; the lock is given up when it cannot be
// reached, makes no progress or takes too long.

#include <algorithm>
#include <cmath>
#include <limits>

#include "sonar/policy/sonar_agent.hpp"
#include "sonar/policy/sonar_agent_detail.hpp"

namespace sonar::policy {

using detail::Clock;
using detail::msSince;

namespace {

/// Calls visit(position, distance to `centre_m`, path cost) for every explored, unblocked cell of
/// the planning map within `radius_m` of `centre_m` (a square around it) that the agent can reach.
template <typename Visit>
void forReachableCellsNear(const NavigationMap& nav, const std::vector<float>& reach,
                           const Eigen::Vector2d& centre_m, double radius_m, Visit&& visit) {
  const auto& g = nav.grid.geometry;
  const core::CellIndex c = nav.cell(centre_m);
  const int radius = static_cast<int>(std::ceil(radius_m / g.resolution()));
  for (int r = c.row - radius; r <= c.row + radius; ++r) {
    for (int col = c.col - radius; col <= c.col + radius; ++col) {
      const core::CellIndex n{r, col};
      if (!g.contains(n) || !nav.explored(r, col) || nav.grid.blocked(n)) continue;
      const float cost = reach[g.linear(n)];
      if (!(cost < std::numeric_limits<float>::infinity())) continue;
      const Eigen::Vector2d p = g.position(n);
      visit(p, (p - centre_m).norm(), cost);
    }
  }
}

}  // namespace

std::optional<Eigen::Vector2d> SonarAgent::standoffGoal(const std::vector<float>& reach) const {
  // The reachable point of the explored area standoff_view_m (+- 0.1 m) from the lock centre
  // that is cheapest to walk to.
  const double lo = config_.standoff_view_m - 0.1, hi = config_.standoff_view_m + 0.1;
  float best = std::numeric_limits<float>::infinity();
  std::optional<Eigen::Vector2d> goal;
  forReachableCellsNear(nav_, reach, lock_.target->centre_m, hi,
                        [&](const Eigen::Vector2d& p, double d, float cost) {
                          if (d < lo || d > hi || !(cost < best)) return;
                          best = cost;
                          goal = p;
                        });
  return goal;
}

std::optional<Eigen::Vector2d> SonarAgent::lockGoal(const std::vector<float>& reach) const {
  if (lock_.standoff) return standoffGoal(reach);
  // Paper §3.4.6: the nearest navigable point of the explored area to the lock centre; with
  // the vertical view check, the nearest from which the lock's heights are in the frame, if one
  // lies within the closest point's range (else the nearest, as without).
  const double view_m = lockViewDistance();
  double best = std::numeric_limits<double>::infinity();
  double best_in_view = std::numeric_limits<double>::infinity();
  std::optional<Eigen::Vector2d> goal, goal_in_view;
  forReachableCellsNear(nav_, reach, lock_.target->centre_m, 3.0,
                        [&](const Eigen::Vector2d& p, double d, float) {
                          if (d < best) {
                            best = d;
                            goal = p;
                          }
                          if (d >= view_m && d < best_in_view) {
                            best_in_view = d;
                            goal_in_view = p;
                          }
                        });
  if (view_m > 0.0 && goal_in_view && best_in_view <= config_.closest_point_max_distance_m)
    return goal_in_view;
  return goal;
}

std::optional<core::Action> SonarAgent::approachLock(const StepContext& ctx) {
  const core::Pose2& pose = ctx.pose;
  const double distance = detail::nearestDistance(pose.position_m, lock_.target->cells_m);
  // Stop in range only while the target is in this very frame: then it is visible from here,
  // which is what makes a position a view point (close to a low or high object it is not).
  // (The FBE baseline stops in range without looking.)
  // A lock whose heights are in the frame only from farther than the stop range (a picture
  // high on a wall) is stopped at from as near as the frame shows it, within the view point
  // range.
  const double stop_m = std::max(
      config_.stop_distance_m, std::min(lockViewDistance(), config_.closest_point_max_distance_m));
  if (distance <= stop_m && (lock_.seen_now || firstDetectionTargeting())) {
    if (!vlmDoubtsLock(1)) return stop(Phase::kApproach, "target_reached");
    rejectLockByVlm();
    return std::nullopt;
  }
  const auto goal = lockGoal(ctx.reach);
  if (!goal) {
    // The map is rebuilt next step.
    if (approachOnNarrowMap()) return in(Phase::kRecover, core::Action::kTurnLeft);
    rejectLock("no reachable point near the lock");
    return std::nullopt;
  }
  // Progress is measured along the path (a detour may first lead away from the object).
  const float cost = ctx.reach[nav_.grid.geometry.linear(nav_.cell(*goal))];
  if (cost < lock_.best_cost - 1.0f) {
    lock_.best_cost = cost;
    lock_.best_step = step_;
  }
  if (step_ - lock_.best_step >= config_.no_progress_steps) {
    rejectLock("no progress toward the lock");
    return std::nullopt;
  }
  if (step_ - lock_.acquired_step >= config_.max_approach_steps) {
    rejectLock("approach took too long");
    return std::nullopt;
  }
  trace_.goal_m = *goal;
  if ((*goal - pose.position_m).norm() <= 1.5 * nav_.grid.geometry.resolution())
    return verifyFromClosestPoint(ctx, distance);
  bool failed = false;
  const auto t0 = Clock::now();
  const core::Action a = followPath(ctx.obs, pose, *goal, &failed);
  trace_.planning_ms += msSince(t0);
  if (failed) {
    rejectLock("no path to the lock");
    return std::nullopt;
  }
  return in(Phase::kApproach, a);
}

}  // namespace sonar::policy
