#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "sonar/mapping/fusion_map_builder.hpp"
#include "sonar/planning/grid_planner.hpp"
#include "sonar/policy/dar_scorer.hpp"

namespace sonar::policy {

/// How the agent's own maps become a planning grid (paper §3.5: A* on the obstacle map).
struct NavigationMapConfig {
  int cells_per_planning_cell = 2;  ///< 2 x 5 cm = 10 cm planning cells.
  double body_radius_m = 0.18;      ///< Obstacles are inflated by this ...
  double inflation_margin_m = 0.0;  ///< ... plus this.
  double unknown_cost = 1.0;        ///< Unknown cells are optimistic: traversable at this cost.
  double near_obstacle_cost = 2.0;  ///< Cost of free cells within near_obstacle_m of inflation ...
  double near_obstacle_m = 0.15;    ///< ... to keep paths off walls.
  double margin_m = 1.5;            ///< The grid covers every mapped cell plus this margin.
};

/// A planning grid over the mapped part of the fusion maps: one planning cell covers
/// `cells_per_planning_cell`² map cells and is an obstacle if any of them is; obstacles are
/// inflated by the body radius; cells the agent has stood on stay free.
struct NavigationMap {
  planning::CostGrid grid;
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> explored;
  core::CellIndex cell(const Eigen::Vector2d& p_m) const { return grid.geometry.index(p_m); }
  Eigen::Vector2d position(const core::CellIndex& c) const { return grid.geometry.position(c); }
};

/// Builds the planning grid. `visited_m` are positions the agent has occupied (map frame);
/// `walked_m` positions it walked through in order by heading rather than by the planner (to a
/// flight), whose cells between places a step apart are freed as well.
NavigationMap buildNavigationMap(const mapping::FusionMapBuilder& builder,
                                 const std::vector<Eigen::Vector2d>& visited_m,
                                 const NavigationMapConfig& config,
                                 const std::vector<Eigen::Vector2d>& walked_m = {});

/// Path distances [m] from `predicted_m` to each of `cells_m` over the planning map (unknown cells
/// free, obstacles not): from the free cell nearest the point, plus the straight step to that
/// cell; +inf for a cell not connected to it. A point beyond the grid starts from the grid's
/// edge. `max_m` is the largest distance to any connected cell. nullopt when no free cell lies
/// within 2 m of the point (or of its edge cell).
std::optional<PredictedDistances> pathDistancesFrom(const NavigationMap& nav,
                                                    const Eigen::Vector2d& predicted_m,
                                                    const std::vector<Eigen::Vector2d>& cells_m);

}  // namespace sonar::policy
