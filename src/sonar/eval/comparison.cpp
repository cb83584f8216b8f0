#include "sonar/eval/comparison.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>

#include "sonar/core/error.hpp"

namespace sonar::eval {

namespace {

/// Start-distance bins of the comparison [m]: a bin holds d with lo <= d < hi.
constexpr double kDistanceBinEdges[] = {0.0, 4.0, 8.0, 12.0};

std::string signedPct(const nlohmann::json& d) {
  if (d.is_null()) return "–";
  const double mean = d["mean"].get<double>();
  return (mean > 0 ? "+" : "") + percentText(mean) + " " + intervalText(d["ci"]);
}

/// Mean of values with its 95 % normal interval: {"mean", "ci": [lo, hi], "episodes"}; null
/// for no values.
nlohmann::json meanWithInterval(const std::vector<double>& values) {
  if (values.empty()) return nullptr;
  const auto [lo, hi] = meanInterval(values);
  double mean = 0.0;
  for (double x : values) mean += x;
  mean /= static_cast<double>(values.size());
  return {{"mean", mean}, {"ci", {lo, hi}}, {"episodes", values.size()}};
}

/// SR and SPL of one run over the shared episodes, with intervals and failure reasons.
nlohmann::json runSummary(const std::vector<const EpisodeResult*>& runs) {
  int successes = 0;
  std::vector<double> spl;
  std::map<std::string, int> reasons;
  for (const EpisodeResult* r : runs) {
    successes += r->scores.success ? 1 : 0;
    spl.push_back(r->scores.spl);
    if (!r->scores.success) ++reasons[r->failure_reason];
  }
  const auto [lo, hi] = wilsonInterval(successes, static_cast<int>(runs.size()));
  const nlohmann::json spl_mean = meanWithInterval(spl);
  return {{"success", static_cast<double>(successes) / static_cast<double>(runs.size())},
          {"success_ci", {lo, hi}},
          {"spl", spl_mean["mean"]},
          {"spl_ci", spl_mean["ci"]},
          {"failure_reasons", reasons}};
}

struct Pair {
  const EpisodeResult* a;
  const EpisodeResult* b;
};

nlohmann::json pairedDeltas(const std::vector<Pair>& pairs) {
  std::vector<double> success, spl;
  for (const Pair& p : pairs) {
    success.push_back((p.a->scores.success ? 1.0 : 0.0) - (p.b->scores.success ? 1.0 : 0.0));
    spl.push_back(p.a->scores.spl - p.b->scores.spl);
  }
  return {{"episodes", pairs.size()},
          {"delta_success", meanWithInterval(success)},
          {"delta_spl", meanWithInterval(spl)}};
}

std::string reasonList(const nlohmann::json& reasons) {
  std::string out;
  for (const auto& [reason, count] : reasons.items()) {
    if (!out.empty()) out += ", ";
    out += reason + " " + std::to_string(count.get<int>());
  }
  return out.empty() ? "–" : out;
}

}  // namespace

std::string percentText(double rate) {
  std::ostringstream ss;
  ss << std::fixed << std::setprecision(1) << 100.0 * rate;
  return ss.str();
}

std::string intervalText(const nlohmann::json& ci) {
  return "[" + percentText(ci[0].get<double>()) + ", " + percentText(ci[1].get<double>()) + "]";
}

std::vector<EpisodeResult> readEpisodeResults(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError(path, "", "cannot read");
  std::vector<EpisodeResult> results;
  std::set<std::string> ids;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    results.push_back(resultFromLine(line, path, number));
    if (!ids.insert(results.back().episode_id).second)
      throw core::InputError(path, "line " + std::to_string(number),
                             "episode '" + results.back().episode_id + "' appears twice");
  }
  return results;
}

nlohmann::json pairedDifference(const std::map<std::string, double>& a,
                                const std::map<std::string, double>& b) {
  std::vector<double> d;
  for (const auto& [id, v] : a) {
    const auto it = b.find(id);
    if (it != b.end()) d.push_back(v - it->second);
  }
  return meanWithInterval(d);
}

