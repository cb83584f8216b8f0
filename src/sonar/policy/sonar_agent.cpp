#include "sonar/policy/sonar_agent.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sonar/core/categories.hpp"
#include "sonar/core/rng.hpp"
#include "sonar/mapping/stair_cues.hpp"
#include "sonar/perception/label_checks.hpp"
#include "sonar/policy/sonar_agent_detail.hpp"
#include "sonar/prediction/target_prediction_module.hpp"

namespace sonar::policy {

using detail::Clock;
using detail::msSince;

namespace {

planning::GreedyLocalPlannerConfig narrowLocalPlanner(const SonarAgentConfig& c) {
  planning::GreedyLocalPlannerConfig out = c.local_planner;
  out.clearance_margin_m = c.narrow.clearance_margin_m;
  return out;
}

}  // namespace

const char* phaseName(Phase phase) {
  switch (phase) {
    case Phase::kLookAround:
      return "look_around";
    case Phase::kApproach:
      return "approach";
    case Phase::kVerify:
      return "verify";
    case Phase::kExplore:
      return "explore";
    case Phase::kRecover:
      return "recover";
    case Phase::kEndGame:
      return "end_game";
    case Phase::kChangeFloor:
      return "change_floor";
  }
  return "?";
}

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
  if (config_.exploration == Exploration::kDar) return "sonar";
  return firstDetectionTargeting() ? "fbe" : "frontier";
}

bool SonarAgent::usesRgb() const { return detector_->usesRgb() || vlm_->usesRgb(); }

void SonarAgent::reset(int goal_category, std::uint64_t seed) {
  target_ = goal_category;
  step_ = 0;
  detector_->reset(core::mixSeed(seed, 1));
  vlm_->reset(core::mixSeed(seed, 2));
  builder_.reset(goal_category);
  local_.reset();
  narrow_local_.reset();
  trace_ = {};
  last_choice_ = {};
  last_detection_ = {};
  nav_ = {};
  visited_m_.clear();
  walked_m_.clear();
  lock_ = {};
  rejected_.assign(static_cast<std::size_t>(builder_.maps().geometry.size()), 0);
  explore_ = {};
  narrow_step_ = first_narrow_step_ = -1;
  end_ = {};
  lookAround(config_.initial_spin_turns, core::Action::kTurnLeft);
  last_position_m_.reset();
  floors_.clear();
  floors_.emplace_back();
  floors_.back().stairs = StairMap(config_.floors.exits);
  floor_ = 0;
  exit_.reset();
  last_action_ = core::Action::kStop;
  floor_changes_ = failed_exits_ = 0;
  locks_ = endgame_locks_ = false_locks_ = frontier_choices_ = plan_failures_ = blacklisted_ = 0;
  first_lock_step_ = -1;
  perception_failures_ = 0;
  narrow_lock_approaches_ = 0;
  sci_sum_ = 0.0;
  sci_recent_.clear();
  phase_steps_.fill(0);
  reject_reasons_.clear();
  lock_log_ = nlohmann::json::array();
  stop_reason_.clear();
}

nlohmann::json SonarAgent::episodeInfo() const {
  // The floor keys only where floors played a part, so that one-floor results read as before.
  const int change_floor = static_cast<int>(Phase::kChangeFloor);
  int exits_seen = 0;  // on the start floor (others' include the flight walked)
  if (!floors_.empty()) exits_seen = static_cast<int>(floors_[0].stairs.exits().size());
  const bool floors =
      floors_.size() > 1 || exits_seen > 0 || failed_exits_ > 0 || phase_steps_[change_floor] > 0;
  nlohmann::json phases = nlohmann::json::object();
  for (int p = 0; p < kNumPhases; ++p) {
    if (p != change_floor || floors) phases[phaseName(static_cast<Phase>(p))] = phase_steps_[p];
  }
  nlohmann::json info = {{"locks", locks_},
                         {"endgame_locks", endgame_locks_},
                         {"false_locks", false_locks_},
                         {"first_lock_step", first_lock_step_},
                         {"frontier_choices", frontier_choices_},
                         {"plan_failures", plan_failures_},
                         {"blacklisted_goals", blacklisted_},
                         {"narrow_passage_step", first_narrow_step_},
                         {"narrow_lock_approaches", narrow_lock_approaches_},
                         {"sci_mean", step_ > 0 ? sci_sum_ / step_ : 0.0},
                         {"perception_failures", perception_failures_},
                         {"lock_rejections", reject_reasons_},
                         {"lock_log", lock_log_},
                         {"phase_steps", phases},
                         {"stop_reason", stop_reason_}};
  if (floors) {
    info["floors_visited"] = floors_.size();
    info["floor_changes"] = floor_changes_;
    info["failed_exits"] = failed_exits_;
    info["start_floor_exits"] = exits_seen;
  }
  return info;
}

std::vector<double> SonarAgent::labelVlmScores(const core::Observation& obs,
                                               const std::vector<core::Detection>& detections) {
  if (!builder_.config().vlm_checked_semantics || firstDetectionTargeting()) return {};
  return perception::scoreDetectedLabels(*vlm_, obs, detections, core::objectLabels().size(),
                                         target_, vlm_score_.value_or(-1.0), &perception_failures_);
}

