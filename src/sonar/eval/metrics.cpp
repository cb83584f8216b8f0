#include "sonar/eval/metrics.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "sonar/core/error.hpp"
#include "sonar/core/json_reader.hpp"

namespace sonar::eval {

EpisodeScores scoreEpisode(double d0_m, double path_length_m, double final_distance_m,
                           bool stop_called, double success_distance_m) {
  EpisodeScores s;
  s.dts = final_distance_m;
  s.success = stop_called && final_distance_m <= success_distance_m;
  const double efficiency = d0_m / std::max(d0_m, path_length_m);
  s.spl = s.success ? efficiency : 0.0;
  s.soft_spl = std::max(0.0, 1.0 - final_distance_m / d0_m) * efficiency;
  return s;
}

std::string failureReason(bool success, bool stop_called, bool stuck, bool target_seen) {
  if (success) return "success";
  if (stop_called) return "stopped_too_far";
  if (stuck) return "stuck";
  return target_seen ? "timeout_target_seen" : "timeout_target_never_seen";
}

nlohmann::json resultToJson(const EpisodeResult& r) {
  nlohmann::json j = {
      {"episode_id", r.episode_id},
      {"scene_id", r.scene_id},
      {"object_category", r.object_category},
      {"success", r.scores.success},
      {"spl", r.scores.spl},
      {"soft_spl", r.scores.soft_spl},
      {"dts", r.scores.dts},
      {"steps", r.steps},
      {"path_length_m", r.path_length_m},
      {"geodesic_start_m", r.geodesic_start_m},
      {"collisions", r.collisions},
      {"stop_called", r.stop_called},
      {"target_seen", r.target_seen},
      {"end_pose", {{"x_m", r.end_x_m}, {"y_m", r.end_y_m}, {"yaw_deg", r.end_yaw_deg}}},
      {"target_in_view_at_end", r.target_in_view_at_end},
      {"failure_reason", r.failure_reason},
      {"agent_info", r.agent_info}};
  if (r.same_floor) j["same_floor"] = *r.same_floor;  // multi-floor houses only
  if (r.goal_on_start_floor) j["goal_on_start_floor"] = *r.goal_on_start_floor;
  if (!r.lock_anatomy.empty()) j["lock_anatomy"] = r.lock_anatomy;
  return j;
}

namespace {

/// A field of a result line that has the right JSON type but a value no result can hold.
struct BadField : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double numberAt(const nlohmann::json& j, const char* key) {
  const auto& v = j.at(key);
  if (!v.is_number()) throw BadField(std::string(key) + ": expected a number");
  return v.get<double>();
}

/// A count (steps, collisions, lock tallies): an integer in 0..INT_MAX. A float such as 1e30
/// would not fit an int, and converting it would be undefined behaviour.
int countOf(const nlohmann::json& v, const std::string& what) {
  const auto count = core::integerIn(v, 0, INT_MAX);
  if (!count)
    throw BadField(what + ": expected a count (an integer from 0 to " + std::to_string(INT_MAX) +
                   ")");
  return static_cast<int>(*count);
}

/// lock_anatomy: {outcome: {place: count}}, as episode_session writes it and summarize sums it.
nlohmann::json lockAnatomyAt(const nlohmann::json& j) {
  if (!j.contains("lock_anatomy")) return nlohmann::json::object();
  const auto& a = j.at("lock_anatomy");
  if (!a.is_object()) throw BadField("lock_anatomy: expected an object");
  for (const auto& outcome : a.items()) {
    if (!outcome.value().is_object())
      throw BadField("lock_anatomy." + outcome.key() + ": expected an object");
    for (const auto& place : outcome.value().items())
      countOf(place.value(), "lock_anatomy." + outcome.key() + "." + place.key());
  }
  return a;
}

}  // namespace

EpisodeResult resultFromJson(const nlohmann::json& j) {
  EpisodeResult r;
  r.episode_id = j.at("episode_id").get<std::string>();
  r.scene_id = j.at("scene_id").get<std::string>();
  r.object_category = j.at("object_category").get<std::string>();
  r.scores.success = j.at("success").get<bool>();
  r.scores.spl = numberAt(j, "spl");
  r.scores.soft_spl = numberAt(j, "soft_spl");
  r.scores.dts = numberAt(j, "dts");
  r.steps = countOf(j.at("steps"), "steps");
  r.path_length_m = numberAt(j, "path_length_m");
  r.geodesic_start_m = numberAt(j, "geodesic_start_m");
  r.collisions = countOf(j.at("collisions"), "collisions");
  r.stop_called = j.at("stop_called").get<bool>();
  r.target_seen = j.value("target_seen", false);
  if (j.contains("end_pose")) {  // absent in files from before it was recorded
    const auto& e = j.at("end_pose");
    r.end_x_m = numberAt(e, "x_m");
    r.end_y_m = numberAt(e, "y_m");
    r.end_yaw_deg = numberAt(e, "yaw_deg");
  }
  r.target_in_view_at_end = j.value("target_in_view_at_end", false);
  r.failure_reason = j.at("failure_reason").get<std::string>();
  r.agent_info = j.value("agent_info", nlohmann::json::object());
  if (j.contains("same_floor")) r.same_floor = j.at("same_floor").get<bool>();
  if (j.contains("goal_on_start_floor"))
    r.goal_on_start_floor = j.at("goal_on_start_floor").get<bool>();
  r.lock_anatomy = lockAnatomyAt(j);
  return r;
}

EpisodeResult resultFromLine(const std::string& line, const std::string& path, int number,
                             const std::string& advice) {
  const auto reject = [&](const std::string& what) {
    return core::InputError(path, "line " + std::to_string(number),
                            "not an episode result (" + what + ")" + advice);
  };
  try {
    return resultFromJson(nlohmann::json::parse(line));
  } catch (const nlohmann::json::exception& e) {
    std::string what = e.what();
    const auto bracket = what.find("] ");  // drop nlohmann's "[json.exception...] " prefix
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    throw reject(what);
  } catch (const BadField& e) {
    throw reject(e.what());
  }
}

std::pair<double, double> wilsonInterval(int successes, int n) {
  if (n <= 0) return {0.0, 0.0};
  const double z = 1.959963984540054, p = static_cast<double>(successes) / n;
  const double denom = 1.0 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / denom;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::pair<double, double> meanInterval(const std::vector<double>& v) {
  if (v.empty()) return {0.0, 0.0};
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= v.size();
  double var = 0.0;
  for (double x : v) var += (x - mean) * (x - mean);
  var = v.size() > 1 ? var / (v.size() - 1) : 0.0;
  const double half = 1.959963984540054 * std::sqrt(var / v.size());
  return {mean - half, mean + half};
}

nlohmann::json summarize(std::vector<EpisodeResult> results, const std::string& agent,
                         const std::vector<std::string>& disabled) {
  std::sort(results.begin(), results.end(), [](const EpisodeResult& a, const EpisodeResult& b) {
    return a.episode_id < b.episode_id;
  });
  const int n = static_cast<int>(results.size());
  double success = 0, spl = 0, soft = 0, dts = 0, steps = 0;
  std::vector<double> spls;
  std::map<std::string, std::array<double, 3>> per_cat;  // episodes, successes, spl sum
  // same_floor / cross_floor, and other_floor_only: no goal on the start's floor at all.
  std::map<std::string, std::array<double, 3>> per_floor;
  std::map<std::string, int> reasons;
  std::map<std::string, std::map<std::string, int>> locks;  // outcome -> at_goal / elsewhere
  std::map<std::string, double> anatomy = {
      {"timeout", 0.0}, {"false_positive_stop", 0.0}, {"stop_short_of_goal", 0.0}, {"stuck", 0.0}};
  for (const auto& r : results) {
    success += r.scores.success;
    spl += r.scores.spl;
    soft += r.scores.soft_spl;
    dts += r.scores.dts;
    steps += r.steps;
    spls.push_back(r.scores.spl);
    auto& c = per_cat[r.object_category];
    c[0] += 1;
    c[1] += r.scores.success;
    c[2] += r.scores.spl;
    const auto count_in = [&](const char* group) {
      auto& f = per_floor[group];
      f[0] += 1;
      f[1] += r.scores.success;
      f[2] += r.scores.spl;
    };
    if (r.same_floor) count_in(*r.same_floor ? "same_floor" : "cross_floor");
    if (r.goal_on_start_floor && !*r.goal_on_start_floor) count_in("other_floor_only");
    ++reasons[r.failure_reason];
    for (const auto& outcome : r.lock_anatomy.items()) {
      for (const auto& place : outcome.value().items())
        locks[outcome.key()][place.key()] += place.value().get<int>();
    }
    if (r.scores.success) continue;
    if (!r.stop_called) {
      anatomy[r.failure_reason == "stuck" ? "stuck" : "timeout"] += 1;
    } else {
      anatomy[isFalsePositiveStop(r) ? "false_positive_stop" : "stop_short_of_goal"] += 1;
    }
  }
  const double denom = std::max(1, n);
  nlohmann::json j;
  j["agent"] = agent;
  j["disabled"] = disabled;
  j["episodes"] = n;
  j["success"] = success / denom;
  j["spl"] = spl / denom;
  j["soft_spl"] = soft / denom;
  j["dts"] = dts / denom;
  j["steps_mean"] = steps / denom;
  const auto sci = wilsonInterval(static_cast<int>(success), n);
  const auto spl_ci = meanInterval(spls);
  j["success_ci"] = {sci.first, sci.second};
  // SPL lives in [0, 1]; the normal approximation may step outside near the ends.
  j["spl_ci"] = {std::max(0.0, spl_ci.first), std::min(1.0, spl_ci.second)};
  nlohmann::json cats = nlohmann::json::object();
  for (const auto& [cat, c] : per_cat) {
    cats[cat] = {
        {"episodes", static_cast<int>(c[0])}, {"success", c[1] / c[0]}, {"spl", c[2] / c[0]}};
  }
  j["per_category"] = cats;
  if (!per_floor.empty()) {
    // Multi-floor datasets: both groups, an empty one with zeros; other_floor_only when the
    // dataset records goal_on_start_floor.
    nlohmann::json floors = nlohmann::json::object();
    for (const char* group : {"same_floor", "cross_floor", "other_floor_only"}) {
      if (!per_floor.count(group) && std::string(group) == "other_floor_only") continue;
      const auto& c = per_floor[group];
      const double k = std::max(1.0, c[0]);
      floors[group] = {
          {"episodes", static_cast<int>(c[0])}, {"success", c[1] / k}, {"spl", c[2] / k}};
    }
    j["by_floor"] = floors;
  }
  j["failure_reasons"] = reasons;
  if (!locks.empty()) j["lock_anatomy"] = locks;
  for (auto& [name, count] : anatomy) count /= denom;
  j["failure_anatomy"] = anatomy;
  return j;
}

std::string summaryMarkdown(const nlohmann::json& s) {
  std::ostringstream md;
  md.setf(std::ios::fixed);
  md.precision(3);
  md << "# Evaluation summary: " << s["agent"].get<std::string>() << "\n\n";
  md << "| episodes | SR | SPL | SoftSPL | DTS (m) | steps | SR 95 % CI | SPL 95 % CI |\n";
  md << "|---|---|---|---|---|---|---|---|\n";
  md << "| " << s["episodes"].get<int>() << " | " << s["success"].get<double>() << " | "
     << s["spl"].get<double>() << " | " << s["soft_spl"].get<double>() << " | "
     << s["dts"].get<double>() << " | " << s["steps_mean"].get<double>() << " | ["
     << s["success_ci"][0].get<double>() << ", " << s["success_ci"][1].get<double>() << "] | ["
     << s["spl_ci"][0].get<double>() << ", " << s["spl_ci"][1].get<double>() << "] |\n\n";
  md << "## Per category\n\n| category | episodes | SR | SPL |\n|---|---|---|---|\n";
  for (const auto& [cat, c] : s["per_category"].items()) {
    md << "| " << cat << " | " << c["episodes"].get<int>() << " | " << c["success"].get<double>()
       << " | " << c["spl"].get<double>() << " |\n";
  }
  if (s.contains("by_floor")) {
    md << "\n## By floor\n\n| goal | episodes | SR | SPL |\n|---|---|---|---|\n";
    for (const auto& [group, c] : s["by_floor"].items()) {
      md << "| " << group << " | " << c["episodes"].get<int>() << " | "
         << c["success"].get<double>() << " | " << c["spl"].get<double>() << " |\n";
    }
  }
  md << "\n## Outcomes\n\n| outcome | episodes |\n|---|---|\n";
  for (const auto& [reason, count] : s["failure_reasons"].items()) {
    md << "| " << reason << " | " << count.get<int>() << " |\n";
  }
  return md.str();
}

}  // namespace sonar::eval
