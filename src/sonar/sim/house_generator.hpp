#pragma once

#include <cstdint>

#include "sonar/sim/house_priors.hpp"
#include "sonar/sim/navigability.hpp"
#include "sonar/sim/scene.hpp"
#include "sonar/sim/view_points.hpp"

namespace sonar::sim {

/// Knobs of the procedural house generator (docs/house-generator.md). The room count defaults
/// are the default profile's; houseConfigForProfile() gives another profile's.
struct HouseGeneratorConfig {
  int min_rooms = 4;      ///< Fewest rooms (hallway included).
  int max_rooms = 14;     ///< Most rooms (hallway included).
  int max_attempts = 40;  ///< Floor plans tried before giving up (each attempt is seeded).
  NavigabilityConfig navigability;
  ViewPointConfig view_points = [] {
    ViewPointConfig c;
    c.stride_cells = 2;  // the generator only needs to know a view point exists
    return c;
  }();
};

/// The generator config a profile's houses are made with: its room count range
/// (program.room_count of its priors), everything else default.
HouseGeneratorConfig houseConfigForPriors(const HousePriors& priors);

/// Generates a furnished single-floor house from a seed. Deterministic: the same seed,
/// config and priors give an identical Scene (and byte-identical JSON). The result passes
/// checkScene(): rooms mutually reachable, every object with a view point.
/// Throws core::InputError for an invalid config (e.g. min_rooms > max_rooms), and
/// std::runtime_error if no valid house was found within max_attempts.
Scene generateHouse(std::uint64_t seed, const HouseGeneratorConfig& config,
                    const HousePriors& priors = defaultHousePriors());

}  // namespace sonar::sim
