#pragma once

#include <map>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "sonar/mapping/stair_cues.hpp"

namespace sonar::policy {

/// How stair cues become exits to another floor (docs/agent.md, "Floors").
struct FloorExitConfig {
  double cell_m = 0.1;        ///< Cues are pooled on cells this size ...
  int join_cells = 2;         ///< ... and cells this close (Chebyshev) join one flight.
  int min_rising_cells = 8;   ///< A rising flight needs this many cells ...
  double min_rise_m = 0.45;   ///< ... and to climb this high;
  double min_gradient = 0.4;  ///< its fitted surface rises this steeply [m/m] ...
  double max_gradient = 1.4;  ///< ... at most.
  int min_drop_cells = 3;     ///< A drop needs this many edge cells.
  double standoff_m = 0.4;    ///< The entry point stands this far before the first step.
};

/// A way to another floor: where the body stands to take it and the direction to walk.
struct StairExit {
  Eigen::Vector2d entry_m = Eigen::Vector2d::Zero();     ///< Map frame, on this floor.
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  ///< Unit, along the flight.
  bool up = true;
  int cells = 0;  ///< Cue cells behind it (its evidence).
};

/// The stair cues one floor's frames have shown, pooled on a coarse grid; exits() clusters them
/// into flights. Deterministic (ordered containers).
class StairMap {
 public:
  explicit StairMap(const FloorExitConfig& config = {}) : config_(config) {}
  void add(const mapping::StairCues& cues);
  /// Records an exit known from walking it (the flight the agent arrived by), which needs no
  /// cue.
  void addWalked(const StairExit& exit) { walked_.push_back(exit); }
  std::vector<StairExit> exits() const;
  bool empty() const { return rising_.empty() && drops_.empty() && walked_.empty(); }

 private:
  using Key = std::pair<int, int>;
  Key key(const Eigen::Vector2d& p) const;
  Eigen::Vector2d centre(const Key& k) const;
  /// Groups of keys within join_cells of one another.
  template <typename Map>
  std::vector<std::vector<Key>> clusters(const Map& cells) const;

  FloorExitConfig config_;
  std::map<Key, float> rising_;  // lowest point seen in the cell
  struct DropCell {
    Eigen::Vector2d direction_sum = Eigen::Vector2d::Zero();
    int count = 0;
  };
  std::map<Key, DropCell> drops_;
  std::vector<StairExit> walked_;
};

}  // namespace sonar::policy
