#include "sonar/eval/dataset_stats.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <numeric>
#include <set>

#include "sonar/core/statistics.hpp"
#include "sonar/sim/scene_check.hpp"
#include "sonar/sim/scene_io.hpp"

namespace sonar::eval {

namespace {

namespace fs = std::filesystem;

nlohmann::json spread(std::vector<double> v) {
  if (v.empty()) return nullptr;
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  return {{"mean", mean},
          {"median", core::quantile(v, 0.5)},
          {"min", core::quantile(v, 0.0)},
          {"p90", core::quantile(v, 0.9)},
          {"max", core::quantile(v, 1.0)}};
}

}  // namespace

nlohmann::json datasetStatistics(const EpisodeDataset& ds) {
  std::map<std::string, int> per_category;
  std::set<std::string> scene_ids;
  std::vector<double> geodesic, ratio;
  for (const auto& e : ds.episodes) {
    ++per_category[e.object_category];
    scene_ids.insert(e.scene_id);
    geodesic.push_back(e.geodesic_distance_m);
    if (e.euclidean_distance_m > 0.0)
      ratio.push_back(e.geodesic_distance_m / e.euclidean_distance_m);
  }
  std::vector<double> navigable, rooms;
  for (const auto& id : scene_ids) {
    const sim::Scene scene = sim::loadScene((fs::path(ds.base_dir) / id).string());
    const nlohmann::json info = sim::sceneInfo(scene);
    navigable.push_back(info["navigable_area_m2"].get<double>());
    rooms.push_back(static_cast<double>(scene.rooms.size()));
  }
  int least = 0, most = 0;
  if (!per_category.empty()) {
    least = most = per_category.begin()->second;
    for (const auto& [category, n] : per_category) {
      least = std::min(least, n);
      most = std::max(most, n);
    }
  }
  nlohmann::json j;
  j["split"] = ds.info.value("split", "");
  j["profile"] = ds.info.value("profile", "default");
  j["detector"] = ds.info.value("detector", "default");
  j["episodes"] = ds.episodes.size();
  j["scenes"] = scene_ids.size();
  j["categories"] = per_category.size();
  j["episodes_per_category"] = {{"min", least}, {"max", most}};
  j["geodesic_start_m"] = spread(geodesic);
  j["geodesic_over_euclidean_mean"] =
      ratio.empty() ? 0.0 : std::accumulate(ratio.begin(), ratio.end(), 0.0) / ratio.size();
  j["navigable_area_m2"] = spread(navigable);
  j["rooms"] = spread(rooms);
  return j;
}

}  // namespace sonar::eval
