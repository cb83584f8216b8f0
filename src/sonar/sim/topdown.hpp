#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sonar/sim/navigability.hpp"
#include "sonar/sim/scene.hpp"

namespace sonar::sim {

struct TopdownConfig {
  double pixels_per_m = 60.0;  ///< Drawing scale.
  double margin_m = 0.6;       ///< Blank border around the house.
  bool labels = true;          ///< Room and object labels.
  /// In a house of several floors: draw only this floor's rooms, walls and objects, and the
  /// flights that leave or reach it (hatched); -1: everything, one floor over another.
  int floor = -1;
};

/// Fill colour (BGR) of a room type in pictures.
cv::Scalar roomTypeColor(RoomType type);

/// Top-down picture of a house: rooms coloured by type and labelled, walls, door gaps,
/// windows, objects labelled by category, and floor the body cannot reach shaded darker.
/// +y points up in the picture.
cv::Mat drawTopdown(const Scene& scene, const NavGrid& grid, const TopdownConfig& config = {});

/// Pixel of a world x-y position in drawTopdown()'s picture of `scene` with `config`.
cv::Point topdownPixel(const Scene& scene, const TopdownConfig& config,
                       const Eigen::Vector2d& p_world);
/// Draws an agent's trajectory (world x-y) over a drawTopdown() picture: the path from blue
/// to red, a ring at the start and a filled dot at the end (green on success, red otherwise).
void drawTrajectory(cv::Mat& image, const Scene& scene, const TopdownConfig& config,
                    const std::vector<Eigen::Vector2d>& trail_world, bool success);
/// Writes the picture as PNG (atomically; throws core::InputError when it cannot).
void writePng(const cv::Mat& image, const std::string& path);

}  // namespace sonar::sim
