#include "sonar/planning/grid_planner.hpp"

#include <cmath>
#include <limits>
#include <queue>
#include <vector>

#include <gtest/gtest.h>

#include "sonar/core/rng.hpp"
#include "test_util.hpp"

namespace sonar::planning {
namespace {

CostGrid randomGrid(core::Rng& rng, int rows, int cols, double blocked_share) {
  CostGrid g;
  g.geometry = core::GridGeometry(Eigen::Vector2d::Zero(), 0.1, rows, cols);
  g.cost = CostGrid::Layer::Constant(rows, cols, 1.0f);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (rng.uniform01() < blocked_share) {
        g.cost(r, c) = CostGrid::kBlocked;
      } else {
        g.cost(r, c) = static_cast<float>(1.0 + 3.0 * rng.uniform01());  // costs in [1, 4)
      }
    }
  }
  return g;
}

double pathCost(const CostGrid& g, const std::vector<core::CellIndex>& path) {
  double cost = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const int dr = std::abs(path[i].row - path[i - 1].row);
    const int dc = std::abs(path[i].col - path[i - 1].col);
    EXPECT_LE(std::max(dr, dc), 1) << "path jumps";
    EXPECT_FALSE(g.blocked(path[i]));
    cost += (dr + dc == 2 ? std::sqrt(2.0) : 1.0) * g.cost(path[i].row, path[i].col);
  }
  return cost;
}

TEST(GridPlanner, AStarCostEqualsDijkstraOnRandomGrids) {
  const std::uint64_t seed = test::testSeed();
  SCOPED_TRACE("seed " + std::to_string(seed));
  core::Rng rng(seed);
  int compared = 0, unreachable = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const CostGrid g = randomGrid(rng, 20 + trial % 17, 25 + trial % 11, 0.25);
    const core::CellIndex start{rng.uniformInt(0, g.geometry.rows() - 1),
                                rng.uniformInt(0, g.geometry.cols() - 1)};
    if (g.blocked(start)) continue;
    const std::vector<float> field = costField(g, start);
    for (int k = 0; k < 10; ++k) {
      const core::CellIndex goal{rng.uniformInt(0, g.geometry.rows() - 1),
                                 rng.uniformInt(0, g.geometry.cols() - 1)};
      const PlanResult plan = planAStar(g, start, goal);
      if (g.blocked(goal)) {
        EXPECT_EQ(plan.status, PlanStatus::kGoalOccupied);
        continue;
      }
      const float d = field[g.geometry.linear(goal)];
      if (!std::isfinite(d)) {
        EXPECT_EQ(plan.status, PlanStatus::kNoPath);
        ++unreachable;
        continue;
      }
      ASSERT_EQ(plan.status, PlanStatus::kOk);
      EXPECT_NEAR(plan.cost, d, 1e-3 * std::max(1.0f, d));
      EXPECT_NEAR(pathCost(g, plan.path), plan.cost, 1e-6 * std::max(1.0, plan.cost));
      EXPECT_EQ(plan.path.front(), start);
      EXPECT_EQ(plan.path.back(), goal);
      ++compared;
    }
  }
  EXPECT_GT(compared, 200);
  EXPECT_GT(unreachable, 0);  // the random grids do cut some goals off
}

// A textbook Dijkstra with a binary heap and the same step costs, summed in the same order.
std::vector<float> referenceField(const CostGrid& g, const core::CellIndex& start) {
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  std::vector<double> exact(g.geometry.size(), std::numeric_limits<double>::infinity());
  std::vector<float> dist(exact.size(), std::numeric_limits<float>::infinity());
  exact[g.geometry.linear(start)] = 0.0;
  open.push({0.0, g.geometry.linear(start)});
  while (!open.empty()) {
    const auto [key, cell] = open.top();
    open.pop();
    if (key > exact[cell]) continue;
    dist[cell] = static_cast<float>(key);
    const core::CellIndex c = g.geometry.fromLinear(cell);
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        const core::CellIndex n{c.row + dr, c.col + dc};
        if ((!dr && !dc) || g.blocked(n)) continue;
        if (dr && dc && (g.blocked({c.row + dr, c.col}) || g.blocked({c.row, c.col + dc})))
          continue;
        const double nd = key + (dr && dc ? std::sqrt(2.0) : 1.0) * g.cost(n.row, n.col);
        if (nd < exact[g.geometry.linear(n)]) {
          exact[g.geometry.linear(n)] = nd;
          open.push({nd, g.geometry.linear(n)});
        }
      }
    }
  }
  return dist;
}

TEST(GridPlanner, CostFieldIsBitForBitATextbookDijkstra) {
  // costField's radix heap pops equal keys in another order than a binary heap; with positive
  // step costs the distances may not change by a single bit. Grids with many equal costs (all
  // 1: many ties) and with random costs.
  core::Rng rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    CostGrid g = randomGrid(rng, 20 + trial, 45 - trial, 0.25);
    if (trial % 2 == 0) {
      for (int r = 0; r < g.geometry.rows(); ++r)
        for (int c = 0; c < g.geometry.cols(); ++c)
          if (g.cost(r, c) < CostGrid::kBlocked) g.cost(r, c) = 1.0f;
    }
    const core::CellIndex start{g.geometry.rows() / 2, g.geometry.cols() / 2};
    g.cost(start.row, start.col) = 1.0f;
    const std::vector<float> field = costField(g, start), expected = referenceField(g, start);
    ASSERT_EQ(field.size(), expected.size());
    int reached = 0;
    for (std::size_t i = 0; i < field.size(); ++i) {
      ASSERT_EQ(field[i], expected[i]) << "trial " << trial << ", cell " << i;
      reached += std::isfinite(field[i]);
    }
    EXPECT_GT(reached, 10) << "trial " << trial;
  }
}

