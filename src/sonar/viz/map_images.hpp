#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "sonar/mapping/fusion_map_builder.hpp"

namespace sonar::viz {

/// Region of a map worth drawing: the touched bounds with a margin, clamped to the map.
cv::Rect mapCrop(const mapping::FusionMapBuilder& builder, int margin_cells = 10);

/// Obstacles black, explored free space white, unexplored grey, frontiers red, the agent blue.
/// +y up. `crop` is in (col, row) cells.
cv::Mat drawOccupancy(const mapping::FusionMaps& maps, const cv::Rect& crop,
                      const core::CellIndex* agent = nullptr);
/// SMap_multi in label colours, brightness by CMap_multi; unlabelled cells dark.
cv::Mat drawMultiObject(const mapping::FusionMaps& maps, const cv::Rect& crop);
/// A float layer (CMap_target, V, smoothed V, ...) through a colour map, 0 black.
cv::Mat drawScalar(const mapping::FusionMaps::FloatLayer& layer, const cv::Rect& crop,
                   float max_value = 1.0f);

/// Writes obstacle_explored_frontier.png, semantic_multi.png, confidence_target.png,
/// value.png and value_smoothed.png into `dir` (created if missing).
void saveMapPngs(const mapping::FusionMapBuilder& builder, const std::string& dir);

}  // namespace sonar::viz
