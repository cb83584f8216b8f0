#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "sonar/core/camera.hpp"
#include "sonar/core/detection.hpp"
#include "sonar/core/grid_geometry.hpp"
#include "sonar/core/observation.hpp"
#include "sonar/mapping/map_rules.hpp"

namespace sonar::mapping {

/// Everything tunable in the map builder; defaults follow the paper and Habitat's camera.
struct FusionMapConfig {
  double size_m = 60.0;  ///< Square map side; the episode start is at the centre.
  double cell_size_m = 0.05;
  core::CameraConfig camera;  ///< Intrinsics, height and the depth clip range.
  double obstacle_min_height_m =
      0.10;  ///< Depth points in [min, max] above the floor are obstacles.
  double obstacle_max_height_m = 1.00;
  int depth_stride_px = 2;            ///< Back-project every n-th pixel in x and y.
  bool near_clip_is_obstacle = true;  ///< Depth clipped at min range marks an obstacle there.
  /// Mask depth filter: a detection's pixels are projected only within the run of occupied
  /// depth-histogram bins (this wide) around the fullest bin; 0 turns the filter off.
  double semantic_depth_bin_m = 0.25;
  double semantic_depth_min_bin_fraction = 0.01;  ///< Bins with at most this share are gaps.
  double collision_mark_distance_m = 0.35;        ///< A collision marks cells this far ahead ...
  double collision_mark_half_angle_deg = 15.0;    ///< ... over this half-angle.
  double explored_ray_step_deg = 0.5;             ///< Angular spacing of explored-map rays.
  int min_frontier_cells = 5;                     ///< Smaller frontiers are dropped.
  double value_max_range_m = 5.0;                 ///< d_max of Algorithm 2.
  double value_ray_step_deg = 0.5;                ///< Angular spacing of value-map rays.
  /// false: the paper's update V <- (V^2 + S_w^2) / (V + S_w) with S_w = S * w, w the ray's
  /// cos^2 weight; it leans to the larger of the two and stores the score times the weight, so
  /// a cell only ever seen off the axis stays low whatever the score. true: VLFM's
  /// confidence-weighted average, V <- (c V + w S) / (c + w) and c <- (c^2 + w^2) / (c + w), so
  /// repeated views average the VLM's noise out and the weight says how much a view counts.
  bool value_confidence_weighted = false;
  /// true: every multi-object cell also keeps the VLM's mean score for its label over the frames
  /// whose detections put that label there (FusionMaps::multi_vlm), so a reader can weigh a
  /// detector look-alike by what the VLM says of the same frames. Needs update()'s label scores.
  bool vlm_checked_semantics = false;
  /// With vlm_checked_semantics: > 0, a cell whose mean VLM score is below this reads as
  /// unlabelled and one at or above it as CMap_multi; 0, every cell reads as CMap_multi times its
  /// mean score (FusionMaps::checkedMultiConfidence).
  double vlm_check_min_score = 0.0;
  double sci_confidence = 0.6;  ///< SCI counts CMap_multi > this (paper).
  double sci_dense = 0.6;       ///< SCI > dense: dense; >= sparse: moderate; else sparse.
  double sci_sparse = 0.3;
};

/// The paper's Semantic Cue Intensity classes.
enum class SciClass { kSparse, kModerate, kDense };
const char* sciClassName(SciClass c);

/// One connected group of frontier cells.
struct Frontier {
  std::vector<core::CellIndex> cells;
  Eigen::Vector2d centroid_m = Eigen::Vector2d::Zero();  ///< Map frame [m].
  core::CellIndex representative;  ///< The member cell closest to the centroid.
};

/// The map layers over one geometry (map frame = the episode start frame: x along the start
/// heading, y to its left, metres; index (row, col) with row along +y). Unknown is 0 in O, E, F,
/// 0 confidence, kNoLabel label.
struct FusionMaps {
  using ByteLayer = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using LabelLayer = Eigen::Matrix<std::int16_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using FloatLayer = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using CountLayer = Eigen::Matrix<std::uint16_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  core::GridGeometry geometry;
  ByteLayer obstacle;            ///< O: 1 occupied.
  ByteLayer explored;            ///< E: 1 observed.
  ByteLayer frontier;            ///< F: 1 frontier cell.
  ByteLayer target_semantic;     ///< SMap_target: 1 where the target was detected.
  FloatLayer target_confidence;  ///< CMap_target.
  LabelLayer multi_label;        ///< SMap_multi: label id, kNoLabel if none.
  FloatLayer multi_confidence;   ///< CMap_multi.
  FloatLayer value;              ///< V (raw, Algorithm 2).
  FloatLayer value_confidence;   ///< c of V (FusionMapConfig::value_confidence_weighted only).
  /// FusionMapConfig::vlm_checked_semantics only (else empty): the mean VLM score for the cell's
  /// SMap_multi label over the frames that put that label there (0 before the first), and the
  /// number of those frames. A change of the cell's label starts the mean again.
  FloatLayer multi_vlm;
  CountLayer multi_vlm_frames;
  float vlm_check_min_score = 0.0f;  ///< FusionMapConfig::vlm_check_min_score.

