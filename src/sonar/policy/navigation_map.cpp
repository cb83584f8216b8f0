#include "sonar/policy/navigation_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace sonar::policy {
namespace {

/// The free planning cell nearest to `p_m` (the grid's edge first when p_m lies beyond it),
/// searched in rings up to `max_rings`; nullopt when none.
std::optional<core::CellIndex> nearestFreeCell(const NavigationMap& nav, const Eigen::Vector2d& p_m,
                                               int max_rings) {
  const core::GridGeometry& g = nav.grid.geometry;
  core::CellIndex c = nav.cell(p_m);
  c.row = std::clamp(c.row, 0, g.rows() - 1);
  c.col = std::clamp(c.col, 0, g.cols() - 1);
  for (int ring = 0; ring <= max_rings; ++ring) {
    std::optional<core::CellIndex> best;
    double best_d = std::numeric_limits<double>::infinity();
    for (int r = c.row - ring; r <= c.row + ring; ++r) {
      for (int col = c.col - ring; col <= c.col + ring; ++col) {
        if (std::max(std::abs(r - c.row), std::abs(col - c.col)) != ring) continue;
        const core::CellIndex n{r, col};
        if (nav.grid.blocked(n)) continue;
        const double d = (g.position(n) - p_m).norm();
        if (d < best_d) {
          best_d = d;
          best = n;
        }
      }
    }
    if (best) return best;
  }
  return std::nullopt;
}

}  // namespace

NavigationMap buildNavigationMap(const mapping::FusionMapBuilder& builder,
                                 const std::vector<Eigen::Vector2d>& visited_m,
                                 const NavigationMapConfig& config,
                                 const std::vector<Eigen::Vector2d>& walked_m) {
  const mapping::FusionMaps& maps = builder.maps();
  const core::GridGeometry& g = maps.geometry;
  const int k = std::max(1, config.cells_per_planning_cell);
  const double res = g.resolution() * k;
  auto [lo, hi] = builder.touchedBounds();
  if (hi.row < lo.row) lo = hi = g.index(Eigen::Vector2d::Zero());
  // Align planning cells to blocks of k map cells so each covers whole map cells.
  const int margin = static_cast<int>(std::ceil(config.margin_m / res));
  const int r0 = std::max(0, lo.row / k - margin), c0 = std::max(0, lo.col / k - margin);
  const int r1 = std::min((g.rows() - 1) / k, hi.row / k + margin);
  const int c1 = std::min((g.cols() - 1) / k, hi.col / k + margin);
  NavigationMap nav;
  const Eigen::Vector2d origin = g.origin() + Eigen::Vector2d(c0 * k, r0 * k) * g.resolution();
  nav.grid.geometry = core::GridGeometry(origin, res, r1 - r0 + 1, c1 - c0 + 1);
  const int rows = nav.grid.geometry.rows(), cols = nav.grid.geometry.cols();
  planning::Mask occupied = planning::Mask::Zero(rows, cols);
  nav.explored = decltype(nav.explored)::Zero(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const int mr = (r0 + r) * k, mc = (c0 + c) * k;
      const int hr = std::min(mr + k, g.rows()) - mr, hc = std::min(mc + k, g.cols()) - mc;
      occupied(r, c) = maps.obstacle.block(mr, mc, hr, hc).any() ? 1 : 0;
      nav.explored(r, c) = maps.explored.block(mr, mc, hr, hc).any() ? 1 : 0;
    }
  }
  // Half a cell more than the radius: a cell is blocked if the body centred anywhere in it
  // could touch the obstacle cell's centre.
  const double inflate_cells = (config.body_radius_m + config.inflation_margin_m) / res + 0.5;
  const auto blocked = planning::inflate(occupied, inflate_cells);
  const auto near = planning::inflate(blocked, config.near_obstacle_m / res);
  nav.grid.cost = planning::CostGrid::Layer::Constant(rows, cols, 1.0f);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      float& cost = nav.grid.cost(r, c);
      if (blocked(r, c)) {
        cost = planning::CostGrid::kBlocked;
      } else {
        if (!nav.explored(r, c)) cost = static_cast<float>(config.unknown_cost);
        if (near(r, c)) cost = std::max(cost, static_cast<float>(config.near_obstacle_cost));
      }
    }
  }
  // The agent has stood here: whatever the inflated map says, the body fits. Where it walked
  // by heading (to a flight), where the planner would not have sent it, the way between places
  // a step apart is freed too, or the cells it stood on would be islands it cannot plan out of.
  const auto free_at = [&](const Eigen::Vector2d& p) {
    const core::CellIndex c = nav.cell(p);
    if (nav.grid.geometry.contains(c) && !occupied(c.row, c.col)) {
      float& cost = nav.grid.cost(c.row, c.col);
      if (!(cost < planning::CostGrid::kBlocked))
        cost = static_cast<float>(config.near_obstacle_cost);
    }
  };
  for (const Eigen::Vector2d& p : visited_m) free_at(p);
  constexpr double kStepApartM = 0.5;
  for (std::size_t i = 1; i < walked_m.size(); ++i) {
    const Eigen::Vector2d d = walked_m[i] - walked_m[i - 1];
    if (d.norm() > kStepApartM) continue;
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / (0.5 * res))));
    for (int j = 0; j <= n; ++j) free_at(walked_m[i - 1] + d * (static_cast<double>(j) / n));
  }
  return nav;
}

std::optional<PredictedDistances> pathDistancesFrom(const NavigationMap& nav,
                                                    const Eigen::Vector2d& predicted_m,
                                                    const std::vector<Eigen::Vector2d>& cells_m) {
  const core::GridGeometry& g = nav.grid.geometry;
  const int max_rings = static_cast<int>(std::ceil(2.0 / g.resolution()));
  const std::optional<core::CellIndex> start = nearestFreeCell(nav, predicted_m, max_rings);
  if (!start) return std::nullopt;
  const std::vector<float> field = planning::costField(nav.grid, *start);
  if (field.empty()) return std::nullopt;
  const double offset_m = (g.position(*start) - predicted_m).norm();
  PredictedDistances out;
  for (const float f : field) {
    if (f < std::numeric_limits<float>::infinity())
      out.max_m = std::max(out.max_m, offset_m + f * g.resolution());
  }
  out.to_candidate_m.reserve(cells_m.size());
  for (const Eigen::Vector2d& p : cells_m) {
    const core::CellIndex n = nav.cell(p);
    const float f = g.contains(n) ? field[g.linear(n)] : std::numeric_limits<float>::infinity();
    out.to_candidate_m.push_back(f < std::numeric_limits<float>::infinity()
                                     ? static_cast<float>(offset_m + f * g.resolution())
                                     : std::numeric_limits<float>::infinity());
  }
  return out;
}

}  // namespace sonar::policy
