#pragma once

// Internal to the house generator: furniture placement by room type.

#include <vector>

#include "sonar/core/rng.hpp"
#include "sonar/sim/floor_plan.hpp"
#include "sonar/sim/house_priors.hpp"
#include "sonar/sim/scene.hpp"

namespace sonar::sim::detail {

/// An object placed by the furnisher with what later steps need to know about it.
struct PlacedObject {
  SceneObject object;
  const FurnitureKind* kind = nullptr;
  bool on_floor = true;  ///< Stands on the floor (not hung, not on another object).
};

/// Furnishes every room of a plan following P(kind | room type). Object ids are assigned in
/// placement order starting at `first_id`; support_id refers to those ids.
std::vector<PlacedObject> furnish(const FloorPlan& plan, core::Rng& rng, const HousePriors& priors,
                                  int first_id);

/// Parts of a shape template for an envelope of `size` (object frame, origin at the centre).
std::vector<ObjectPart> shapeParts(const std::string& shape, const Eigen::Vector3d& size);

}  // namespace sonar::sim::detail
