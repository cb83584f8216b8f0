#pragma once

#include <memory>

#include "sonar/core/camera.hpp"
#include "sonar/core/image.hpp"
#include "sonar/core/observation.hpp"
#include "sonar/sim/scene.hpp"

namespace sonar::sim {

struct RendererConfig {
  core::CameraConfig camera;
  int threads = 2;  ///< Worker threads per frame (1 or more).
  /// Off: no RGB image (RenderedFrame::rgb left empty); depth and ground truth are the same.
  bool rgb = true;
  double ambient = 0.42;  ///< Ambient share of the Lambertian shading, [0, 1].
  /// Direction towards the fixed light (world frame; normalised by the renderer).
  Eigen::Vector3d light_direction = Eigen::Vector3d(0.35, 0.55, 0.76);
};

/// One rendered frame.
struct RenderedFrame {
  core::ImageRgb8 rgb;
  core::ImageF32 depth;  ///< Planar depth [m], clipped to [min_depth_m, max_depth_m].
  core::GroundTruthFrame ground_truth;
};

/// An observation holding a rendered frame's images (GPS, compass and collision left at rest),
/// for tools that render poses directly rather than through a Simulator.
core::Observation observationFromFrame(const RenderedFrame& frame, int step);

/// Ray-cast RGB-D + semantic camera over a scene (Embree 3, coherent 16-ray packets along image
/// rows).
///
/// The camera sits at camera.height_m above the floor under it (at height floor_z_m: a
/// multi-floor house's storey, or a flight's ramp) at a planar pose and looks along the
/// pose's heading, level. Depth is Habitat's: distance along the optical axis (not along the
/// ray), clipped to [min_depth_m, max_depth_m] = [0.5, 5.0] m; a ray that hits nothing reads
/// max_depth_m. RGB is Lambertian shading of per-surface albedo (room-type floor and wall
/// materials with tile and plank patterns, object colours) under one fixed light plus ambient.
/// Thread-safe: concurrent render() calls on one Renderer are allowed.
class Renderer {
 public:
  Renderer(const Scene& scene, const RendererConfig& config);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders into `frame` (reusing its buffers) with `threads` workers (<= 0: config.threads),
  /// the camera's floor at height floor_z_m.
  void render(const core::Pose2& pose, RenderedFrame& frame, int threads = 0,
              double floor_z_m = 0.0) const;
  RenderedFrame render(const core::Pose2& pose) const;
  /// The reference figure of `sonar bench`: seconds Embree alone takes to trace the camera rays
  /// of `pose` in render()'s packets, bands and threads (<= 0: config.threads). The rays of a
  /// band are set up before its clock starts; nothing is shaded or written. With several
  /// threads, the slowest thread's time.
  double traversalSeconds(const core::Pose2& pose, int threads = 0) const;

  const core::CameraIntrinsics& intrinsics() const;
  const RendererConfig& config() const;
  std::size_t triangleCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sonar::sim
