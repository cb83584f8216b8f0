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

/// Length of floor at each end of a flight that also belongs to the flight's layer [m]: the
/// body changes between a floor and a flight where both hold it at the same height.
inline constexpr double kStairLandingM = 0.6;

/// Two layers hold the body at one height (where it may change between them) when their
/// surfaces there are this close [m].
inline constexpr double kSameSurfaceM = 1e-3;

/// Continuous collision queries for the agent's body on the house's walking layers: layer
/// f < floorCount() is floor f, layer floorCount() + k is flight scene.stairs[k]. The body fits
/// at a position of a layer when its centre is on that layer's surface (a room of the floor
/// outside its stairwells; the flight's width, with kStairLandingM of floor at either end) and
/// its disc keeps at least the radius from every solid whose height range meets the body's above
/// that surface (a flight's own steps are its surface, not obstacles). Thread-safe for
/// concurrent const queries.
class CollisionWorld {
 public:
  CollisionWorld(const Scene& scene, const NavigabilityConfig& config);

  /// True when the body can stand with its axis at p (world x-y) on a layer.
  bool bodyFits(const Eigen::Vector2d& p_world, int layer = 0) const;
  /// Distance from p to the nearest footprint blocking the body on a layer, capped at `cap_m`.
  double clearance(const Eigen::Vector2d& p_world, double cap_m, int layer = 0) const;
  /// True when p is on the layer's walking surface (whether or not the body fits there).
  bool onSurface(const Eigen::Vector2d& p_world, int layer) const;
  /// Height of the layer's walking surface at p [m].
  double surfaceHeight(const Eigen::Vector2d& p_world, int layer) const;
  int layerCount() const { return static_cast<int>(layers_.size()); }
  int floorCount() const { return floor_count_; }
  /// The floor a layer belongs to (a flight: its lower floor).
  int layerFloor(int layer) const;
  /// Layers a body on `layer` can step onto: the flights of a floor, the floors of a flight.
  const std::vector<int>& neighbourLayers(int layer) const { return layers_[layer].neighbours; }
  /// Footprints that may block the body on a layer (walls, object parts and stair boxes in its
  /// height band; on a flight, in the band over any of its heights).
  const std::vector<core::OrientedBox>& blockers(int layer = 0) const {
    return layers_[layer].blockers;
  }
  const NavigabilityConfig& config() const { return config_; }

  /// The layer a body standing at p with its feet at `height_m` is on: a layer whose surface
  /// holds p within 0.25 m of that height and where the body fits (floors first); -1 if none.
  int layerAt(const Eigen::Vector2d& p_world, double height_m) const;
  /// The layer a body on `layer` ends on after a straight step from `from` to `to`, or -1 when
  /// it does not fit: it stays on its layer when it fits at the step's midpoint and end there,
  /// else it changes to a neighbouring layer whose surface holds it at `from` at the same
  /// height (a flight's landing) and where it fits at the midpoint and end.
  int stepLayer(int layer, const Eigen::Vector2d& from, const Eigen::Vector2d& to) const;

 private:
  struct Layer {
    int floor = 0;
    int stair = -1;  ///< Index into stairs_, -1 for a floor.
    double elevation_m = 0.0;
    std::vector<Room> rooms;                          ///< A floor's rooms.
    std::vector<std::vector<Eigen::Vector2d>> holes;  ///< A floor's stairwells.
    std::vector<core::OrientedBox> blockers;
    core::GridGeometry buckets;
    std::vector<std::vector<int>> bucket_members;
    std::vector<int> neighbours;
  };
  std::vector<int> bucketsNear(const Layer& layer, const Eigen::Vector2d& p, double radius) const;
  bool onFloor(const Layer& floor, const Eigen::Vector2d& p) const;

  NavigabilityConfig config_;
  int floor_count_ = 1;
  std::vector<Stair> stairs_;
  std::vector<double> elevations_;
  std::vector<Layer> layers_;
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

/// Rasterises navigability of one walking layer (CollisionWorld's numbering; 0 is the ground
/// floor) at cell centres over the scene's bounds; exact for the body model (disc vs.
/// footprints). Every layer of a scene gets the same grid geometry.
NavGrid buildNavGrid(const Scene& scene, const NavigabilityConfig& config, int layer = 0);
NavGrid buildNavGrid(const Scene& scene, const CollisionWorld& world, int layer = 0);

}  // namespace sonar::sim
