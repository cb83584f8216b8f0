#include "sonar/sim/geodesic.hpp"

#include <cmath>
#include <numeric>
#include <queue>

namespace sonar::sim {

namespace {

struct Move {
  int drow = 0;
  int dcol = 0;
  double length_cells = 0.0;
  std::vector<std::pair<int, int>> touched;  ///< Cells (drow, dcol) the segment touches.
};

// Cells (unit squares centred on integer points) met by the closed segment from (0,0)
// to (dcol, drow), corners included, so a move never cuts a blocked corner.
std::vector<std::pair<int, int>> touchedCells(int drow, int dcol) {
  std::vector<std::pair<int, int>> cells;
  const int r0 = std::min(0, drow), r1 = std::max(0, drow);
  const int c0 = std::min(0, dcol), c1 = std::max(0, dcol);
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      if ((r == 0 && c == 0) || (r == drow && c == dcol)) continue;
      // Liang-Barsky clip of the segment against the closed square [c±0.5] x [r±0.5].
      double t0 = 0.0, t1 = 1.0;
      bool hit = true;
      const double p0[2] = {0.0, 0.0};
      const double d[2] = {static_cast<double>(dcol), static_cast<double>(drow)};
      const double lo[2] = {c - 0.5 - 1e-9, r - 0.5 - 1e-9};
      const double hi[2] = {c + 0.5 + 1e-9, r + 0.5 + 1e-9};
      for (int k = 0; k < 2 && hit; ++k) {
        if (d[k] == 0.0) {
          hit = p0[k] >= lo[k] && p0[k] <= hi[k];
          continue;
        }
        double ta = (lo[k] - p0[k]) / d[k], tb = (hi[k] - p0[k]) / d[k];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        hit = t0 <= t1;
      }
      if (hit) cells.emplace_back(r, c);
    }
  }
  return cells;
}

const std::vector<Move>& moves() {
  static const std::vector<Move> kMoves = [] {
    std::vector<Move> out;
    for (int dr = -3; dr <= 3; ++dr) {
      for (int dc = -3; dc <= 3; ++dc) {
        if ((dr == 0 && dc == 0) || std::gcd(std::abs(dr), std::abs(dc)) != 1) continue;
        out.push_back({dr, dc, std::hypot(dr, dc), touchedCells(dr, dc)});
      }
    }
    return out;
  }();
  return kMoves;
}

}  // namespace

GeodesicField::GeodesicField(const NavGrid& grid, const std::vector<Eigen::Vector2d>& sources_world)
    : geometry_(grid.geometry),
      distance_m_(grid.geometry.size(), kUnreachable),
      navigable_(grid.navigable.data(), grid.navigable.data() + grid.navigable.size()) {
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const double res = geometry_.resolution();
  for (const auto& p : sources_world) {
    // Seed the source's cell and its 8 neighbours with their straight-line distance, so
    // a source between cell centres is not snapped (errors stay below a cell).
    const auto center = geometry_.index(p);
    if (!grid.isNavigable(center)) continue;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        const core::CellIndex cell{center.row + dr, center.col + dc};
        if (!grid.isNavigable(cell)) continue;
        const int idx = geometry_.linear(cell);
        const double d = (p - geometry_.position(cell)).norm();
        if (d < distance_m_[idx]) {
          distance_m_[idx] = d;
          open.push({d, idx});
        }
      }
    }
  }
  const int rows = geometry_.rows(), cols = geometry_.cols();
  while (!open.empty()) {
    const auto [d, idx] = open.top();
    open.pop();
    if (d > distance_m_[idx]) continue;
    const int r = idx / cols, c = idx % cols;
    for (const auto& m : moves()) {
      const int nr = r + m.drow, nc = c + m.dcol;
      if (nr < 0 || nr >= rows || nc < 0 || nc >= cols) continue;
      const int nidx = nr * cols + nc;
      if (!navigable_[nidx]) continue;
      const double nd = d + m.length_cells * res;
      if (nd >= distance_m_[nidx]) continue;
      bool clear = true;
      for (const auto& [tr, tc] : m.touched) {
        const int rr = r + tr, cc = c + tc;
        if (rr < 0 || rr >= rows || cc < 0 || cc >= cols || !navigable_[rr * cols + cc]) {
          clear = false;
          break;
        }
      }
      if (!clear) continue;
      distance_m_[nidx] = nd;
      open.push({nd, nidx});
    }
  }
}

double GeodesicField::atCell(const core::CellIndex& cell) const {
  if (!geometry_.contains(cell)) return kUnreachable;
  return distance_m_[geometry_.linear(cell)];
}

std::optional<double> GeodesicField::at(const Eigen::Vector2d& p_world) const {
  const auto center = geometry_.index(p_world);
  double best = kUnreachable;
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dc = -1; dc <= 1; ++dc) {
      const core::CellIndex cell{center.row + dr, center.col + dc};
      if (!geometry_.contains(cell) || !navigable_[geometry_.linear(cell)]) continue;
      const double d = distance_m_[geometry_.linear(cell)];
      if (!std::isfinite(d)) continue;
      best = std::min(best, d + (p_world - geometry_.position(cell)).norm());
    }
  }
  if (!std::isfinite(best)) return std::nullopt;
  return best;
}

std::optional<double> geodesicDistance(const NavGrid& grid, const Eigen::Vector2d& a_world,
                                       const Eigen::Vector2d& b_world) {
  const GeodesicField field(grid, {b_world});
  return field.at(a_world);
}

}  // namespace sonar::sim
