#include "apps/sonar/agent_config_io.hpp"

#include <vector>

#include "apps/sonar/yaml_settings.hpp"
#include "sonar/core/error.hpp"

namespace sonar::apps {

namespace {

/// The agent's tunables by key path; one table serves reading and echoing.
std::vector<Setting> params(policy::SonarAgentConfig& c) {
  return {
      {"dar.epsilon", &c.dar.epsilon},
      {"dar.travel_cost_per_m", &c.dar.travel_cost_per_m},
      {"dar.geodesic_distance", &c.dar.geodesic_distance},
      {"dar.value_over_candidates", &c.dar.value_over_candidates},
      {"lock.lock_confidence", &c.lock.lock_confidence},
      {"lock.neighbourhood_radius_m", &c.lock.neighbourhood_radius_m},
      {"lock.trigger_radius_m", &c.lock.trigger_radius_m},
      {"initial_spin_turns", &c.initial_spin_turns},
      {"look_around_every_m", &c.look_around_every_m},
      {"look_around_min_unseen_m2", &c.look_around_min_unseen_m2},
      {"look_around_range_m", &c.look_around_range_m},
      {"rechoose_interval_steps", &c.rechoose_interval_steps},
      {"rechoose_keeps_weights", &c.rechoose_keeps_weights},
      {"rechoose_margin", &c.rechoose_margin},
      {"sci_window_steps", &c.sci_window_steps},
      {"tpm_ignores_rejected", &c.tpm_ignores_rejected},
      {"goal_reached_m", &c.goal_reached_m},
      {"still_frontier_m", &c.still_frontier_m},
      {"waypoint_distance_m", &c.waypoint_distance_m},
      {"goal_failures_to_blacklist", &c.goal_failures_to_blacklist},
      {"blacklist_radius_m", &c.blacklist_radius_m},
      {"no_progress_steps", &c.no_progress_steps},
      {"max_approach_steps", &c.max_approach_steps},
      {"no_frontier_patience_steps", &c.no_frontier_patience_steps},
      {"stop_distance_m", &c.stop_distance_m},
      {"closest_point_max_distance_m", &c.closest_point_max_distance_m},
      {"verify_distance_m", &c.verify_distance_m},
      {"verify_confidence", &c.verify_confidence},
      {"verify_bearing_deg", &c.verify_bearing_deg},
      {"false_lock_misses", &c.false_lock_misses},
      {"verify_min_distance_m", &c.verify_min_distance_m},
      {"reject_radius_m", &c.reject_radius_m},
      {"vlm_reject_radius_m", &c.vlm_reject_radius_m},
      {"vertical_view_check", &c.vertical_view_check},
      {"standoff_view_m", &c.standoff_view_m},
      {"vlm_keep_min_score", &c.vlm_keep_min_score},
      {"nearest_frontier_vlm_checks", &c.nearest_frontier_vlm_checks},
      {"vlm_stop_at_closest_point", &c.vlm_stop_at_closest_point},
      {"vlm_verify_min_score", &c.vlm_verify_min_score},
      {"vlm_verify_frames", &c.vlm_verify_frames},
      {"vlm_verify_distance_m", &c.vlm_verify_distance_m},
      {"endgame_min_confidence", &c.endgame_min_confidence},
      {"navigation.cells_per_planning_cell", &c.navigation.cells_per_planning_cell},
      {"navigation.body_radius_m", &c.navigation.body_radius_m},
      {"navigation.inflation_margin_m", &c.navigation.inflation_margin_m},
      {"navigation.unknown_cost", &c.navigation.unknown_cost},
      {"navigation.near_obstacle_cost", &c.navigation.near_obstacle_cost},
      {"navigation.near_obstacle_m", &c.navigation.near_obstacle_m},
      {"navigation.margin_m", &c.navigation.margin_m},
      {"narrow.enabled", &c.narrow.enabled},
      {"narrow.cells_per_planning_cell", &c.narrow.cells_per_planning_cell},
      {"narrow.clearance_margin_m", &c.narrow.clearance_margin_m},
      {"local_planner.turn_tolerance_deg", &c.local_planner.turn_tolerance_deg},
      {"local_planner.step_m", &c.local_planner.step_m},
      {"local_planner.body_radius_m", &c.local_planner.body_radius_m},
      {"local_planner.clearance_margin_m", &c.local_planner.clearance_margin_m},
      {"local_planner.obstacle_min_height_m", &c.local_planner.obstacle_min_height_m},
      {"local_planner.obstacle_max_height_m", &c.local_planner.obstacle_max_height_m},
      {"local_planner.min_blocking_points", &c.local_planner.min_blocking_points},
      {"local_planner.escape_tolerance_deg", &c.local_planner.escape_tolerance_deg},
      {"local_planner.max_escape_turns", &c.local_planner.max_escape_turns},
      {"map.obstacle_min_height_m", &c.map.obstacle_min_height_m},
      {"map.obstacle_max_height_m", &c.map.obstacle_max_height_m},
      {"map.depth_stride_px", &c.map.depth_stride_px},
      {"map.near_clip_is_obstacle", &c.map.near_clip_is_obstacle},
      {"map.semantic_depth_bin_m", &c.map.semantic_depth_bin_m},
      {"map.semantic_depth_min_bin_fraction", &c.map.semantic_depth_min_bin_fraction},
      {"map.min_frontier_cells", &c.map.min_frontier_cells},
      {"map.value_max_range_m", &c.map.value_max_range_m},
      {"map.value_confidence_weighted", &c.map.value_confidence_weighted},
      {"map.vlm_checked_semantics", &c.map.vlm_checked_semantics},
      {"map.vlm_check_min_score", &c.map.vlm_check_min_score},
      {"map.sci_confidence", &c.map.sci_confidence},
      {"map.sci_dense", &c.map.sci_dense},
      {"map.sci_sparse", &c.map.sci_sparse},
      {"floors.exit_cost_m", &c.floors.exit_cost_m},
      {"floors.on_floor_m", &c.floors.on_floor_m},
      {"floors.same_floor_m", &c.floors.same_floor_m},
      {"floors.arrival_rise_m", &c.floors.arrival_rise_m},
      {"floors.entry_reached_m", &c.floors.entry_reached_m},
      {"floors.leave_steps", &c.floors.leave_steps},
      {"floors.max_walk_steps", &c.floors.max_walk_steps},
      {"floors.lead_m", &c.floors.lead_m},
      {"floors.failed_exit_radius_m", &c.floors.failed_exit_radius_m},
      {"floors.walked_flight_radius_m", &c.floors.walked_flight_radius_m},
      {"floors.exit_against_nearest", &c.floors.exit_against_nearest},
      {"floors.standoff_m", &c.floors.exits.standoff_m},
      {"floors.min_rise_m", &c.floors.cues.min_rise_m},
  };
}

}  // namespace

void applyAgentConfigFile(const std::string& path, policy::SonarAgentConfig& config) {
  applyYamlSettings(path, params(config));
  if (config.sci_window_steps < 1)
    throw core::InputError(path, "sci_window_steps", "must be at least 1 (frames)");
  if (!(config.map.vlm_check_min_score >= 0.0 && config.map.vlm_check_min_score < 1.0))
    throw core::InputError(path, "map.vlm_check_min_score", "expected a score in [0, 1)");
  if (!(config.standoff_view_m >= 0.0))
    throw core::InputError(path, "standoff_view_m", "must be 0 (off) or a distance in metres");
  if (!(config.vlm_reject_radius_m >= 0.0))
    throw core::InputError(path, "vlm_reject_radius_m",
                           "must be 0 (reject_radius_m) or a distance in metres");
  if (!(config.look_around_every_m >= 0.0))
    throw core::InputError(path, "look_around_every_m", "must be 0 (off) or a distance in metres");
  if (!(config.look_around_min_unseen_m2 >= 0.0))
    throw core::InputError(path, "look_around_min_unseen_m2",
                           "must be 0 (the whole turn) or an area in square metres");
  if (!(config.look_around_range_m > 0.0))
    throw core::InputError(path, "look_around_range_m", "must be a distance in metres above 0");
}

nlohmann::json agentConfigJson(const policy::SonarAgentConfig& config) {
  policy::SonarAgentConfig copy = config;
  nlohmann::json out = settingsJson(params(copy));
  out["components_disabled"] = policy::disabledNames(config.components);
  out["exploration"] = config.exploration == policy::Exploration::kDar ? "dar" : "nearest_frontier";
  // Recorded only off the default, so runs from before it existed resume unchanged.
  if (config.rechoose_margin == 0.0) out.erase("rechoose_margin");
  if (config.sci_window_steps == 1) out.erase("sci_window_steps");
  if (!config.tpm_ignores_rejected) out.erase("tpm_ignores_rejected");
  if (config.standoff_view_m == 0.0) out.erase("standoff_view_m");
  if (config.vlm_reject_radius_m == 0.0) out.erase("vlm_reject_radius_m");
  if (!config.nearest_frontier_vlm_checks) out.erase("nearest_frontier_vlm_checks");
  if (config.look_around_every_m == 0.0) {
    out.erase("look_around_every_m");
    out.erase("look_around_min_unseen_m2");
    out.erase("look_around_range_m");
  }
  if (!config.map.vlm_checked_semantics) {
    out.erase("map.vlm_checked_semantics");
    out.erase("map.vlm_check_min_score");
  }
  // Recorded only off the default, so runs from before the fbe baseline resume unchanged.
  if (config.targeting == policy::Targeting::kFirstDetection) {
    out["targeting"] = "first_detection";
    out["first_detection_confidence"] = config.first_detection_confidence;
  }
  return out;
}

}  // namespace sonar::apps
