#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sonar/eval/metrics.hpp"

namespace sonar::eval {

/// Every line of an episodes.jsonl, read only. Throws core::InputError naming the file, the line
/// and what is wrong when a line is not an episode result or an episode id repeats.
std::vector<EpisodeResult> readEpisodeResults(const std::string& path);

/// Mean and 95 % normal interval of the per-episode differences a − b over the episode ids both
/// maps hold: {"mean", "ci": [lo, hi], "episodes"}; null when they share none.
nlohmann::json pairedDifference(const std::map<std::string, double>& a,
                                const std::map<std::string, double>& b);

/// Two runs on the same episodes, paired by episode id (docs/evaluation.md, `sonar compare`):
/// each run's SR and SPL with intervals and failure reasons over the shared episodes, the paired
/// differences a − b, which episodes only one run solves (with the other's failure reason), the
/// failures both share, the differences by the start's geodesic distance and per scene, and the
/// largest SR lead a could have over b while the shared failures stay. Throws core::InputError
/// when the runs share no episode.
nlohmann::json compareRuns(const std::vector<EpisodeResult>& a, const std::vector<EpisodeResult>& b,
                           const std::string& a_name, const std::string& b_name);

/// A rate in [0, 1] as a percentage with one decimal: 0.8864 → "88.6".
std::string percentText(double rate);
/// A 95 % interval [lo, hi] of rates as "[lo, hi]" in percent.
std::string intervalText(const nlohmann::json& ci);

/// The comparison as Markdown tables.
std::string comparisonMarkdown(const nlohmann::json& comparison);

}  // namespace sonar::eval
