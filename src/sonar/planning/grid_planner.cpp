#include "sonar/planning/grid_planner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <queue>

namespace sonar::planning {

namespace {

constexpr double kSqrt2 = 1.4142135623730951;
constexpr int kDr[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDc[8] = {0, 0, 1, -1, 1, -1, 1, -1};

struct QueueItem {
  double key;
  int cell;
  bool operator>(const QueueItem& o) const {
    // Ties broken by cell index so the search order never depends on the heap's internals.
    return key > o.key || (key == o.key && cell > o.cell);
  }
};
using MinQueue = std::priority_queue<QueueItem, std::vector<QueueItem>, std::greater<QueueItem>>;

/// A monotone radix heap (Ahuja, Mehlhorn, Orlin and Tarjan 1990) over non-negative double
/// keys, compared through their bit patterns (which order non-negative doubles as integers).
/// Valid when no key pushed is below the last key popped, as in Dijkstra's search. Pops come
/// in exact key order; among equal keys in any order, which does not change the distances
/// Dijkstra's search computes with positive step costs.
class RadixHeap {
 public:
  bool empty() const { return size_ == 0; }
  void push(double key, int cell) {
    const std::uint64_t k = bits(key);
    buckets_[bucketOf(k)].push_back({k, cell});
    ++size_;
  }
  /// Removes and returns an item of the smallest key.
  std::pair<double, int> pop() {
    if (buckets_[0].empty()) {
      int b = 1;
      while (buckets_[b].empty()) ++b;
      // The new minimum, then every item of its bucket moves to a lower one.
      std::uint64_t least = buckets_[b].front().first;
      for (const auto& item : buckets_[b]) least = std::min(least, item.first);
      last_ = least;
      for (const auto& item : buckets_[b]) buckets_[bucketOf(item.first)].push_back(item);
      buckets_[b].clear();
    }
    const auto item = buckets_[0].back();
    buckets_[0].pop_back();
    --size_;
    double key;
    std::memcpy(&key, &item.first, sizeof key);
    return {key, item.second};
  }

 private:
  static std::uint64_t bits(double key) {
    std::uint64_t k;
    std::memcpy(&k, &key, sizeof k);
    return k;
  }
  int bucketOf(std::uint64_t k) const { return k == last_ ? 0 : 64 - __builtin_clzll(k ^ last_); }
  std::array<std::vector<std::pair<std::uint64_t, int>>, 65> buckets_;
  std::uint64_t last_ = 0;
  std::size_t size_ = 0;
};

double octile(const core::CellIndex& a, const core::CellIndex& b) {
  const int dr = std::abs(a.row - b.row), dc = std::abs(a.col - b.col);
  return (kSqrt2 - 1.0) * std::min(dr, dc) + std::max(dr, dc);
}

/// Calls f(neighbour, step_length) for each move out of `c` that enters an unblocked cell and
/// does not cut a blocked corner.
template <typename F>
void forEachMove(const CostGrid& g, const core::CellIndex& c, F&& f) {
  for (int k = 0; k < 8; ++k) {
    const core::CellIndex n{c.row + kDr[k], c.col + kDc[k]};
    if (g.blocked(n)) continue;
    if (k >= 4 && (g.blocked({c.row + kDr[k], c.col}) || g.blocked({c.row, c.col + kDc[k]})))
      continue;
    f(n, k >= 4 ? kSqrt2 : 1.0);
  }
}

}  // namespace

const char* planStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kStartOccupied:
      return "start_occupied";
    case PlanStatus::kGoalOccupied:
      return "goal_occupied";
    case PlanStatus::kNoPath:
      return "no_path";
    case PlanStatus::kTimedOut:
      return "timed_out";
  }
  return "unknown";
}

PlanResult planAStar(const CostGrid& grid, const core::CellIndex& start,
                     const core::CellIndex& goal, const PlannerConfig& config) {
  PlanResult result;
  if (grid.blocked(start)) {
    result.status = PlanStatus::kStartOccupied;
    return result;
  }
  if (grid.blocked(goal)) {
    result.status = PlanStatus::kGoalOccupied;
    return result;
  }
  const auto& g = grid.geometry;
  std::vector<double> dist(g.size(), std::numeric_limits<double>::infinity());
  std::vector<int> parent(g.size(), -1);
  std::vector<std::uint8_t> closed(g.size(), 0);
  MinQueue open;
  const int s = g.linear(start), t = g.linear(goal);
  dist[s] = 0.0;
  open.push({octile(start, goal), s});
  while (!open.empty()) {
    const QueueItem top = open.top();
    open.pop();
    if (closed[top.cell]) continue;
    closed[top.cell] = 1;
    ++result.expansions;
    if (top.cell == t) break;
    if (config.max_expansions > 0 && result.expansions >= config.max_expansions) {
      result.status = PlanStatus::kTimedOut;
      return result;
    }
    const core::CellIndex c = g.fromLinear(top.cell);
    forEachMove(grid, c, [&](const core::CellIndex& n, double step) {
      const int ni = g.linear(n);
      const double nd = dist[top.cell] + step * grid.cost(n.row, n.col);
      if (nd < dist[ni]) {
        dist[ni] = nd;
        parent[ni] = top.cell;
        open.push({nd + octile(n, goal), ni});
      }
    });
  }
  if (!closed[t]) return result;  // kNoPath
  result.status = PlanStatus::kOk;
  result.cost = dist[t];
  for (int i = t; i != -1; i = parent[i]) result.path.push_back(g.fromLinear(i));
  std::reverse(result.path.begin(), result.path.end());
  return result;
}