nlohmann::json compareRuns(const std::vector<EpisodeResult>& a, const std::vector<EpisodeResult>& b,
                           const std::string& a_name, const std::string& b_name) {
  std::map<std::string, const EpisodeResult*> by_id;
  for (const EpisodeResult& r : b) by_id[r.episode_id] = &r;
  std::vector<Pair> pairs;
  for (const EpisodeResult& r : a) {
    const auto it = by_id.find(r.episode_id);
    if (it != by_id.end()) pairs.push_back({&r, it->second});
  }
  if (pairs.empty()) throw core::InputError(b_name, "", "no episode in common with " + a_name);
  std::sort(pairs.begin(), pairs.end(),
            [](const Pair& x, const Pair& y) { return x.a->episode_id < y.a->episode_id; });

  std::vector<const EpisodeResult*> runs_a, runs_b;
  std::map<std::string, int> a_only_b_reasons, b_only_a_reasons, both_fail;
  std::vector<std::string> a_only_ids, b_only_ids;
  std::vector<std::string> changed_ids;  // any field of the result differs, to the bit
  int both_fail_count = 0, b_failures = 0;
  for (const Pair& p : pairs) {
    runs_a.push_back(p.a);
    runs_b.push_back(p.b);
    if (resultToJson(*p.a) != resultToJson(*p.b)) changed_ids.push_back(p.a->episode_id);
    const bool sa = p.a->scores.success, sb = p.b->scores.success;
    b_failures += sb ? 0 : 1;
    if (sa && !sb) {
      ++a_only_b_reasons[p.b->failure_reason];
      a_only_ids.push_back(p.a->episode_id);
    } else if (!sa && sb) {
      ++b_only_a_reasons[p.a->failure_reason];
      b_only_ids.push_back(p.a->episode_id);
    } else if (!sa && !sb) {
      ++both_fail_count;
      ++both_fail[p.a->failure_reason + " / " + p.b->failure_reason];
    }
  }
  const double n = static_cast<double>(pairs.size());

  nlohmann::json out = pairedDeltas(pairs);
  out["a"] = a_name;
  out["b"] = b_name;
  out["only_in_a"] = a.size() - pairs.size();
  out["only_in_b"] = b.size() - pairs.size();
  out["a_summary"] = runSummary(runs_a);
  out["b_summary"] = runSummary(runs_b);
  out["only_a_succeeds"] = {{"episodes", a_only_ids.size()},
                            {"b_failure_reasons", a_only_b_reasons},
                            {"ids", a_only_ids}};
  out["only_b_succeeds"] = {{"episodes", b_only_ids.size()},
                            {"a_failure_reasons", b_only_a_reasons},
                            {"ids", b_only_ids}};
  out["both_fail"] = {{"episodes", both_fail_count}, {"reasons_a_b", both_fail}};
  out["changed_episodes"] = {{"episodes", changed_ids.size()}, {"ids", changed_ids}};
  // If a solved every episode except those both fail now, it would lead b by this much in SR.
  out["max_success_lead_with_shared_failures"] = (b_failures - both_fail_count) / n;

  nlohmann::json bins = nlohmann::json::array();
  const std::size_t n_edges = std::size(kDistanceBinEdges);
  for (std::size_t i = 0; i < n_edges; ++i) {
    const double lo = kDistanceBinEdges[i];
    const double hi =
        i + 1 < n_edges ? kDistanceBinEdges[i + 1] : std::numeric_limits<double>::infinity();
    std::vector<Pair> in_bin;
    for (const Pair& p : pairs) {
      if (p.a->geodesic_start_m >= lo && p.a->geodesic_start_m < hi) in_bin.push_back(p);
    }
    nlohmann::json bin = pairedDeltas(in_bin);
    bin["from_m"] = lo;
    bin["to_m"] = std::isinf(hi) ? nlohmann::json(nullptr) : nlohmann::json(hi);
    bins.push_back(bin);
  }
  out["by_start_distance"] = bins;

  std::map<std::string, std::vector<Pair>> per_scene;
  for (const Pair& p : pairs) per_scene[p.a->scene_id].push_back(p);
  nlohmann::json scenes = nlohmann::json::array();
  for (const auto& [scene, scene_pairs] : per_scene) {
    int sa = 0, sb = 0;
    for (const Pair& p : scene_pairs) {
      sa += p.a->scores.success ? 1 : 0;
      sb += p.b->scores.success ? 1 : 0;
    }
    scenes.push_back({{"scene_id", scene},
                      {"episodes", scene_pairs.size()},
                      {"a_successes", sa},
                      {"b_successes", sb}});
  }
  out["by_scene"] = scenes;
  return out;
}

