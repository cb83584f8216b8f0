#pragma once

#include <string>

#include "sonar/core/image.hpp"
#include "sonar/core/observation.hpp"
#include "sonar/sim/scene.hpp"

namespace sonar::sim {

/// Writes rgb.png (8-bit RGB), depth.png (16-bit, millimetres) and semantic.png (a colour per
/// object instance; floor, walls and ceiling in their room type's colour, darkened) into `dir`,
/// and depth_vis.png (8-bit, near bright, 5 m black) for people.
/// Files are written atomically; throws core::InputError when it cannot.
void writeFramePngs(const core::ImageRgb8& rgb, const core::ImageF32& depth,
                    const core::GroundTruthFrame& truth, const Scene& scene,
                    const std::string& dir);

/// Colour of an object instance in semantic pictures (deterministic from the id), RGB.
std::array<std::uint8_t, 3> instanceColor(int object_id);

}  // namespace sonar::sim
