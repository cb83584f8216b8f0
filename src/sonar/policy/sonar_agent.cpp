#include "sonar/policy/sonar_agent.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "sonar/core/categories.hpp"
#include "sonar/core/geometry.hpp"
#include "sonar/core/rng.hpp"
#include "sonar/prediction/target_prediction_module.hpp"

namespace sonar::policy {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double bearingTo(const core::Pose2& pose, const Eigen::Vector2d& p_m) {
  const Eigen::Vector2d d = p_m - pose.position_m;
  return core::wrapAngle(std::atan2(d.y(), d.x()) - pose.yaw_rad);
}

planning::GreedyLocalPlannerConfig narrowLocalPlanner(const SonarAgentConfig& c) {
  planning::GreedyLocalPlannerConfig out = c.local_planner;
  out.clearance_margin_m = c.narrow.clearance_margin_m;
  return out;
}

double nearestDistance(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& points) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& q : points) best = std::min(best, (p - q).norm());
  return best;
}

}  // namespace

SonarAgent::SonarAgent(const SonarAgentConfig& config,
                       std::unique_ptr<perception::Detector> detector,
                       std::unique_ptr<perception::VlmScorer> vlm,
                       std::shared_ptr<const prediction::TargetPredictor> predictor)
    : config_(config),
      detector_(std::move(detector)),
      vlm_(std::move(vlm)),
      predictor_(std::move(predictor)),
      builder_(config.map),
      locker_(config.lock, config.components),
      dar_(config.dar),
      local_(config.local_planner),
      narrow_local_(narrowLocalPlanner(config)),
      narrow_navigation_(config.navigation) {
  narrow_navigation_.cells_per_planning_cell = config.narrow.cells_per_planning_cell;
  assert(detector_ && vlm_);
  assert(predictor_ || !config_.components.tpm || config_.exploration != Exploration::kDar);
}

SonarAgent::~SonarAgent() = default;

std::string SonarAgent::name() const {
  return config_.exploration == Exploration::kNearestFrontier ? "frontier" : "sonar";
}

void SonarAgent::reset(int goal_category, std::uint64_t seed) {
  target_ = goal_category;
  step_ = 0;
  detector_->reset(core::mixSeed(seed, 1));
  vlm_->reset(core::mixSeed(seed, 2));
  builder_.reset(goal_category);
  local_.reset();
  narrow_local_.reset();
  narrow_step_ = -1;
  narrow_lock_ = false;
  narrow_lock_approaches_ = 0;
  trace_ = {};
  last_choice_ = {};
  last_detection_ = {};
  nav_ = {};
  visited_m_.clear();
  goal_.reset();
  blacklist_m_.clear();
  lock_.reset();
  lock_confirmed_ = false;
  lock_misses_ = 0;
  rejected_.assign(static_cast<std::size_t>(builder_.maps().geometry.size()), 0);
  no_frontier_steps_ = 0;
  second_chance_used_ = false;
  locks_ = endgame_locks_ = false_locks_ = frontier_choices_ = plan_failures_ = blacklisted_ = 0;
  first_lock_step_ = -1;
  perception_failures_ = 0;
  sci_sum_ = 0.0;
  reject_reasons_.clear();
  stop_reason_.clear();
}

nlohmann::json SonarAgent::episodeInfo() const {
  return {{"locks", locks_},
          {"endgame_locks", endgame_locks_},
          {"false_locks", false_locks_},
          {"first_lock_step", first_lock_step_},
          {"frontier_choices", frontier_choices_},
          {"plan_failures", plan_failures_},
          {"blacklisted_goals", blacklisted_},
          {"narrow_passage_step", narrow_step_},
          {"narrow_lock_approaches", narrow_lock_approaches_},
          {"sci_mean", step_ > 0 ? sci_sum_ / step_ : 0.0},
          {"perception_failures", perception_failures_},
          {"lock_rejections", reject_reasons_},
          {"stop_reason", stop_reason_}};
}

