#include "sonar/eval/dataset_maker.hpp"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>

#include "sonar/core/categories.hpp"
#include "sonar/core/error.hpp"
#include "sonar/core/rng.hpp"
#include "sonar/sim/geodesic.hpp"
#include "sonar/sim/house_generator.hpp"
#include "sonar/sim/house_priors.hpp"
#include "sonar/sim/scene_check.hpp"
#include "sonar/sim/scene_io.hpp"

namespace sonar::eval {

namespace fs = std::filesystem;

namespace {

// The fixed splits (splitSpec's doc comment says what each is for).
struct SplitRow {
  const char* name;
  std::uint64_t first_seed, last_seed;
  int episodes_per_house;
  std::uint64_t episode_stream;
  int keep_first;
  bool hard;  // mp3d houses, realistic perception
};
constexpr SplitRow kSplits[] = {
    {"val", 1001, 1011, 200, 7001, 0, false},
    {"val_mini", 1001, 1011, 200, 7001, 20, false},
    {"train", 1, 100, 20, 7002, 0, false},
    {"dev", 1, 11, 20, 7003, 0, false},
    {"val_hard", 4001, 4011, 200, 7101, 0, true},
    {"val_hard_mini", 4001, 4011, 200, 7101, 20, true},
    {"train_hard", 3001, 3100, 20, 7102, 0, true},
    {"dev_hard", 3001, 3011, 20, 7103, 0, true},
};

}  // namespace

SplitSpec splitSpec(const std::string& name) {
  for (const SplitRow& row : kSplits) {
    if (name != row.name) continue;
    SplitSpec s;
    s.name = name;
    for (std::uint64_t x = row.first_seed; x <= row.last_seed; ++x) s.house_seeds.push_back(x);
    s.episodes_per_house = row.episodes_per_house;
    s.episode_stream = row.episode_stream;
    s.keep_first = row.keep_first;
    if (row.hard) {
      s.profile = "mp3d";
      s.detector = "realistic";
    }
    return s;
  }
  std::string names;
  for (const auto& n : splitNames()) names += (names.empty() ? "" : ", ") + n;
  throw core::InputError("--split", "", "expected one of " + names + ", got '" + name + "'");
}

const std::vector<std::string>& splitNames() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> names;
    for (const SplitRow& row : kSplits) names.emplace_back(row.name);
    return names;
  }();
  return kNames;
}

sim::Scene splitHouse(const SplitSpec& split, std::size_t index) {
  const sim::HousePriors& priors = sim::housePriorsForProfile(split.profile);
  return sim::generateHouse(split.house_seeds.at(index), sim::houseConfigForPriors(priors), priors);
}

void makeSceneEpisodes(const sim::Scene& scene, const std::string& scene_id, int count,
                       std::uint64_t seed, const DatasetMakerConfig& config, EpisodeDataset& out) {
  const sim::NavGrid grid = sim::buildNavGrid(scene, config.navigability);
  const auto view_points = sim::computeViewPoints(scene, grid, config.view_points);
  std::map<int, std::vector<std::size_t>> objects_of;  // goal category id -> object indices
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const auto label = core::labelId(scene.objects[i].category);
    if (label && core::isGoalCategory(*label) && !view_points[i].empty())
      objects_of[*label].push_back(i);
  }
  std::vector<core::CellIndex> starts;
  for (int r = 0; r < grid.geometry.rows(); ++r) {
    for (int c = 0; c < grid.geometry.cols(); ++c) {
      if (grid.inMainComponent({r, c})) starts.push_back({r, c});
    }
  }
  std::map<int, sim::GeodesicField> fields;
  for (const auto& [category, indices] : objects_of) {
    std::vector<Eigen::Vector2d> sources;
    std::vector<GoalObject> goals;
    for (std::size_t i : indices) {
      sources.insert(sources.end(), view_points[i].begin(), view_points[i].end());
      const auto& o = scene.objects[i];
      goals.push_back({o.id, o.category, o.position, view_points[i]});
    }
    fields.emplace(category, sim::GeodesicField(grid, sources));
    out.goals_by_category[goalsKey(scene_id, core::goalCategories()[category])] = std::move(goals);
  }

  core::Rng rng(seed);
  std::vector<int> categories;
  for (const auto& entry : objects_of) categories.push_back(entry.first);
  std::vector<int> deck;
  std::size_t dealt = 0;
  int made = 0;
  while (made < count && !categories.empty()) {
    if (dealt == deck.size()) {
      deck = categories;
      for (std::size_t i = deck.size(); i > 1; --i) {  // Fisher-Yates with our own RNG
        std::swap(deck[i - 1], deck[rng.uniformInt(0, static_cast<int>(i) - 1)]);
      }
      dealt = 0;
    }
    const int category = deck[dealt++];
    const auto& field = fields.at(category);
    bool found = false;
    for (int attempt = 0; attempt < config.start_attempts && !found; ++attempt) {
      const auto& cell = starts[rng.uniformInt(0, static_cast<int>(starts.size()) - 1)];
      const Eigen::Vector2d p = grid.geometry.position(cell);
      const auto d = field.at(p);
      if (!d || *d < config.min_geodesic_m || *d > config.max_geodesic_m) continue;
      Episode e;
      e.episode_id = fs::path(scene_id).stem().string() + "_" + std::to_string(made);
      e.scene_id = scene_id;
      e.object_category = core::goalCategories()[category];
      e.start_position = p;
      e.start_yaw_rad = rng.uniform(-M_PI, M_PI);
      e.geodesic_distance_m = *d;
      double best = 1e18;
      for (const auto& g : out.goals_by_category.at(goalsKey(scene_id, e.object_category))) {
        best = std::min(best, (g.position.head<2>() - p).norm());
      }
      e.euclidean_distance_m = best;
      out.episodes.push_back(e);
      ++made;
      found = true;
    }
    if (!found) {
      // No start in [min, max] for this category here: drop it and deal on.
      categories.erase(std::remove(categories.begin(), categories.end(), category),
                       categories.end());
      deck.erase(std::remove(deck.begin() + static_cast<long>(dealt), deck.end(), category),
                 deck.end());
    }
  }
}

