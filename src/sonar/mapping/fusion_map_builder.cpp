#include "sonar/mapping/fusion_map_builder.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

namespace sonar::mapping {

const char* sciClassName(SciClass c) {
  switch (c) {
    case SciClass::kSparse:
      return "sparse";
    case SciClass::kModerate:
      return "moderate";
    case SciClass::kDense:
      return "dense";
  }
  return "?";
}

FusionMapBuilder::FusionMapBuilder(const FusionMapConfig& config)
    : config_(config), k_(core::CameraIntrinsics::fromConfig(config.camera)) {
  const int n = static_cast<int>(std::lround(config.size_m / config.cell_size_m));
  maps_.geometry = core::GridGeometry(Eigen::Vector2d::Constant(-0.5 * n * config.cell_size_m),
                                      config.cell_size_m, n, n);
  reset(-1);
}

void FusionMapBuilder::reset(int target_label) {
  const int n = maps_.geometry.rows(), m = maps_.geometry.cols();
  target_label_ = target_label;
  maps_.obstacle = FusionMaps::ByteLayer::Zero(n, m);
  maps_.explored = FusionMaps::ByteLayer::Zero(n, m);
  maps_.frontier = FusionMaps::ByteLayer::Zero(n, m);
  maps_.target_semantic = FusionMaps::ByteLayer::Zero(n, m);
  maps_.target_confidence = FusionMaps::FloatLayer::Zero(n, m);
  maps_.multi_label = FusionMaps::LabelLayer::Constant(n, m, kNoLabel);
  maps_.multi_confidence = FusionMaps::FloatLayer::Zero(n, m);
  maps_.value = FusionMaps::FloatLayer::Zero(n, m);
  maps_.value_confidence = FusionMaps::FloatLayer::Zero(n, m);
  const int checked = config_.vlm_checked_semantics ? 1 : 0;
  maps_.multi_vlm = FusionMaps::FloatLayer::Zero(n * checked, m * checked);
  maps_.multi_vlm_frames = FusionMaps::CountLayer::Zero(n * checked, m * checked);
  maps_.vlm_check_min_score = static_cast<float>(config_.vlm_check_min_score);
  stamp_.assign(static_cast<std::size_t>(n) * m, 0);
  best_weight_.assign(stamp_.size(), 0.0f);
  stamp_value_ = 0;
  frontiers_.clear();
  touched_lo_ = {n, m};
  touched_hi_ = {-1, -1};
}

core::Pose2 FusionMapBuilder::agentPose(const core::Observation& obs) {
  core::Pose2 p;
  p.position_m = obs.gps_m;
  p.yaw_rad = obs.compass_rad;
  return p;
}

void FusionMapBuilder::touch(const core::CellIndex& c) {
  touched_lo_ = {std::min(touched_lo_.row, c.row), std::min(touched_lo_.col, c.col)};
  touched_hi_ = {std::max(touched_hi_.row, c.row), std::max(touched_hi_.col, c.col)};
  dirty_lo_ = {std::min(dirty_lo_.row, c.row), std::min(dirty_lo_.col, c.col)};
  dirty_hi_ = {std::max(dirty_hi_.row, c.row), std::max(dirty_hi_.col, c.col)};
}

void FusionMapBuilder::touchRegion(const core::CellIndex& lo, const core::CellIndex& hi) {
  dirty_lo_ = {maps_.geometry.rows(), maps_.geometry.cols()};
  dirty_hi_ = {-1, -1};
  touch(lo);
  touch(hi);
}

FrameProjection::FrameProjection(const core::CameraIntrinsics& k, const core::CameraConfig& camera,
                                 const core::GridGeometry& geometry, const core::Pose2& pose,
                                 int width, int height)
    : geometry_(geometry),
      position_m_(pose.position_m),
      cos_(std::cos(pose.yaw_rad)),
      sin_(std::sin(pose.yaw_rad)),
      camera_height_m_(camera.height_m),
      min_depth_m_(camera.min_depth_m),
      max_depth_m_(camera.max_depth_m) {
  xo_.resize(static_cast<std::size_t>(std::max(0, width)));
  yo_.resize(static_cast<std::size_t>(std::max(0, height)));
  for (int c = 0; c < width; ++c) xo_[c] = (c + 0.5 - k.cx) / k.fx;
  for (int r = 0; r < height; ++r) yo_[r] = (r + 0.5 - k.cy) / k.fy;
}

bool FrameProjection::project(const core::ImageF32& depth, int row, int col, core::CellIndex& cell,
                              double& height, bool accept_near_clip) const {
  const double d = depth.at(row, col);
  if (!usable(d, accept_near_clip)) return false;
  height = this->height(d, row);
  cell = this->cell(d, col);
  return geometry_.contains(cell);
}

const std::vector<int>& FrameProjection::stridedCells(const core::ImageF32& depth,
                                                      int stride) const {
  if (strided_depth_ == &depth && strided_stride_ == stride) return strided_cells_;
  strided_cells_.clear();
  for (int r = stride / 2; r < depth.height; r += stride) {
    for (int c = stride / 2; c < depth.width; c += stride) {
      core::CellIndex cell;
      double h = 0.0;
      strided_cells_.push_back(project(depth, r, c, cell, h) ? geometry_.linear(cell) : -1);
    }
  }
  strided_depth_ = &depth;
  strided_stride_ = stride;
  return strided_cells_;
}

FrameProjection FusionMapBuilder::projection(const core::Observation& obs,
                                             const core::Pose2& pose) const {
  return FrameProjection(k_, config_.camera, maps_.geometry, pose, obs.depth.width,
                         obs.depth.height);
}

void FusionMapBuilder::updateObstacles(const core::Observation& obs, const core::Pose2& pose,
                                       const FrameProjection& projection) {
  const int stride = std::max(1, config_.depth_stride_px);
  const std::vector<int>& cells = projection.stridedCells(obs.depth, stride);
  std::size_t k = 0;
  for (int r = stride / 2; r < obs.depth.height; r += stride) {
    for (int c = stride / 2; c < obs.depth.width; c += stride, ++k) {
      // A reading clipped at the minimum range is something within it (the floor is never that
      // close in view): mark it at the clip range, on the far side of the truth, so that an
      // agent standing at a wall still has the wall in its map.
      const double d = obs.depth.at(r, c);
      if (!projection.usable(d, config_.near_clip_is_obstacle)) continue;
      const double h = projection.height(d, r);
      if (h < config_.obstacle_min_height_m || h > config_.obstacle_max_height_m) continue;
      // The shared cell, except for a near-clipped reading, which that table leaves out.
      core::CellIndex cell = maps_.geometry.fromLinear(std::max(0, cells[k]));
      if (cells[k] < 0) {
        if (projection.usable(d)) continue;  // a usable reading whose point is off the map
        cell = projection.cell(d, c);
        if (!maps_.geometry.contains(cell)) continue;
      }
      maps_.obstacle(cell.row, cell.col) = 1;
      touch(cell);
    }
  }
  if (obs.collided) {
    // The body hit something it did not see: mark a short arc ahead.
    const double half = config_.collision_mark_half_angle_deg * M_PI / 180.0;
    for (double a = -half; a <= half + 1e-9; a += half / 2) {
      const double yaw = pose.yaw_rad + a;
      const Eigen::Vector2d p = pose.position_m + config_.collision_mark_distance_m *
                                                      Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
      const auto cell = maps_.geometry.index(p);
      if (!maps_.geometry.contains(cell)) continue;
      maps_.obstacle(cell.row, cell.col) = 1;
      touch(cell);
    }
  }
}

void FusionMapBuilder::updateExplored(const core::Observation& obs, const core::Pose2& pose) {
  const auto& g = maps_.geometry;
  const double half_fov = 0.5 * config_.camera.hfov_deg * M_PI / 180.0;
  const double step = config_.explored_ray_step_deg * M_PI / 180.0;
  const double max_range = config_.camera.max_depth_m;
  for (double a = -half_fov; a <= half_fov + 1e-9; a += step) {
    // The image column looking in this direction, and how far the camera saw there: the
    // farthest reading of the column in the floor plane (max range where it saw nothing).
    const double xo = -std::tan(a);  // optical x is to the right, angles count to the left
    const int col =
        std::clamp(static_cast<int>(std::floor(xo * k_.fx + k_.cx)), 0, obs.depth.width - 1);
    double reach = 0.0;
    for (int r = 0; r < obs.depth.height; r += std::max(1, config_.depth_stride_px)) {
      const double d = std::min<double>(obs.depth.at(r, col), max_range);
      reach = std::max(reach, d * std::sqrt(1.0 + xo * xo));
    }
    const double yaw = pose.yaw_rad + a;
    const Eigen::Vector2d dir(std::cos(yaw), std::sin(yaw));
    for (double t = 0.0; t <= reach; t += 0.5 * g.resolution()) {
      const auto cell = g.index(pose.position_m + t * dir);
      if (!g.contains(cell)) break;
      maps_.explored(cell.row, cell.col) = 1;
      touch(cell);
      if (maps_.obstacle(cell.row, cell.col)) break;  // the ray ends at the first obstacle
    }
  }
}

std::pair<float, float> FusionMapBuilder::maskDepthRange(const core::Observation& obs,
                                                         const core::Detection& det) const {
  constexpr float kAll = std::numeric_limits<float>::infinity();
  if (!(config_.semantic_depth_bin_m > 0.0)) return {-kAll, kAll};
  // Histogram of the mask's depths; keep the run of occupied bins around the fullest one. A
  // mask that bleeds over an occluder in front of (or a wall behind) the object puts those
  // pixels in a separate run, which is dropped.
  const double lo = config_.camera.min_depth_m, bin = config_.semantic_depth_bin_m;
  const int bins = static_cast<int>(std::ceil((config_.camera.max_depth_m - lo) / bin)) + 1;
  std::vector<int> hist(static_cast<std::size_t>(bins), 0);
  int total = 0;
  const int stride = std::max(1, config_.depth_stride_px);
  for (int r = det.box.y0 + stride / 2; r < det.box.y1; r += stride) {
    for (int col = det.box.x0 + stride / 2; col < det.box.x1; col += stride) {
      if (!det.mask.at(r - det.box.y0, col - det.box.x0)) continue;
      const int b = std::clamp(static_cast<int>((obs.depth.at(r, col) - lo) / bin), 0, bins - 1);
      ++hist[b];
      ++total;
    }
  }
  if (total == 0) return {-kAll, kAll};
  const int peak = static_cast<int>(std::max_element(hist.begin(), hist.end()) - hist.begin());
  const double min_count = config_.semantic_depth_min_bin_fraction * total;
  int first = peak, last = peak;
  while (first > 0 && hist[first - 1] > min_count) --first;
  while (last + 1 < bins && hist[last + 1] > min_count) ++last;
  return {static_cast<float>(lo + first * bin), static_cast<float>(lo + (last + 1) * bin)};
}

void FusionMapBuilder::updateSemantics(const core::Observation& obs,
                                       const FrameProjection& projection,
                                       const std::vector<core::Detection>& detections,
                                       const std::vector<double>& label_vlm) {
  const int stride = std::max(1, config_.depth_stride_px);
  const int cols = maps_.geometry.cols();
  const bool checked = maps_.multi_vlm.size() > 0;
  for (const auto& det : detections) {
    // Each cell is updated once per detection, whatever number of pixels land in it.
    ++stamp_value_;
    const auto c = static_cast<float>(det.confidence);
    const double vlm = det.label >= 0 && static_cast<std::size_t>(det.label) < label_vlm.size()
                           ? label_vlm[static_cast<std::size_t>(det.label)]
                           : -1.0;
    const bool is_target = det.label == target_label_;
    const auto [near_m, far_m] = maskDepthRange(obs, det);
    for (int r = det.box.y0 + stride / 2; r < det.box.y1; r += stride) {
      for (int col = det.box.x0 + stride / 2; col < det.box.x1; col += stride) {
        if (!det.mask.at(r - det.box.y0, col - det.box.x0)) continue;
        const float d = obs.depth.at(r, col);
        if (d < near_m || d > far_m) continue;
        core::CellIndex cell;
        double h = 0.0;
        if (!projection.project(obs.depth, r, col, cell, h)) continue;
        auto& mark = stamp_[cell.row * cols + cell.col];
        if (mark == stamp_value_) continue;
        mark = stamp_value_;
        // Algorithm 1: the multi-object layers for every detection, the target layers too
        // when the detection is the target.
        std::int16_t& label = maps_.multi_label(cell.row, cell.col);
        const std::int16_t before = label;
        updateMultiCell(label, maps_.multi_confidence(cell.row, cell.col),
                        static_cast<std::int16_t>(det.label), c);
        if (checked) updateVlmCheck(cell, before, label == det.label, vlm);
        if (is_target) {
          updateTargetCell(maps_.target_semantic(cell.row, cell.col),
                           maps_.target_confidence(cell.row, cell.col), c);
        }
        touch(cell);
      }
    }
  }
}

void FusionMapBuilder::updateVlmCheck(const core::CellIndex& cell, std::int16_t label_before,
                                      bool detection_holds_cell, double vlm) {
  float& mean = maps_.multi_vlm(cell.row, cell.col);
  std::uint16_t& frames = maps_.multi_vlm_frames(cell.row, cell.col);
  if (maps_.multi_label(cell.row, cell.col) != label_before) {
    mean = 0.0f;
    frames = 0;
  }
  if (!detection_holds_cell || vlm < 0.0 || frames == std::numeric_limits<std::uint16_t>::max())
    return;
  ++frames;
  mean += (static_cast<float>(std::min(vlm, 1.0)) - mean) / static_cast<float>(frames);
}

int FusionMapBuilder::updateValue(const core::Pose2& pose, double score) {
  const auto& g = maps_.geometry;
  const int cols = g.cols();
  const double half_fov = 0.5 * config_.camera.hfov_deg * M_PI / 180.0;
  const double step = config_.value_ray_step_deg * M_PI / 180.0;
  ++stamp_value_;
  std::vector<int> cells;
  for (double a = -half_fov; a <= half_fov + 1e-9; a += step) {
    // Weight of a ray: cos^2 of its angle from the optical axis scaled so the FOV edge is at
    // 90° (VLFM's confidence weighting): 1 on the axis, 0 at the edges.
    const double w = std::pow(std::cos(a / half_fov * 0.5 * M_PI), 2);
    // What the cell keeps of its best ray: the weight (confidence-weighted) or S * w (paper).
    const auto kept = static_cast<float>(config_.value_confidence_weighted ? w : score * w);
    const double yaw = pose.yaw_rad + a;
    const Eigen::Vector2d dir(std::cos(yaw), std::sin(yaw));
    for (double t = 0.0; t <= config_.value_max_range_m; t += 0.5 * g.resolution()) {
      const auto cell = g.index(pose.position_m + t * dir);
      if (!g.contains(cell) || maps_.obstacle(cell.row, cell.col)) break;  // Algorithm 2
      const int i = cell.row * cols + cell.col;
      if (stamp_[i] != stamp_value_) {
        stamp_[i] = stamp_value_;
        best_weight_[i] = kept;
        cells.push_back(i);
      } else {
        best_weight_[i] = std::max(best_weight_[i], kept);
      }
    }
  }
  // One update per cell per frame, with the best-weighted ray through it.
  const auto s = static_cast<float>(score);
  for (int i : cells) {
    float& v = maps_.value.data()[i];
    if (config_.value_confidence_weighted) {
      updateValueCellWeighted(v, maps_.value_confidence.data()[i], s, best_weight_[i]);
    } else {
      v = updateValueCell(v, best_weight_[i]);
    }
    touch(g.fromLinear(i));
  }
  return static_cast<int>(cells.size());
}

double FusionMapBuilder::computeSci(const core::Observation& obs, const FrameProjection& projection,
                                    int* valid_pixels) const {
  // SCI (paper §3.4 item 3): over the pixels of the current view, the share whose map cell has
  // a label with CMap_multi > 0.6.
  const int stride = std::max(1, config_.depth_stride_px);
  int valid = 0, semantic = 0;
  const std::int16_t* labels = maps_.multi_label.data();
  const float* confidence = maps_.multi_confidence.data();
  for (const int i : projection.stridedCells(obs.depth, stride)) {
    if (i < 0) continue;
    ++valid;
    semantic += labels[i] != kNoLabel && confidence[i] > config_.sci_confidence;
  }
  if (valid_pixels) *valid_pixels = valid;
  return valid > 0 ? static_cast<double>(semantic) / valid : 0.0;
}

void FusionMapBuilder::updateFrontiers() {
  const auto& g = maps_.geometry;
  if (touched_hi_.row < 0) return;
  // F changes only where E or O changed (and their neighbours): recompute there.
  const int r0 = std::max(1, dirty_lo_.row - 1), r1 = std::min(g.rows() - 2, dirty_hi_.row + 1);
  const int c0 = std::max(1, dirty_lo_.col - 1), c1 = std::min(g.cols() - 2, dirty_hi_.col + 1);
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      bool f = maps_.explored(r, c) && !maps_.obstacle(r, c);
      if (f) {
        f = false;
        for (int dr = -1; dr <= 1 && !f; ++dr) {
          for (int dc = -1; dc <= 1 && !f; ++dc) f = (dr || dc) && !maps_.explored(r + dr, c + dc);
        }
      }
      maps_.frontier(r, c) = f ? 1 : 0;
    }
  }
  // Group frontier cells into 8-connected frontiers.
  frontiers_.clear();
  ++stamp_value_;
  const int cols = g.cols();
  std::deque<core::CellIndex> queue;
  for (int r = std::max(1, touched_lo_.row); r <= std::min(g.rows() - 2, touched_hi_.row); ++r) {
    for (int c = std::max(1, touched_lo_.col); c <= std::min(g.cols() - 2, touched_hi_.col); ++c) {
      if (!maps_.frontier(r, c) || stamp_[r * cols + c] == stamp_value_) continue;
      Frontier f;
      stamp_[r * cols + c] = stamp_value_;
      queue.push_back({r, c});
      while (!queue.empty()) {
        const auto cell = queue.front();
        queue.pop_front();
        f.cells.push_back(cell);
        for (int dr = -1; dr <= 1; ++dr) {
          for (int dc = -1; dc <= 1; ++dc) {
            const core::CellIndex n{cell.row + dr, cell.col + dc};
            if (!g.contains(n) || !maps_.frontier(n.row, n.col) ||
                stamp_[n.row * cols + n.col] == stamp_value_)
              continue;
            stamp_[n.row * cols + n.col] = stamp_value_;
            queue.push_back(n);
          }
        }
      }
      if (static_cast<int>(f.cells.size()) < config_.min_frontier_cells) continue;
      for (const auto& cell : f.cells) f.centroid_m += g.position(cell);
      f.centroid_m /= static_cast<double>(f.cells.size());
      double best = std::numeric_limits<double>::infinity();
      for (const auto& cell : f.cells) {
        const double d = (g.position(cell) - f.centroid_m).squaredNorm();
        if (d < best) {
          best = d;
          f.representative = cell;
        }
      }
      frontiers_.push_back(std::move(f));
    }
  }
}

