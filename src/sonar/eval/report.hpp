#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sonar/eval/metrics.hpp"

namespace sonar::eval {

/// A self-contained HTML report of a run (summary.html): the headline metrics with their 95 %
/// intervals, per-category bars, failure reasons and the episode list, linking each episode's
/// video (videos/<id>.mp4) and trajectory picture (trajectories/<id>.png) when they exist in
/// `out_dir`. Inline CSS only: it opens from disk with no server, network or script.
std::string summaryHtml(const nlohmann::json& summary, std::vector<EpisodeResult> results,
                        const std::string& out_dir);

}  // namespace sonar::eval