core::Action SonarAgent::act(const core::Observation& obs) {
  trace_ = {};
  const core::Pose2 pose = mapping::FusionMapBuilder::agentPose(obs);
  // Off the floor's height (on a flight) the frame would be projected from the wrong height:
  // the maps wait for the next floor.
  trace_.on_stairs =
      floorsOn() && std::abs(obs.gps_height_m - floorHeight()) > config_.floors.on_floor_m;
  if (!trace_.on_stairs) {
    // Off a flight the odometer takes up again from where it left off (visited_m_ is per floor).
    if (last_position_m_) walked_since_look_m_ += (pose.position_m - *last_position_m_).norm();
    last_position_m_ = pose.position_m;
    visited_m_.push_back(pose.position_m);
    if (exit_) walked_m_.push_back(pose.position_m);
  }

  auto t0 = Clock::now();
  last_detection_ = detector_->detect(obs, core::allLabelIds());
  const perception::DetectionResult& det = last_detection_;
  if (det.status != core::PerceptionStatus::kOk) ++perception_failures_;
  // Without the value map nothing reads V, so the VLM is not asked. A missing score is 0, which
  // leaves V unchanged (Eq. V-update with S = 0).
  double score = 0.0;
  bool vlm_failed = false;
  vlm_score_.reset();
  if (asksVlm()) {
    const perception::VlmResult r = vlm_->score(obs, target_);
    if (r.status == core::PerceptionStatus::kOk) {
      score = r.score;
      vlm_score_ = r.score;
    } else {
      ++perception_failures_;
      vlm_failed = true;
    }
  }
  const std::vector<double> label_vlm = labelVlmScores(obs, det.detections);
  trace_.perception_ms = msSince(t0);

  t0 = Clock::now();
  if (!trace_.on_stairs) {
    // The FBE baseline keeps geometry maps only: no detection reaches the semantic layers.
    trace_.map = builder_.update(
        obs, firstDetectionTargeting() ? std::vector<core::Detection>{} : det.detections, score,
        label_vlm);
    if (floorsOn() && !obs.depth.empty()) {
      floors_[floor_].stairs.add(
          mapping::detectStairCues(obs.depth, builder_.projection(obs, pose), config_.floors.cues));
    }
  }
  trace_.mapping_ms = msSince(t0);
  sci_sum_ += trace_.map.sci;
  sci_recent_.push_back(trace_.map.sci);
  while (static_cast<int>(sci_recent_.size()) > std::max(1, config_.sci_window_steps))
    sci_recent_.pop_front();
  double sci = 0.0;
  for (const double s : sci_recent_) sci += s;
  trace_.weights = darWeights(sci / static_cast<double>(sci_recent_.size()), config_.components);
  // Degraded mode: without this frame's VLM score, DAR trusts the TPM alone (when it has one).
  if (vlm_failed && config_.components.tpm) trace_.weights = {1.0, 0.0};

  const core::Action action = decide(obs, det);
  trace_.action = action;
  trace_.floor = floor_;
  trace_.locked = lock_.target.has_value();
  trace_.lock_confirmed = lock_.confirmed;
  trace_.lock = lock_.target;
  ++phase_steps_[static_cast<int>(trace_.phase)];
  ++step_;
  last_action_ = action;
  return action;
}

void SonarAgent::lookAround(int turns, core::Action direction) {
  look_until_ = step_ + turns;
  look_turn_ = direction;
  walked_since_look_m_ = 0.0;
}

core::Action SonarAgent::in(Phase phase, core::Action action) {
  trace_.phase = phase;
  return action;
}

core::Action SonarAgent::stop(Phase phase, const std::string& reason) {
  stop_reason_ = reason;
  if (lock_.target) logLock("stop: " + reason);
  return in(phase, core::Action::kStop);
}

core::Action SonarAgent::decide(const core::Observation& obs,
                                const perception::DetectionResult& det) {
  StepContext ctx{obs, det, mapping::FusionMapBuilder::agentPose(obs), {}};
  // On a flight nothing else is asked: the maps are those of the floor it left.
  if (exit_ && exit_->walking) {
    if (const auto action = walkStairs(ctx)) return *action;
  }
  const auto t0 = Clock::now();
  nav_ = buildNavigationMap(builder_, visited_m_, navigationConfig(), walked_m_);
  ctx.reach = reach_cache_.field(nav_.grid, nav_.cell(ctx.pose.position_m));
  trace_.planning_ms += msSince(t0);
  // Cannot happen (the agent's own cell is always free); turning is harmless if it does.
  if (ctx.reach.empty()) return in(Phase::kRecover, core::Action::kTurnLeft);

  trackLock(ctx);
  if (lock_.target) {
    if (const auto action = approachLock(ctx)) return *action;
  }
  if (step_ < look_until_) return in(Phase::kLookAround, look_turn_);
  if (const auto action = changeFloor(ctx)) return *action;
  if (const auto action = explore(ctx)) return *action;
  if (const auto action = recoverOnNarrowMap()) return *action;
  if (const auto action = leaveFloor(ctx, std::numeric_limits<float>::infinity())) return *action;
  return endGame(ctx);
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
  planning::LocalPlannerInput input;
  input.pose = pose;
  input.waypoint_m = wp_m;
  input.depth = obs.depth.empty() ? nullptr : &obs.depth;
  input.collided = obs.collided;
  return narrow() ? narrow_local_.next(input) : local_.next(input);
}

}  // namespace sonar::policy
