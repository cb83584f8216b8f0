#pragma once

#include <vector>

#include <Eigen/Core>

#include "sonar/core/grid_geometry.hpp"
#include "sonar/mapping/fusion_map_builder.hpp"

namespace sonar::policy {

/// The four components of the paper's ablation (Table 2). All on: the full agent.
struct Components {
  bool stl = true;  ///< Single-Target Localization: CMap_target in target locking.
  bool mol = true;  ///< Multi-Object Localization: CMap_multi in target locking.
  bool tpm = true;  ///< Target Prediction Module: the 1/(D + eps) term of DAR.
  bool vm = true;   ///< Value Map: the V term of DAR.
  /// Not in the paper: a map per floor and stairs taken as exits (docs/agent.md, "Floors");
  /// off, one map for the whole episode, as a single-floor agent.
  bool floors = true;
};

/// Parses "STL,MOL,TPM,VM,FLOORS" style lists of disabled components (case-sensitive names);
/// throws core::InputError naming `flag` for an unknown name, or for a combination that leaves
/// nothing to lock with (STL and MOL) or nothing to score frontiers with (TPM and VM).
Components componentsWithout(const std::vector<std::string>& disabled, const std::string& flag);
/// The disabled names of a component set, in the order STL, MOL, TPM, VM, FLOORS.
std::vector<std::string> disabledNames(const Components& components);

/// The paper's dynamic weights (§3.4 item 3): w_pred = 1 − SCI, w_vlm = SCI; without TPM
/// w_vlm = 1 (w_pred = 0), without VM w_pred = 1 (w_vlm = 0).
struct DarWeights {
  double w_pred = 0.5;
  double w_vlm = 0.5;
};
DarWeights darWeights(double sci, const Components& components);

struct DarConfig {
  /// ε of DAR = w_pred / (D + ε) + w_vlm · V, with D the distance map normalised to [0, 1].
  double epsilon = 0.5;
  /// Not in the paper: DAR − travel_cost_per_m · (path cost to the cell [m]), the cost every
  /// frontier explorer since Yamauchi weighs a goal's gain against. 0 is the paper's DAR, which
  /// may send the agent across a big house for a small gain in score and back at the next
  /// choice. 0.2 chosen on 1 413 train-house episodes (docs/results.md, stop 36).
  double travel_cost_per_m = 0.2;
  /// Not in the paper's text, which leaves D's metric open: D is the path distance from the
  /// predicted point over the agent's planning map (unknown cells free, walls not), rather than
  /// the straight line, which ranks a frontier behind a wall as near the prediction.
  bool geodesic_distance = false;
  /// Not in the paper: V over its largest value among the candidates rather than over the map,
  /// so that the value term spans [0, w_vlm] over the frontiers it chooses among. The map's
  /// normaliser is its single best cell (often where the target, or a look-alike, was seen),
  /// which leaves the frontiers' values a small band beside the TPM term.
  bool value_over_candidates = false;
};

/// Distances from the predicted point to each candidate [m], and the largest such distance
/// over the map (D's normaliser), when D is not the straight line (DarConfig::geodesic_distance).
struct PredictedDistances {
  std::vector<float> to_candidate_m;  ///< One per candidate; +inf where not connected.
  double max_m = 0.0;
};

/// One candidate frontier cell and its score terms.
struct FrontierScore {
  core::CellIndex cell;     ///< Fusion-map cell.
  double distance_m = 0.0;  ///< Distance to the nearest predicted target point [m].
  double d_norm = 0.0;      ///< D(x, y): distance_m over the largest distance in the map.
  double value = 0.0;       ///< V_smoothed(x, y) (over the candidates' best, if so configured).
  double path_m = 0.0;      ///< Path cost from the agent (0 when none was given).
  double dar = 0.0;
};

/// Dual-model Aggregation Reasoning (paper §3.4 item 4, Eq. DAR):
/// DAR(x, y) = w_pred · 1 / (D(x, y) + ε) + w_vlm · V_smoothed(x, y) for each candidate cell.
/// D is the Euclidean distance to the nearest predicted point, normalised to [0, 1] by its
/// largest value over the box [lo, hi] of mapped cells (the domain V is normalised over).
/// With DarConfig::travel_cost_per_m > 0 the candidates' path costs `path_m` (one per candidate,
/// or empty for none) are charged against the score. Given `distances` (one per candidate), D is
/// those over their `max_m` instead of the Euclidean distance; a candidate not connected to the
/// prediction has D = 1.
class DarScorer {
 public:
  explicit DarScorer(const DarConfig& config = {}) : config_(config) {}

  std::vector<FrontierScore> score(const core::GridGeometry& geometry,
                                   const std::vector<core::CellIndex>& candidates,
                                   const std::vector<Eigen::Vector2d>& predicted_m,
                                   const mapping::FusionMaps::FloatLayer& smoothed_value,
                                   const core::CellIndex& lo, const core::CellIndex& hi,
                                   const DarWeights& weights, const std::vector<float>& path_m = {},
                                   const PredictedDistances* distances = nullptr) const;
  /// Index of the highest DAR (the first on ties), or -1 for no candidates. Eq. (arg max).
  static int best(const std::vector<FrontierScore>& scores);

 private:
  DarConfig config_;
};

}  // namespace sonar::policy
