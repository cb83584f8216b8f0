#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sonar/core/detection.hpp"
#include "sonar/core/image.hpp"

namespace sonar::viz {

/// RGB image buffer to an OpenCV BGR picture.
cv::Mat toBgr(const core::ImageRgb8& rgb);

/// Colour (BGR) of a label in pictures, stable across runs.
cv::Scalar labelColor(int label);

/// The frame with each detection's mask tinted in its label's colour, its box, and
/// "label 0.87" above it. `caption` (optional) is written in the top-left corner.
/// With a non-empty `size` the picture is scaled to it first and the overlays drawn at that size
/// (cheaper than drawing at full size and shrinking).
cv::Mat drawDetections(const core::ImageRgb8& rgb, const std::vector<core::Detection>& detections,
                       const std::string& caption = "", const cv::Size& size = {});

}  // namespace sonar::viz
