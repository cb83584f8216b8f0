#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "sonar/sim/navigability.hpp"
#include "sonar/sim/scene.hpp"

namespace sonar::sim {

struct TopdownConfig {
  double pixels_per_m = 60.0;  ///< Drawing scale.
  double margin_m = 0.6;       ///< Blank border around the house.
  bool labels = true;          ///< Room and object labels.
};

/// Fill colour (BGR) of a room type in pictures.
cv::Scalar roomTypeColor(RoomType type);

/// Top-down picture of a house: rooms coloured by type and labelled, walls, door gaps,
/// windows, objects labelled by category, and floor the body cannot reach shaded darker.
/// +y points up in the picture.
cv::Mat drawTopdown(const Scene& scene, const NavGrid& grid, const TopdownConfig& config = {});

/// Writes the picture as PNG (atomically; throws core::InputError when it cannot).
void writePng(const cv::Mat& image, const std::string& path);

}  // namespace sonar::sim
