#pragma once

#include <cmath>

#include <Eigen/Core>

namespace sonar::core {

/// The agent's RGB-D camera (DESIGN.md §2: Habitat ObjectNav MP3D settings).
struct CameraConfig {
  int width_px = 640;
  int height_px = 480;
  double hfov_deg = 79.0;    ///< Horizontal field of view [deg].
  double height_m = 0.88;    ///< Optical centre above the floor [m].
  double min_depth_m = 0.5;  ///< Depth is clipped to [min, max] like Habitat's depth sensor [m].
  double max_depth_m = 5.0;
};

/// Pinhole intrinsics. Optical frame: x right, y down, z forward (OpenCV convention); pixel
/// (u, v) = (col + 0.5, row + 0.5) at its centre.
struct CameraIntrinsics {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  int width = 0, height = 0;

  /// Square pixels, principal point at the image centre, fx from the horizontal FOV.
  static CameraIntrinsics fromHfov(int width_px, int height_px, double hfov_deg) {
    CameraIntrinsics k;
    k.width = width_px;
    k.height = height_px;
    k.fx = 0.5 * width_px / std::tan(0.5 * hfov_deg * M_PI / 180.0);
    k.fy = k.fx;
    k.cx = 0.5 * width_px;
    k.cy = 0.5 * height_px;
    return k;
  }
  static CameraIntrinsics fromConfig(const CameraConfig& c) {
    return fromHfov(c.width_px, c.height_px, c.hfov_deg);
  }
  /// Vertical field of view [rad].
  double vfovRad() const { return 2.0 * std::atan(0.5 * height / fy); }
  /// Optical-frame ray through the centre of pixel (row, col), with z = 1.
  Eigen::Vector3d ray(int row, int col) const {
    return {(col + 0.5 - cx) / fx, (row + 0.5 - cy) / fy, 1.0};
  }
};

/// Planar pose of the agent: position on the floor and heading (yaw about +z, CCW from +x).
struct Pose2 {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
};

}  // namespace sonar::core
