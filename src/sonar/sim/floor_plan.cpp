#include "sonar/sim/floor_plan.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <set>

namespace sonar::sim::detail {

namespace {

using core::Rng;

struct PlanRoom {
  RoomType type;
  double target_area_m2 = 0.0;
  RectCm rect;
};

int toCm(double m) { return static_cast<int>(std::lround(m * 100.0)); }

bool contains(const std::vector<RoomType>& types, RoomType t) {
  return std::find(types.begin(), types.end(), t) != types.end();
}

// How many corridor wings (one hallway each) a house of n rooms has.
int corridorCount(int n_rooms, const ProgramPrior& program) {
  if (n_rooms < program.hallway_from_rooms) return 0;
  if (program.rooms_per_corridor <= 0) return 1;
  const int wings = (n_rooms + program.rooms_per_corridor - 1) / program.rooms_per_corridor;
  return std::clamp(wings, 1, program.max_corridors);
}

// Room types of the house: the ones every house has, a hallway per corridor for bigger
// houses, then extra rooms drawn by weight under per-type caps.
std::vector<RoomType> chooseProgram(int n_rooms, Rng& rng, const ProgramPrior& program) {
  std::vector<RoomType> types;
  for (RoomType t : program.always) {
    if (static_cast<int>(types.size()) < n_rooms) types.push_back(t);
  }
  for (int k = corridorCount(n_rooms, program); k > 0; --k) types.push_back(RoomType::kHallway);
  std::map<RoomType, int> counts;
  for (RoomType t : types) ++counts[t];
  while (static_cast<int>(types.size()) < n_rooms) {
    std::vector<RoomType> options;
    std::vector<double> weights;
    for (const auto& [type, weight] : program.extra_weights) {
      const auto cap = program.extra_caps.find(type);
      if (cap != program.extra_caps.end() && counts[type] >= cap->second) continue;
      // A closet belongs to a bedroom, a bathroom serves at most two bedrooms.
      if (type == RoomType::kCloset && counts[type] >= counts[RoomType::kBedroom]) continue;
      options.push_back(type);
      weights.push_back(weight);
    }
    if (options.empty()) break;
    const RoomType t = options[rng.weightedIndex(weights)];
    types.push_back(t);
    ++counts[t];
  }
  return types;
}

// Binary treemap: splits rooms [begin, end) into two contiguous groups of balanced area and
// the rectangle across its longer side in proportion, recursively.
void treemap(std::vector<PlanRoom>& rooms, std::size_t begin, std::size_t end, RectCm rect) {
  if (end - begin == 1) {
    rooms[begin].rect = rect;
    return;
  }
  double total = 0.0;
  for (std::size_t i = begin; i < end; ++i) total += rooms[i].target_area_m2;
  std::size_t split = begin + 1;
  double best = 1e18, left_area = 0.0, acc = 0.0;
  for (std::size_t i = begin; i + 1 < end; ++i) {
    acc += rooms[i].target_area_m2;
    const double err = std::abs(acc - 0.5 * total);
    if (err < best) {
      best = err;
      split = i + 1;
      left_area = acc;
    }
  }
  const double frac = left_area / total;
  RectCm a = rect, b = rect;
  if (rect.width() >= rect.height()) {
    const int x = rect.x0 + static_cast<int>(std::lround(frac * rect.width()));
    a.x1 = x;
    b.x0 = x;
  } else {
    const int y = rect.y0 + static_cast<int>(std::lround(frac * rect.height()));
    a.y1 = y;
    b.y0 = y;
  }
  treemap(rooms, begin, split, a);
  treemap(rooms, split, end, b);
}

// Orders rooms so the treemap keeps related rooms together: public rooms first, then each
// bedroom followed by its closet, bathrooms between bedrooms, service rooms last.
std::vector<PlanRoom> orderForTreemap(std::vector<PlanRoom> rooms, Rng& rng) {
  auto take = [&](RoomType t) {
    std::vector<PlanRoom> out;
    for (const auto& r : rooms) {
      if (r.type == t) out.push_back(r);
    }
    return out;
  };
  std::vector<PlanRoom> ordered;
  auto append = [&](const std::vector<PlanRoom>& v) {
    ordered.insert(ordered.end(), v.begin(), v.end());
  };
  const auto living = take(RoomType::kLivingRoom), dining = take(RoomType::kDiningRoom),
             kitchen = take(RoomType::kKitchen), bedrooms = take(RoomType::kBedroom),
             closets = take(RoomType::kCloset), baths = take(RoomType::kBathroom),
             office = take(RoomType::kOffice), laundry = take(RoomType::kLaundry),
             gym = take(RoomType::kGym);
  // Types of the mp3d profile (none in a default house, so its draws are unchanged).
  using R = RoomType;
  const auto entry = take(R::kEntryway), family = take(R::kFamilyRoom), porch = take(R::kPorch),
             rec = take(R::kRecRoom), library = take(R::kLibrary), toilets = take(R::kToilet),
             utility = take(R::kUtility), garage = take(R::kGarage);
  append(porch);
  append(entry);
  if (rng.bernoulli(0.5)) {
    append(kitchen);
    append(dining);
    append(living);
  } else {
    append(living);
    append(dining);
    append(kitchen);
  }
  append(family);
  append(rec);
  append(library);
  append(garage);
  append(utility);
  append(laundry);
  append(toilets);
  append(office);
  append(gym);
  std::size_t c = 0, b = 0;
  for (std::size_t i = 0; i < bedrooms.size(); ++i) {
    if (b < baths.size() && (i % 2 == 1 || rng.bernoulli(0.3))) ordered.push_back(baths[b++]);
    ordered.push_back(bedrooms[i]);
    if (c < closets.size()) ordered.push_back(closets[c++]);
  }
  while (b < baths.size()) ordered.push_back(baths[b++]);
  while (c < closets.size()) ordered.push_back(closets[c++]);
  return ordered;
}

double drawArea(RoomType t, Rng& rng, const HousePriors& priors) {
  const auto& r = priors.room_types.at(t).area_m2;
  return rng.uniform(r.lo, r.hi);
}

// Small houses: one rectangle split by a treemap.
std::vector<PlanRoom> layoutTreemap(std::vector<PlanRoom> rooms, Rng& rng) {
  rooms = orderForTreemap(std::move(rooms), rng);
  double total = 0.0;
  for (const auto& r : rooms) total += r.target_area_m2;
  const double aspect = rng.uniform(1.0, 1.7);
  const int w = toCm(std::sqrt(total * aspect));
  const int h = toCm(total / (0.01 * w));
  treemap(rooms, 0, rooms.size(), {0, 0, w, h});
  return rooms;
}

// One corridor wing in its own frame: u along the corridor from its open end (u = 0), v across
// it. Rooms in two rows (v in [0, depth) and [depth + corridor, 2 depth + corridor)), the
// hallway between them; the rows are stretched to end together.
struct Wing {
  std::vector<PlanRoom> rooms;  // rects in (u, v) centimetres; the hallway last
  int length = 0, width = 0;
};

Wing layWing(const std::vector<PlanRoom>& band, PlanRoom hall, int corridor, double depth_m,
             const HousePriors& priors) {
  const int depth = toCm(depth_m);
  // A room no narrower than its type allows, nor (where the profile says) so narrow against the
  // band's depth that the plan would be rejected as too elongated.
  const int min_width =
      priors.program.band_max_aspect > 0.0 ? toCm(depth_m / priors.program.band_max_aspect) : 0;
  auto width_of = [&](const PlanRoom& r) {
    const double min_side = priors.room_types.at(r.type).min_side_m;
    return std::max({toCm(r.target_area_m2 / depth_m), toCm(min_side), min_width});
  };
  // Split the ordered band rooms into south and north rows of balanced length.
  int total_w = 0;
  for (const auto& r : band) total_w += width_of(r);
  std::size_t split = 1;
  int acc = 0, best = 1 << 30;
  for (std::size_t i = 0; i + 1 < band.size(); ++i) {
    acc += width_of(band[i]);
    if (std::abs(2 * acc - total_w) < best) {
      best = std::abs(2 * acc - total_w);
      split = i + 1;
    }
  }
  if (band.size() < 2) split = band.size();
  std::vector<PlanRoom> south(band.begin(), band.begin() + split);
  std::vector<PlanRoom> north(band.begin() + split, band.end());
  auto row_length = [&](const std::vector<PlanRoom>& row) {
    int l = 0;
    for (const auto& r : row) l += width_of(r);
    return l;
  };
  Wing wing;
  wing.length = std::max(row_length(south), row_length(north));
  wing.width = 2 * depth + corridor;
  auto lay_row = [&](std::vector<PlanRoom>& row, int v0, int v1) {
    if (row.empty()) return;
    const int natural = row_length(row);
    int u = 0;
    for (std::size_t i = 0; i < row.size(); ++i) {
      // Stretch every room of a short row so both rows end together.
      int w = static_cast<int>(
          std::lround(static_cast<double>(width_of(row[i])) * wing.length / natural));
      if (i + 1 == row.size()) w = wing.length - u;
      row[i].rect = {u, v0, u + w, v1};
      u += w;
    }
  };
  lay_row(south, 0, depth);
  lay_row(north, depth + corridor, wing.width);
  hall.rect = {0, depth, wing.length, depth + corridor};
  // An empty row leaves the corridor against an exterior wall: widen it into that space.
  if (north.empty()) hall.rect.y1 = wing.width;
  if (south.empty()) hall.rect.y0 = 0;
  wing.rooms = south;
  wing.rooms.insert(wing.rooms.end(), north.begin(), north.end());
  wing.rooms.push_back(hall);
  return wing;
}

// Splits the ordered band rooms into `k` contiguous groups of about equal floor area.
std::vector<std::vector<PlanRoom>> splitBand(const std::vector<PlanRoom>& band, int k) {
  double total = 0.0;
  for (const auto& r : band) total += r.target_area_m2;
  std::vector<std::vector<PlanRoom>> groups(k);
  double acc = 0.0;
  for (const auto& r : band) {
    const int g = std::min(k - 1, static_cast<int>(k * (acc + 0.5 * r.target_area_m2) / total));
    groups[g].push_back(r);
    acc += r.target_area_m2;
  }
  return groups;
}

// Houses with corridors: a public block (living, dining, maybe kitchen, ...) at one end, and a
// corridor wing running east from it between two bands of rooms that all open onto the
// corridor. Profiles with several corridors add wings running north and south from the public
// block, so the house is an L, T or cross of wings around it.
std::vector<PlanRoom> layoutCorridor(std::vector<PlanRoom> rooms, Rng& rng,
                                     const HousePriors& priors) {
  const auto& program = priors.program;
  const bool kitchen_public = rng.bernoulli(program.kitchen_public_p);
  std::vector<PlanRoom> pub, band, halls;
  for (const auto& r : rooms) {
    if (r.type == RoomType::kHallway) {
      halls.push_back(r);
    } else if (contains(program.public_rooms, r.type) ||
               (r.type == RoomType::kKitchen && kitchen_public)) {
      pub.push_back(r);
    } else {
      band.push_back(r);
    }
  }
  if (halls.empty()) halls.push_back({RoomType::kHallway, 0.0, {}});
  band = orderForTreemap(band, rng);
  const int corridor = toCm(rng.uniform(program.corridor_width_m.lo, program.corridor_width_m.hi));
  const double depth_m = rng.uniform(program.band_depth_m.lo, program.band_depth_m.hi);
  const int wings = static_cast<int>(halls.size());
  const auto groups = splitBand(band, wings);
  const Wing east = layWing(groups[0], halls[0], corridor, depth_m, priors);

  // Public block spans the east wing's full width at its west end, and is wide enough for the
  // corridors of the north and south wings to open onto it.
  const int house_depth = east.width;
  double pub_area = 0.0;
  for (const auto& r : pub) pub_area += r.target_area_m2;
  const int min_pub_width = wings > 1 ? std::max(320, toCm(program.corridor_width_m.hi) + 80) : 320;
  const int pub_width = std::max(toCm(pub_area / (0.01 * house_depth)), min_pub_width);
  std::vector<PlanRoom> pub_sorted = orderForTreemap(pub, rng);
  treemap(pub_sorted, 0, pub_sorted.size(), {0, 0, pub_width, house_depth});

  std::vector<PlanRoom> out = pub_sorted;
  for (auto r : east.rooms) {
    r.rect = {pub_width + r.rect.x0, r.rect.y0, pub_width + r.rect.x1, r.rect.y1};
    out.push_back(r);
  }
  for (int w = 1; w < wings; ++w) {
    const int corr = toCm(rng.uniform(program.corridor_width_m.lo, program.corridor_width_m.hi));
    const double dm = rng.uniform(program.band_depth_m.lo, program.band_depth_m.hi);
    const Wing wing = layWing(groups[w], halls[w], corr, dm, priors);
    // The wing's corridor (v in [depth, depth + corr]) opens onto the public block's north
    // (w = 1) or south (w = 2) side, at least 40 cm in from its corners.
    const int depth = toCm(dm);
    const int lo = 40 - depth, hi = pub_width - 40 - depth - corr;
    const int xo = rng.uniformInt(lo, std::max(lo, hi));
    for (auto r : wing.rooms) {
      const RectCm q = r.rect;
      if (w == 1) {
        r.rect = {xo + q.y0, house_depth + q.x0, xo + q.y1, house_depth + q.x1};
      } else {
        r.rect = {xo + q.y0, -q.x1, xo + q.y1, -q.x0};
      }
      out.push_back(r);
    }
  }
  return out;
}

// Rotates the plan by k * 90° and optionally mirrors it, then moves it to the origin.
void transformPlan(std::vector<PlanRoom>& rooms, int quarter_turns, bool mirror) {
  for (auto& r : rooms) {
    int x0 = r.rect.x0, y0 = r.rect.y0, x1 = r.rect.x1, y1 = r.rect.y1;
    if (mirror) {
      std::swap(x0, x1);
      x0 = -x0;
      x1 = -x1;
    }
    for (int k = 0; k < quarter_turns; ++k) {
      const int nx0 = -y1, nx1 = -y0;
      y0 = x0;
      y1 = x1;
      x0 = nx0;
      x1 = nx1;
    }
    r.rect = {x0, y0, x1, y1};
  }
  int mx = 1 << 30, my = 1 << 30;
  for (const auto& r : rooms) {
    mx = std::min(mx, r.rect.x0);
    my = std::min(my, r.rect.y0);
  }
  for (auto& r : rooms) {
    r.rect.x0 -= mx;
    r.rect.x1 -= mx;
    r.rect.y0 -= my;
    r.rect.y1 -= my;
  }
}

struct EdgeRun {
  int a = 0, b = 0;  // interval along the line [cm]
  int room = -1;
};

// Walls from room rectangles: every line carrying room edges is cut into runs with the same
// pair of rooms on its two sides, one wall per run.
std::vector<Wall> buildWalls(const std::vector<RectCm>& rects, const ProgramPrior& program,
                             double height_m) {
  // key: (orientation, coordinate) -> runs of rooms on the lower/left side and upper/right side
  struct Line {
    std::vector<EdgeRun> below;  // rooms whose top (or right) edge lies on the line
    std::vector<EdgeRun> above;  // rooms whose bottom (or left) edge lies on the line
  };
  std::map<std::pair<int, int>, Line> lines;  // (0 horizontal | 1 vertical, coordinate)
  for (int i = 0; i < static_cast<int>(rects.size()); ++i) {
    const auto& r = rects[i];
    lines[{0, r.y0}].above.push_back({r.x0, r.x1, i});
    lines[{0, r.y1}].below.push_back({r.x0, r.x1, i});
    lines[{1, r.x0}].above.push_back({r.y0, r.y1, i});
    lines[{1, r.x1}].below.push_back({r.y0, r.y1, i});
  }
  std::vector<Wall> walls;
  for (const auto& [key, line] : lines) {
    std::set<int> cuts;
    for (const auto* runs : {&line.below, &line.above}) {
      for (const auto& run : *runs) {
        cuts.insert(run.a);
        cuts.insert(run.b);
      }
    }
    auto room_at = [](const std::vector<EdgeRun>& runs, int a, int b) {
      for (const auto& run : runs) {
        if (run.a <= a && run.b >= b) return run.room;
      }
      return -1;
    };
    const std::vector<int> pts(cuts.begin(), cuts.end());
    int run_start = -1, cur_below = -2, cur_above = -2;
    const auto& line_key = key;  // C++17 lambdas cannot capture a structured binding
    auto flush = [&](int end) {
      if (run_start < 0 || (cur_below < 0 && cur_above < 0)) return;
      Wall wall;
      const double c = cmToM(line_key.second);
      if (line_key.first == 0) {
        // Horizontal, pointing +x: left side is +y (the room above).
        wall.start = {cmToM(run_start), c};
        wall.end = {cmToM(end), c};
        wall.rooms = {cur_above, cur_below};
      } else {
        // Vertical, pointing +y: left side is -x (the room whose right edge is here).
        wall.start = {c, cmToM(run_start)};
        wall.end = {c, cmToM(end)};
        wall.rooms = {cur_below, cur_above};
      }
      const bool exterior = cur_below < 0 || cur_above < 0;
      wall.thickness =
          exterior ? program.exterior_wall_thickness_m : program.interior_wall_thickness_m;
      wall.height = height_m;
      wall.id = static_cast<int>(walls.size());
      walls.push_back(wall);
    };
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const int below = room_at(line.below, pts[i], pts[i + 1]);
      const int above = room_at(line.above, pts[i], pts[i + 1]);
      if (below != cur_below || above != cur_above) {
        flush(pts[i]);
        run_start = pts[i];
        cur_below = below;
        cur_above = above;
      }
    }
    if (!pts.empty()) flush(pts.back());
  }
  return walls;
}

double pairWeight(RoomType a, RoomType b) {
  if (a > b) std::swap(a, b);
  using R = RoomType;
  auto is = [&](R x, R y) { return (a == x && b == y) || (a == y && b == x); };
  if (a == R::kHallway || b == R::kHallway) return 1.0;
  if (is(R::kLivingRoom, R::kDiningRoom) || is(R::kKitchen, R::kDiningRoom)) return 1.0;
  if (is(R::kLivingRoom, R::kKitchen)) return 1.2;
  if (is(R::kBedroom, R::kCloset)) return 1.0;
  if (is(R::kKitchen, R::kLaundry)) return 1.5;
  if (is(R::kLivingRoom, R::kOffice) || is(R::kLivingRoom, R::kGym)) return 2.0;
  if (is(R::kBedroom, R::kBathroom)) return 2.0;
  if (is(R::kLivingRoom, R::kBedroom) || is(R::kLivingRoom, R::kBathroom)) return 2.5;
  if (is(R::kKitchen, R::kBathroom) || is(R::kKitchen, R::kCloset)) return 8.0;
  // Pairs of the mp3d profile's room types.
  if (a == R::kEntryway || b == R::kEntryway) return b == R::kGarage || a == R::kGarage ? 1.5 : 1.1;
  if (is(R::kFamilyRoom, R::kKitchen) || is(R::kFamilyRoom, R::kLivingRoom)) return 1.1;
  const bool social_a = a == R::kLivingRoom || a == R::kFamilyRoom || a == R::kDiningRoom ||
                        a == R::kRecRoom || a == R::kLibrary;
  const bool social_b = b == R::kLivingRoom || b == R::kFamilyRoom || b == R::kDiningRoom ||
                        b == R::kRecRoom || b == R::kLibrary;
  if (social_a && social_b) return 1.4;
  if ((a == R::kPorch && social_b) || (b == R::kPorch && social_a)) return 1.5;
  if (is(R::kPorch, R::kKitchen)) return 1.6;
  if (is(R::kGarage, R::kKitchen) || is(R::kGarage, R::kUtility) || is(R::kGarage, R::kLaundry) ||
      is(R::kUtility, R::kKitchen) || is(R::kUtility, R::kLaundry))
    return 1.5;
  if (a == R::kToilet || b == R::kToilet) return social_a || social_b ? 1.8 : 3.0;
  if (a == R::kGarage || b == R::kGarage || a == R::kPorch || b == R::kPorch) return 6.0;
  return 4.0;
}

struct Adjacency {
  int a = 0, b = 0;
  int wall = 0;
  double weight = 0.0;
};

}  // namespace

