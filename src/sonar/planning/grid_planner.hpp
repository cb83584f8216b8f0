#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "sonar/core/grid_geometry.hpp"

namespace sonar::planning {

/// Traversal cost per cell: the cost of entering it per metre-equivalent cell step (>= 1), or
/// kBlocked. Row-major over `geometry`.
struct CostGrid {
  static constexpr float kBlocked = std::numeric_limits<float>::infinity();
  using Layer = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  core::GridGeometry geometry;
  Layer cost;

  bool blocked(const core::CellIndex& c) const {
    return !geometry.contains(c) || !(cost(c.row, c.col) < kBlocked);
  }
};

/// nav2-style failure codes; never thrown from the step loop.
enum class PlanStatus { kOk, kStartOccupied, kGoalOccupied, kNoPath, kTimedOut };
const char* planStatusName(PlanStatus status);

struct PlannerConfig {
  int max_expansions = 0;  ///< > 0: give up with kTimedOut after this many expanded cells.
};

/// A planned path: cells from start to goal inclusive; `cost` in cell steps weighted by the
/// entered cells' costs (a straight step costs 1·c, a diagonal √2·c).
struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  std::vector<core::CellIndex> path;
  double cost = std::numeric_limits<double>::infinity();
  int expansions = 0;
};

/// A* over the 8-connected grid with the octile heuristic (admissible because every cost is
/// >= 1). Diagonal moves may not cut a blocked corner. Equal to Dijkstra's cost (tested).
PlanResult planAStar(const CostGrid& grid, const core::CellIndex& start,
                     const core::CellIndex& goal, const PlannerConfig& config = {});

/// Dijkstra from `start` over the same graph: cost to every cell (+inf where unreachable),
/// row-major. An empty vector when the start is blocked.
std::vector<float> costField(const CostGrid& grid, const core::CellIndex& start);

/// costField of the last grid and start asked for, kept: the step loop asks again with the same
/// planning map whenever a frame adds nothing at the planning resolution (a turn in explored
/// space). The same costs to the bit and the same start give the same field, so a repeated
/// question is answered from the copy.
class CostFieldCache {
 public:
  const std::vector<float>& field(const CostGrid& grid, const core::CellIndex& start);
  int hits() const { return hits_; }
  int misses() const { return misses_; }

 private:
  bool sameQuestion(const CostGrid& grid, const core::CellIndex& start) const;
  CostGrid grid_;
  core::CellIndex start_;
  std::vector<float> field_;
  bool valid_ = false;
  int hits_ = 0, misses_ = 0;
};

/// A row-major 0/1 cell mask.
using Mask = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Marks every cell within `radius_cells` (Euclidean, in cells) of a set cell: obstacle
/// inflation by the body radius.
Mask inflate(const Mask& mask, double radius_cells);

/// True when the straight segment between two cell centres crosses no blocked cell.
bool lineOfSight(const CostGrid& grid, const core::CellIndex& a, const core::CellIndex& b);

/// The path point `distance_m` along the path from its first cell (paper §3.5: the waypoint
/// 1 m ahead), pulled back toward the start until the segment from the start is in line of
/// sight. Returns the last cell for a shorter path; the first for a one-cell path.
core::CellIndex waypointAlong(const CostGrid& grid, const std::vector<core::CellIndex>& path,
                              double distance_m);

}  // namespace sonar::planning
