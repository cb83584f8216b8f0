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

/// Storeys of generated multi-floor houses: floor to floor [m] (2.7 m walls, 0.3 m slab), and
/// their flights: 16 risers of 0.1875 m on treads of 0.22 m (a 3.52 m run, pitch 40°, within
/// the 42° that building codes allow for homes), 1.1 m wide.
inline constexpr double kGeneratedStoreyM = 3.0;
inline constexpr int kGeneratedStairSteps = 16;
inline constexpr double kGeneratedStairRunM = 3.52, kGeneratedStairWidthM = 1.1;

/// Generates a furnished house of `floors` storeys (1 to 3; 1 gives generateHouse(seed)).
/// The ground floor is generateHouse(seed) when a flight fits in one of its rooms, else a house
/// of a seed drawn from `seed`; each upper floor is a house of its own seed, with no more rooms
/// than the ground floor, that fits in the ground floor's footprint (laid at one of its corners
/// or midway, turned by 90° or not; its front door dropped), joined to the floor below by a
/// straight flight along a wall of a room on each floor, with the furniture in the flight's way
/// removed. Deterministic; the result passes checkScene() (all floors reachable through the
/// stairs). With storey programmes in the priors (HousePriors::storeys) the ground floor is
/// drawn from the ground programme and every floor above from the upper one, each with its own
/// room count (config's room range is then not used). Throws as generateHouse does.
Scene generateMultiFloorHouse(std::uint64_t seed, int floors, const HouseGeneratorConfig& config,
                              const HousePriors& priors = defaultHousePriors());

}  // namespace sonar::sim