core::Action SonarAgent::act(const core::Observation& obs) {
  trace_ = {};
  const core::Pose2 pose = mapping::FusionMapBuilder::agentPose(obs);
  visited_m_.push_back(pose.position_m);

  auto t0 = Clock::now();
  last_detection_ = detector_->detect(obs, core::allLabelIds());
  const perception::DetectionResult& det = last_detection_;
  if (det.status != core::PerceptionStatus::kOk) ++perception_failures_;
  // Without the value map nothing reads V, so the VLM is not asked. A missing score is 0, which
  // leaves V unchanged (Eq. V-update with S = 0).
  double score = 0.0;
  bool vlm_failed = false;
  if (config_.components.vm && config_.exploration == Exploration::kDar) {
    const perception::VlmResult r = vlm_->score(obs, target_);
    if (r.status == core::PerceptionStatus::kOk) {
      score = r.score;
    } else {
      ++perception_failures_;
      vlm_failed = true;
    }
  }
  trace_.perception_ms = msSince(t0);

  t0 = Clock::now();
  trace_.map = builder_.update(obs, det.detections, score);
  trace_.mapping_ms = msSince(t0);
  sci_sum_ += trace_.map.sci;
  trace_.weights = darWeights(trace_.map.sci, config_.components);
  // Degraded mode: without this frame's VLM score, DAR trusts the TPM alone (when it has one).
  if (vlm_failed && config_.components.tpm) trace_.weights = {1.0, 0.0};

  const core::Action action = decide(obs, det);
  trace_.action = action;
  trace_.locked = lock_.has_value();
  trace_.lock_confirmed = lock_confirmed_;
  trace_.lock = lock_;
  ++step_;
  return action;
}

core::Action SonarAgent::stop(const std::string& reason) {
  stop_reason_ = reason;
  return core::Action::kStop;
}

void SonarAgent::rejectLock(const char* why) {
  ++reject_reasons_[why];
  const core::GridGeometry& g = builder_.maps().geometry;
  const int radius = static_cast<int>(std::ceil(config_.reject_radius_m / g.resolution()));
  const core::CellIndex c = g.index(lock_->centre_m);
  for (int r = c.row - radius; r <= c.row + radius; ++r) {
    for (int col = c.col - radius; col <= c.col + radius; ++col) {
      if (!g.contains({r, col})) continue;
      if ((g.position({r, col}) - lock_->centre_m).norm() <= config_.reject_radius_m)
        rejected_[g.linear({r, col})] = 1;
    }
  }
  ++false_locks_;
  lock_.reset();
  narrow_lock_ = false;
  lock_confirmed_ = false;
  lock_misses_ = 0;
  goal_.reset();
}

void SonarAgent::adoptLock(TargetLock found) {
  const bool moved = !lock_ || (found.centre_m - lock_->centre_m).norm() > 1.0;
  if (!lock_) {
    ++locks_;
    lock_step_ = step_;
    if (first_lock_step_ < 0) first_lock_step_ = step_;
    goal_.reset();
  }
  if (moved) {
    narrow_lock_ = false;
    lock_confirmed_ = false;
    lock_misses_ = 0;
    lock_best_cost_ = std::numeric_limits<float>::infinity();
    lock_best_step_ = step_;
  }
  lock_ = std::move(found);
}

void SonarAgent::updateLock(const core::Observation& obs, const perception::DetectionResult& det,
                            const core::Pose2& pose) {
  lock_seen_now_ = false;
  const auto [lo, hi] = builder_.touchedBounds();
  if (auto found = locker_.find(builder_.maps(), target_, lo, hi, rejected_))
    adoptLock(std::move(*found));
  if (!lock_) return;

  // Verification: near the lock, the target must show up in the frame where the lock is.
  const double distance = (lock_->centre_m - pose.position_m).norm();
  if (distance > config_.verify_distance_m) return;
  const auto k = core::CameraIntrinsics::fromConfig(config_.map.camera);
  const double bearing = bearingTo(pose, lock_->centre_m);
  const double tolerance = core::degToRad(config_.verify_bearing_deg);
  for (const core::Detection& d : det.detections) {
    if (d.label != target_ || d.confidence < config_.verify_confidence) continue;
    // Bearings of the box edges (left of the image centre is positive).
    const double left = std::atan((k.cx - d.box.x0) / k.fx);
    const double right = std::atan((k.cx - d.box.x1) / k.fx);
    if (bearing <= left + tolerance && bearing >= right - tolerance) {
      lock_confirmed_ = true;
      lock_seen_now_ = true;
      lock_misses_ = 0;
      return;
    }
  }
  if (lock_confirmed_ || distance < config_.verify_min_distance_m) return;
  const double half_fov = 0.5 * core::degToRad(config_.map.camera.hfov_deg) - tolerance / 2;
  if (std::abs(bearing) > half_fov || obs.depth.empty()) return;
  // Counts as a miss only if the line of sight to the lock is open: the depth column toward
  // it reaches at least as far as the lock (less a margin).
  const int col =
      std::clamp(static_cast<int>(k.cx - k.fx * std::tan(bearing)), 0, obs.depth.width - 1);
  float reach = 0.0f;
  for (int row = 0; row < obs.depth.height; row += 4)
    reach = std::max(reach, obs.depth.at(row, col));
  if (reach + 0.3 < distance * std::cos(bearing)) return;
  if (++lock_misses_ >= config_.false_lock_misses) rejectLock("not seen when approached");
}

