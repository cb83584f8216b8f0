#pragma once

#include <nlohmann/json.hpp>

#include "sonar/eval/dataset.hpp"

namespace sonar::eval {

/// The statistics a benchmark is compared by (docs/benchmark.md), as JSON: `episodes`,
/// `scenes`, `categories` (distinct goal categories with episodes), `episodes_per_category`
/// {min, max}, `geodesic_start_m` {mean, median, p90, max}, `geodesic_over_euclidean_mean`,
/// and over the scenes `navigable_area_m2` and `rooms` {mean, median, min, max} (navigable
/// area as `sonar scene info` reports it), plus the dataset's `profile` and `detector`.
/// Loads every scene once from the dataset's folder; throws core::InputError naming a scene
/// file that cannot be read.
nlohmann::json datasetStatistics(const EpisodeDataset& dataset);

}  // namespace sonar::eval
