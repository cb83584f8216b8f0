#include "sonar/policy/dar_scorer.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "sonar/core/error.hpp"

namespace sonar::policy {

Components componentsWithout(const std::vector<std::string>& disabled, const std::string& flag) {
  Components c;
  for (const std::string& name : disabled) {
    if (name == "STL") {
      c.stl = false;
    } else if (name == "MOL") {
      c.mol = false;
    } else if (name == "TPM") {
      c.tpm = false;
    } else if (name == "VM") {
      c.vm = false;
    } else if (name == "FLOORS") {
      c.floors = false;
    } else {
      throw core::InputError(
          flag, "", "unknown component '" + name + "' (expected STL, MOL, TPM, VM or FLOORS)");
    }
  }
  if (!c.stl && !c.mol)
    throw core::InputError(flag, "",
                           "disabling both STL and MOL leaves no map to lock a target with");
  if (!c.tpm && !c.vm)
    throw core::InputError(flag, "",
                           "disabling both TPM and VM leaves nothing to score frontiers with "
                           "(use --agent frontier for nearest-frontier exploration)");
  return c;
}

std::vector<std::string> disabledNames(const Components& c) {
  std::vector<std::string> out;
  if (!c.stl) out.push_back("STL");
  if (!c.mol) out.push_back("MOL");
  if (!c.tpm) out.push_back("TPM");
  if (!c.vm) out.push_back("VM");
  if (!c.floors) out.push_back("FLOORS");
  return out;
}

DarWeights darWeights(double sci, const Components& components) {
  const double s = std::clamp(sci, 0.0, 1.0);
  DarWeights w{1.0 - s, s};  // Eq. (weights): sparse scenes trust the TPM, dense ones the VLM
  if (!components.tpm) w = {0.0, 1.0};
  if (!components.vm) w = {1.0, 0.0};
  return w;
}

std::vector<FrontierScore> DarScorer::score(const core::GridGeometry& g,
                                            const std::vector<core::CellIndex>& candidates,
                                            const std::vector<Eigen::Vector2d>& predicted,
                                            const mapping::FusionMaps::FloatLayer& value,
                                            const core::CellIndex& lo, const core::CellIndex& hi,
                                            const DarWeights& w, const std::vector<float>& path_m,
                                            const PredictedDistances* distances) const {
  if (!path_m.empty() && path_m.size() != candidates.size())
    throw std::invalid_argument("DarScorer::score: one path cost per candidate");
  if (distances != nullptr && distances->to_candidate_m.size() != candidates.size())
    throw std::invalid_argument("DarScorer::score: one predicted distance per candidate");
  auto nearest = [&](const Eigen::Vector2d& p) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& q : predicted) best = std::min(best, (p - q).norm());
    return best;
  };
  // The farthest point of a box from any point is one of its corners.
  double d_max = 0.0;
  for (const auto& corner : {core::CellIndex{lo.row, lo.col}, core::CellIndex{lo.row, hi.col},
                             core::CellIndex{hi.row, lo.col}, core::CellIndex{hi.row, hi.col}}) {
    d_max = std::max(d_max, nearest(g.position(corner)));
  }
  float value_scale = 1.0f;
  if (config_.value_over_candidates) {
    float best = 0.0f;
    for (const core::CellIndex& c : candidates) best = std::max(best, value(c.row, c.col));
    value_scale = best > 0.0f ? 1.0f / best : 0.0f;
  }
  std::vector<FrontierScore> out;
  out.reserve(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const core::CellIndex& c = candidates[i];
    FrontierScore s;
    s.cell = c;
    s.value = value(c.row, c.col) * value_scale;
    if (distances != nullptr && distances->max_m > 0.0) {
      s.distance_m = distances->to_candidate_m[i];
      s.d_norm = std::min(1.0, s.distance_m / distances->max_m);  // +inf: not connected, 1
    } else if (!predicted.empty() && d_max > 0.0) {
      s.distance_m = nearest(g.position(c));
      s.d_norm = std::min(1.0, s.distance_m / d_max);
    } else {
      s.d_norm = 1.0;  // no prediction: the TPM term is the same everywhere
    }
    s.dar = w.w_pred / (s.d_norm + config_.epsilon) + w.w_vlm * s.value;  // Eq. (DAR)
    if (!path_m.empty()) {
      s.path_m = path_m[i];
      s.dar -= config_.travel_cost_per_m * s.path_m;
    }
    out.push_back(s);
  }
  return out;
}

int DarScorer::best(const std::vector<FrontierScore>& scores) {
  int best = -1;
  for (int i = 0; i < static_cast<int>(scores.size()); ++i) {
    if (best < 0 || scores[i].dar > scores[best].dar) best = i;
  }
  return best;
}

}  // namespace sonar::policy
