#include "sonar/policy/target_locker.hpp"

#include <algorithm>
#include <cmath>

#include "sonar/planning/grid_planner.hpp"

namespace sonar::policy {

namespace {

bool isRejected(const std::vector<std::uint8_t>& rejected, const core::GridGeometry& g, int r,
                int c) {
  return !rejected.empty() && rejected[static_cast<std::size_t>(g.linear({r, c}))] != 0;
}

}  // namespace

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
  return search(m, target, lo, hi, rejected, true);
}

std::optional<TargetLock> TargetLocker::findBest(const mapping::FusionMaps& m, int target,
                                                 const core::CellIndex& lo,
                                                 const core::CellIndex& hi,
                                                 const std::vector<std::uint8_t>& rejected,
                                                 double min_confidence) const {
  auto lock = search(m, target, lo, hi, rejected, false);
  if (lock && lock->confidence < min_confidence) return std::nullopt;
  return lock;
}

std::optional<TargetLock> TargetLocker::search(const mapping::FusionMaps& m, int target,
                                               const core::CellIndex& lo, const core::CellIndex& hi,
                                               const std::vector<std::uint8_t>& rejected,
                                               bool need_trigger) const {
  const core::GridGeometry& g = m.geometry;
  const int r0 = std::max(0, lo.row), r1 = std::min(g.rows() - 1, hi.row);
  const int c0 = std::max(0, lo.col), c1 = std::min(g.cols() - 1, hi.col);
  if (r1 < r0 || c1 < c0) return std::nullopt;
  // Where the peak may be: near the cells meeting the lock condition, or anywhere.
  const bool anywhere = !need_trigger || config_.trigger_radius_m < 0.0;
  planning::Mask near;
  if (need_trigger) {
    near = planning::Mask::Zero(r1 - r0 + 1, c1 - c0 + 1);
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        if (!isRejected(rejected, g, r, c) && triggers(m, target, r, c)) near(r - r0, c - c0) = 1;
      }
    }
    if (!near.any()) return std::nullopt;
    if (!anywhere) near = planning::inflate(near, config_.trigger_radius_m / g.resolution());
  }
  TargetLock lock;
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      if (isRejected(rejected, g, r, c) || !(anywhere || near(r - r0, c - c0))) continue;
      const float f = fusion(m, target, r, c);
      if (f > lock.confidence) {
        lock.confidence = f;
        lock.peak = {r, c};
      }
    }
  }
  if (lock.confidence <= 0.0) return std::nullopt;
  return withCentre(std::move(lock), m, target, rejected);
}

TargetLock TargetLocker::withCentre(TargetLock lock, const mapping::FusionMaps& m, int target,
                                    const std::vector<std::uint8_t>& rejected) const {
  // Centre of the peak's neighbourhood, weighted by CMap_fusion.
  const core::GridGeometry& g = m.geometry;
  const int radius = static_cast<int>(std::ceil(config_.neighbourhood_radius_m / g.resolution()));
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double weight = 0.0;
  for (int r = lock.peak.row - radius; r <= lock.peak.row + radius; ++r) {
    for (int c = lock.peak.col - radius; c <= lock.peak.col + radius; ++c) {
      if (!g.contains({r, c}) || isRejected(rejected, g, r, c)) continue;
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
