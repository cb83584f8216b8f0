#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "sonar/mapping/fusion_map_builder.hpp"
#include "sonar/policy/dar_scorer.hpp"

namespace sonar::policy {

struct TargetLockerConfig {
  double lock_confidence = 0.7;         ///< A cell with CMap_target > this locks (paper §3.4.6).
  double neighbourhood_radius_m = 0.3;  ///< Cells around the CMap_fusion peak for the centre.
  /// The CMap_fusion peak is taken among cells this close to a cell meeting the lock condition
  /// (the object that triggered the lock), not anywhere on the map; negative: anywhere.
  double trigger_radius_m = 0.5;
};

/// A locked target: the CMap_fusion peak, the confidence-weighted centre of its neighbourhood
/// and the neighbourhood's cells (map frame).
struct TargetLock {
  core::CellIndex peak;
  double confidence = 0.0;  ///< CMap_fusion at the peak.
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> cells_m;
};

/// Target locking (paper §3.4 item 6). With STL and MOL: the lock condition is a cell with
/// SMap_target set and CMap_target > lock_confidence; CMap_fusion is the mean of CMap_target
/// and CMap_multi over cells where SMap_target is set and SMap_multi holds the target label.
/// Without STL (MOL only) the multi-object map alone: condition SMap_multi = target with
/// CMap_multi > lock_confidence, CMap_fusion = CMap_multi there. Without MOL (STL only):
/// CMap_fusion = CMap_target over SMap_target. The peak is the CMap_fusion maximum within
/// trigger_radius_m of the cells meeting the condition: where the multi-object map holds another
/// label over all of them (CMap_fusion 0 around the trigger), it vetoes the lock instead of
/// sending the agent to the best fused cell elsewhere. Cells where `rejected` is nonzero
/// (row-major over the map geometry; may be empty) take no part: they belong to locks found false.
class TargetLocker {
 public:
  TargetLocker(const TargetLockerConfig& config, const Components& components)
      : config_(config), components_(components) {}

  /// The lock, if the condition holds now; scans only the mapped box [lo, hi].
  std::optional<TargetLock> find(const mapping::FusionMaps& maps, int target_label,
                                 const core::CellIndex& lo, const core::CellIndex& hi,
                                 const std::vector<std::uint8_t>& rejected) const;
  /// The CMap_fusion maximum over the mapped box, whether or not the lock condition holds, if it
  /// is at least `min_confidence`: the best remaining evidence, for when nothing is left to
  /// explore.
  std::optional<TargetLock> findBest(const mapping::FusionMaps& maps, int target_label,
                                     const core::CellIndex& lo, const core::CellIndex& hi,
                                     const std::vector<std::uint8_t>& rejected,
                                     double min_confidence) const;
  /// CMap_fusion at a cell under the configured components (0 where a cell is no candidate).
  float fusion(const mapping::FusionMaps& maps, int target_label, int row, int col) const;

 private:
  bool triggers(const mapping::FusionMaps& maps, int target_label, int row, int col) const;
  /// The CMap_fusion peak over the box, near the cells meeting the condition if `need_trigger`.
  std::optional<TargetLock> search(const mapping::FusionMaps& maps, int target_label,
                                   const core::CellIndex& lo, const core::CellIndex& hi,
                                   const std::vector<std::uint8_t>& rejected,
                                   bool need_trigger) const;
  /// Fills in the confidence-weighted centre of the peak's neighbourhood and its cells.
  TargetLock withCentre(TargetLock lock, const mapping::FusionMaps& maps, int target_label,
                        const std::vector<std::uint8_t>& rejected) const;

  TargetLockerConfig config_;
  Components components_;
};

}  // namespace sonar::policy
