#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sonar::eval {

/// Habitat ObjectNav success radius: STOP within this geodesic distance of a view point [m].
inline constexpr double kSuccessDistanceM = 0.1;

/// Scores of one episode, as Habitat defines them (DESIGN.md §2).
struct EpisodeScores {
  bool success = false;   ///< STOP called with d_T <= 0.1 m.
  double spl = 0.0;       ///< success · d0 / max(d0, L).
  double soft_spl = 0.0;  ///< max(0, 1 − d_T / d0) · d0 / max(d0, L).
  double dts = 0.0;       ///< d_T: geodesic distance to the nearest view point at the end [m].
};

/// d0: geodesic start → nearest view point; path_length_m: sum of step displacements L;
/// final_distance_m: d_T.
EpisodeScores scoreEpisode(double d0_m, double path_length_m, double final_distance_m,
                           bool stop_called, double success_distance_m = kSuccessDistanceM);

/// Why an episode did not succeed: "success", "stopped_too_far", "stuck",
/// "timeout_target_seen" or "timeout_target_never_seen".
std::string failureReason(bool success, bool stop_called, bool stuck, bool target_seen);

/// Farthest a STOP may be from the goal's view points and still count as a stop at the goal
/// that fell short [m]: the view-point radius (DESIGN.md §2, 1.0 m).
inline constexpr double kFalsePositiveStopDistanceM = 1.0;

/// One line of episodes.jsonl.
struct EpisodeResult {
  std::string episode_id;
  std::string scene_id;
  std::string object_category;
  EpisodeScores scores;
  int steps = 0;
  double path_length_m = 0.0;
  double geodesic_start_m = 0.0;
  int collisions = 0;
  bool stop_called = false;
  bool target_seen = false;
  /// Where the agent ended (for `sonar render --x --y --yaw` of its last view).
  double end_x_m = 0.0, end_y_m = 0.0, end_yaw_deg = 0.0;
  /// The goal category filled at least the runner's pixel threshold of the last frame.
  bool target_in_view_at_end = false;
  std::string failure_reason;
  nlohmann::json agent_info = nlohmann::json::object();  ///< Agent::episodeInfo().
  /// Multi-floor houses: whether the nearest goal is on the start's floor, and whether any goal
  /// is (episode info).
  std::optional<bool> same_floor;
  std::optional<bool> goal_on_start_floor;
  /// Agents that log their locks (episode info "lock_log"): how each lock ended, counted as
  /// at a goal object or elsewhere (lockAnatomy, episode_session.hpp). Empty: none logged.
  nlohmann::json lock_anatomy = nlohmann::json::object();
};

/// The published failure anatomies' "false-positive stop": STOP called with no goal object of
/// the category in front of the agent, i.e. farther than kFalsePositiveStopDistanceM from every
/// view point (DTS). A failed STOP closer than that stopped at the goal but short of a view point.
inline bool isFalsePositiveStop(const EpisodeResult& r) {
  return r.stop_called && !r.scores.success && r.scores.dts > kFalsePositiveStopDistanceM;
}

nlohmann::json resultToJson(const EpisodeResult& result);
/// Parses a line written by resultToJson. Throws nlohmann::json exceptions on a missing field or a
/// wrong type, and std::runtime_error on a value no result holds (a count that is not an integer
/// in 0..INT_MAX, a lock_anatomy that is not {outcome: {place: count}}).
EpisodeResult resultFromJson(const nlohmann::json& json);
/// Line `number` of the episodes.jsonl at `path`. Throws core::InputError
/// "<path>: line <number>: not an episode result (<what is wrong>)<advice>" when it is not one.
EpisodeResult resultFromLine(const std::string& line, const std::string& path, int number,
                             const std::string& advice = "");

/// 95 % interval of a mean: Wilson's for a rate in [0, 1] of 0/1 outcomes.
std::pair<double, double> wilsonInterval(int successes, int n);
/// 95 % normal-approximation interval of a sample mean.
std::pair<double, double> meanInterval(const std::vector<double>& values);

/// summary.json (DESIGN.md §5) from finished episodes (order-independent: sorted by id). Its
/// `failure_anatomy` gives shares of all episodes: `timeout` (500 steps without STOP, not
/// stuck), `false_positive_stop`, `stop_short_of_goal` (failed STOP within 1 m of a view point)
/// and `stuck`.
nlohmann::json summarize(std::vector<EpisodeResult> results, const std::string& agent,
                         const std::vector<std::string>& disabled);
/// summary.md: the same as tables.
std::string summaryMarkdown(const nlohmann::json& summary);

}  // namespace sonar::eval