MapUpdateInfo FusionMapBuilder::update(const core::Observation& obs,
                                       const std::vector<core::Detection>& detections,
                                       double vlm_score, const std::vector<double>& label_vlm) {
  const core::Pose2 pose = agentPose(obs);
  dirty_lo_ = {maps_.geometry.rows(), maps_.geometry.cols()};
  dirty_hi_ = {-1, -1};
  const auto agent = maps_.geometry.index(pose.position_m);
  if (maps_.geometry.contains(agent)) touch(agent);
  MapUpdateInfo info;
  info.agent_cell = agent;
  if (!obs.depth.empty()) {
    const FrameProjection frame = projection(obs, pose);
    updateObstacles(obs, pose, frame);
    updateSemantics(obs, frame, detections, label_vlm);
    updateExplored(obs, pose);
    info.value_cells = updateValue(pose, std::clamp(vlm_score, 0.0, 1.0));
    info.sci = computeSci(obs, frame, &info.fov_pixels);
  }
  updateFrontiers();
  info.sci_class = info.sci > config_.sci_dense     ? SciClass::kDense
                   : info.sci >= config_.sci_sparse ? SciClass::kModerate
                                                    : SciClass::kSparse;
  return info;
}

FusionMaps::FloatLayer FusionMapBuilder::smoothedValue() const {
  const auto& v = maps_.value;
  FusionMaps::FloatLayer out = FusionMaps::FloatLayer::Zero(v.rows(), v.cols());
  if (touched_hi_.row < 0) return out;
  const int r0 = std::max(1, touched_lo_.row - 1),
            r1 = std::min<int>(v.rows() - 2, touched_hi_.row + 1);
  const int c0 = std::max(1, touched_lo_.col - 1),
            c1 = std::min<int>(v.cols() - 2, touched_hi_.col + 1);
  // V' = G3x3 * V with the binomial kernel [1 2 1]^T [1 2 1] / 16.
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      const float s =
          (v(r - 1, c - 1) + 2 * v(r - 1, c) + v(r - 1, c + 1) + 2 * v(r, c - 1) + 4 * v(r, c) +
           2 * v(r, c + 1) + v(r + 1, c - 1) + 2 * v(r + 1, c) + v(r + 1, c + 1)) /
          16.0f;
      out(r, c) = s;
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
  }
  // Min-max normalisation to [0, 1] over the mapped domain.
  if (hi > lo) {
    out.block(r0, c0, r1 - r0 + 1, c1 - c0 + 1) =
        (out.block(r0, c0, r1 - r0 + 1, c1 - c0 + 1).array() - lo) / (hi - lo);
  } else {
    out.setZero();
  }
  return out;
}

}  // namespace sonar::mapping
