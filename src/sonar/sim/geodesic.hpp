#pragma once

#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "sonar/core/grid_geometry.hpp"
#include "sonar/sim/navigability.hpp"

namespace sonar::sim {

/// The navigation grids of a house's walking layers (CollisionWorld numbering: floors, then
/// flights), all over one geometry, with each cell's surface height and the layers a cell's
/// body may change to.
struct LayeredNav {
  std::vector<NavGrid> layers;
  std::vector<std::vector<float>> height_m;  ///< Per layer, per cell (row-major).
  std::vector<std::vector<int>> neighbours;  ///< Per layer: the layers it joins.

  const core::GridGeometry& geometry() const { return layers.front().geometry; }
};

/// Every layer's grid and heights (buildNavGrid per layer). In a house of several layers the
/// grids' components are house-wide: one component spans the floors its flights join, and
/// component_sizes, largest_component and mainArea() are the house's.
LayeredNav buildLayeredNav(const Scene& scene, const NavigabilityConfig& config);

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
  /// Distances over every walking layer of a house (a multi-floor one): moves within a layer as
  /// above, costed in 3-D (a flight's climb counts), and a free change of layer at every cell
  /// where two neighbouring layers both hold the body at the same height. Sources are
  /// (point, layer) pairs.
  GeodesicField(const LayeredNav& nav,
                const std::vector<std::pair<Eigen::Vector2d, int>>& sources_world);

  /// Distance at a cell centre [m]; kUnreachable when no source can be reached.
  double atCell(const core::CellIndex& cell, int layer = 0) const;
  /// Distance at a world point [m]: the best of (cell distance + straight distance to the cell
  /// centre) over the navigable cells around p; nullopt when unreachable (never a number).
  std::optional<double> at(const Eigen::Vector2d& p_world, int layer = 0) const;
  const core::GridGeometry& geometry() const { return geometry_; }

 private:
  void solve(const std::vector<const NavGrid*>& layers, const LayeredNav* nav,
             const std::vector<std::pair<Eigen::Vector2d, int>>& sources);

  core::GridGeometry geometry_;
  std::vector<double> distance_m_;       ///< Layer-major: layer · cells + cell.
  std::vector<std::uint8_t> navigable_;  ///< Same layout.
};

/// Geodesic distance between two (point, layer) pairs of a house, nullopt when unreachable.
std::optional<double> geodesicDistance(const LayeredNav& nav,
                                       const std::pair<Eigen::Vector2d, int>& a_world,
                                       const std::pair<Eigen::Vector2d, int>& b_world);

/// Geodesic distance between two world points, nullopt when unreachable.
std::optional<double> geodesicDistance(const NavGrid& grid, const Eigen::Vector2d& a_world,
                                       const Eigen::Vector2d& b_world);

}  // namespace sonar::sim