std::optional<Eigen::Vector2d> SonarAgent::lockGoal(const std::vector<float>& reach) const {
  // Paper §3.4.6: the nearest navigable point of the explored area to the lock centre.
  const auto& g = nav_.grid.geometry;
  const core::CellIndex c = nav_.cell(lock_->centre_m);
  const int radius = static_cast<int>(std::ceil(3.0 / g.resolution()));
  double best = std::numeric_limits<double>::infinity();
  std::optional<Eigen::Vector2d> goal;
  for (int r = c.row - radius; r <= c.row + radius; ++r) {
    for (int col = c.col - radius; col <= c.col + radius; ++col) {
      const core::CellIndex n{r, col};
      if (!g.contains(n) || !nav_.explored(r, col) || nav_.grid.blocked(n)) continue;
      if (!(reach[g.linear(n)] < std::numeric_limits<float>::infinity())) continue;
      const double d = (g.position(n) - lock_->centre_m).norm();
      if (d < best) {
        best = d;
        goal = g.position(n);
      }
    }
  }
  return goal;
}

bool SonarAgent::goalIsStale() const {
  const auto& m = builder_.maps();
  const core::GridGeometry& g = m.geometry;
  const core::CellIndex c = g.index(goal_->position_m);
  const int radius = static_cast<int>(std::ceil(config_.still_frontier_m / g.resolution()));
  for (int r = c.row - radius; r <= c.row + radius; ++r) {
    for (int col = c.col - radius; col <= c.col + radius; ++col) {
      if (g.contains({r, col}) && m.frontier(r, col)) return false;
    }
  }
  return true;
}