TEST(GridPlanner, CostFieldCacheAnswersARepeatedQuestionAndOnlyThat) {
  core::Rng rng(5);
  CostGrid g = randomGrid(rng, 30, 40, 0.2);
  const core::CellIndex start{15, 20}, other{15, 21};
  g.cost(start.row, start.col) = g.cost(other.row, other.col) = 1.0f;
  CostFieldCache cache;
  EXPECT_EQ(cache.field(g, start), costField(g, start));
  EXPECT_EQ(cache.field(g, start), costField(g, start));
  EXPECT_EQ(cache.hits(), 1);
  // Another start, one changed cost, a shifted origin: each is a new question.
  EXPECT_EQ(cache.field(g, other), costField(g, other));
  g.cost(3, 4) = g.cost(3, 4) < CostGrid::kBlocked ? CostGrid::kBlocked : 2.0f;
  EXPECT_EQ(cache.field(g, other), costField(g, other));
  g.geometry = core::GridGeometry(Eigen::Vector2d(0.1, 0.0), 0.1, 30, 40);
  cache.field(g, other);
  EXPECT_EQ(cache.hits(), 1);
  EXPECT_EQ(cache.misses(), 4);
  EXPECT_EQ(cache.field(g, other), costField(g, other));
  EXPECT_EQ(cache.hits(), 2);
}

TEST(GridPlanner, StatusCodes) {
  CostGrid g;
  g.geometry = core::GridGeometry(Eigen::Vector2d::Zero(), 0.1, 5, 5);
  g.cost = CostGrid::Layer::Constant(5, 5, 1.0f);
  for (int r = 0; r < 5; ++r) g.cost(r, 2) = CostGrid::kBlocked;  // a wall splits the grid
  EXPECT_EQ(planAStar(g, {0, 2}, {0, 0}).status, PlanStatus::kStartOccupied);
  EXPECT_EQ(planAStar(g, {0, 0}, {4, 2}).status, PlanStatus::kGoalOccupied);
  EXPECT_EQ(planAStar(g, {0, 0}, {4, 4}).status, PlanStatus::kNoPath);
  PlannerConfig limited;
  limited.max_expansions = 2;
  EXPECT_EQ(planAStar(g, {0, 0}, {4, 0}, limited).status, PlanStatus::kTimedOut);
  const PlanResult ok = planAStar(g, {0, 0}, {4, 0});
  EXPECT_EQ(ok.status, PlanStatus::kOk);
  EXPECT_DOUBLE_EQ(ok.cost, 4.0);
}

TEST(GridPlanner, DiagonalsDoNotCutBlockedCorners) {
  CostGrid g;
  g.geometry = core::GridGeometry(Eigen::Vector2d::Zero(), 0.1, 2, 2);
  g.cost = CostGrid::Layer::Constant(2, 2, 1.0f);
  g.cost(0, 1) = CostGrid::kBlocked;
  g.cost(1, 0) = CostGrid::kBlocked;
  EXPECT_EQ(planAStar(g, {0, 0}, {1, 1}).status, PlanStatus::kNoPath);
}

TEST(GridPlanner, InflationIsADiscOfTheRadius) {
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m =
      decltype(m)::Zero(21, 21);
  m(10, 10) = 1;
  const auto out = inflate(m, 3.0);
  for (int r = 0; r < 21; ++r) {
    for (int c = 0; c < 21; ++c) {
      const double d = std::hypot(r - 10, c - 10);
      EXPECT_EQ(out(r, c) != 0, d <= 3.0 + 1e-9) << r << "," << c;
    }
  }
}

TEST(GridPlanner, WaypointIsOneMetreAlongAndInLineOfSight) {
  CostGrid g;
  g.geometry = core::GridGeometry(Eigen::Vector2d::Zero(), 0.1, 30, 30);
  g.cost = CostGrid::Layer::Constant(30, 30, 1.0f);
  // Straight path along a row: the waypoint is 10 cells (1 m) ahead.
  std::vector<core::CellIndex> straight;
  for (int c = 0; c < 25; ++c) straight.push_back({5, c});
  EXPECT_EQ(waypointAlong(g, straight, 1.0), (core::CellIndex{5, 10}));
  // An L-shaped path round a blocked corner: the waypoint is pulled back into line of sight.
  for (int r = 0; r < 10; ++r) g.cost(r, 6) = CostGrid::kBlocked;
  std::vector<core::CellIndex> around;
  for (int r = 2; r <= 11; ++r) around.push_back({r, 5});
  for (int c = 6; c <= 9; ++c) around.push_back({11, c});
  for (int r = 10; r >= 2; --r) around.push_back({r, 9});
  const core::CellIndex wp = waypointAlong(g, around, 2.0);
  EXPECT_TRUE(lineOfSight(g, around.front(), wp));
  EXPECT_NE(wp, around.front());
  // With one cell, the waypoint is that cell.
  EXPECT_EQ(waypointAlong(g, {{3, 3}}, 1.0), (core::CellIndex{3, 3}));
}

}  // namespace
}  // namespace sonar::planning
