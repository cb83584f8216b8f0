#include "sonar/policy/target_locker.hpp"

#include <algorithm>
#include <cmath>

namespace sonar::policy {

bool TargetLocker::triggers(const mapping::FusionMaps& m, int target, int r, int c) const {
  if (components_.stl)
    return m.target_semantic(r, c) && m.target_confidence(r, c) > config_.lock_confidence;
  return m.multi_label(r, c) == target && m.multi_confidence(r, c) > config_.lock_confidence;
}

float TargetLocker::fusion(const mapping::FusionMaps& m, int target, int r, int c) const {
  const bool in_target = m.target_semantic(r, c) != 0;
  const bool in_multi = m.multi_label(r, c) == target;
  if (components_.stl && components_.mol) {
    return in_target && in_multi ? 0.5f * (m.target_confidence(r, c) + m.multi_confidence(r, c))
                                 : 0.0f;
  }
  if (components_.stl) return in_target ? m.target_confidence(r, c) : 0.0f;
  return in_multi ? m.multi_confidence(r, c) : 0.0f;
}

std::optional<TargetLock> TargetLocker::find(const mapping::FusionMaps& m, int target,
                                             const core::CellIndex& lo, const core::CellIndex& hi,
                                             const std::vector<std::uint8_t>& rejected) const {
  const core::GridGeometry& g = m.geometry;
  auto is_rejected = [&](int r, int c) {
    return !rejected.empty() && rejected[static_cast<std::size_t>(r) * g.cols() + c] != 0;
  };
  bool triggered = false;
  TargetLock lock;
  for (int r = std::max(0, lo.row); r <= std::min(g.rows() - 1, hi.row); ++r) {
    for (int c = std::max(0, lo.col); c <= std::min(g.cols() - 1, hi.col); ++c) {
      if (is_rejected(r, c)) continue;
      triggered = triggered || triggers(m, target, r, c);
      const float f = fusion(m, target, r, c);
      if (f > lock.confidence) {
        lock.confidence = f;
        lock.peak = {r, c};
      }
    }
  }
  if (!triggered || lock.confidence <= 0.0) return std::nullopt;
  // Centre of the peak's neighbourhood, weighted by CMap_fusion.
  const int radius = static_cast<int>(std::ceil(config_.neighbourhood_radius_m / g.resolution()));
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double weight = 0.0;
  for (int r = lock.peak.row - radius; r <= lock.peak.row + radius; ++r) {
    for (int c = lock.peak.col - radius; c <= lock.peak.col + radius; ++c) {
      if (!g.contains({r, c}) || is_rejected(r, c)) continue;
      const Eigen::Vector2d p = g.position({r, c});
      if ((p - g.position(lock.peak)).norm() > config_.neighbourhood_radius_m) continue;
      const float f = fusion(m, target, r, c);
      if (f <= 0.0f) continue;
      sum += f * p;
      weight += f;
      lock.cells_m.push_back(p);
    }
  }
  lock.centre_m = sum / weight;
  return lock;
}

}  // namespace sonar::policy
