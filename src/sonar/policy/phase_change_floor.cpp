// The change-floor phase (docs/agent.md, "Floors"): an exit to another floor, recognised from
// depth (floor_exits.hpp), is chosen like a frontier at its path cost plus a floor-change cost,
// approached on the map, then walked along the flight's axis with the maps held until the body
// stands level at another height; there the floor's maps are brought in (new or kept).

#include <algorithm>
#include <cmath>
#include <limits>

#include "sonar/core/geometry.hpp"
#include "sonar/policy/sonar_agent.hpp"
#include "sonar/policy/sonar_agent_detail.hpp"

namespace sonar::policy {

namespace {

constexpr float kUnreachable = std::numeric_limits<float>::infinity();

/// Path cost to `p_m` on `nav`, from the nearest free planning cell within 3 cells of it (an
/// entry point next to a flight's first step can fall in the obstacles' inflation).
float reachAt(const NavigationMap& nav, const std::vector<float>& reach,
              const Eigen::Vector2d& p_m) {
  const core::GridGeometry& g = nav.grid.geometry;
  const core::CellIndex c = nav.cell(p_m);
  float best = kUnreachable;
  double best_d = std::numeric_limits<double>::infinity();
  for (int r = c.row - 3; r <= c.row + 3; ++r) {
    for (int col = c.col - 3; col <= c.col + 3; ++col) {
      const core::CellIndex n{r, col};
      if (!g.contains(n) || nav.grid.blocked(n)) continue;
      const float d = reach[g.linear(n)];
      const double off = std::hypot(r - c.row, col - c.col);
      if (d < kUnreachable && off < best_d) {
        best_d = off;
        best = d;
      }
    }
  }
  return best;
}

}  // namespace

double SonarAgent::floorHeight() const { return floors_[floor_].elevation_m; }

std::optional<core::Action> SonarAgent::leaveFloor(const StepContext& ctx, float frontier_cost) {
  if (!floorsOn() || exit_) return std::nullopt;
  const FloorMemory& here = floors_[floor_];
  if (here.stairs.empty()) return std::nullopt;
  const FloorChangeConfig& c = config_.floors;
  std::optional<StairExit> best;
  float best_cost = kUnreachable;
  for (const StairExit& e : here.stairs.exits()) {
    if (detail::nearestDistance(e.entry_m, here.failed_exits_m) <= c.failed_exit_radius_m) continue;
    // Where it leads, if it was walked before: a floor already visited is returned to only
    // when this one has nothing left to explore, and never when that one had nothing either.
    int leads_to = -1;
    for (const auto& link : here.links) {
      if (core::pointSegmentDistance(e.entry_m, link.from_m, link.to_m) <= c.walked_flight_radius_m)
        leads_to = link.floor;
    }
    if (leads_to >= 0 && (floors_[leads_to].exhausted || frontier_cost < kUnreachable)) continue;
    const float d = reachAt(nav_, ctx.reach, e.entry_m);
    if (d < best_cost) {
      best_cost = d;
      best = e;
    }
  }
  // Path costs are in planning cells; exit_cost_m is in metres.
  const float exit_cost = static_cast<float>(c.exit_cost_m / nav_.grid.geometry.resolution());
  if (!best || !(best_cost + exit_cost < frontier_cost)) return std::nullopt;
  ExitState s;
  s.exit = *best;
  s.exhausted = !(frontier_cost < kUnreachable);
  s.chosen_step = s.best_step = step_;
  s.best_cost = best_cost;
  exit_ = s;
  explore_.goal.reset();
  return changeFloor(ctx);
}

std::optional<core::Action> SonarAgent::changeFloor(const StepContext& ctx) {
  if (!exit_) return std::nullopt;
  if (exit_->walking) return walkStairs(ctx);
  ExitState& e = *exit_;
  const Eigen::Vector2d& entry = e.exit.entry_m;
  if ((entry - ctx.pose.position_m).norm() <= config_.floors.entry_reached_m) {
    e.walking = true;
    e.walk_step = step_;
    e.start_height_m = e.last_height_m = ctx.obs.gps_height_m;
    e.left_floor = false;
    return walkStairs(ctx);
  }
  const float d = reachAt(nav_, ctx.reach, entry);
  if (d < e.best_cost - 0.5f) {
    e.best_cost = d;
    e.best_step = step_;
  }
  if (!(d < kUnreachable) || step_ - e.best_step >= config_.no_progress_steps) {
    failExit("not reached");
    return std::nullopt;
  }
  trace_.goal_m = entry;
  bool failed = false;
  const auto t0 = detail::Clock::now();
  const core::Action a = followPath(ctx.obs, ctx.pose, entry, &failed);
  trace_.planning_ms += detail::msSince(t0);
  if (failed) {
    failExit("no path");
    return std::nullopt;
  }
  return in(Phase::kChangeFloor, a);
}

std::optional<core::Action> SonarAgent::walkStairs(const StepContext& ctx) {
  ExitState& e = *exit_;
  const FloorChangeConfig& c = config_.floors;
  const double h = ctx.obs.gps_height_m;
  const double dz = h - e.start_height_m;
  if (std::abs(dz) > c.on_floor_m) e.left_floor = true;
  const bool stepped = last_action_ == core::Action::kMoveForward && !ctx.obs.collided;
  const bool level_step = stepped && std::abs(h - e.last_height_m) < 0.02;
  e.last_height_m = h;
  if (e.left_floor && level_step && std::abs(dz) >= c.arrival_rise_m) {
    arrive(ctx.pose);
    return std::nullopt;
  }
  if (e.returning && level_step && std::abs(dz) <= c.on_floor_m) {
    failExit("flight not finished");  // back where it started
    return std::nullopt;
  }
  // Walked a metre from the entry without leaving the floor: the flight may lie the other way
  // (an edge seen end-on gives the direction only up to its sign). Tried once.
  if (!e.left_floor && !e.flipped &&
      (ctx.pose.position_m - e.exit.entry_m).norm() > c.entry_reached_m + 1.0) {
    e.flipped = true;
    e.exit.direction = -e.exit.direction;
    e.searching = false;
  }
  if (!e.left_floor && step_ - e.walk_step >= c.leave_steps) {
    failExit("no flight");
    return std::nullopt;
  }
  if (step_ - e.walk_step >= c.max_walk_steps) {
    if (e.returning || !e.left_floor) {
      failExit("flight not finished");
      return std::nullopt;
    }
    // Stuck on the flight: walk it back rather than explore from a frozen map.
    e.returning = true;
    e.walk_step = step_;
    e.searching = false;
    e.heading_rad = core::wrapAngle(ctx.pose.yaw_rad + M_PI);
  }
  const auto turn_to = [&](double yaw) {
    const double d = core::wrapAngle(yaw - ctx.pose.yaw_rad);
    if (std::abs(d) > core::degToRad(config_.local_planner.turn_tolerance_deg))
      return in(Phase::kChangeFloor, d > 0.0 ? core::Action::kTurnLeft : core::Action::kTurnRight);
    return in(Phase::kChangeFloor, core::Action::kMoveForward);
  };
  // A bump (a side wall, a railing): headings around the one that bumped are tried in turn,
  // 30° either side, then 60° and 90°, until a step goes through.
  if (ctx.obs.collided && last_action_ == core::Action::kMoveForward) {
    if (!e.searching) {
      e.searching = true;
      e.bump_yaw_rad = ctx.pose.yaw_rad;
      e.tries = 0;
    }
    const int k = e.tries++ % 6;
    const double offset = (k / 2 + 1) * M_PI / 6 * (k % 2 == 0 ? 1.0 : -1.0);
    e.search_yaw_rad = core::wrapAngle(e.bump_yaw_rad + offset);
  } else if (stepped) {
    e.searching = false;
    // On the flight a step that went through sets the heading: the flight's walls keep the
    // body on it better than an axis estimated from afar.
    if (e.left_floor) e.heading_rad = ctx.pose.yaw_rad;
  }
  if (e.searching) return turn_to(e.search_yaw_rad);
  if (e.left_floor || e.returning) return turn_to(e.heading_rad);
  // Not on the flight yet: head for its axis a little ahead of the body.
  const Eigen::Vector2d& u = e.exit.direction;
  const double along = (ctx.pose.position_m - e.exit.entry_m).dot(u);
  const Eigen::Vector2d target = e.exit.entry_m + (std::max(along, 0.0) + c.lead_m) * u;
  trace_.goal_m = target;
  trace_.waypoint_m = target;
  return turn_to(ctx.pose.yaw_rad + detail::bearingTo(ctx.pose, target));
}

void SonarAgent::failExit(const char* why) {
  floors_[floor_].failed_exits_m.push_back(exit_->exit.entry_m);
  ++failed_exits_;
  ++reject_reasons_[std::string("exit ") + why];
  exit_.reset();
  local_.reset();
}

void SonarAgent::arrive(const core::Pose2& pose) {
  const FloorChangeConfig& c = config_.floors;
  const ExitState e = *exit_;
  exit_.reset();
  const double h = e.last_height_m;
  const int from = floor_;
  int to = -1;
  for (int k = 0; k < static_cast<int>(floors_.size()); ++k) {
    if (std::abs(floors_[k].elevation_m - h) <= c.same_floor_m) to = k;
  }
  if (to < 0) {
    floors_.emplace_back();
    floors_.back().elevation_m = h;
    floors_.back().stairs = StairMap(c.exits);
    to = static_cast<int>(floors_.size()) - 1;
    lookAround(config_.initial_spin_turns, core::Action::kTurnLeft);
  }
  floors_[from].exhausted = e.exhausted;
  floors_[from].links.push_back({e.exit.entry_m, pose.position_m, to});
  // The flight it came by is an exit back, known without a cue.
  StairExit back;
  back.entry_m = pose.position_m;
  back.direction = -e.exit.direction;
  back.up = !e.exit.up;
  floors_[to].stairs.addWalked(back);
  floors_[to].links.push_back({e.exit.entry_m, pose.position_m, from});
  ++floor_changes_;
  switchFloor(to);
}

void SonarAgent::switchFloor(int k) {
  FloorMemory& here = floors_[floor_];
  here.maps.emplace(std::move(builder_));
  here.visited_m = std::move(visited_m_);
  here.walked_m = std::move(walked_m_);
  here.rejected = std::move(rejected_);
  here.blacklist_m = std::move(explore_.blacklist_m);
  FloorMemory& there = floors_[k];
  if (there.maps) {
    builder_ = std::move(*there.maps);
    there.maps.reset();
    visited_m_ = std::move(there.visited_m);
    walked_m_ = std::move(there.walked_m);
    rejected_ = std::move(there.rejected);
    explore_.blacklist_m = std::move(there.blacklist_m);
  } else {
    builder_ = mapping::FusionMapBuilder(config_.map);
    builder_.reset(target_);
    visited_m_.clear();
    walked_m_.clear();
    rejected_.assign(static_cast<std::size_t>(builder_.maps().geometry.size()), 0);
    explore_.blacklist_m.clear();
  }
  floor_ = k;
  lock_ = {};
  explore_.goal.reset();
  end_ = {};
  last_choice_ = {};
  local_.reset();
  narrow_local_.reset();
  // The narrow-passage mode answers one floor's map running out of frontiers; another floor's
  // map starts on the usual grid and switches again if it runs out too.
  narrow_step_ = -1;
}

}  // namespace sonar::policy
