#include "sonar/sim/navigability.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

#include "sonar/core/geometry.hpp"

namespace sonar::sim {

namespace {
constexpr double kBucketSizeM = 0.5;
}  // namespace

CollisionWorld::CollisionWorld(const Scene& scene, const NavigabilityConfig& config)
    : config_(config), rooms_(scene.rooms) {
  for (const auto& solid : sceneSolids(scene)) {
    const auto& box = solid.box;
    if (box.zMin() < config.agent_height_m && box.zMax() > config.floor_clearance_m) {
      blockers_.push_back(box);
    }
  }
  auto [lo, hi] = scene.bounds();
  for (const auto& b : blockers_) {
    const auto [blo, bhi] = b.footprintBounds();
    lo = lo.cwiseMin(blo);
    hi = hi.cwiseMax(bhi);
  }
  buckets_ = core::GridGeometry::covering(lo, hi, kBucketSizeM, kBucketSizeM);
  bucket_members_.resize(buckets_.size());
  for (int i = 0; i < static_cast<int>(blockers_.size()); ++i) {
    const auto [blo, bhi] = blockers_[i].footprintBounds();
    const auto c0 = buckets_.index(blo);
    const auto c1 = buckets_.index(bhi);
    for (int r = std::max(0, c0.row); r <= std::min(buckets_.rows() - 1, c1.row); ++r) {
      for (int c = std::max(0, c0.col); c <= std::min(buckets_.cols() - 1, c1.col); ++c) {
        bucket_members_[buckets_.linear({r, c})].push_back(i);
      }
    }
  }
}

std::vector<int> CollisionWorld::bucketsNear(const Eigen::Vector2d& p, double radius) const {
  std::vector<int> out;
  const auto c0 = buckets_.index(p - Eigen::Vector2d::Constant(radius));
  const auto c1 = buckets_.index(p + Eigen::Vector2d::Constant(radius));
  for (int r = std::max(0, c0.row); r <= std::min(buckets_.rows() - 1, c1.row); ++r) {
    for (int c = std::max(0, c0.col); c <= std::min(buckets_.cols() - 1, c1.col); ++c) {
      for (int i : bucket_members_[buckets_.linear({r, c})]) out.push_back(i);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

double CollisionWorld::clearance(const Eigen::Vector2d& p_world, double cap_m) const {
  double best = cap_m;
  for (int i : bucketsNear(p_world, cap_m)) {
    best = std::min(best, blockers_[i].footprintDistance(p_world));
  }
  return best;
}

int CollisionWorld::roomAt(const Eigen::Vector2d& p_world) const {
  for (const auto& room : rooms_) {
    if (core::pointInPolygon(room.polygon, p_world)) return room.id;
  }
  return -1;
}

bool CollisionWorld::bodyFits(const Eigen::Vector2d& p_world) const {
  if (roomAt(p_world) < 0) return false;
  return clearance(p_world, config_.agent_radius_m) >= config_.agent_radius_m;
}

double NavGrid::mainArea() const {
  if (largest_component < 0) return 0.0;
  return component_sizes[largest_component] * geometry.resolution() * geometry.resolution();
}

std::vector<core::CellIndex> mainComponentCells(const NavGrid& grid) {
  std::vector<core::CellIndex> cells;
  for (int r = 0; r < grid.geometry.rows(); ++r) {
    for (int c = 0; c < grid.geometry.cols(); ++c) {
      if (grid.inMainComponent({r, c})) cells.push_back({r, c});
    }
  }
  return cells;
}

NavGrid buildNavGrid(const Scene& scene, const NavigabilityConfig& config) {
  NavGrid grid;
  const auto [lo, hi] = scene.bounds();
  grid.geometry = core::GridGeometry::covering(lo, hi, config.cell_size_m, 2 * config.cell_size_m);
  const auto& g = grid.geometry;
  grid.room = NavGrid::IntLayer::Constant(g.rows(), g.cols(), -1);
  for (const auto& room : scene.rooms) {
    Eigen::Vector2d rlo = room.polygon.front(), rhi = rlo;
    for (const auto& p : room.polygon) {
      rlo = rlo.cwiseMin(p);
      rhi = rhi.cwiseMax(p);
    }
    const auto c0 = g.index(rlo), c1 = g.index(rhi);
    for (int r = std::max(0, c0.row); r <= std::min(g.rows() - 1, c1.row); ++r) {
      for (int c = std::max(0, c0.col); c <= std::min(g.cols() - 1, c1.col); ++c) {
        if (grid.room(r, c) < 0 && core::pointInPolygon(room.polygon, g.position({r, c}))) {
          grid.room(r, c) = room.id;
        }
      }
    }
  }
  grid.navigable = (grid.room.array() >= 0).cast<std::uint8_t>();

  // Blocked cells: the body's disc would reach into a blocking footprint.
  const CollisionWorld world(scene, config);
  const double radius = config.agent_radius_m;
  for (const auto& box : world.blockers()) {
    const auto [blo, bhi] = box.footprintBounds();
    const auto c0 = g.index(blo - Eigen::Vector2d::Constant(radius));
    const auto c1 = g.index(bhi + Eigen::Vector2d::Constant(radius));
    for (int r = std::max(0, c0.row); r <= std::min(g.rows() - 1, c1.row); ++r) {
      for (int c = std::max(0, c0.col); c <= std::min(g.cols() - 1, c1.col); ++c) {
        if (grid.navigable(r, c) && box.footprintDistance(g.position({r, c})) < radius) {
          grid.navigable(r, c) = 0;
        }
      }
    }
  }

  // 4-connected components: every move of the geodesic solver crosses only 4-connected
  // navigable cells, so these are exactly the sets of mutually reachable cells.
  grid.component = NavGrid::IntLayer::Constant(g.rows(), g.cols(), -1);
  std::deque<core::CellIndex> queue;
  for (int r = 0; r < g.rows(); ++r) {
    for (int c = 0; c < g.cols(); ++c) {
      if (!grid.navigable(r, c) || grid.component(r, c) >= 0) continue;
      const int label = static_cast<int>(grid.component_sizes.size());
      int size = 0;
      grid.component(r, c) = label;
      queue.push_back({r, c});
      while (!queue.empty()) {
        const auto cell = queue.front();
        queue.pop_front();
        ++size;
        const core::CellIndex nbrs[4] = {{cell.row + 1, cell.col},
                                         {cell.row - 1, cell.col},
                                         {cell.row, cell.col + 1},
                                         {cell.row, cell.col - 1}};
        for (const auto& n : nbrs) {
          if (grid.isNavigable(n) && grid.component(n.row, n.col) < 0) {
            grid.component(n.row, n.col) = label;
            queue.push_back(n);
          }
        }
      }
      grid.component_sizes.push_back(size);
    }
  }
  if (!grid.component_sizes.empty()) {
    grid.largest_component = static_cast<int>(
        std::max_element(grid.component_sizes.begin(), grid.component_sizes.end()) -
        grid.component_sizes.begin());
  }
  return grid;
}

}  // namespace sonar::sim
