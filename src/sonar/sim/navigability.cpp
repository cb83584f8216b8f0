#include "sonar/sim/navigability.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

#include "sonar/core/geometry.hpp"

namespace sonar::sim {

namespace {
constexpr double kBucketSizeM = 0.5;

/// Does a box meet the body's band over a surface at some height in [z0, z1]?
bool meetsBand(const core::OrientedBox& box, double z0, double z1,
               const NavigabilityConfig& config) {
  return box.zMin() < z1 + config.agent_height_m && box.zMax() > z0 + config.floor_clearance_m;
}
}  // namespace

CollisionWorld::CollisionWorld(const Scene& scene, const NavigabilityConfig& config)
    : config_(config), floor_count_(scene.floorCount()), stairs_(scene.stairs) {
  for (int f = 0; f < floor_count_; ++f) elevations_.push_back(scene.elevation(f));
  const auto solids = sceneSolids(scene);
  auto [lo, hi] = scene.bounds();
  for (const auto& solid : solids) {
    const auto [blo, bhi] = solid.box.footprintBounds();
    lo = lo.cwiseMin(blo);
    hi = hi.cwiseMax(bhi);
  }
  // Solids meeting the body's band over a surface between heights z0 and z1, except `skip`'s.
  auto blockersBetween = [&](double z0, double z1, int skip_stair) {
    std::vector<core::OrientedBox> out;
    for (const auto& solid : solids) {
      if (solid.kind == SolidKind::kStep && solid.owner_id == skip_stair) continue;
      if (meetsBand(solid.box, z0, z1, config)) out.push_back(solid.box);
    }
    return out;
  };
  for (int f = 0; f < floor_count_; ++f) {
    Layer layer;
    layer.floor = f;
    layer.elevation_m = elevations_[f];
    for (const auto& room : scene.rooms) {
      if (room.floor == f) layer.rooms.push_back(room);
    }
    for (const auto& stair : scene.stairs) {
      if (stair.floor + 1 == f) layer.holes.push_back(stairFootprint(stair));
    }
    layer.blockers = blockersBetween(layer.elevation_m, layer.elevation_m, -1);
    layers_.push_back(std::move(layer));
  }
  for (std::size_t k = 0; k < scene.stairs.size(); ++k) {
    const Stair& stair = scene.stairs[k];
    Layer layer;
    layer.floor = stair.floor;
    layer.stair = static_cast<int>(k);
    layer.elevation_m = elevations_[stair.floor];
    layer.blockers =
        blockersBetween(elevations_[stair.floor], elevations_[stair.floor + 1], stair.id);
    layer.neighbours = {stair.floor, stair.floor + 1};
    const int id = static_cast<int>(layers_.size());
    layers_[stair.floor].neighbours.push_back(id);
    layers_[stair.floor + 1].neighbours.push_back(id);
    layers_.push_back(std::move(layer));
  }
  for (auto& layer : layers_) {
    layer.buckets = core::GridGeometry::covering(lo, hi, kBucketSizeM, kBucketSizeM);
    layer.bucket_members.resize(layer.buckets.size());
    for (int i = 0; i < static_cast<int>(layer.blockers.size()); ++i) {
      const auto [blo, bhi] = layer.blockers[i].footprintBounds();
      const auto c0 = layer.buckets.index(blo);
      const auto c1 = layer.buckets.index(bhi);
      for (int r = std::max(0, c0.row); r <= std::min(layer.buckets.rows() - 1, c1.row); ++r) {
        for (int c = std::max(0, c0.col); c <= std::min(layer.buckets.cols() - 1, c1.col); ++c) {
          layer.bucket_members[layer.buckets.linear({r, c})].push_back(i);
        }
      }
    }
  }
}

std::vector<int> CollisionWorld::bucketsNear(const Layer& layer, const Eigen::Vector2d& p,
                                             double radius) const {
  std::vector<int> out;
  const auto& b = layer.buckets;
  const auto c0 = b.index(p - Eigen::Vector2d::Constant(radius));
  const auto c1 = b.index(p + Eigen::Vector2d::Constant(radius));
  for (int r = std::max(0, c0.row); r <= std::min(b.rows() - 1, c1.row); ++r) {
    for (int c = std::max(0, c0.col); c <= std::min(b.cols() - 1, c1.col); ++c) {
      for (int i : layer.bucket_members[b.linear({r, c})]) out.push_back(i);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

double CollisionWorld::clearance(const Eigen::Vector2d& p_world, double cap_m, int layer) const {
  const Layer& l = layers_[layer];
  // On a flight the band moves with the surface: only solids meeting it here count.
  const bool flight = l.stair >= 0;
  const double z = flight ? surfaceHeight(p_world, layer) : l.elevation_m;
  double best = cap_m;
  for (int i : bucketsNear(l, p_world, cap_m)) {
    const auto& box = l.blockers[i];
    if (flight && !meetsBand(box, z, z, config_)) continue;
    best = std::min(best, box.footprintDistance(p_world));
  }
  return best;
}

bool CollisionWorld::onFloor(const Layer& floor, const Eigen::Vector2d& p) const {
  const auto in = [&](const std::vector<Eigen::Vector2d>& polygon) {
    return core::pointInPolygon(polygon, p);
  };
  if (std::none_of(floor.rooms.begin(), floor.rooms.end(),
                   [&](const Room& room) { return in(room.polygon); }))
    return false;
  return std::none_of(floor.holes.begin(), floor.holes.end(), in);
}

bool CollisionWorld::onSurface(const Eigen::Vector2d& p_world, int layer) const {
  const Layer& l = layers_[layer];
  if (l.stair < 0) return onFloor(l, p_world);
  const Stair& stair = stairs_[l.stair];
  const Eigen::Vector2d sl = stairCoordinates(stair, p_world);
  if (std::abs(sl.y()) >= 0.5 * stair.width_m - kStairSideWallM) return false;
  if (sl.x() < -kStairLandingM || sl.x() > stair.run() + kStairLandingM) return false;
  // The landings are floor: of the lower floor before the first step, of the upper one after.
  if (sl.x() < 0.0) return onFloor(layers_[stair.floor], p_world);
  if (sl.x() > stair.run()) return onFloor(layers_[stair.floor + 1], p_world);
  return true;
}

double CollisionWorld::surfaceHeight(const Eigen::Vector2d& p_world, int layer) const {
  const Layer& l = layers_[layer];
  if (l.stair < 0) return l.elevation_m;
  const Stair& stair = stairs_[l.stair];
  return stairHeightAt(stair, elevations_[stair.floor], elevations_[stair.floor + 1], p_world);
}

int CollisionWorld::layerFloor(int layer) const { return layers_[layer].floor; }

bool CollisionWorld::bodyFits(const Eigen::Vector2d& p_world, int layer) const {
  if (!onSurface(p_world, layer)) return false;
  return clearance(p_world, config_.agent_radius_m, layer) >= config_.agent_radius_m;
}

int CollisionWorld::layerAt(const Eigen::Vector2d& p_world, double height_m) const {
  for (int layer = 0; layer < layerCount(); ++layer) {
    if (std::abs(surfaceHeight(p_world, layer) - height_m) <= 0.25 && bodyFits(p_world, layer))
      return layer;
  }
  return -1;
}

int CollisionWorld::stepLayer(int layer, const Eigen::Vector2d& from,
                              const Eigen::Vector2d& to) const {
  const Eigen::Vector2d mid = 0.5 * (from + to);
  if (bodyFits(to, layer) && bodyFits(mid, layer)) return layer;
  // A change of layer starts where both hold the body at one height: on a flight's landing.
  const double height = surfaceHeight(from, layer);
  for (int next : neighbourLayers(layer)) {
    if (!onSurface(from, next) || std::abs(surfaceHeight(from, next) - height) > kSameSurfaceM)
      continue;
    if (bodyFits(to, next) && bodyFits(mid, next)) return next;
  }
  return -1;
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

NavGrid buildNavGrid(const Scene& scene, const NavigabilityConfig& config, int layer) {
  const CollisionWorld world(scene, config);
  return buildNavGrid(scene, world, layer);
}

NavGrid buildNavGrid(const Scene& scene, const CollisionWorld& world, int layer) {
  const NavigabilityConfig& config = world.config();
  NavGrid grid;
  const auto [lo, hi] = scene.bounds();
  grid.geometry = core::GridGeometry::covering(lo, hi, config.cell_size_m, 2 * config.cell_size_m);
  const auto& g = grid.geometry;
  grid.room = NavGrid::IntLayer::Constant(g.rows(), g.cols(), -1);
  if (layer >= world.floorCount()) {
    // A flight: its cells lie in no room; the body is tested at each cell of its bounds.
    const Stair& stair = scene.stairs.at(layer - world.floorCount());
    grid.navigable = NavGrid::ByteLayer::Zero(g.rows(), g.cols());
    const auto foot = stairFootprint(stair);
    Eigen::Vector2d slo = foot.front(), shi = slo;
    for (const auto& p : foot) {
      slo = slo.cwiseMin(p);
      shi = shi.cwiseMax(p);
    }
    const Eigen::Vector2d reach = Eigen::Vector2d::Constant(kStairLandingM + config.cell_size_m);
    const auto c0 = g.index(slo - reach), c1 = g.index(shi + reach);
    for (int r = std::max(0, c0.row); r <= std::min(g.rows() - 1, c1.row); ++r) {
      for (int c = std::max(0, c0.col); c <= std::min(g.cols() - 1, c1.col); ++c) {
        grid.navigable(r, c) = world.bodyFits(g.position({r, c}), layer) ? 1 : 0;
      }
    }
  } else {
    const int floor = layer;
    for (const auto& room : scene.rooms) {
      if (room.floor != floor) continue;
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
    // Stairwells of this floor: no floor to stand on.
    for (const auto& stair : scene.stairs) {
      if (stair.floor + 1 != floor) continue;
      const auto foot = stairFootprint(stair);
      Eigen::Vector2d slo = foot.front(), shi = slo;
      for (const auto& p : foot) {
        slo = slo.cwiseMin(p);
        shi = shi.cwiseMax(p);
      }
      const auto c0 = g.index(slo), c1 = g.index(shi);
      for (int r = std::max(0, c0.row); r <= std::min(g.rows() - 1, c1.row); ++r) {
        for (int c = std::max(0, c0.col); c <= std::min(g.cols() - 1, c1.col); ++c) {
          if (grid.navigable(r, c) && core::pointInPolygon(foot, g.position({r, c})))
            grid.navigable(r, c) = 0;
        }
      }
    }
    // Blocked cells: the body's disc would reach into a blocking footprint.
    const double radius = config.agent_radius_m;
    for (const auto& box : world.blockers(layer)) {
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
