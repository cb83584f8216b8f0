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

/// Relabels the layers' components house-wide: components of two layers that share a cell
/// where both hold the body at one height (a flight's landing) become one, so every layer's
/// inMainComponent() means reachable in the house's largest connected part.
void joinComponents(LayeredNav& nav) {
  std::vector<int> offset, parent;
  for (const auto& grid : nav.layers) {
    offset.push_back(static_cast<int>(parent.size()));
    for (std::size_t k = 0; k < grid.component_sizes.size(); ++k)
      parent.push_back(static_cast<int>(parent.size()));
  }
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  const int cells = nav.geometry().size();
  for (std::size_t a = 0; a < nav.layers.size(); ++a) {
    for (int b : nav.neighbours[a]) {
      const int* ca = nav.layers[a].component.data();
      const int* cb = nav.layers[b].component.data();
      for (int i = 0; i < cells; ++i) {
        if (ca[i] < 0 || cb[i] < 0 ||
            std::abs(nav.height_m[a][i] - nav.height_m[b][i]) > kSameSurfaceM)
          continue;
        parent[find(offset[a] + ca[i])] = find(offset[b] + cb[i]);
      }
    }
  }
  // Compact labels in order of first appearance (layer by layer, row-major).
  std::vector<int> label(parent.size(), -1), sizes;
  for (std::size_t l = 0; l < nav.layers.size(); ++l) {
    for (std::size_t k = 0; k < nav.layers[l].component_sizes.size(); ++k) {
      const int root = find(offset[l] + static_cast<int>(k));
      if (label[root] < 0) {
        label[root] = static_cast<int>(sizes.size());
        sizes.push_back(0);
      }
      sizes[label[root]] += nav.layers[l].component_sizes[k];
    }
  }
  int largest = -1;
  for (int k = 0; k < static_cast<int>(sizes.size()); ++k) {
    if (largest < 0 || sizes[k] > sizes[largest]) largest = k;
  }
  for (std::size_t l = 0; l < nav.layers.size(); ++l) {
    auto& grid = nav.layers[l];
    int* c = grid.component.data();
    for (int i = 0; i < cells; ++i) {
      if (c[i] >= 0) c[i] = label[find(offset[l] + c[i])];
    }
    grid.component_sizes = sizes;
    grid.largest_component = largest;
  }
}

}  // namespace

LayeredNav buildLayeredNav(const Scene& scene, const NavigabilityConfig& config) {
  const CollisionWorld world(scene, config);
  LayeredNav nav;
  for (int layer = 0; layer < world.layerCount(); ++layer) {
    nav.layers.push_back(buildNavGrid(scene, world, layer));
    const auto& g = nav.layers.back().geometry;
    std::vector<float> heights(static_cast<std::size_t>(g.size()));
    for (int i = 0; i < g.size(); ++i)
      heights[i] = static_cast<float>(world.surfaceHeight(g.position(g.fromLinear(i)), layer));
    nav.height_m.push_back(std::move(heights));
    nav.neighbours.push_back(world.neighbourLayers(layer));
  }
  if (nav.layers.size() > 1) joinComponents(nav);
  return nav;
}

GeodesicField::GeodesicField(const NavGrid& grid, const std::vector<Eigen::Vector2d>& sources_world)
    : geometry_(grid.geometry) {
  std::vector<std::pair<Eigen::Vector2d, int>> sources;
  for (const auto& p : sources_world) sources.emplace_back(p, 0);
  solve({&grid}, nullptr, sources);
}

GeodesicField::GeodesicField(const LayeredNav& nav,
                             const std::vector<std::pair<Eigen::Vector2d, int>>& sources_world)
    : geometry_(nav.geometry()) {
  std::vector<const NavGrid*> layers;
  for (const auto& grid : nav.layers) layers.push_back(&grid);
  solve(layers, &nav, sources_world);
}