EpisodeDataset makeSplit(const SplitSpec& split, const std::string& out_dir,
                         const DatasetMakerConfig& config,
                         const std::function<void(int, int)>& progress) {
  EpisodeDataset ds;
  fs::create_directories(fs::path(out_dir) / "scenes");
  std::vector<std::uint64_t> seeds_json(split.house_seeds.begin(), split.house_seeds.end());
  ds.info = {
      {"split", split.name},
      {"house_seeds", seeds_json},
      {"episodes_per_house", split.keep_first > 0 ? split.keep_first : split.episodes_per_house},
      {"generator", "sonar-house-generator-v1"},
      {"min_geodesic_m", config.min_geodesic_m},
      {"max_geodesic_m", config.max_geodesic_m},
      {"view_point_lattice_m", config.view_points.stride_cells * config.navigability.cell_size_m}};
  if (split.profile != "default") {
    // The easy splits' info stays as it was, so they regenerate byte-identically.
    ds.info["generator"] = "sonar-house-generator-v1-" + split.profile;
    ds.info["profile"] = split.profile;
    ds.info["detector"] = split.detector;
  }
  int index = 0;
  for (std::size_t h = 0; h < split.house_seeds.size(); ++h) {
    const std::uint64_t seed = split.house_seeds[h];
    const sim::Scene house = splitHouse(split, h);
    const std::string scene_id = "scenes/" + house.name + ".json";
    sim::saveScene(house, (fs::path(out_dir) / scene_id).string());
    EpisodeDataset part;
    makeSceneEpisodes(house, scene_id, split.episodes_per_house,
                      core::mixSeed(split.episode_stream, seed), config, part);
    if (split.keep_first > 0 && static_cast<int>(part.episodes.size()) > split.keep_first) {
      part.episodes.resize(split.keep_first);
    }
    ds.episodes.insert(ds.episodes.end(), part.episodes.begin(), part.episodes.end());
    ds.goals_by_category.insert(part.goals_by_category.begin(), part.goals_by_category.end());
    if (progress) progress(++index, static_cast<int>(split.house_seeds.size()));
  }
  return ds;
}

EpisodeDataset makeSceneSet(
    const std::vector<std::string>& scene_paths, const std::string& name, int episodes_per_scene,
    const std::string& out_dir, const DatasetMakerConfig& config,
    const std::function<void(const std::string&, const std::string&)>& skipped,
    const std::function<void(int, int)>& progress) {
  EpisodeDataset ds;
  fs::create_directories(fs::path(out_dir) / "scenes");
  std::vector<std::string> names;
  // Why a scene file cannot be used, or nullopt when it can (then `scene` holds it).
  auto unusable = [&](const std::string& path, sim::Scene& scene) -> std::optional<std::string> {
    try {
      scene = sim::loadScene(path);
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    if (std::find(names.begin(), names.end(), scene.name) != names.end())
      return "another scene is also named '" + scene.name + "'";
    const sim::SceneCheckResult check =
        sim::checkScene(scene, {config.navigability, sim::ViewPointConfig{}});
    if (check.valid) return std::nullopt;
    return "fails sonar scene check: " + check.problems.front() +
           (check.problems.size() > 1
                ? " (and " + std::to_string(check.problems.size() - 1) + " more)"
                : "");
  };
  int index = 0;
  for (const auto& path : scene_paths) {
    sim::Scene scene;
    if (const auto reason = unusable(path, scene)) {
      skipped(path, *reason);
    } else {
      names.push_back(scene.name);
      const std::string scene_id = "scenes/" + scene.name + ".json";
      sim::saveScene(scene, (fs::path(out_dir) / scene_id).string());
      EpisodeDataset part;
      makeSceneEpisodes(scene, scene_id, episodes_per_scene,
                        core::mixSeed(core::hashString(name), core::hashString(scene.name)), config,
                        part);
      ds.episodes.insert(ds.episodes.end(), part.episodes.begin(), part.episodes.end());
      ds.goals_by_category.insert(part.goals_by_category.begin(), part.goals_by_category.end());
    }
    if (progress) progress(++index, static_cast<int>(scene_paths.size()));
  }
  ds.info = {
      {"split", name},
      {"scenes", names},
      {"episodes_per_scene", episodes_per_scene},
      {"generator", "scene files"},
      {"min_geodesic_m", config.min_geodesic_m},
      {"max_geodesic_m", config.max_geodesic_m},
      {"view_point_lattice_m", config.view_points.stride_cells * config.navigability.cell_size_m}};
  return ds;
}

}  // namespace sonar::eval
