#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sonar/core/detection.hpp"
#include "sonar/core/observation.hpp"
#include "sonar/mapping/fusion_map_builder.hpp"

namespace sonar::viz {

/// A frontier cell and its DAR score, for the DAR tile.
struct ScoredCell {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  ///< Map frame.
  double score = 0.0;
};

/// Everything one step's panel shows. Positions are in the map frame [m]. The pointers must
/// stay valid during drawStepPanel(); a null observation or builder draws blank tiles.
struct PanelInput {
  const core::Observation* observation = nullptr;
  const std::vector<core::Detection>* detections = nullptr;
  const mapping::FusionMapBuilder* builder = nullptr;
  core::Pose2 pose;                           ///< Agent, map frame.
  std::vector<Eigen::Vector2d> trajectory_m;  ///< Agent positions so far.
  std::vector<Eigen::Vector2d> path_m;        ///< Planned A* path.
  std::optional<Eigen::Vector2d> goal_m;      ///< Exploration goal or the lock's goal.
  std::optional<Eigen::Vector2d> waypoint_m;  ///< Local target.
  std::vector<Eigen::Vector2d> predicted_m;   ///< TPM target points.
  std::vector<ScoredCell> frontier_scores;    ///< DAR of the last choice.
  std::optional<Eigen::Vector2d> lock_m;      ///< Locked target centre.
  // Caption.
  std::string target;
  int step = 0;
  std::string action;
  double sci = 0.0;
  std::string sci_class;
  double w_pred = 0.0, w_vlm = 0.0;
  std::string lock_state;  ///< "none", "locked", "confirmed", ...
  std::string floor;       ///< In multi-floor houses: "floor 1", "floor 0 (on stairs)"; else "".
};

/// Panel geometry [px]: top row RGB (with detections) and depth at 360 x 270 beside the caption;
/// bottom row five square 192 px map tiles (occupancy + frontiers + path + trajectory,
/// multi-object semantics, value map, TPM distance map with predicted points, DAR scores with
/// the chosen frontier). 960 x 462, even sizes for video codecs.
inline constexpr int kPanelWidth = 960;
inline constexpr int kPanelHeight = 462;

/// One step's panel data, owned: copies of the frame, the detections and the part of the map
/// the tiles show. Taking it is a few copies (well under a millisecond) and needs the
/// builder; drawing it does not, so videos draw their panels on the encoder's thread.
struct PanelCapture {
  PanelInput overlay;  ///< Poses, paths, scores and caption; its pointers are null.
  core::ImageRgb8 rgb;
  core::ImageF32 depth;
  std::vector<core::Detection> detections;
  bool has_maps = false;
  /// The square crop of the mapped area every tile shows, as a map of its own (its geometry
  /// places map-frame positions; only the layers the tiles use are filled).
  mapping::FusionMaps maps;
};

/// Copies what drawPanel() needs out of `input` (whose pointers need only live this long).
PanelCapture capturePanel(const PanelInput& input);

/// Draws a captured panel (BGR, 8 bit, kPanelWidth x kPanelHeight).
cv::Mat drawPanel(const PanelCapture& capture);

/// drawPanel(capturePanel(input)). The map tiles share one square crop of the mapped area.
cv::Mat drawStepPanel(const PanelInput& input);

}  // namespace sonar::viz