void GeodesicField::solve(const std::vector<const NavGrid*>& layers, const LayeredNav* nav,
                          const std::vector<std::pair<Eigen::Vector2d, int>>& sources) {
  const int cells = geometry_.size();
  distance_m_.assign(layers.size() * static_cast<std::size_t>(cells), kUnreachable);
  navigable_.clear();
  for (const NavGrid* grid : layers)
    navigable_.insert(navigable_.end(), grid->navigable.data(),
                      grid->navigable.data() + grid->navigable.size());
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const double res = geometry_.resolution();
  for (const auto& [p, layer] : sources) {
    if (layer < 0 || layer >= static_cast<int>(layers.size())) continue;
    const NavGrid& grid = *layers[layer];
    // Seed the source's cell and its 8 neighbours with their straight-line distance, so
    // a source between cell centres is not snapped (errors stay below a cell).
    const auto center = geometry_.index(p);
    if (!grid.isNavigable(center)) continue;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        const core::CellIndex cell{center.row + dr, center.col + dc};
        if (!grid.isNavigable(cell)) continue;
        const int idx = layer * cells + geometry_.linear(cell);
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
    const auto [d, at_idx] = open.top();
    open.pop();
    if (d > distance_m_[at_idx]) continue;
    const int layer = at_idx / cells, idx = at_idx % cells, base = layer * cells;
    const std::uint8_t* navigable = navigable_.data() + base;
    const float* height = nav ? nav->height_m[layer].data() : nullptr;
    const int r = idx / cols, c = idx % cols;
    for (const auto& m : moves()) {
      const int nr = r + m.drow, nc = c + m.dcol;
      if (nr < 0 || nr >= rows || nc < 0 || nc >= cols) continue;
      const int nidx = nr * cols + nc;
      if (!navigable[nidx]) continue;
      double step = m.length_cells * res;
      if (height && height[nidx] != height[idx]) {
        const double climb = static_cast<double>(height[nidx]) - height[idx];
        step = std::sqrt(step * step + climb * climb);
      }
      const double nd = d + step;
      if (nd >= distance_m_[base + nidx]) continue;
      bool clear = true;
      for (const auto& [tr, tc] : m.touched) {
        const int rr = r + tr, cc = c + tc;
        if (rr < 0 || rr >= rows || cc < 0 || cc >= cols || !navigable[rr * cols + cc]) {
          clear = false;
          break;
        }
      }
      if (!clear) continue;
      distance_m_[base + nidx] = nd;
      open.push({nd, base + nidx});
    }
    // A change of layer where both hold the body at one height (a flight's landing).
    if (!nav) continue;
    for (int next : nav->neighbours[layer]) {
      const int nidx = next * cells + idx;
      if (!navigable_[nidx] || d >= distance_m_[nidx]) continue;
      if (std::abs(nav->height_m[next][idx] - height[idx]) > kSameSurfaceM) continue;
      distance_m_[nidx] = d;
      open.push({d, nidx});
    }
  }
}

double GeodesicField::atCell(const core::CellIndex& cell, int layer) const {
  if (!geometry_.contains(cell)) return kUnreachable;
  return distance_m_[layer * static_cast<std::size_t>(geometry_.size()) + geometry_.linear(cell)];
}

std::optional<double> GeodesicField::at(const Eigen::Vector2d& p_world, int layer) const {
  const auto center = geometry_.index(p_world);
  const std::size_t base = layer * static_cast<std::size_t>(geometry_.size());
  double best = kUnreachable;
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dc = -1; dc <= 1; ++dc) {
      const core::CellIndex cell{center.row + dr, center.col + dc};
      if (!geometry_.contains(cell) || !navigable_[base + geometry_.linear(cell)]) continue;
      const double d = distance_m_[base + geometry_.linear(cell)];
      if (!std::isfinite(d)) continue;
      best = std::min(best, d + (p_world - geometry_.position(cell)).norm());
    }
  }
  if (!std::isfinite(best)) return std::nullopt;
  return best;
}

std::optional<double> geodesicDistance(const LayeredNav& nav,
                                       const std::pair<Eigen::Vector2d, int>& a_world,
                                       const std::pair<Eigen::Vector2d, int>& b_world) {
  const GeodesicField field(nav, {b_world});
  return field.at(a_world.first, a_world.second);
}

std::optional<double> geodesicDistance(const NavGrid& grid, const Eigen::Vector2d& a_world,
                                       const Eigen::Vector2d& b_world) {
  const GeodesicField field(grid, {b_world});
  return field.at(a_world);
}

}  // namespace sonar::sim