  /// CMap_multi as the VLM's mean score for the cell's label leaves it, when the maps keep that
  /// score (vlm_checked_semantics): 0 below vlm_check_min_score (> 0), CMap_multi at or above
  /// it; CMap_multi times the mean score when vlm_check_min_score is 0. Else CMap_multi.
  float checkedMultiConfidence(int row, int col) const {
    if (multi_vlm.size() == 0) return multi_confidence(row, col);
    const float mean = multi_vlm(row, col);
    if (vlm_check_min_score > 0.0f)
      return mean >= vlm_check_min_score ? multi_confidence(row, col) : 0.0f;
    return multi_confidence(row, col) * mean;
  }
};

/// Per-step summary of what the update saw.
struct MapUpdateInfo {
  double sci = 0.0;  ///< Semantic Cue Intensity of this frame.
  SciClass sci_class = SciClass::kSparse;
  int fov_pixels = 0;   ///< Pixels with a valid depth counted for SCI.
  int value_cells = 0;  ///< Cells updated in V this step.
  core::CellIndex agent_cell;
};

/// Back-projection of one frame's depth pixels onto the map: the heading's cosine and sine and
/// every column's and row's ray offset are computed once per frame, so a pixel costs a few
/// multiply-adds. The arithmetic is the same for every caller (map updates, SCI, lock cells).
class FrameProjection {
 public:
  FrameProjection(const core::CameraIntrinsics& k, const core::CameraConfig& camera,
                  const core::GridGeometry& geometry, const core::Pose2& pose, int width,
                  int height);

  /// False for a reading clipped at the far end, or (unless accepted) at the near end: a
  /// clipped reading carries no exact position.
  bool usable(double depth_m, bool accept_near_clip = false) const {
    return (accept_near_clip || depth_m > min_depth_m_ + 1e-4) && depth_m < max_depth_m_ - 1e-4;
  }
  /// Height [m] above the floor of the point seen at `depth_m` in image row `row`.
  double height(double depth_m, int row) const { return camera_height_m_ - depth_m * yo_[row]; }
  /// Map cell of the point seen at `depth_m` in image column `col` (may be off the map).
  core::CellIndex cell(double depth_m, int col) const {
    return geometry_.index(point(depth_m, col));
  }
  /// Map-frame position [m] of the point seen at `depth_m` in image column `col`.
  Eigen::Vector2d point(double depth_m, int col) const {
    // Optical z along the heading, optical x to the right (sin, -cos), optical y down:
    // p = position + d (cos, sin) + d xo (sin, -cos), evaluated in this order.
    const double across = depth_m * xo_[col];
    const double x = (position_m_.x() + depth_m * cos_) + across * sin_;
    const double y = (position_m_.y() + depth_m * sin_) + across * -cos_;
    return {x, y};
  }
  /// The depth [m] at which image row `row` would see a level floor; infinity for rows at or
  /// above the horizon.
  double floorDepth(int row) const {
    return yo_[row] > 0.0 ? camera_height_m_ / yo_[row] : std::numeric_limits<double>::infinity();
  }
  double maxDepth() const { return max_depth_m_; }
  const Eigen::Vector2d& position() const { return position_m_; }
  /// Map cell and height of pixel (row, col) of `depth`; false for a clipped reading or a
  /// point off the map.
  bool project(const core::ImageF32& depth, int row, int col, core::CellIndex& cell, double& height,
               bool accept_near_clip = false) const;
  /// For the pixels (stride/2 + i stride, stride/2 + j stride) of `depth`, row by row: the
  /// linear map cell project() gives, or -1 where it gives false. Computed once per
  /// projection and depth image, then shared by the passes that visit those pixels.
  const std::vector<int>& stridedCells(const core::ImageF32& depth, int stride) const;

