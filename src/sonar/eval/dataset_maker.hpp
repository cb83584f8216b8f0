#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sonar/eval/dataset.hpp"
#include "sonar/sim/navigability.hpp"
#include "sonar/sim/scene.hpp"
#include "sonar/sim/view_points.hpp"

namespace sonar::eval {

/// Which houses a split uses and how many episodes each gets.
struct SplitSpec {
  std::string name;
  std::vector<std::uint64_t> house_seeds;
  int episodes_per_house = 20;
  std::uint64_t episode_stream = 0;  ///< Seeds the episode draw (dev differs from train).
  int keep_first = 0;                ///< > 0: keep only the first K episodes of each house.
  std::string profile = "default";   ///< House generator profile (sim::housePriorsForProfile).
  /// Simulated detector preset the split is evaluated with unless --detector says otherwise.
  std::string detector = "default";
  bool multi_floor = false;  ///< Houses of 2 or 3 storeys (every third seed: 3) with stairs.
};

/// The fixed splits. Easy benchmark (default profile): val (houses 1001-1011, 200 episodes
/// each), val_mini (the first 20 of each val house), train (houses 1-100, 20 each, for the
/// TPM), dev (houses 1-11 of train, 20 other episodes each). Hard benchmark (mp3d profile,
/// `realistic` perception; docs/benchmark.md): val_hard (houses 4001-4011, 200 each),
/// val_hard_mini (the first 20 of each), train_hard (houses 3001-3100, 20 each), dev_hard
/// (houses 3001-3011 of train_hard, 20 other episodes each). Multi-floor benchmark (mp3d
/// houses of 2-3 storeys, `realistic` perception; docs/benchmark.md): val_floors (houses
/// 6001-6011, 200 each), val_floors_mini (the first 20 of each), train_floors (5001-5100, 20
/// each), dev_floors (5001-5011, 20 other episodes each). Throws core::InputError for another
/// name.
SplitSpec splitSpec(const std::string& name);

/// Names of the fixed splits, in the order splitSpec documents them.
const std::vector<std::string>& splitNames();

/// The split's house `index` (0-based into house_seeds), as makeSplit generates it.
sim::Scene splitHouse(const SplitSpec& split, std::size_t index);

struct DatasetMakerConfig {
  double min_geodesic_m = 1.0;   ///< Start to nearest view point, at least [m].
  double max_geodesic_m = 30.0;  ///< ... and at most [m].
  int start_attempts = 400;      ///< Start draws per episode before a category is given up.
  sim::NavigabilityConfig navigability;
  sim::ViewPointConfig view_points = [] {
    sim::ViewPointConfig c;
    // A 10 cm lattice: any point of a view-point region is within 7 cm of a stored point,
    // so "within 0.1 m of a view point" keeps its meaning at a tenth of the file size.
    c.stride_cells = 2;
    return c;
  }();
};

/// Goal objects (goal categories with at least one view point) and episodes for one house.
/// Categories are dealt from a reshuffled deck, so in any prefix of the episodes no category
/// has more than one episode over any other. Deterministic in `seed`.
void makeSceneEpisodes(const sim::Scene& scene, const std::string& scene_id, int count,
                       std::uint64_t seed, const DatasetMakerConfig& config, EpisodeDataset& out);

/// Generates the split's houses into `out_dir`/scenes and returns the dataset (scene ids
/// relative to out_dir). Calls `progress(house_index, house_count)` after each house.
EpisodeDataset makeSplit(const SplitSpec& split, const std::string& out_dir,
                         const DatasetMakerConfig& config,
                         const std::function<void(int, int)>& progress = {});

/// Episodes for any scene files (e.g. imported ProcTHOR houses) under the rules of the
/// built-in splits: each valid scene is copied to `out_dir`/scenes/<name>.json and gets
/// `episodes_per_scene` episodes seeded by its name. A scene that cannot be read, fails
/// `sonar scene check` or repeats a name is skipped: `skipped(path, reason)` is called and the
/// run goes on. Calls `progress(index, count)` after each file.
EpisodeDataset makeSceneSet(
    const std::vector<std::string>& scene_paths, const std::string& name, int episodes_per_scene,
    const std::string& out_dir, const DatasetMakerConfig& config,
    const std::function<void(const std::string&, const std::string&)>& skipped,
    const std::function<void(int, int)>& progress = {});

}  // namespace sonar::eval
