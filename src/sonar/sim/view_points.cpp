#include "sonar/sim/view_points.hpp"

#include <algorithm>
#include <cmath>

namespace sonar::sim {

namespace {
constexpr double kBucketSizeM = 1.0;

// Points of a part worth looking at: its centre, its bottom centre, and its top face (centre
// and inset corners), nudged 1 cm inside so they count as the part's surface.
std::vector<Eigen::Vector3d> samplePoints(const core::OrientedBox& part) {
  std::vector<Eigen::Vector3d> points;
  points.push_back(part.center);
  points.emplace_back(part.center.x(), part.center.y(),
                      part.zMin() + std::min(0.01, part.half_size.z()));
  const double c = std::cos(part.yaw_rad), s = std::sin(part.yaw_rad);
  const double top = part.zMax() - std::min(0.01, part.half_size.z());
  const double fx = 0.6 * part.half_size.x(), fy = 0.6 * part.half_size.y();
  for (const auto& [u, v] : {std::pair{0.0, 0.0}, {fx, fy}, {fx, -fy}, {-fx, fy}, {-fx, -fy}}) {
    points.emplace_back(part.center.x() + c * u - s * v, part.center.y() + s * u + c * v, top);
  }
  return points;
}
}  // namespace

VisibilityOracle::VisibilityOracle(const Scene& scene) : solids_(sceneSolids(scene)) {
  auto [lo, hi] = scene.bounds();
  for (const auto& s : solids_) {
    const auto [blo, bhi] = s.box.footprintBounds();
    lo = lo.cwiseMin(blo);
    hi = hi.cwiseMax(bhi);
  }
  buckets_ = core::GridGeometry::covering(lo, hi, kBucketSizeM, kBucketSizeM);
  bucket_members_.resize(buckets_.size());
  for (int i = 0; i < static_cast<int>(solids_.size()); ++i) {
    const auto [blo, bhi] = solids_[i].box.footprintBounds();
    const auto c0 = buckets_.index(blo), c1 = buckets_.index(bhi);
    for (int r = std::max(0, c0.row); r <= std::min(buckets_.rows() - 1, c1.row); ++r) {
      for (int c = std::max(0, c0.col); c <= std::min(buckets_.cols() - 1, c1.col); ++c) {
        bucket_members_[buckets_.linear({r, c})].push_back(i);
      }
    }
  }
}

bool VisibilityOracle::visible(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                               int target_object_id, const core::OrientedBox& target_part) const {
  const auto entry = target_part.segmentEntry(eye, target);
  const double t_target = entry ? *entry : 1.0;
  const Eigen::Vector2d lo = eye.head<2>().cwiseMin(target.head<2>());
  const Eigen::Vector2d hi = eye.head<2>().cwiseMax(target.head<2>());
  const auto c0 = buckets_.index(lo), c1 = buckets_.index(hi);
  // Segments are short (<= a few metres), so the buckets of their bounding box are few;
  // a solid in several buckets is tested more than once, which is harmless.
  for (int r = std::max(0, c0.row); r <= std::min(buckets_.rows() - 1, c1.row); ++r) {
    for (int c = std::max(0, c0.col); c <= std::min(buckets_.cols() - 1, c1.col); ++c) {
      for (int i : bucket_members_[buckets_.linear({r, c})]) {
        const auto& solid = solids_[i];
        if (solid.kind == SolidKind::kObject && solid.owner_id == target_object_id) continue;
        const auto t = solid.box.segmentEntry(eye, target);
        if (t && *t < t_target) return false;
      }
    }
  }
  return true;
}

std::vector<Eigen::Vector2d> objectViewPoints(const SceneObject& object, const NavGrid& grid,
                                              const VisibilityOracle& oracle,
                                              const ViewPointConfig& config, double floor_z_m) {
  const core::OrientedBox envelope = object.envelope();
  const double half_vfov =
      std::atan(std::tan(0.5 * config.hfov_deg * M_PI / 180.0) / config.aspect);
  // Look at the largest parts (most of what a camera sees of an object).
  std::vector<core::OrientedBox> parts;
  for (const auto& part : object.parts) parts.push_back(object.partBox(part));
  std::sort(parts.begin(), parts.end(),
            [](const auto& a, const auto& b) { return a.half_size.prod() > b.half_size.prod(); });
  if (parts.size() > 3) parts.resize(3);
  std::vector<std::pair<Eigen::Vector3d, const core::OrientedBox*>> targets;
  for (const auto& part : parts) {
    for (const auto& p : samplePoints(part)) targets.emplace_back(p, &part);
  }

  const auto& g = grid.geometry;
  const auto [lo, hi] = envelope.footprintBounds();
  const Eigen::Vector2d reach = Eigen::Vector2d::Constant(config.max_distance_m);
  const auto c0 = g.index(lo - reach), c1 = g.index(hi + reach);
  const int stride = std::max(1, config.stride_cells);
  std::vector<Eigen::Vector2d> points;
  for (int r = std::max(0, c0.row); r <= std::min(g.rows() - 1, c1.row); r += stride) {
    for (int c = std::max(0, c0.col); c <= std::min(g.cols() - 1, c1.col); c += stride) {
      const core::CellIndex cell{r, c};
      if (config.main_component_only ? !grid.inMainComponent(cell) : !grid.isNavigable(cell)) {
        continue;
      }
      const Eigen::Vector2d p = g.position(cell);
      if (envelope.footprintDistance(p) > config.max_distance_m) continue;
      const Eigen::Vector3d eye(p.x(), p.y(), floor_z_m + config.camera_height_m);
      for (const auto& [target, part] : targets) {
        const double horizontal = (target.head<2>() - p).norm();
        const double elevation = std::atan2(target.z() - eye.z(), horizontal);
        if (std::abs(elevation) > half_vfov) continue;
        if (oracle.visible(eye, target, object.id, *part)) {
          points.push_back(p);
          break;
        }
      }
    }
  }
  return points;
}

std::vector<std::vector<Eigen::Vector2d>> computeViewPoints(const Scene& scene, const NavGrid& grid,
                                                            const ViewPointConfig& config) {
  const VisibilityOracle oracle(scene);
  std::vector<std::vector<Eigen::Vector2d>> out;
  out.reserve(scene.objects.size());
  for (const auto& object : scene.objects) {
    out.push_back(objectViewPoints(object, grid, oracle, config));
  }
  return out;
}

std::vector<std::vector<Eigen::Vector2d>> computeViewPoints(
    const Scene& scene, const std::vector<const NavGrid*>& floor_grids,
    const ViewPointConfig& config) {
  const VisibilityOracle oracle(scene);
  std::vector<std::vector<Eigen::Vector2d>> out;
  out.reserve(scene.objects.size());
  for (const auto& object : scene.objects) {
    const int floor = scene.roomFloor(object.room_id);
    out.push_back(
        objectViewPoints(object, *floor_grids.at(floor), oracle, config, scene.elevation(floor)));
  }
  return out;
}

}  // namespace sonar::sim
