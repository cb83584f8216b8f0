#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sonar/sim/scene.hpp"

namespace sonar::sim {

/// Where a furniture kind goes in a room (data/priors/room_objects.yaml explains each).
enum class PlaceMode { kWall, kCorner, kFree, kHung, kOn, kAround, kFront, kBeside };

/// A closed range [lo, hi].
struct Range {
  double lo = 0.0;
  double hi = 0.0;
};

/// One kind of furniture: its goal or non-goal category, shape, size and placement.
struct FurnitureKind {
  std::string name;
  std::string category;
  std::string shape;            ///< Part template: box, table, chair, sofa, bed, ...
  std::array<Range, 3> size_m;  ///< Depth (x), width (y), height (z) ranges [m].
  PlaceMode place = PlaceMode::kWall;
  std::vector<std::string> parents;  ///< Kinds it goes on / around / in front of / beside.
  Range height_m;                    ///< Centre height for hung kinds [m].
  double clearance_m = 0.6;          ///< Free-standing clearance to walls and furniture [m].
  std::array<int, 3> color = {128, 128, 128};
};

/// P(kind | room type) entry: the room gets `count` in [min, max] with probability p.
struct RoomObjectPrior {
  std::string kind;
  double p = 0.0;
  int count_min = 1;
  int count_max = 1;
  std::vector<std::string> unless;  ///< Skipped when the room already has one of these kinds.
};

struct RoomTypePrior {
  Range area_m2;
  double min_side_m = 2.0;
  std::vector<RoomObjectPrior> objects;  ///< In placement order.
};

/// Room programme and house-level numbers.
struct ProgramPrior {
  std::vector<RoomType> always;
  int hallway_from_rooms = 6;
  std::map<RoomType, double> extra_weights;
  std::map<RoomType, int> extra_caps;
  Range corridor_width_m{1.2, 1.6};
  Range band_depth_m{3.0, 4.4};
  Range wall_height_m{2.5, 3.0};
  double exterior_wall_thickness_m = 0.2;
  double interior_wall_thickness_m = 0.1;
  Range door_width_m{0.8, 1.0};
  double door_height_m = 2.05;
  Range floor_area_m2{40.0, 300.0};
  /// Rooms per house when the command line does not say (hallways included).
  Range room_count{4.0, 14.0};
  /// 0: one corridor (the default profile). Otherwise a house gets one corridor wing per this
  /// many rooms (rounded up), at most max_corridors, each with its own hallway.
  int rooms_per_corridor = 0;
  int max_corridors = 1;
  /// > 0: a room in a corridor band is at least band depth / this wide, so small rooms (a
  /// toilet, a closet) are not drawn as strips the plan check rejects. 0: off (default profile).
  double band_max_aspect = 0.0;
  /// Room types laid out in the public block at one end of the corridors; the kitchen joins
  /// them with probability kitchen_public_p.
  std::vector<RoomType> public_rooms{RoomType::kLivingRoom, RoomType::kDiningRoom};
  double kitchen_public_p = 0.6;
  /// Rooms entered from one neighbour only (a closet off a bedroom).
  std::vector<RoomType> leaf_rooms{RoomType::kCloset, RoomType::kBathroom};
  /// Rooms the front door may open into, in order of preference.
  std::vector<RoomType> entry_rooms{RoomType::kHallway, RoomType::kLivingRoom};
  /// Rooms without windows, and rooms whose windows have a high sill (1.3 m, not 0.9 m).
  std::vector<RoomType> windowless_rooms{RoomType::kCloset, RoomType::kHallway, RoomType::kLaundry};
  std::vector<RoomType> high_sill_rooms{RoomType::kBathroom};
};

/// The programmes of a house of several storeys (priors' `storeys`): the ground floor's room
/// mix and the one of every floor above, each the house programme with its room count, floor
/// area, the rooms every such floor has, the extra rooms' weights and caps and the layout's
/// room groups replaced. Without them every storey is drawn from `program`.
struct StoreyPrograms {
  ProgramPrior ground;
  ProgramPrior upper;
};

/// Everything the house generator draws from (data/priors/room_objects.yaml).
struct HousePriors {
  std::string profile = "default";  ///< The generator profile these priors belong to.
  ProgramPrior program;
  std::optional<StoreyPrograms> storeys;
  std::map<RoomType, RoomTypePrior> room_types;
  std::map<std::string, FurnitureKind> kinds;

  const FurnitureKind& kind(const std::string& name) const { return kinds.at(name); }
};

/// P(label present | room type) implied by the priors: for each room type (rows, in
/// core::roomTypeNames() order) and object label (columns, core::objectLabels() order),
/// 1 − Π(1 − p) over the room's kinds of that label. Placement can still fail, so realised
/// houses show somewhat less (docs/house-generator.md has the measured table).
std::vector<std::vector<double>> labelGivenRoomType(const HousePriors& priors);

/// Parses priors from YAML text; throws core::InputError naming `source` and the field.
/// A file with `kinds_from: room_objects.yaml` starts from the default priors' furniture kinds
/// (its own `kinds` add to them or replace them by name).
HousePriors parseHousePriors(const std::string& yaml_text, const std::string& source);

/// The priors compiled into the binary (data/priors/room_objects.yaml at build time).
const HousePriors& defaultHousePriors();

/// The embedded YAML text itself.
const std::string& defaultHousePriorsText();

/// Names of the generator profiles: "default" (data/priors/room_objects.yaml) and "mp3d"
/// (data/priors/mp3d.yaml: Matterport3D-scale houses, docs/benchmark.md).
const std::vector<std::string>& houseProfileNames();

/// The embedded priors of a profile; throws core::InputError naming `flag` for another name.
const HousePriors& housePriorsForProfile(const std::string& name,
                                         const std::string& flag = "--profile");

}  // namespace sonar::sim
