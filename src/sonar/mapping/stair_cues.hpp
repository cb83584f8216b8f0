#pragma once

#include <vector>

#include <Eigen/Core>

#include "sonar/core/image.hpp"
#include "sonar/mapping/fusion_map_builder.hpp"

namespace sonar::mapping {

/// What makes a run of depth points a flight of stairs, and a floor that ends a drop
/// (docs/agent.md, "Floors"). Heights are above the floor the agent stands on.
struct StairCueConfig {
  int stride_px = 4;                ///< Every n-th column and row of the depth image.
  double floor_tolerance_m = 0.06;  ///< Points within this of height 0 are the floor.
  /// Rising: a run that leaves the floor and climbs at least min_rise_m in steps no larger than
  /// max_step_m (horizontally and vertically between neighbouring samples), at a slope
  /// h / (run + slope_offset_m) between min_slope and max_slope once h > slope_check_m. A wall
  /// or a piece of furniture rises too steeply; the floor under a table breaks the run.
  double min_rise_m = 0.45;
  double max_step_m = 0.3;
  double max_riser_m = 0.3;   ///< A run rising straight up (within 5 cm) more than this is a wall.
  double max_tread_m = 0.45;  ///< A run level (within 3 cm) for longer than this is a top.
  /// A flight climbs in separate risers, each after a tread (or, seen from below the camera's
  /// height, after a jump back to the next riser): a run needs at least this many. A sofa seen
  /// from beside it (front, seat, back: two rises) or a chest's top edge is not a flight, while
  /// any flight that climbs min_rise_m in risers of at most 0.2 m has three.
  int min_risers = 3;
  double min_riser_m = 0.08;  ///< A riser rises this much above the tread before it.
  /// A run may also start at the column's first usable sample (the body at the foot or on the
  /// landing, the floor before the steps hidden or within the near clip), at most this high.
  double max_first_m = 0.7;
  double slope_offset_m = 0.25;
  double slope_check_m = 0.3;
  double min_slope = 0.35;
  double max_slope = 1.3;
  /// Dropping: the floor ends and the next sample up the column is far below it (drop_m), or
  /// clipped at the far range where a level floor would have been seen at least
  /// floor_margin_m inside the range. Only edges within max_edge_range_m count.
  double drop_m = 0.4;
  double floor_margin_m = 0.75;
  double max_edge_range_m = 3.5;
};

/// A point on a flight that rises from the floor.
struct StairPoint {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  ///< Map frame.
  double height_m = 0.0;
};

/// The last floor point before a drop, and the direction the camera looked across it.
struct StairEdge {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  ///< Unit, map frame.
};

/// One frame's stair cues.
struct StairCues {
  std::vector<StairPoint> rising;
  std::vector<StairEdge> drops;
};

/// Reads the cues of stairs going up or down from one depth frame, column by column from the
/// bottom of the image: geometry only, no label. `projection` is the frame's back-projection
/// (heights above the current floor).
StairCues detectStairCues(const core::ImageF32& depth, const FrameProjection& projection,
                          const StairCueConfig& config = {});

}  // namespace sonar::mapping
