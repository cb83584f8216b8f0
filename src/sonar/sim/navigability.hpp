#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sonar/core/grid_geometry.hpp"
#include "sonar/sim/scene.hpp"

namespace sonar::sim {

/// Agent body and grid used to decide where the agent can stand (DESIGN.md §2).
struct NavigabilityConfig {
  double cell_size_m = 0.05;        ///< Navigability grid cell [m].
  double agent_radius_m = 0.18;     ///< Body cylinder radius [m].
  double agent_height_m = 0.88;     ///< Body cylinder height [m].
  double floor_clearance_m = 0.02;  ///< Solids entirely below this height (rugs) do not block [m].
};

/// Continuous collision queries for the agent's body: the body fits at a position when its
/// centre is on a room's floor and its disc keeps at least the radius from every solid whose
/// height range meets the body's. Thread-safe for concurrent const queries.
class CollisionWorld {
 public:
  CollisionWorld(const Scene& scene, const NavigabilityConfig& config);

  /// True when the body can stand with its axis at p (world x-y).
  bool bodyFits(const Eigen::Vector2d& p_world) const;
  /// Distance from p to the nearest blocking footprint, capped at `cap_m`.
  double clearance(const Eigen::Vector2d& p_world, double cap_m) const;
  /// Id of the room whose floor polygon contains p, or -1.
  int roomAt(const Eigen::Vector2d& p_world) const;
  /// Footprints that block the body (walls and object parts in its height band).
  const std::vector<core::OrientedBox>& blockers() const { return blockers_; }
  const NavigabilityConfig& config() const { return config_; }

 private:
  std::vector<int> bucketsNear(const Eigen::Vector2d& p, double radius) const;

  NavigabilityConfig config_;
  std::vector<Room> rooms_;
  std::vector<core::OrientedBox> blockers_;
  core::GridGeometry buckets_;
  std::vector<std::vector<int>> bucket_members_;
};

/// Cells where the body fits, the room of each cell, and connected components.
/// Layers are row-major matrices over `geometry` (row along +y, col along +x).
struct NavGrid {
  using ByteLayer = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using IntLayer = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  core::GridGeometry geometry;
  ByteLayer navigable;  ///< 1 where the body fits at the cell centre, else 0.
  IntLayer room;        ///< Room id under the cell centre, -1 outside every room.
  IntLayer component;   ///< 4-connected component of navigable cells, -1 where not navigable.
  std::vector<int> component_sizes;  ///< Cells per component.
  int largest_component = -1;        ///< Index of the biggest component (-1 if none).

  bool isNavigable(const core::CellIndex& c) const {
    return geometry.contains(c) && navigable(c.row, c.col) != 0;
  }
  /// True when the cell lies in the largest component.
  bool inMainComponent(const core::CellIndex& c) const {
    return geometry.contains(c) && component(c.row, c.col) == largest_component &&
           largest_component >= 0;
  }
  /// Navigable area of the largest component [m^2].
  double mainArea() const;
};

/// Cells of the grid's main component, row-major order.
std::vector<core::CellIndex> mainComponentCells(const NavGrid& grid);

/// Rasterises navigability at cell centres; exact for the body model (disc vs. footprints).
NavGrid buildNavGrid(const Scene& scene, const NavigabilityConfig& config);

}  // namespace sonar::sim