namespace {

/// Up to ten episode ids after a colon, and how many more.
std::string changedList(const nlohmann::json& ids) {
  if (ids.empty()) return "";
  std::string text = ":";
  const std::size_t shown = std::min<std::size_t>(ids.size(), 10);
  for (std::size_t i = 0; i < shown; ++i) text += " " + ids[i].get<std::string>();
  if (ids.size() > shown) text += " and " + std::to_string(ids.size() - shown) + " more";
  return text;
}

}  // namespace

std::string comparisonMarkdown(const nlohmann::json& c) {
  std::ostringstream md;
  const auto& sa = c["a_summary"];
  const auto& sb = c["b_summary"];
  md << "# " << c["a"].get<std::string>() << " (a) against " << c["b"].get<std::string>()
     << " (b)\n\n"
     << c["episodes"].get<int>() << " shared episodes (" << c["only_in_a"].get<int>()
     << " only in a, " << c["only_in_b"].get<int>()
     << " only in b, left out). Rates in %; 95 % intervals: Wilson for SR, normal for SPL and "
        "for the paired differences a − b.\n\n"
     << "Changed episodes (any field of the result differs): "
     << c["changed_episodes"]["episodes"].get<int>() << changedList(c["changed_episodes"]["ids"])
     << ".\n\n"
     << "| run | SR | SR 95 % | SPL | SPL 95 % | failure reasons |\n|---|---|---|---|---|---|\n";
  for (const auto& [name, s] : {std::pair{"a", &sa}, std::pair{"b", &sb}}) {
    md << "| " << name << " | " << percentText((*s)["success"].get<double>()) << " | "
       << intervalText((*s)["success_ci"]) << " | " << percentText((*s)["spl"].get<double>())
       << " | " << intervalText((*s)["spl_ci"]) << " | " << reasonList((*s)["failure_reasons"])
       << " |\n";
  }
  md << "\nΔSR a − b: " << signedPct(c["delta_success"])
     << "; ΔSPL a − b: " << signedPct(c["delta_spl"]) << "\n\n"
     << "| episodes | count | the other run's failure reasons |\n|---|---|---|\n"
     << "| only a succeeds | " << c["only_a_succeeds"]["episodes"].get<int>() << " | "
     << reasonList(c["only_a_succeeds"]["b_failure_reasons"]) << " |\n"
     << "| only b succeeds | " << c["only_b_succeeds"]["episodes"].get<int>() << " | "
     << reasonList(c["only_b_succeeds"]["a_failure_reasons"]) << " |\n"
     << "| both fail | " << c["both_fail"]["episodes"].get<int>() << " | "
     << reasonList(c["both_fail"]["reasons_a_b"]) << " (a / b) |\n\n"
     << "Largest SR lead of a over b while the shared failures stay: "
     << percentText(c["max_success_lead_with_shared_failures"].get<double>()) << " points.\n\n"
     << "| start geodesic distance | episodes | ΔSR a − b | ΔSPL a − b |\n|---|---|---|---|\n";
  for (const auto& bin : c["by_start_distance"]) {
    std::ostringstream range;
    range << bin["from_m"].get<double>();
    if (bin["to_m"].is_null()) {
      range << " m and more";
    } else {
      range << "–" << bin["to_m"].get<double>() << " m";
    }
    md << "| " << range.str() << " | " << bin["episodes"].get<int>() << " | "
       << signedPct(bin["delta_success"]) << " | " << signedPct(bin["delta_spl"]) << " |\n";
  }
  md << "\n| scene | episodes | a successes | b successes |\n|---|---|---|---|\n";
  for (const auto& s : c["by_scene"]) {
    md << "| " << s["scene_id"].get<std::string>() << " | " << s["episodes"].get<int>() << " | "
       << s["a_successes"].get<int>() << " | " << s["b_successes"].get<int>() << " |\n";
  }
  return md.str();
}

}  // namespace sonar::eval
