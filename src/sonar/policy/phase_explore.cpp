// The explore phase: a frontier goal (DAR's arg max, or the nearest for the frontier baseline),
// re-chosen when reached, stale, not approached for a while or at an interval, and followed
// along the A* path; goals that cannot be reached are blacklisted.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "sonar/policy/sonar_agent.hpp"
#include "sonar/policy/sonar_agent_detail.hpp"
#include "sonar/prediction/target_prediction_module.hpp"

namespace sonar::policy {

using detail::Clock;
using detail::msSince;

bool SonarAgent::goalIsStale() const {
  const auto& m = builder_.maps();
  const core::GridGeometry& g = m.geometry;
  const core::CellIndex c = g.index(explore_.goal->position_m);
  const int radius = static_cast<int>(std::ceil(config_.still_frontier_m / g.resolution()));
  for (int r = c.row - radius; r <= c.row + radius; ++r) {
    for (int col = c.col - radius; col <= c.col + radius; ++col) {
      if (g.contains({r, col}) && m.frontier(r, col)) return false;
    }
  }
  return true;
}

std::pair<int, core::Action> SonarAgent::lookAroundTurns(const core::Pose2& pose) const {
  constexpr int kSectors = 12;  // one per 30° turn
  if (!(config_.look_around_min_unseen_m2 > 0.0))
    return {config_.initial_spin_turns, core::Action::kTurnLeft};
  // The unseen floor in each sector (sector j faces yaw + 30° j), integrated along rays that end
  // at the first mapped obstacle: each sample at range t stands for t dθ dt of floor.
  const auto& m = builder_.maps();
  const core::GridGeometry& g = m.geometry;
  constexpr int kRays = 360;
  const double dtheta = 2.0 * M_PI / kRays, dt = 0.5 * g.resolution();
  std::array<double, kSectors> unseen{};
  for (int i = 0; i < kRays; ++i) {
    const double a = i * dtheta;
    const int sector = static_cast<int>(std::lround(a / (2.0 * M_PI / kSectors))) % kSectors;
    const Eigen::Vector2d dir(std::cos(pose.yaw_rad + a), std::sin(pose.yaw_rad + a));
    for (double t = dt; t <= config_.look_around_range_m; t += dt) {
      const core::CellIndex c = g.index(pose.position_m + t * dir);
      if (!g.contains(c) || m.obstacle(c.row, c.col)) break;
      if (!m.explored(c.row, c.col)) unseen[sector] += t * dtheta * dt;
    }
  }
  // The frame shows the sectors whose centres it spans (79°: 11, 0 and 1); turning k steps left
  // shows up to sector k + shown, k steps right down to 12 - shown - k.
  const int shown = static_cast<int>(std::floor(0.5 * config_.map.camera.hfov_deg / 30.0));
  int lo = kSectors, hi = -1;
  for (int j = shown + 1; j < kSectors - shown; ++j) {
    if (unseen[j] < config_.look_around_min_unseen_m2) continue;
    lo = std::min(lo, j);
    hi = std::max(hi, j);
  }
  if (hi < 0) return {0, core::Action::kTurnLeft};
  const int left = hi - shown, right = kSectors - shown - lo;
  return left <= right ? std::pair{left, core::Action::kTurnLeft}
                       : std::pair{right, core::Action::kTurnRight};
}

bool SonarAgent::chooseFrontier(const core::Pose2& pose, const std::vector<float>& reach,
                                const DarWeights& weights, const Eigen::Vector2d* incumbent) {
  const auto& maps = builder_.maps();
  const core::GridGeometry& g = maps.geometry;
  std::vector<core::CellIndex> candidates;
  std::vector<float> cost;
  for (const mapping::Frontier& f : builder_.frontiers()) {
    for (const core::CellIndex& c : f.cells) {
      const Eigen::Vector2d p = g.position(c);
      if ((p - pose.position_m).norm() <= config_.goal_reached_m) continue;
      const core::CellIndex n = nav_.cell(p);
      if (!nav_.grid.geometry.contains(n)) continue;
      const float d = reach[nav_.grid.geometry.linear(n)];
      if (!(d < std::numeric_limits<float>::infinity())) continue;
      if (detail::nearestDistance(p, explore_.blacklist_m) <= config_.blacklist_radius_m) continue;
      candidates.push_back(c);
      cost.push_back(d);
    }
  }
  if (candidates.empty()) {
    explore_.goal.reset();
    return false;
  }
  int best = 0;
  explore_.nearest_cost = *std::min_element(cost.begin(), cost.end());
  if (config_.exploration == Exploration::kNearestFrontier) {
    best = static_cast<int>(std::min_element(cost.begin(), cost.end()) - cost.begin());
  } else {
    auto t0 = Clock::now();
    std::vector<Eigen::Vector2d> predicted;
    if (config_.components.tpm)
      predicted.push_back(predictor_->predictTarget(
          maps, pose.position_m, target_, config_.tpm_ignores_rejected ? &rejected_ : nullptr));
    trace_.tpm_ms = msSince(t0);
    t0 = Clock::now();
    const auto [lo, hi] = builder_.touchedBounds();
    const mapping::FusionMaps::FloatLayer value =
        config_.components.vm ? builder_.smoothedValue()
                              : mapping::FusionMaps::FloatLayer::Zero(g.rows(), g.cols());
    // The path costs in metres (the planner's are in planning cells).
    std::vector<float> cost_m(cost.size());
    for (std::size_t i = 0; i < cost.size(); ++i)
      cost_m[i] = cost[i] * static_cast<float>(nav_.grid.geometry.resolution());
    std::optional<PredictedDistances> along_paths;
    if (config_.dar.geodesic_distance && !predicted.empty()) {
      std::vector<Eigen::Vector2d> cells_m;
      cells_m.reserve(candidates.size());
      for (const core::CellIndex& c : candidates) cells_m.push_back(g.position(c));
      along_paths = pathDistancesFrom(nav_, predicted.front(), cells_m);
    }
    last_choice_ = {};
    last_choice_.step = step_;
    last_choice_.weights = weights;
    last_choice_.sci = trace_.map.sci;
    last_choice_.scores = dar_.score(g, candidates, predicted, value, lo, hi, weights, cost_m,
                                     along_paths ? &*along_paths : nullptr);
    // Eq. (arg max); among equal scores (a flat value map early on) the cheaper path. The
    // current goal's cells carry the re-choice margin.
    const auto score = [&](int i) {
      const bool held = incumbent != nullptr && (g.position(candidates[i]) - *incumbent).norm() <=
                                                    config_.blacklist_radius_m;
      return last_choice_.scores[i].dar + (held ? config_.rechoose_margin : 0.0);
    };
    for (int i = 1; i < static_cast<int>(candidates.size()); ++i) {
      const double a = score(i), b = score(best);
      if (a > b + 1e-9 || (std::abs(a - b) <= 1e-9 && cost[i] < cost[best])) best = i;
    }
    last_choice_.predicted_m = std::move(predicted);
    last_choice_.chosen = best;
    trace_.dar_ms = msSince(t0);
  }
  Goal goal;
  goal.position_m = g.position(candidates[best]);
  goal.chosen_step = step_;
  goal.best_cost = cost[best];
  goal.best_cost_step = step_;
  goal.weights = weights;
  // The same goal again (the interval re-choice keeps landing there): its progress clock and
  // failures carry over, or an agent that cannot get closer would never give it up.
  std::optional<Goal>& current = explore_.goal;
  if (current && (current->position_m - goal.position_m).norm() <= config_.blacklist_radius_m) {
    goal.best_cost = std::min(goal.best_cost, current->best_cost);
    goal.best_cost_step = current->best_cost_step;
    goal.failures = current->failures;
  }
  current = goal;
  ++frontier_choices_;
  return true;
}

std::optional<core::Action> SonarAgent::explore(const StepContext& ctx) {
  const core::Pose2& pose = ctx.pose;
  std::optional<Goal>& goal = explore_.goal;
  auto t0 = Clock::now();
  bool rechoose = !goal.has_value();
  DarWeights weights = trace_.weights;
  std::optional<Eigen::Vector2d> incumbent;  // the goal an interval re-choice may keep
  if (goal) {
    const core::CellIndex gc = nav_.cell(goal->position_m);
    const float d = nav_.grid.geometry.contains(gc) ? ctx.reach[nav_.grid.geometry.linear(gc)]
                                                    : std::numeric_limits<float>::infinity();
    if (d < goal->best_cost - 1.0f) {
      goal->best_cost = d;
      goal->best_cost_step = step_;
    }
    const bool no_progress = step_ - goal->best_cost_step >= config_.no_progress_steps;
    if (no_progress) {
      explore_.blacklist_m.push_back(goal->position_m);
      ++blacklisted_;
    }
    const bool reached =
        (goal->position_m - pose.position_m).norm() <= config_.goal_reached_m || goalIsStale();
    if (reached && config_.look_around_every_m > 0.0 &&
        walked_since_look_m_ >= config_.look_around_every_m) {
      // At the edge of what it has seen, after a walk: a turn in place shows the sides and the
      // back before the next choice (the first turn is this step's).
      const auto [turns, direction] = lookAroundTurns(pose);
      lookAround(turns, direction);  // none at all (0 turns) still restarts the odometer
      if (turns > 0) {
        goal.reset();
        trace_.planning_ms += msSince(t0);
        return in(Phase::kLookAround, direction);
      }
    }
    const bool done = no_progress || reached;
    rechoose = done || step_ - goal->chosen_step >= config_.rechoose_interval_steps;
    if (!done && config_.rechoose_keeps_weights) weights = goal->weights;
    if (rechoose && !done && config_.rechoose_margin != 0.0) incumbent = goal->position_m;
  }
  trace_.planning_ms += msSince(t0);
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (rechoose) {
      if (!chooseFrontier(pose, ctx.reach, weights, incumbent ? &*incumbent : nullptr)) break;
      // A fresh choice: an exit to another floor may be cheaper (phase_change_floor.cpp).
      if (const auto action = leaveFloor(
              ctx, config_.floors.exit_against_nearest ? explore_.nearest_cost : goal->best_cost))
        return action;
      // An exit chosen and given up at once (no path after all) took the goal with it.
      if (!goal) continue;
    }
    rechoose = true;
    weights = trace_.weights;  // a goal that cannot be planned to is replaced from this frame
    incumbent.reset();
    trace_.goal_m = goal->position_m;
    bool failed = false;
    t0 = Clock::now();
    const core::Action a = followPath(ctx.obs, pose, goal->position_m, &failed);
    trace_.planning_ms += msSince(t0);
    if (!failed) {
      end_.no_frontier_steps = 0;
      return in(Phase::kExplore, a);
    }
    if (++goal->failures >= config_.goal_failures_to_blacklist) {
      explore_.blacklist_m.push_back(goal->position_m);
      ++blacklisted_;
    }
  }
  goal.reset();
  return std::nullopt;
}

}  // namespace sonar::policy
