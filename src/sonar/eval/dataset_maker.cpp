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
  bool hard;    // mp3d houses, realistic perception
  bool floors;  // 2-3 storeys joined by stairs
};
constexpr SplitRow kSplits[] = {
    {"val", 1001, 1011, 200, 7001, 0, false, false},
    {"val_mini", 1001, 1011, 200, 7001, 20, false, false},
    {"train", 1, 100, 20, 7002, 0, false, false},
    {"dev", 1, 11, 20, 7003, 0, false, false},
    {"val_hard", 4001, 4011, 200, 7101, 0, true, false},
    {"val_hard_mini", 4001, 4011, 200, 7101, 20, true, false},
    {"train_hard", 3001, 3100, 20, 7102, 0, true, false},
    {"dev_hard", 3001, 3011, 20, 7103, 0, true, false},
    {"val_floors", 6001, 6011, 200, 7201, 0, true, true},
    {"val_floors_mini", 6001, 6011, 200, 7201, 20, true, true},
    {"train_floors", 5001, 5100, 20, 7202, 0, true, true},
    {"dev_floors", 5001, 5011, 20, 7203, 0, true, true},
};

/// Storeys of a floors split's house: 3 for every third seed, else 2.
int storeys(std::uint64_t seed) { return seed % 3 == 0 ? 3 : 2; }

/// Share of a multi-floor house's episodes drawn to want their nearest goal on another floor
/// than the start. Many categories have instances on every floor, so fewer episodes end up
/// cross-floor: 0.4 gives about a fifth (docs/benchmark.md).
constexpr double kCrossFloorDraw = 0.3;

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
    s.multi_floor = row.floors;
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
  const std::uint64_t seed = split.house_seeds.at(index);
  if (split.multi_floor)
    return sim::generateMultiFloorHouse(seed, storeys(seed), sim::houseConfigForPriors(priors),
                                        priors);
  return sim::generateHouse(seed, sim::houseConfigForPriors(priors), priors);
}

void makeSceneEpisodes(const sim::Scene& scene, const std::string& scene_id, int count,
                       std::uint64_t seed, const DatasetMakerConfig& config, EpisodeDataset& out) {
  const sim::LayeredNav nav = sim::buildLayeredNav(scene, config.navigability);
  const int floors = scene.floorCount();
  std::vector<const sim::NavGrid*> floor_grids;
  for (int f = 0; f < floors; ++f) floor_grids.push_back(&nav.layers[f]);
  const auto& geometry = nav.geometry();
  const auto view_points = sim::computeViewPoints(scene, floor_grids, config.view_points);
  std::map<int, std::vector<std::size_t>> objects_of;  // goal category id -> object indices
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const auto label = core::labelId(scene.objects[i].category);
    if (label && core::isGoalCategory(*label) && !view_points[i].empty())
      objects_of[*label].push_back(i);
  }
  // Starts: the main component's cells of every floor (never on a flight).
  std::vector<std::pair<core::CellIndex, int>> starts;
  for (int f = 0; f < floors; ++f) {
    for (int r = 0; r < geometry.rows(); ++r) {
      for (int c = 0; c < geometry.cols(); ++c) {
        if (nav.layers[f].inMainComponent({r, c})) starts.push_back({{r, c}, f});
      }
    }
  }
  std::map<int, sim::GeodesicField> fields;
  // In a multi-floor house, also the distance to the goals of each floor alone: the nearest
  // goal's floor is the one whose field is smallest at the start.
  std::map<int, std::vector<sim::GeodesicField>> floor_fields;
  for (const auto& [category, indices] : objects_of) {
    std::vector<std::pair<Eigen::Vector2d, int>> sources;
    std::vector<std::vector<std::pair<Eigen::Vector2d, int>>> by_floor(floors);
    std::vector<GoalObject> goals;
    for (std::size_t i : indices) {
      const auto& o = scene.objects[i];
      const int floor = scene.roomFloor(o.room_id);
      for (const auto& v : view_points[i]) {
        sources.emplace_back(v, floor);
        by_floor[floor].emplace_back(v, floor);
      }
      goals.push_back({o.id, o.category, o.position, view_points[i], scene.elevation(floor)});
    }
    fields.emplace(category, sim::GeodesicField(nav, sources));
    if (floors > 1) {
      for (const auto& s : by_floor) floor_fields[category].emplace_back(nav, s);
    }
    out.goals_by_category[goalsKey(scene_id, core::goalCategories()[category])] = std::move(goals);
  }
  auto nearest_goal_floor = [&](int category, const Eigen::Vector2d& p, int layer) {
    int best = -1;
    double best_d = 1e18;
    for (int f = 0; f < floors; ++f) {
      const auto d = floor_fields.at(category)[f].at(p, layer);
      if (d && *d < best_d) {
        best_d = *d;
        best = f;
      }
    }
    return best;
  };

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
    // Multi-floor houses: a seeded share of the episodes wants its goal on another floor (for
    // the first three quarters of the attempts; then any start in range will do).
    const bool want_cross = floors > 1 && rng.bernoulli(kCrossFloorDraw);
    bool found = false;
    for (int attempt = 0; attempt < config.start_attempts && !found; ++attempt) {
      const auto& [cell, layer] = starts[rng.uniformInt(0, static_cast<int>(starts.size()) - 1)];
      const Eigen::Vector2d p = geometry.position(cell);
      const auto d = field.at(p, layer);
      if (!d || *d < config.min_geodesic_m || *d > config.max_geodesic_m) continue;
      std::optional<EpisodeFloors> episode_floors;
      if (floors > 1) {
        episode_floors = EpisodeFloors{layer, nearest_goal_floor(category, p, layer)};
        episode_floors->goal_on_start_floor =
            floor_fields.at(category)[layer].at(p, layer).has_value();
        if (attempt < 3 * config.start_attempts / 4 && episode_floors->sameFloor() == want_cross)
          continue;
      }
      Episode e;
      e.episode_id = fs::path(scene_id).stem().string() + "_" + std::to_string(made);
      e.scene_id = scene_id;
      e.object_category = core::goalCategories()[category];
      e.start_position = p;
      e.start_height_m = scene.elevation(layer);
      e.floors = episode_floors;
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
  if (split.multi_floor) {
    ds.info["storeys"] = "2, or 3 for every third house seed";
    ds.info["cross_floor_draw"] = kCrossFloorDraw;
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
