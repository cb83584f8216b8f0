# Settings of the SONAR agent (sonar eval/ablate/bench step --config FILE). Every key is
# optional; these are the defaults. Units are in the names. Unknown keys are errors.
# Component switches and the exploration mode come from --disable and --agent, not from here.
blacklist_radius_m: 0.5
closest_point_max_distance_m: 1.0
dar:
  epsilon: 0.5
  geodesic_distance: false
  travel_cost_per_m: 0.2
  value_over_candidates: false
endgame_min_confidence: 0.0
false_lock_misses: 3
floors:
  arrival_rise_m: 1.0
  entry_reached_m: 0.35
  exit_cost_m: 8.0
  exit_against_nearest: false
  failed_exit_radius_m: 1.0
  lead_m: 2.0
  leave_steps: 24
  max_walk_steps: 60
  min_rise_m: 0.45
  on_floor_m: 0.1
  same_floor_m: 1.0
  standoff_m: 0.4
  walked_flight_radius_m: 1.5
goal_failures_to_blacklist: 2
goal_reached_m: 0.5
initial_spin_turns: 12
local_planner:
  body_radius_m: 0.18
  clearance_margin_m: 0.05
  escape_tolerance_deg: 60.0
  max_escape_turns: 6
  min_blocking_points: 3
  obstacle_max_height_m: 1.0
  obstacle_min_height_m: 0.1
  step_m: 0.25
  turn_tolerance_deg: 15.0
lock:
  lock_confidence: 0.7
  neighbourhood_radius_m: 0.3
  trigger_radius_m: 0.5
map:
  depth_stride_px: 2
  min_frontier_cells: 5
  near_clip_is_obstacle: true
  obstacle_max_height_m: 1.0
  obstacle_min_height_m: 0.1
  sci_confidence: 0.6
  sci_dense: 0.6
  sci_sparse: 0.3
  semantic_depth_bin_m: 0.25
  semantic_depth_min_bin_fraction: 0.01
  value_confidence_weighted: false
  value_max_range_m: 5.0
  vlm_check_min_score: 0.0
  vlm_checked_semantics: false
look_around_every_m: 0.0
look_around_min_unseen_m2: 0.0
look_around_range_m: 3.0
max_approach_steps: 150
narrow:
  cells_per_planning_cell: 1
  clearance_margin_m: 0.0
  enabled: true
navigation:
  body_radius_m: 0.18
  cells_per_planning_cell: 2
  inflation_margin_m: 0.0
  margin_m: 1.5
  near_obstacle_cost: 2.0
  near_obstacle_m: 0.15
  unknown_cost: 1.0
nearest_frontier_vlm_checks: false
no_frontier_patience_steps: 12
no_progress_steps: 30
rechoose_interval_steps: 20
rechoose_keeps_weights: false
rechoose_margin: 0.0
reject_radius_m: 0.75
sci_window_steps: 1
standoff_view_m: 0.0
still_frontier_m: 0.3
stop_distance_m: 0.8
tpm_ignores_rejected: false
verify_bearing_deg: 10.0
verify_confidence: 0.65
verify_distance_m: 2.0
verify_min_distance_m: 1.0
vertical_view_check: false
vlm_keep_min_score: 0.5
vlm_reject_radius_m: 0.0
vlm_stop_at_closest_point: false
vlm_verify_distance_m: 5.0
vlm_verify_frames: 2
vlm_verify_min_score: 0.5
waypoint_distance_m: 1.0