std::vector<float> costField(const CostGrid& grid, const core::CellIndex& start) {
  if (grid.blocked(start)) return {};
  const auto& g = grid.geometry;
  const int rows = g.rows(), cols = g.cols();
  // The costs with a border of blocked cells, so that a move is one offset and never leaves
  // the grid; the moves, their order and the arithmetic are forEachMove's.
  const int width = cols + 2;
  std::vector<float> cost(static_cast<std::size_t>(rows + 2) * width, CostGrid::kBlocked);
  for (int r = 0; r < rows; ++r)
    std::copy_n(grid.cost.data() + static_cast<std::ptrdiff_t>(r) * cols, cols,
                cost.data() + static_cast<std::ptrdiff_t>(r + 1) * width + 1);
  int offset[8], straight_a[8], straight_b[8];
  for (int k = 0; k < 8; ++k) {
    offset[k] = kDr[k] * width + kDc[k];
    straight_a[k] = kDr[k] * width;
    straight_b[k] = kDc[k];
  }
  const auto open_cell = [&cost](int p) { return cost[p] < CostGrid::kBlocked; };
  std::vector<float> dist(g.size(), std::numeric_limits<float>::infinity());
  std::vector<double> exact(cost.size(), std::numeric_limits<double>::infinity());
  RadixHeap open;
  const int s = (start.row + 1) * width + start.col + 1;
  exact[s] = 0.0;
  open.push(0.0, s);
  while (!open.empty()) {
    const std::pair<double, int> top = open.pop();
    const double key = top.first;
    const int p = top.second;
    if (key > exact[p]) continue;
    dist[(p / width - 1) * cols + p % width - 1] = static_cast<float>(key);
    for (int k = 0; k < 8; ++k) {
      const int n = p + offset[k];
      if (!open_cell(n)) continue;
      if (k >= 4 && (!open_cell(p + straight_a[k]) || !open_cell(p + straight_b[k]))) continue;
      const double nd = key + (k >= 4 ? kSqrt2 : 1.0) * cost[n];
      if (nd < exact[n]) {
        exact[n] = nd;
        open.push(nd, n);
      }
    }
  }
  return dist;
}

bool CostFieldCache::sameQuestion(const CostGrid& grid, const core::CellIndex& start) const {
  const auto& a = grid.geometry;
  const auto& b = grid_.geometry;
  if (!valid_ || start != start_ || a.rows() != b.rows() || a.cols() != b.cols()) return false;
  if (a.origin() != b.origin() || a.resolution() != b.resolution()) return false;
  return std::memcmp(grid.cost.data(), grid_.cost.data(),
                     sizeof(float) * static_cast<std::size_t>(a.size())) == 0;
}

const std::vector<float>& CostFieldCache::field(const CostGrid& grid,
                                                const core::CellIndex& start) {
  if (sameQuestion(grid, start)) {
    ++hits_;
    return field_;
  }
  ++misses_;
  field_ = costField(grid, start);
  grid_ = grid;
  start_ = start;
  valid_ = true;
  return field_;
}

Mask inflate(const Mask& mask, double radius_cells) {
  const int r = static_cast<int>(std::floor(radius_cells));
  std::vector<std::pair<int, int>> disc;
  for (int dr = -r; dr <= r; ++dr) {
    for (int dc = -r; dc <= r; ++dc) {
      if (dr * dr + dc * dc <= radius_cells * radius_cells) disc.emplace_back(dr, dc);
    }
  }
  auto out = mask;
  const int rows = static_cast<int>(mask.rows()), cols = static_cast<int>(mask.cols());
  for (int row = 0; row < rows; ++row) {
    for (int col = 0; col < cols; ++col) {
      if (!mask(row, col)) continue;
      for (const auto& [dr, dc] : disc) {
        const int rr = row + dr, cc = col + dc;
        if (rr >= 0 && rr < rows && cc >= 0 && cc < cols) out(rr, cc) = 1;
      }
    }
  }
  return out;
}

bool lineOfSight(const CostGrid& grid, const core::CellIndex& a, const core::CellIndex& b) {
  const int dr = b.row - a.row, dc = b.col - a.col;
  const int n = 2 * std::max(std::abs(dr), std::abs(dc));
  for (int i = 0; i <= n; ++i) {
    const double t = n == 0 ? 0.0 : static_cast<double>(i) / n;
    const core::CellIndex c{static_cast<int>(std::lround(a.row + t * dr)),
                            static_cast<int>(std::lround(a.col + t * dc))};
    if (grid.blocked(c)) return false;
  }
  return true;
}

core::CellIndex waypointAlong(const CostGrid& grid, const std::vector<core::CellIndex>& path,
                              double distance_m) {
  if (path.empty()) return {};
  const double res = grid.geometry.resolution();
  std::size_t k = 0;
  double walked = 0.0;
  while (k + 1 < path.size() && walked < distance_m - 1e-9) {
    walked += res * std::hypot(path[k + 1].row - path[k].row, path[k + 1].col - path[k].col);
    ++k;
  }
  while (k > 1 && !lineOfSight(grid, path.front(), path[k])) --k;
  return path[k];
}

}  // namespace sonar::planning