 private:
  const core::GridGeometry& geometry_;
  Eigen::Vector2d position_m_;
  double cos_, sin_;
  double camera_height_m_, min_depth_m_, max_depth_m_;
  std::vector<double> xo_, yo_;             // optical-frame ray offsets per column, per row
  mutable std::vector<int> strided_cells_;  // stridedCells(), once computed
  mutable const core::ImageF32* strided_depth_ = nullptr;
  mutable int strided_stride_ = 0;
};

/// The Multi-scale Fusion Map Builder (paper §3.1, Algorithm 1) and the VLM value map
/// (§3.2, Algorithm 2). Fed once per step with the observation (depth, GPS + compass,
/// collision), the detections and the VLM score; it never sees simulator ground truth.
/// Not thread-safe.
class FusionMapBuilder {
 public:
  explicit FusionMapBuilder(const FusionMapConfig& config = {});

  /// Clears every layer and sets the target for the single-target layers.
  void reset(int target_label);
  /// One step: obstacles from depth, explored region, semantic and confidence maps from the
  /// detections, the value map from `vlm_score`, frontiers, and SCI. `label_vlm[l]`: the VLM's
  /// score for label l on this frame, or negative when it was not asked (read only with
  /// vlm_checked_semantics; a detection whose label has no score adds nothing to multi_vlm).
  MapUpdateInfo update(const core::Observation& observation,
                       const std::vector<core::Detection>& detections, double vlm_score,
                       const std::vector<double>& label_vlm = {});

  const FusionMaps& maps() const { return maps_; }
  const FusionMapConfig& config() const { return config_; }
  int targetLabel() const { return target_label_; }
  /// Frontiers (connected F cells of at least min_frontier_cells), from the latest update.
  const std::vector<Frontier>& frontiers() const { return frontiers_; }
  /// V after the 3x3 Gaussian and min-max normalisation to [0, 1] (paper §3.4 item 2), over
  /// the explored bounding box; cells outside it are 0.
  FusionMaps::FloatLayer smoothedValue() const;
  /// Bounding box (inclusive) of every cell written so far.
  std::pair<core::CellIndex, core::CellIndex> touchedBounds() const {
    return {touched_lo_, touched_hi_};
  }
  /// Agent pose in the map frame from GPS + compass.
  static core::Pose2 agentPose(const core::Observation& observation);

  // The steps of update(), public for tests.
  void updateObstacles(const core::Observation& observation, const core::Pose2& pose,
                       const FrameProjection& projection);
  void updateExplored(const core::Observation& observation, const core::Pose2& pose);
  void updateSemantics(const core::Observation& observation, const FrameProjection& projection,
                       const std::vector<core::Detection>& detections,
                       const std::vector<double>& label_vlm = {});
  int updateValue(const core::Pose2& pose, double score);
  double computeSci(const core::Observation& observation, const FrameProjection& projection,
                    int* valid_pixels = nullptr) const;
  void updateFrontiers();
  /// Declares cells [lo, hi] written from outside (tools, tests editing layers by hand), so the
  /// next frontier update covers them.
  void touchRegion(const core::CellIndex& lo, const core::CellIndex& hi);
  /// The back-projection of `observation`'s depth pixels from `pose` (see FrameProjection).
  FrameProjection projection(const core::Observation& observation, const core::Pose2& pose) const;

 private:
  void touch(const core::CellIndex& c);
  /// vlm_checked_semantics: after a detection's update of `cell` (whose label was
  /// `label_before`), restarts the VLM mean if the label changed and adds `vlm` (negative: not
  /// asked) when the cell now holds the detection's label.
  void updateVlmCheck(const core::CellIndex& cell, std::int16_t label_before,
                      bool detection_holds_cell, double vlm);
  /// Depth range [m] of a detection's mask pixels that belong to the object (see config).
  std::pair<float, float> maskDepthRange(const core::Observation& observation,
                                         const core::Detection& detection) const;

  FusionMapConfig config_;
  core::CameraIntrinsics k_;
  FusionMaps maps_;
  int target_label_ = -1;
  std::vector<Frontier> frontiers_;
  std::vector<std::uint32_t> stamp_;  // per-cell marks for once-per-pass updates
  std::uint32_t stamp_value_ = 0;
  std::vector<float> best_weight_;  // value update: best weighted score per cell this step
  core::CellIndex touched_lo_, touched_hi_;
  core::CellIndex dirty_lo_, dirty_hi_;  // cells changed this step (frontier recompute)
};

}  // namespace sonar::mapping