std::optional<FloorPlan> makeFloorPlan(int n_rooms, Rng& rng, const HousePriors& priors) {
  const auto& program = priors.program;
  std::vector<PlanRoom> rooms;
  for (RoomType t : chooseProgram(n_rooms, rng, program)) {
    rooms.push_back({t, t == RoomType::kHallway ? 0.0 : drawArea(t, rng, priors), {}});
  }
  // Keep the total floor area inside the programme's range.
  double total = 0.0;
  for (const auto& r : rooms) total += r.target_area_m2;
  const double scale =
      std::clamp(total, program.floor_area_m2.lo * 1.02, program.floor_area_m2.hi * 0.85) / total;
  for (auto& r : rooms) r.target_area_m2 *= scale;

  const bool has_hall = std::any_of(rooms.begin(), rooms.end(),
                                    [](const PlanRoom& r) { return r.type == RoomType::kHallway; });
  rooms = has_hall ? layoutCorridor(std::move(rooms), rng, priors)
                   : layoutTreemap(std::move(rooms), rng);
  // The mirror is drawn before the turn: the order GCC evaluated them in as call arguments
  // (unspecified in C++), kept so that houses do not depend on the compiler.
  const bool mirror = rng.bernoulli(0.5);
  const int quarter_turns = rng.uniformInt(0, 3);
  transformPlan(rooms, quarter_turns, mirror);

  FloorPlan plan;
  plan.wall_height_m =
      toCm(rng.uniform(program.wall_height_m.lo, program.wall_height_m.hi)) / 100.0;
  double area = 0.0;
  for (std::size_t i = 0; i < rooms.size(); ++i) {
    const auto& r = rooms[i].rect;
    const double min_side = priors.room_types.at(rooms[i].type).min_side_m;
    if (std::min(r.width(), r.height()) < toCm(min_side) - 1) return std::nullopt;
    // Very elongated rooms (other than corridors) are implausible.
    const double aspect =
        static_cast<double>(std::max(r.width(), r.height())) / std::min(r.width(), r.height());
    if (rooms[i].type != RoomType::kHallway && aspect > 3.2) return std::nullopt;
    Room room;
    room.id = static_cast<int>(i);
    room.type = rooms[i].type;
    room.polygon = {{cmToM(r.x0), cmToM(r.y0)},
                    {cmToM(r.x1), cmToM(r.y0)},
                    {cmToM(r.x1), cmToM(r.y1)},
                    {cmToM(r.x0), cmToM(r.y1)}};
    plan.rooms.push_back(room);
    plan.rects.push_back(r);
    area += r.areaM2();
  }
  if (area < program.floor_area_m2.lo || area > program.floor_area_m2.hi) return std::nullopt;
  plan.footprint = plan.rects.front();
  for (const auto& r : plan.rects) {
    plan.footprint = {std::min(plan.footprint.x0, r.x0), std::min(plan.footprint.y0, r.y0),
                      std::max(plan.footprint.x1, r.x1), std::max(plan.footprint.y1, r.y1)};
  }
  plan.walls = buildWalls(plan.rects, program, plan.wall_height_m);

  // Doors: a spanning tree over rooms that may be walked through, preferring plausible
  // pairs (hallway to anything, kitchen to dining, ...); closets and bathrooms hang off
  // the best neighbour; a few extra doors make loops between public rooms.
  const double door_margin = 0.15 + 0.5 * program.exterior_wall_thickness_m;
  const double min_shared = program.door_width_m.hi + 2.0 * door_margin;
  std::vector<Adjacency> adjacency;
  for (const auto& wall : plan.walls) {
    if (wall.rooms[0] < 0 || wall.rooms[1] < 0 || wall.length() < min_shared) continue;
    const double w = pairWeight(plan.rooms[wall.rooms[0]].type, plan.rooms[wall.rooms[1]].type);
    adjacency.push_back({wall.rooms[0], wall.rooms[1], wall.id, w + rng.uniform(0.0, 0.5)});
  }
  std::sort(adjacency.begin(), adjacency.end(), [](const Adjacency& x, const Adjacency& y) {
    return x.weight != y.weight ? x.weight < y.weight : x.wall < y.wall;
  });
  const int n = static_cast<int>(plan.rooms.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> find = [&](int x) {
    return parent[x] == x ? x : parent[x] = find(parent[x]);
  };
  std::vector<int> door_walls;
  std::set<std::pair<int, int>> connected_pairs;
  auto connect = [&](const Adjacency& e) {
    door_walls.push_back(e.wall);
    connected_pairs.insert({std::min(e.a, e.b), std::max(e.a, e.b)});
    parent[find(e.a)] = find(e.b);
  };
  auto leaf = [&](int room) { return contains(program.leaf_rooms, plan.rooms[room].type); };
  for (const auto& e : adjacency) {
    if (!leaf(e.a) && !leaf(e.b) && find(e.a) != find(e.b)) connect(e);
  }
  for (int r = 0; r < n; ++r) {
    if (!leaf(r)) continue;
    for (const auto& e : adjacency) {
      const int other = e.a == r ? e.b : (e.b == r ? e.a : -1);
      if (other >= 0 && !leaf(other)) {
        connect(e);
        break;
      }
    }
  }
  // Whatever is still apart (e.g. hub rooms only linked through a bathroom) joins by any wall.
  for (const auto& e : adjacency) {
    if (find(e.a) != find(e.b)) connect(e);
  }
  for (int r = 1; r < n; ++r) {
    if (find(r) != find(0)) return std::nullopt;
  }
  for (const auto& e : adjacency) {
    const auto key = std::make_pair(std::min(e.a, e.b), std::max(e.a, e.b));
    if (connected_pairs.count(key) || leaf(e.a) || leaf(e.b)) continue;
    if (e.weight < 1.7 && rng.bernoulli(0.35)) connect(e);
  }
  for (int wall_id : door_walls) {
    Wall& wall = plan.walls[wall_id];
    if (!wall.openings.empty()) continue;
    const double width =
        toCm(rng.uniform(program.door_width_m.lo, program.door_width_m.hi)) / 100.0;
    const double lo = door_margin, hi = wall.length() - door_margin - width;
    const double start = toCm(rng.uniform(lo, std::max(lo, hi))) / 100.0;
    wall.openings.push_back({OpeningType::kDoor, start, start + width, 0.0, program.door_height_m});
  }

  // Front door: closed, in an exterior wall of the first of the entry rooms that has one.
  auto exterior_walls_of = [&](RoomType type) {
    std::vector<int> ids;
    for (const auto& wall : plan.walls) {
      const int inside = wall.rooms[0] >= 0 ? wall.rooms[0] : wall.rooms[1];
      const bool exterior = wall.rooms[0] < 0 || wall.rooms[1] < 0;
      if (exterior && plan.rooms[inside].type == type && wall.length() >= 1.5)
        ids.push_back(wall.id);
    }
    return ids;
  };
  std::vector<int> entry_walls;
  for (RoomType type : program.entry_rooms) {
    if (entry_walls.empty()) entry_walls = exterior_walls_of(type);
  }
  if (entry_walls.empty()) return std::nullopt;
  auto add_fixture = [&](Wall& wall, OpeningType type, double start, double end, double bottom,
                         double top) {
    wall.openings.push_back({type, start, end, bottom, top});
    plan.fixtures.push_back(openingFixture(wall, wall.openings.back()));
  };
  {
    Wall& wall =
        plan.walls[entry_walls[rng.uniformInt(0, static_cast<int>(entry_walls.size()) - 1)]];
    const double width = 0.95;
    const double lo = door_margin, hi = wall.length() - door_margin - width;
    const double start = toCm(rng.uniform(lo, std::max(lo, hi))) / 100.0;
    add_fixture(wall, OpeningType::kDoor, start, start + width, 0.0, program.door_height_m);
  }
  // Windows on exterior walls of rooms that have them.
  for (auto& wall : plan.walls) {
    if ((wall.rooms[0] >= 0 && wall.rooms[1] >= 0) || !wall.openings.empty()) continue;
    const RoomType type = plan.rooms[wall.rooms[0] >= 0 ? wall.rooms[0] : wall.rooms[1]].type;
    if (contains(program.windowless_rooms, type)) continue;
    const bool high_sill = contains(program.high_sill_rooms, type);
    const double len = wall.length();
    if (len < 1.8 || !rng.bernoulli(high_sill ? 0.5 : 0.85)) continue;
    const int count = len > 4.5 ? 2 : 1;
    const double slot = len / count;
    const double width = toCm(rng.uniform(0.8, std::min(1.6, slot - 0.8))) / 100.0;
    const double sill = high_sill ? 1.3 : 0.9;
    for (int k = 0; k < count; ++k) {
      const double start = toCm(k * slot + 0.5 * (slot - width)) / 100.0;
      add_fixture(wall, OpeningType::kWindow, start, start + width, sill, 2.1);
    }
  }
  return plan;
}

int maxProgramRooms(const ProgramPrior& program) {
  for (const auto& [type, weight] : program.extra_weights) {
    if (weight > 0.0 && !program.extra_caps.count(type)) return std::numeric_limits<int>::max();
  }
  // With every type capped, drawing for "as many as possible" stops once no type may be added,
  // and where it stops does not depend on the draws.
  Rng rng(0);
  int bounded = static_cast<int>(program.always.size()) + 1;
  for (const auto& [type, cap] : program.extra_caps) bounded += std::max(0, cap);
  return static_cast<int>(chooseProgram(bounded, rng, program).size());
}

}  // namespace sonar::sim::detail