bool SonarAgent::chooseFrontier(const core::Pose2& pose, const std::vector<float>& reach,
                                const DarWeights& weights) {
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
      if (nearestDistance(p, blacklist_m_) <= config_.blacklist_radius_m) continue;
      candidates.push_back(c);
      cost.push_back(d);
    }
  }
  if (candidates.empty()) {
    goal_.reset();
    return false;
  }
  int best = 0;
  if (config_.exploration == Exploration::kNearestFrontier) {
    best = static_cast<int>(std::min_element(cost.begin(), cost.end()) - cost.begin());
  } else {
    auto t0 = Clock::now();
    std::vector<Eigen::Vector2d> predicted;
    if (config_.components.tpm)
      predicted.push_back(predictor_->predictTarget(maps, pose.position_m, target_));
    trace_.tpm_ms = msSince(t0);
    t0 = Clock::now();
    const auto [lo, hi] = builder_.touchedBounds();
    const mapping::FusionMaps::FloatLayer value =
        config_.components.vm ? builder_.smoothedValue()
                              : mapping::FusionMaps::FloatLayer::Zero(g.rows(), g.cols());
    last_choice_ = {};
    last_choice_.step = step_;
    last_choice_.weights = weights;
    last_choice_.sci = trace_.map.sci;
    last_choice_.scores = dar_.score(g, candidates, predicted, value, lo, hi, weights);
    // Eq. (arg max); among equal scores (a flat value map early on) the cheaper path.
    for (int i = 1; i < static_cast<int>(candidates.size()); ++i) {
      const double a = last_choice_.scores[i].dar, b = last_choice_.scores[best].dar;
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
  if (goal_ && (goal_->position_m - goal.position_m).norm() <= config_.blacklist_radius_m) {
    goal.best_cost = std::min(goal.best_cost, goal_->best_cost);
    goal.best_cost_step = goal_->best_cost_step;
    goal.failures = goal_->failures;
  }
  goal_ = goal;
  ++frontier_choices_;
  return true;
}

core::Action SonarAgent::followPath(const core::Observation& obs, const core::Pose2& pose,
                                    const Eigen::Vector2d& goal_m, bool* failed) {
  const auto& g = nav_.grid.geometry;
  const core::CellIndex start = nav_.cell(pose.position_m);
  core::CellIndex goal = nav_.cell(goal_m);
  // A goal that new obstacles have just covered moves to the nearest free cell close by.
  if (nav_.grid.blocked(goal)) {
    double best = std::numeric_limits<double>::infinity();
    const core::CellIndex c = goal;
    for (int r = c.row - 3; r <= c.row + 3; ++r) {
      for (int col = c.col - 3; col <= c.col + 3; ++col) {
        const core::CellIndex n{r, col};
        const double d = std::hypot(r - c.row, col - c.col);
        if (!nav_.grid.blocked(n) && d < best) {
          best = d;
          goal = n;
        }
      }
    }
  }
  const planning::PlanResult plan = planning::planAStar(nav_.grid, start, goal);
  if (plan.status != planning::PlanStatus::kOk) {
    ++plan_failures_;
    *failed = true;
    return core::Action::kTurnLeft;
  }
  *failed = false;
  for (const auto& c : plan.path) trace_.path_m.push_back(g.position(c));
  const core::CellIndex wp =
      planning::waypointAlong(nav_.grid, plan.path, config_.waypoint_distance_m);
  const Eigen::Vector2d wp_m = plan.path.size() > 1 ? g.position(wp) : goal_m;
  trace_.waypoint_m = wp_m;
  planning::LocalPlannerInput in;
  in.pose = pose;
  in.waypoint_m = wp_m;
  in.depth = obs.depth.empty() ? nullptr : &obs.depth;
  in.collided = obs.collided;
  return narrow() ? narrow_local_.next(in) : local_.next(in);
}

bool SonarAgent::approachOnNarrowMap() {
  if (narrow() || !config_.narrow.enabled) return false;
  narrow_lock_ = true;
  ++narrow_lock_approaches_;
  lock_best_cost_ = std::numeric_limits<float>::infinity();  // path costs of another map
  lock_best_step_ = step_;
  return true;
}

const NavigationMapConfig& SonarAgent::navigationConfig() const {
  return narrow() ? narrow_navigation_ : config_.navigation;
}

std::optional<core::Action> SonarAgent::approachLock(const core::Observation& obs,
                                                     const core::Pose2& pose,
                                                     const std::vector<float>& reach) {
  const double distance = nearestDistance(pose.position_m, lock_->cells_m);
  // Stop in range only while the target is in this very frame: then it is visible from here,
  // which is what makes a position a view point (close to a low or high object it is not).
  if (distance <= config_.stop_distance_m && lock_seen_now_) return stop("target_reached");
  const auto goal = lockGoal(reach);
  if (!goal) {
    if (approachOnNarrowMap()) return core::Action::kTurnLeft;  // the map is rebuilt next step
    rejectLock("no reachable point near the lock");
    return std::nullopt;
  }
  // Progress is measured along the path (a detour may first lead away from the object).
  const float cost = reach[nav_.grid.geometry.linear(nav_.cell(*goal))];
  if (cost < lock_best_cost_ - 1.0f) {
    lock_best_cost_ = cost;
    lock_best_step_ = step_;
  }
  if (step_ - lock_best_step_ >= config_.no_progress_steps) {
    rejectLock("no progress toward the lock");
    return std::nullopt;
  }
  if (step_ - lock_step_ >= config_.max_approach_steps) {
    rejectLock("approach took too long");
    return std::nullopt;
  }
  trace_.goal_m = *goal;
  if ((*goal - pose.position_m).norm() <= 1.5 * nav_.grid.geometry.resolution()) {
    // As close as the map lets the body get: stop on a confirmed lock in view if that is near
    // enough to be a view point, else face the lock so that verification decides.
    const double bearing = bearingTo(pose, lock_->centre_m);
    const core::Action face = bearing > 0.0 ? core::Action::kTurnLeft : core::Action::kTurnRight;
    if (distance > config_.closest_point_max_distance_m) {
      if (approachOnNarrowMap()) return face;  // the finer map is built next step
      rejectLock("no navigable point near enough");
      return std::nullopt;
    }
    if (lock_seen_now_) return stop("closest_reachable_point");
    if (std::abs(bearing) < 0.5 * core::degToRad(config_.map.camera.hfov_deg) &&
        ++lock_misses_ >= config_.false_lock_misses) {
      // Facing it from here and not seeing it: no view point here, or no object.
      rejectLock("not visible from the closest point");
      return std::nullopt;
    }
    return face;
  }
  bool failed = false;
  const auto t0 = Clock::now();
  const core::Action a = followPath(obs, pose, *goal, &failed);
  trace_.planning_ms += msSince(t0);
  if (failed) {
    rejectLock("no path to the lock");
    return std::nullopt;
  }
  return a;
}

core::Action SonarAgent::decide(const core::Observation& obs,
                                const perception::DetectionResult& det) {
  const core::Pose2 pose = mapping::FusionMapBuilder::agentPose(obs);
  auto t0 = Clock::now();
  nav_ = buildNavigationMap(builder_, visited_m_, navigationConfig());
  const core::CellIndex agent_cell = nav_.cell(pose.position_m);
  const std::vector<float> reach = planning::costField(nav_.grid, agent_cell);
  trace_.planning_ms += msSince(t0);
  if (reach.empty()) return core::Action::kTurnLeft;  // cannot happen: the agent's cell is free

  updateLock(obs, det, pose);
  if (lock_) {
    if (const auto action = approachLock(obs, pose, reach)) return *action;
  }

  if (step_ < config_.initial_spin_turns) return core::Action::kTurnLeft;

  t0 = Clock::now();
  bool rechoose = !goal_.has_value();
  DarWeights weights = trace_.weights;
  if (goal_) {
    const core::CellIndex gc = nav_.cell(goal_->position_m);
    const float d = nav_.grid.geometry.contains(gc) ? reach[nav_.grid.geometry.linear(gc)]
                                                    : std::numeric_limits<float>::infinity();
    if (d < goal_->best_cost - 1.0f) {
      goal_->best_cost = d;
      goal_->best_cost_step = step_;
    }
    const bool no_progress = step_ - goal_->best_cost_step >= config_.no_progress_steps;
    if (no_progress) {
      blacklist_m_.push_back(goal_->position_m);
      ++blacklisted_;
    }
    const bool done = no_progress ||
                      (goal_->position_m - pose.position_m).norm() <= config_.goal_reached_m ||
                      goalIsStale();
    rechoose = done || step_ - goal_->chosen_step >= config_.rechoose_interval_steps;
    if (!done && config_.rechoose_keeps_weights) weights = goal_->weights;
  }
  trace_.planning_ms += msSince(t0);
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (rechoose && !chooseFrontier(pose, reach, weights)) break;
    rechoose = true;
    weights = trace_.weights;  // a goal that cannot be planned to is replaced from this frame
    trace_.goal_m = goal_->position_m;
    bool failed = false;
    t0 = Clock::now();
    const core::Action a = followPath(obs, pose, goal_->position_m, &failed);
    trace_.planning_ms += msSince(t0);
    if (!failed) {
      no_frontier_steps_ = 0;
      return a;
    }
    if (++goal_->failures >= config_.goal_failures_to_blacklist) {
      blacklist_m_.push_back(goal_->position_m);
      ++blacklisted_;
    }
  }
  goal_.reset();
  // Nothing reachable on the usual map: plan on the narrow-passage map from the next step (the
  // turn in place below is what the agent does meanwhile anyway).
  if (!narrow() && config_.narrow.enabled) {
    narrow_step_ = step_;
    no_frontier_steps_ = 0;
    return core::Action::kTurnLeft;
  }
  // Nothing left to explore: locks found false get one more chance (verification can err).
  if (!second_chance_used_ && false_locks_ > 0) {
    second_chance_used_ = true;
    std::fill(rejected_.begin(), rejected_.end(), 0);
  }
  // Nor any lock: the best remaining evidence of the target, below the lock threshold, is
  // approached and verified like a lock (a stop still needs the target in the frame there).
  if (!lock_ && config_.endgame_min_confidence >= 0.0) {
    const auto [lo, hi] = builder_.touchedBounds();
    if (auto best = locker_.findBest(builder_.maps(), target_, lo, hi, rejected_,
                                     config_.endgame_min_confidence)) {
      adoptLock(std::move(*best));
      ++endgame_locks_;
      no_frontier_steps_ = 0;
      updateLock(obs, det, pose);
      if (lock_) {
        if (const auto action = approachLock(obs, pose, reach)) return *action;
      }
    }
  }
  // Turn in place a while in case the map changes.
  if (++no_frontier_steps_ > config_.no_frontier_patience_steps) return stop("no_frontier");
  return core::Action::kTurnLeft;
}

}  // namespace sonar::policy
