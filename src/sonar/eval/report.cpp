#include "sonar/eval/report.hpp"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace sonar::eval {

namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string fixed(double v, int digits) {
  std::ostringstream ss;
  ss << std::fixed << std::setprecision(digits) << v;
  return ss.str();
}

std::string pct(double v) { return fixed(100.0 * v, 1); }

std::string ci(const nlohmann::json& j) {
  if (!j.is_array() || j.size() != 2) return "";
  return "[" + pct(j[0].get<double>()) + ", " + pct(j[1].get<double>()) + "]";
}

constexpr const char* kStyle = R"(
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;margin:24px;color:#222;max-width:1100px}
h1{font-size:22px}h2{font-size:18px;margin-top:28px}
table{border-collapse:collapse;font-size:13px}td,th{border-bottom:1px solid #ddd;padding:4px 8px;text-align:left}
th{background:#f4f4f4}.num{text-align:right;font-variant-numeric:tabular-nums}
.bar{height:12px;background:#4a90d9;display:inline-block;vertical-align:middle}
.bar.spl{background:#7bbf6a}.ok{color:#1a7f37}.fail{color:#c62828}
.cards{display:flex;gap:12px;flex-wrap:wrap}.card{border:1px solid #ddd;border-radius:6px;padding:10px 14px;min-width:150px}
.card b{font-size:20px;display:block}.small{color:#666;font-size:12px}
img.thumb{width:120px;border:1px solid #ccc}
)";

}  // namespace

std::string summaryHtml(const nlohmann::json& s, std::vector<EpisodeResult> results,
                        const std::string& out_dir) {
  namespace fs = std::filesystem;
  std::sort(results.begin(), results.end(), [](const EpisodeResult& a, const EpisodeResult& b) {
    return a.episode_id < b.episode_id;
  });
  std::ostringstream h;
  const std::string agent = s.value("agent", std::string("?"));
  std::string disabled;
  const nlohmann::json disabled_list = s.value("disabled", nlohmann::json::array());
  for (const auto& d : disabled_list) {
    disabled += (disabled.empty() ? "" : ",") + d.get<std::string>();
  }
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
    << "<title>sonar eval: " << escape(agent) << "</title><style>" << kStyle
    << "</style></head><body>\n";
  h << "<h1>ObjectNav evaluation: agent <code>" << escape(agent) << "</code>"
    << (disabled.empty() ? "" : " without " + escape(disabled)) << "</h1>\n";
  h << "<p class=\"small\">" << s.value("episodes", 0) << " episodes"
    << (s.value("complete", true) ? "" : " (run incomplete)") << ", seed " << s.value("seed", 0)
    << ", step limit " << s.value("max_steps", 0)
    << ". Intervals are 95 % (Wilson for SR, normal for SPL).</p>\n";
  h << "<div class=\"cards\">";
  auto card = [&](const char* name, const std::string& value, const std::string& sub) {
    h << "<div class=\"card\">" << name << "<b>" << value << "</b><span class=\"small\">" << sub
      << "</span></div>";
  };
  card("Success rate", pct(s.value("success", 0.0)) + " %",
       ci(s.value("success_ci", nlohmann::json())));
  card("SPL", pct(s.value("spl", 0.0)) + " %", ci(s.value("spl_ci", nlohmann::json())));
  card("SoftSPL", pct(s.value("soft_spl", 0.0)) + " %", "");
  card("Distance to success", fixed(s.value("dts", 0.0), 2) + " m", "mean DTS");
  card("Steps", fixed(s.value("steps_mean", 0.0), 1), "mean per episode");
  h << "</div>\n";

  h << "<h2>Per category</h2>\n<table><tr><th>category</th><th class=\"num\">episodes</th>"
    << "<th>success</th><th>SPL</th></tr>\n";
  const nlohmann::json per_category = s.value("per_category", nlohmann::json::object());
  for (const auto& [cat, c] : per_category.items()) {
    const double sr = c.value("success", 0.0), spl = c.value("spl", 0.0);
    h << "<tr><td>" << escape(cat) << "</td><td class=\"num\">" << c.value("episodes", 0)
      << "</td><td><span class=\"bar\" style=\"width:" << fixed(150 * sr, 0) << "px\"></span> "
      << pct(sr) << "</td><td><span class=\"bar spl\" style=\"width:" << fixed(150 * spl, 0)
      << "px\"></span> " << pct(spl) << "</td></tr>\n";
  }
  h << "</table>\n";

  h << "<h2>Outcomes</h2>\n<table><tr><th>reason</th><th class=\"num\">episodes</th></tr>\n";
  const nlohmann::json reasons = s.value("failure_reasons", nlohmann::json::object());
  for (const auto& [reason, n] : reasons.items()) {
    h << "<tr><td>" << escape(reason) << "</td><td class=\"num\">" << n.get<int>()
      << "</td></tr>\n";
  }
  h << "</table>\n";

  h << "<h2>Episodes</h2>\n<table><tr><th>episode</th><th>target</th><th>result</th>"
    << "<th class=\"num\">SPL</th><th class=\"num\">DTS [m]</th><th class=\"num\">steps</th>"
    << "<th class=\"num\">start [m]</th><th>agent</th><th>video</th><th>trajectory</th></tr>\n";
  for (const auto& r : results) {
    const std::string video = "videos/" + r.episode_id + ".mp4";
    const std::string traj = "trajectories/" + r.episode_id + ".png";
    const bool has_video = fs::exists(fs::path(out_dir) / video);
    const bool has_traj = fs::exists(fs::path(out_dir) / traj);
    std::string info;
    if (r.agent_info.contains("stop_reason")) {
      info = r.agent_info.value("stop_reason", std::string());
      if (r.agent_info.value("false_locks", 0) > 0)
        info += " (" + std::to_string(r.agent_info.value("false_locks", 0)) + " false locks)";
    }
    h << "<tr><td>" << escape(r.episode_id) << "</td><td>" << escape(r.object_category)
      << "</td><td class=\"" << (r.scores.success ? "ok" : "fail") << "\">"
      << escape(r.failure_reason) << "</td><td class=\"num\">" << fixed(r.scores.spl, 3)
      << "</td><td class=\"num\">" << fixed(r.scores.dts, 2) << "</td><td class=\"num\">" << r.steps
      << "</td><td class=\"num\">" << fixed(r.geodesic_start_m, 2) << "</td><td>" << escape(info)
      << "</td><td>" << (has_video ? "<a href=\"" + escape(video) + "\">mp4</a>" : std::string("–"))
      << "</td><td>"
      << (has_traj
              ? "<a href=\"" + escape(traj) + "\"><img class=\"thumb\" loading=\"lazy\" src=\"" +
                    escape(traj) + "\" alt=\"trajectory of " + escape(r.episode_id) + "\"></a>"
              : std::string("–"))
      << "</td></tr>\n";
  }
  h << "</table>\n</body></html>\n";
  return h.str();
}

}  // namespace sonar::eval
