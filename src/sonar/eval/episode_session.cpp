#include "sonar/eval/episode_session.hpp"

#include <algorithm>
#include <cmath>

#include "sonar/core/categories.hpp"
#include "sonar/core/geometry.hpp"
#include "sonar/eval/runner.hpp"
#include "sonar/sim/scene_io.hpp"

namespace sonar::eval {

int floorAt(const sim::Scene& scene, double height_m) {
  int best = 0;
  for (int f = 1; f < scene.floorCount(); ++f) {
    if (std::abs(scene.elevation(f) - height_m) < std::abs(scene.elevation(best) - height_m))
      best = f;
  }
  return best;
}

nlohmann::json lockAnatomy(const nlohmann::json& lock_log, const sim::Scene& scene,
                           const Episode& episode, const std::function<bool(int)>& at_view_point) {
  nlohmann::json out = nlohmann::json::object();
  if (!lock_log.is_array()) return out;
  const double c = std::cos(episode.start_yaw_rad), s = std::sin(episode.start_yaw_rad);
  for (const auto& entry : lock_log) {
    if (!entry.is_object() || !entry.contains("x_m") || !entry.contains("y_m") ||
        !entry.contains("outcome") || !entry["x_m"].is_number() || !entry["y_m"].is_number() ||
        !entry["outcome"].is_string())
      continue;
    // The map frame is the start pose's: world = start + R(start yaw) m.
    const double mx = entry["x_m"].get<double>(), my = entry["y_m"].get<double>();
    const Eigen::Vector2d p =
        episode.start_position + Eigen::Vector2d(c * mx - s * my, s * mx + c * my);
    const double height = episode.start_height_m + entry.value("floor_height_m", 0.0);
    const int floor = floorAt(scene, height);
    bool at_goal = false;
    for (const sim::SceneObject& o : scene.objects) {
      if (o.category != episode.object_category) continue;
      const core::OrientedBox box = o.envelope();
      if (floorAt(scene, box.zMin()) != floor) continue;
      if (box.footprintDistance(p) <= kLockAtGoalM) {
        at_goal = true;
        break;
      }
    }
    nlohmann::json& where = out[entry["outcome"].get<std::string>()];
    if (where.is_null()) where = {{"at_goal", 0}, {"elsewhere", 0}};
    where[at_goal ? "at_goal" : "elsewhere"] =
        where[at_goal ? "at_goal" : "elsewhere"].get<int>() + 1;
    if (at_view_point && entry.contains("step") && entry["step"].is_number_integer())
      where["from_view_point"] =
          where.value("from_view_point", 0) + (at_view_point(entry["step"].get<int>()) ? 1 : 0);
  }
  return out;
}

SceneAssets& SceneCache::get(const Episode& episode) {
  const std::string path = dataset_.scenePath(episode);
  std::unique_lock<std::mutex> lock(mutex_);
  auto& slot = assets_[path];
  if (!slot) {
    slot = std::make_unique<SceneAssets>();
    auto scene = std::make_shared<const sim::Scene>(sim::loadScene(path));
    slot->nav = std::make_unique<sim::LayeredNav>(sim::buildLayeredNav(*scene, nav_));
    for (const auto& o : scene->objects)
      slot->label_of_object[o.id] = core::labelId(o.category).value_or(-1);
    slot->scene = std::move(scene);
  }
  return *slot;
}

const sim::GeodesicField& SceneCache::field(SceneAssets& assets, const Episode& episode) {
  std::unique_lock<std::mutex> lock(assets.mutex);
  auto& f = assets.fields[episode.object_category];
  if (!f) {
    std::vector<std::pair<Eigen::Vector2d, int>> sources;
    for (const auto& goal : dataset_.goals(episode)) {
      const int layer = floorAt(*assets.scene, goal.floor_height_m);
      for (const auto& v : goal.view_points) sources.emplace_back(v, layer);
    }
    f = std::make_unique<sim::GeodesicField>(*assets.nav, sources);
  }
  return *f;
}

EpisodeSession::EpisodeSession(const Episode& episode, SceneCache& cache, sim::Simulator& simulator,
                               const EpisodeRules& rules)
    : episode_(episode),
      assets_(cache.get(episode)),
      field_(cache.field(assets_, episode)),
      simulator_(simulator),
      rules_(rules),
      goal_(*core::labelId(episode.object_category)) {
  start_.position_m = episode.start_position;
  start_.yaw_rad = episode.start_yaw_rad;
  observation_ = &simulator_.reset(assets_.scene, start_, goal_, episode.start_height_m);
  start_layer_ = simulator_.layer();
  seen_ = showsGoal(*observation_);
  trail_.push_back(start_.position_m);
  trail_layers_.push_back(start_layer_);
}

std::uint64_t EpisodeSession::agentSeed() const {
  return episodeSeed(rules_.seed, episode_.episode_id);
}

bool EpisodeSession::showsGoal(const core::Observation& o) const {
  int pixels = 0;
  // Neighbouring pixels mostly show the same object: one look-up per change of id.
  std::int32_t last_id = -1;
  bool last_is_goal = false;
  for (std::int32_t id : o.ground_truth.object_id.data) {
    if (id < 0) continue;
    if (id != last_id) {
      const auto it = assets_.label_of_object.find(id);
      last_id = id;
      last_is_goal = it != assets_.label_of_object.end() && it->second == goal_;
    }
    if (last_is_goal && ++pixels >= rules_.target_seen_min_pixels) return true;
  }
  return false;
}

void EpisodeSession::step(core::Action action) {
  if (done()) return;
  observation_ = &simulator_.step(action);
  ++steps_;
  trail_.push_back(simulator_.pose().position_m);
  trail_layers_.push_back(simulator_.layer());
  seen_ = seen_ || showsGoal(*observation_);
  stopped_ = action == core::Action::kStop;
}

EpisodeResult EpisodeSession::result(const nlohmann::json& agent_info) const {
  EpisodeResult r;
  r.episode_id = episode_.episode_id;
  r.scene_id = episode_.scene_id;
  r.object_category = episode_.object_category;
  const core::Pose2 pose = simulator_.pose();
  const auto d_final = field_.at(pose.position_m, simulator_.layer());
  const auto d_start = field_.at(start_.position_m, start_layer_);
  r.geodesic_start_m = d_start.value_or(episode_.geodesic_distance_m);
  r.path_length_m = simulator_.pathLength();
  r.scores = scoreEpisode(r.geodesic_start_m, r.path_length_m, d_final.value_or(1e9), stopped_);
  r.steps = simulator_.steps();
  r.collisions = simulator_.collisions();
  r.stop_called = stopped_;
  r.target_seen = seen_;
  r.end_x_m = pose.position_m.x();
  r.end_y_m = pose.position_m.y();
  r.end_yaw_deg = core::radToDeg(pose.yaw_rad);
  r.target_in_view_at_end = showsGoal(*observation_);
  bool stuck = false;
  if (!stopped_ && static_cast<int>(trail_.size()) > rules_.stuck_window_steps) {
    double spread = 0.0;
    for (std::size_t i = trail_.size() - rules_.stuck_window_steps; i < trail_.size(); ++i) {
      spread = std::max(spread, (trail_[i] - trail_.back()).norm());
    }
    stuck = spread < rules_.stuck_radius_m;
  }
  r.failure_reason = failureReason(r.scores.success, stopped_, stuck, seen_);
  r.agent_info = agent_info;
  if (agent_info.contains("lock_log")) {
    // The agent decided at step k standing at trail_[k].
    const auto at_view_point = [this](int step) {
      if (step < 0 || step >= static_cast<int>(trail_.size())) return false;
      const auto d = field_.at(trail_[step], trail_layers_[step]);
      return d && *d <= kSuccessDistanceM;
    };
    r.lock_anatomy = lockAnatomy(agent_info["lock_log"], *assets_.scene, episode_, at_view_point);
  }
  if (episode_.floors) {
    r.same_floor = episode_.floors->sameFloor();
    r.goal_on_start_floor = episode_.floors->goal_on_start_floor;
  }
  return r;
}

}  // namespace sonar::eval
