#pragma once

#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "sonar/core/grid_geometry.hpp"
#include "sonar/sim/navigability.hpp"

namespace sonar::sim {

/// Geodesic distance from a set of sources over the navigable cells of a NavGrid.
///
/// Method: Dijkstra on the grid with every move (di, dj), max(|di|, |dj|) <= 3 and
/// gcd(di, dj) = 1 (32 moves), each move allowed only when every cell its straight segment
/// touches is navigable, and costed by its Euclidean length. In open space a path of two
/// neighbouring move directions overestimates the straight line by at most
/// 1 / cos(Δ/2) - 1 with Δ the widest angle between move directions (18.43°, between
/// (1, 0) and (3, 1)): at most 1.31 %. Plain 8-connected Dijkstra would err by up to 8.2 %.
class GeodesicField {
 public:
  static constexpr double kUnreachable = std::numeric_limits<double>::infinity();

  /// Distances from `sources_world` (snapped to their cells; sources off the grid or not
  /// navigable are ignored).
  GeodesicField(const NavGrid& grid, const std::vector<Eigen::Vector2d>& sources_world);

  /// Distance at a cell centre [m]; kUnreachable when no source can be reached.
  double atCell(const core::CellIndex& cell) const;
  /// Distance at a world point [m]: the best of (cell distance + straight distance to the cell
  /// centre) over the navigable cells around p; nullopt when unreachable (never a number).
  std::optional<double> at(const Eigen::Vector2d& p_world) const;
  const core::GridGeometry& geometry() const { return geometry_; }

 private:
  core::GridGeometry geometry_;
  std::vector<double> distance_m_;
  std::vector<std::uint8_t> navigable_;
};

/// Geodesic distance between two world points, nullopt when unreachable.
std::optional<double> geodesicDistance(const NavGrid& grid, const Eigen::Vector2d& a_world,
                                       const Eigen::Vector2d& b_world);

}  // namespace sonar::sim
