#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>

#include "apps/sonar/commands.hpp"
#include "sonar/core/categories.hpp"
#include "sonar/core/error.hpp"
#include "sonar/core/json_reader.hpp"
#include "sonar/core/statistics.hpp"
#include "sonar/sim/geodesic.hpp"
#include "sonar/sim/house_generator.hpp"
#include "sonar/sim/house_priors.hpp"
#include "sonar/sim/scene_check.hpp"
#include "sonar/sim/scene_io.hpp"
#include "sonar/sim/topdown.hpp"

namespace sonar::apps {

namespace fs = std::filesystem;

void requireParentDir(const std::string& path, const std::string& flag) {
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent)) {
    throw core::InputError(flag, "", "folder '" + parent.string() + "' does not exist");
  }
}

void emitJson(const nlohmann::json& json, const std::string& out_path) {
  const std::string text = json.dump(2) + "\n";
  std::cout << text;
  if (!out_path.empty()) core::writeFileAtomic(out_path, text);
}

namespace {

// Room count and priors flags shared by `scene generate` and `scene survey`.
struct HouseOptions {
  std::optional<int> min_rooms, max_rooms;
  std::string profile = "default";
  std::string priors_path;

  void add(CLI::App& cmd) {
    cmd.add_option("--profile", profile,
                   "Generator profile: default or mp3d (Matterport3D-scale, docs/benchmark.md)");
    cmd.add_option("--min-rooms", min_rooms, "Fewest rooms (default: the profile's, 4 or 12)");
    cmd.add_option("--max-rooms", max_rooms, "Most rooms (default: the profile's, 14 or 30)");
    cmd.add_option("--priors", priors_path, "Furniture priors YAML (default: the profile's)");
  }
  std::unique_ptr<sim::HousePriors> priors() const {
    if (priors_path.empty())
      return std::make_unique<sim::HousePriors>(sim::housePriorsForProfile(profile));
    if (profile != "default")
      throw core::InputError("--priors", "", "give --priors or --profile, not both");
    std::ifstream in(priors_path);
    if (!in) throw core::InputError(priors_path, "", "cannot open file");
    std::stringstream text;
    text << in.rdbuf();
    return std::make_unique<sim::HousePriors>(sim::parseHousePriors(text.str(), priors_path));
  }
  sim::HouseGeneratorConfig config(const sim::HousePriors& priors) const {
    sim::HouseGeneratorConfig c = sim::houseConfigForPriors(priors);
    if (min_rooms) c.min_rooms = *min_rooms;
    if (max_rooms) c.max_rooms = *max_rooms;
    return c;
  }
};

struct GenerateOptions {
  std::uint64_t seed = 0;
  int floors = 1;
  HouseOptions house;
  std::string out;
};

double elapsedMs(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

std::pair<std::uint64_t, std::uint64_t> parseSeedRange(const std::string& text) {
  const auto dash = text.find('-');
  try {
    if (dash == std::string::npos) {
      const auto s = std::stoull(text);
      return {s, s};
    }
    const auto a = std::stoull(text.substr(0, dash)), b = std::stoull(text.substr(dash + 1));
    if (a <= b) return {a, b};
  } catch (const std::exception&) {
  }
  throw core::InputError("--seeds", "", "expected N or A-B with A <= B, got '" + text + "'");
}

}  // namespace

void addSceneCommands(CLI::App& app, Action& action) {
  CLI::App* scene =
      app.add_subcommand("scene", "Procedural houses: generate, inspect, check, draw");
  scene->require_subcommand(1);
  addProcthorImport(*scene, action);

  auto gen = std::make_shared<GenerateOptions>();
  CLI::App* generate = scene->add_subcommand("generate", "Generate a furnished house from a seed");
  generate->add_option("--seed", gen->seed, "Random seed")->required();
  gen->house.add(*generate);
  generate->add_option("--floors", gen->floors,
                       "Storeys, 1 to 3, joined by stairs (docs/house-generator.md)");
  generate->add_option("--out", gen->out, "Output scene JSON")->required();
  generate->callback([gen, &action] {
    action = [gen] {
      requireParentDir(gen->out, "--out");
      const auto priors = gen->house.priors();
      const sim::HouseGeneratorConfig config = gen->house.config(*priors);
      if (gen->floors > 1 && priors->storeys && (gen->house.min_rooms || gen->house.max_rooms))
        throw core::InputError(gen->house.min_rooms ? "--min-rooms" : "--max-rooms", "",
                               "the profile's storeys set the rooms of each floor");
      const auto t0 = std::chrono::steady_clock::now();
      const sim::Scene house =
          sim::generateMultiFloorHouse(gen->seed, gen->floors, config, *priors);
      const double ms = elapsedMs(t0);
      sim::saveScene(house, gen->out);
      std::cerr << "wrote " << gen->out << ": " << house.floorCount() << " floor"
                << (house.floorCount() > 1 ? "s, " : ", ") << house.rooms.size() << " rooms, "
                << house.objects.size() << " objects, " << house.floorArea() << " m2 in " << ms
                << " ms\n";
      return 0;
    };
  });

  auto info_path = std::make_shared<std::string>();
  auto info_out = std::make_shared<std::string>();
  CLI::App* info = scene->add_subcommand("info", "Rooms, objects and areas of a house as JSON");
  info->add_option("scene", *info_path, "Scene JSON")->required();
  info->add_option("--out", *info_out, "Also write the JSON here");
  info->callback([info_path, info_out, &action] {
    action = [info_path, info_out] {
      emitJson(sim::sceneInfo(sim::loadScene(*info_path)), *info_out);
      return 0;
    };
  });

  auto check_path = std::make_shared<std::string>();
  CLI::App* check = scene->add_subcommand(
      "check", "Exit 0 iff the house is valid (connected, every object seen)");
  check->add_option("scene", *check_path, "Scene JSON")->required();
  check->callback([check_path, &action] {
    action = [check_path] {
      const auto result = sim::checkScene(sim::loadScene(*check_path));
      nlohmann::json j;
      j["scene"] = *check_path;
      j["valid"] = result.valid;
      j["problems"] = result.problems;
      j["navigable_area_m2"] = result.navigable_area_m2;
      const auto& counts = result.view_point_counts;
      j["objects"] = counts.size();
      j["min_view_points"] = counts.empty() ? 0 : *std::min_element(counts.begin(), counts.end());
      emitJson(j, "");
      return result.valid ? 0 : 1;
    };
  });

  auto top_path = std::make_shared<std::string>();
  auto top_out = std::make_shared<std::string>();
  CLI::App* topdown = scene->add_subcommand("topdown", "Draw a house from above as PNG");
  topdown->add_option("scene", *top_path, "Scene JSON")->required();
  topdown->add_option("--out", *top_out, "Output PNG")->required();
  auto top_floor = std::make_shared<int>(-1);
  topdown->add_option("--floor", *top_floor,
                      "Draw only this floor (0 = ground) of a multi-floor house (default: all)");
  topdown->callback([top_path, top_out, top_floor, &action] {
    action = [top_path, top_out, top_floor] {
      requireParentDir(*top_out, "--out");
      const sim::Scene house = sim::loadScene(*top_path);
      const int floors = std::max<int>(1, static_cast<int>(house.floors.size()));
      if (*top_floor < -1 || *top_floor >= floors)
        throw core::InputError("--floor", "",
                               "expected a floor of the scene, 0 to " + std::to_string(floors - 1));
      sim::TopdownConfig tc;
      tc.floor = house.floors.size() > 1 ? *top_floor : -1;
      if (house.floors.size() > 1) {
        // Floor k's walking layer is layer k (floors first, then flights).
        const sim::LayeredNav nav = sim::buildLayeredNav(house, {});
        sim::writePng(sim::drawTopdown(house, nav.layers[std::max(0, tc.floor)], tc), *top_out);
      } else {
        sim::writePng(sim::drawTopdown(house, sim::buildNavGrid(house, {}), tc), *top_out);
      }
      std::cerr << "wrote " << *top_out << "\n";
      return 0;
    };
  });

  struct SurveyOptions {
    std::string seeds = "1-100";
    HouseOptions house;
    std::string out;
  };
  auto sv = std::make_shared<SurveyOptions>();
  CLI::App* survey = scene->add_subcommand(
      "survey", "Generate and check many houses: validity, category coverage, generation time");
  survey->add_option("--seeds", sv->seeds, "Seed range A-B (default 1-100)");
  sv->house.add(*survey);
  survey->add_option("--out", sv->out, "Also write the JSON here");
  survey->callback([sv, &action] {
    action = [sv] {
      const auto [first, last] = parseSeedRange(sv->seeds);
      const auto priors = sv->house.priors();
      const sim::HouseGeneratorConfig config = sv->house.config(*priors);
      std::vector<double> navigable;
      std::map<std::string, int> houses_with;
      std::map<std::string, int> room_types;
      std::map<std::string, int> rooms_of_type;
      std::map<std::string, std::map<std::string, int>> rooms_with;  // type -> category -> rooms
      std::vector<double> gen_ms, rooms, areas;
      int valid = 0, distinct_total = 0;
      nlohmann::json failures = nlohmann::json::array();
      for (std::uint64_t seed = first; seed <= last; ++seed) {
        const auto t0 = std::chrono::steady_clock::now();
        const sim::Scene house = sim::generateHouse(seed, config, *priors);
        gen_ms.push_back(elapsedMs(t0));
        const auto result = sim::checkScene(house);
        navigable.push_back(result.navigable_area_m2);
        if (result.valid) {
          ++valid;
        } else {
          failures.push_back({{"seed", seed}, {"problems", result.problems}});
        }
        std::set<std::string> cats;
        for (const auto& o : house.objects) {
          if (core::isGoalCategory(core::labelId(o.category).value_or(-1))) cats.insert(o.category);
        }
        for (const auto& c : cats) ++houses_with[c];
        distinct_total += static_cast<int>(cats.size());
        std::set<std::string> types;
        for (const auto& r : house.rooms) types.insert(std::string(sim::roomTypeName(r.type)));
        for (const auto& t : types) ++room_types[t];
        for (const auto& r : house.rooms) {
          const std::string type(sim::roomTypeName(r.type));
          ++rooms_of_type[type];
          std::set<std::string> in_room;
          for (const auto& o : house.objects) {
            if (o.room_id == r.id && core::isGoalCategory(core::labelId(o.category).value_or(-1))) {
              in_room.insert(o.category);
            }
          }
          for (const auto& c : in_room) ++rooms_with[type][c];
        }
        rooms.push_back(static_cast<double>(house.rooms.size()));
        areas.push_back(house.floorArea());
      }
      const double n = static_cast<double>(last - first + 1);
      nlohmann::json j;
      j["seeds"] = sv->seeds;
      j["houses"] = static_cast<int>(n);
      j["check_passed"] = valid;
      j["failures"] = failures;
      nlohmann::json fractions = nlohmann::json::object();
      double min_fraction = 1.0;
      for (const auto& c : core::goalCategories()) {
        const double f = houses_with[c] / n;
        fractions[c] = f;
        min_fraction = std::min(min_fraction, f);
      }
      j["category_house_fraction"] = fractions;
      j["min_category_house_fraction"] = min_fraction;
      j["mean_distinct_goal_categories"] = distinct_total / n;
      nlohmann::json type_fractions = nlohmann::json::object();
      for (const auto& [t, count] : room_types) type_fractions[t] = count / n;
      j["room_type_house_fraction"] = type_fractions;
      // Measured P(category present | room type): what a learner can pick up from our houses.
      nlohmann::json given = nlohmann::json::object();
      for (const auto& [type, cats] : rooms_with) {
        for (const auto& [cat, count] : cats) {
          given[type][cat] = std::round(1000.0 * count / rooms_of_type[type]) / 1000.0;
        }
      }
      j["category_given_room_type"] = given;
      j["rooms_mean"] = std::accumulate(rooms.begin(), rooms.end(), 0.0) / n;
      j["floor_area_m2_min"] = *std::min_element(areas.begin(), areas.end());
      j["floor_area_m2_max"] = *std::max_element(areas.begin(), areas.end());
      j["rooms_min"] = *std::min_element(rooms.begin(), rooms.end());
      j["rooms_max"] = *std::max_element(rooms.begin(), rooms.end());
      j["navigable_area_m2_min"] = *std::min_element(navigable.begin(), navigable.end());
      j["navigable_area_m2_mean"] = std::accumulate(navigable.begin(), navigable.end(), 0.0) / n;
      j["navigable_area_m2_max"] = *std::max_element(navigable.begin(), navigable.end());
      j["profile"] = priors->profile;
      j["generate_ms_median"] = core::quantile(gen_ms, 0.5);
      j["generate_ms_p90"] = core::quantile(gen_ms, 0.9);
      j["generate_ms_max"] = core::quantile(gen_ms, 1.0);
      emitJson(j, sv->out);
      return valid == static_cast<int>(n) ? 0 : 1;
    };
  });
}

}  // namespace sonar::apps
