#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "sonar/core/image.hpp"

namespace sonar::core {

/// What a simulator frame knows that the agent must not: per-pixel ground truth, read only by
/// the *simulated* perception backends (DESIGN.md §3).
struct GroundTruthFrame {
  ImageI32 object_id;     ///< Object id under each pixel, -1 where the pixel shows no object.
  ImageI32 object_label;  ///< Label id (core::objectLabels()) of that object, -1 elsewhere.
  ImageI32 room_id;       ///< For floor, wall and ceiling pixels the room they belong to, else -1.
  ImageI32 room_type;     ///< Room type id (core::roomTypeNames()) of those pixels, else -1.
};

/// One observation, as Habitat's ObjectNav gives it to the agent.
struct Observation {
  ImageRgb8 rgb;   ///< H x W x 3, row 0 at the top.
  ImageF32 depth;  ///< Planar depth along the optical axis [m], clipped to [min, max].
  /// Habitat GPS: position relative to the episode start, in the start's frame
  /// (x forward along the start heading, y to its left) [m].
  Eigen::Vector2d gps_m = Eigen::Vector2d::Zero();
  /// Habitat compass: heading relative to the start heading, wrapped to (-pi, pi] [rad].
  double compass_rad = 0.0;
  /// The vertical part of a 3-D GPS (Habitat's GPS sensor with `dimensionality: 3`): the
  /// body's height above its start [m]. 0 in a one-floor house. Only agents that track floors
  /// read it (docs/agent.md, "Floors").
  double gps_height_m = 0.0;
  bool collided = false;   ///< The last MOVE_FORWARD was blocked (the agent did not move).
  int step = 0;            ///< Actions taken so far in the episode.
  int goal_category = -1;  ///< Goal category id (0..20), set by the episode runner.
  /// Ground truth for simulated perception only; empty when rendering is off.
  GroundTruthFrame ground_truth;
};

}  // namespace sonar::core
