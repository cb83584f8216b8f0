#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>

#include "apps/sonar/benches.hpp"
#include "apps/sonar/commands.hpp"
#include "sonar/core/categories.hpp"
#include "sonar/core/error.hpp"
#include "sonar/core/geometry.hpp"
#include "sonar/core/json_reader.hpp"
#include "sonar/core/rng.hpp"
#include "sonar/core/statistics.hpp"
#include "sonar/mapping/fusion_map_builder.hpp"
#include "sonar/perception/simulated_detector.hpp"
#include "sonar/perception/simulated_vlm.hpp"
#include "sonar/sim/agent_body.hpp"
#include "sonar/sim/house_generator.hpp"
#include "sonar/sim/navigability.hpp"
#include "sonar/sim/renderer.hpp"
#include "sonar/sim/scene_io.hpp"
#include "sonar/viz/map_images.hpp"

namespace sonar::apps {

namespace fs = std::filesystem;

perception::RelatednessTable defaultRelatedness();  // perceive_commands.cpp

namespace {

/// Observation at a world pose, with GPS + compass relative to `start`.
core::Observation observe(const sim::Renderer& renderer, const core::Pose2& start,
                          const core::Pose2& pose, int step, sim::RenderedFrame& frame) {
  renderer.render(pose, frame);
  core::Observation obs = sim::observationFromFrame(frame, step);
  const Eigen::Vector2d d = pose.position_m - start.position_m;
  const double c = std::cos(start.yaw_rad), s = std::sin(start.yaw_rad);
  obs.gps_m = {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
  obs.compass_rad = core::wrapAngle(pose.yaw_rad - start.yaw_rad);
  return obs;
}

/// A scripted tour: a full turn (12 x 30°) at the most central navigable cell of every room.
std::vector<core::Pose2> roomTour(const sim::Scene& scene) {
  const sim::NavGrid grid = sim::buildNavGrid(scene, {});
  std::vector<core::Pose2> poses;
  for (const auto& room : scene.rooms) {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const auto& p : room.polygon) centre += p;
    centre /= static_cast<double>(room.polygon.size());
    double best = 1e18;
    Eigen::Vector2d stand = centre;
    for (int r = 0; r < grid.geometry.rows(); ++r) {
      for (int c = 0; c < grid.geometry.cols(); ++c) {
        if (!grid.inMainComponent({r, c}) || grid.room(r, c) != room.id) continue;
        const double d = (grid.geometry.position({r, c}) - centre).squaredNorm();
        if (d < best) {
          best = d;
          stand = grid.geometry.position({r, c});
        }
      }
    }
    if (best == 1e18) continue;
    for (int k = 0; k < 12; ++k) {
      core::Pose2 p;
      p.position_m = stand;
      p.yaw_rad = core::wrapAngle(k * M_PI / 6.0);
      poses.push_back(p);
    }
  }
  return poses;
}

}  // namespace

void addMapCommands(CLI::App& app, Action& action) {
  struct Options {
    std::string scene, preset = "default", out;
    std::uint64_t seed = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("map",
                                     "Build the fusion maps on a scripted tour of a house; layer "
                                     "PNGs and accuracy (map_stats.json)");
  cmd->add_option("--scene", o->scene, "Scene JSON")->required();
  cmd->add_option("--preset", o->preset, "Detector preset: default, clean or realistic");
  cmd->add_option("--seed", o->seed, "Perception seed");
  cmd->add_option("--out", o->out, "Output folder")->required();
  cmd->callback([o, &action] {
    action = [o] {
      const sim::Scene scene = sim::loadScene(o->scene);
      perception::SimulatedDetector detector(perception::detectorPreset(o->preset));
      perception::SimulatedVlm vlm(defaultRelatedness());
      detector.reset(o->seed);
      vlm.reset(o->seed);
      const sim::Renderer renderer(scene, {});
      const auto tour = roomTour(scene);
      if (tour.empty()) throw core::InputError(o->scene, "rooms", "no navigable room to tour");
      mapping::FusionMapBuilder builder;
      const int target = *core::labelId("bed");
      builder.reset(target);
      std::set<int> seen_near;  // objects covering >= 200 px at median depth <= 3 m in some frame
      sim::RenderedFrame frame;
      double sci_sum = 0.0;
      for (std::size_t i = 0; i < tour.size(); ++i) {
        const core::Observation obs =
            observe(renderer, tour.front(), tour[i], static_cast<int>(i), frame);
        const auto det = detector.detect(obs, core::allLabelIds());
        sci_sum += builder.update(obs, det.detections, vlm.score(obs, target).score).sci;
        std::map<int, std::vector<float>> depths;
        for (std::size_t p = 0; p < obs.depth.data.size(); ++p) {
          const int id = obs.ground_truth.object_id.data[p];
          if (id >= 0) depths[id].push_back(obs.depth.data[p]);
        }
        for (auto& [id, d] : depths) {
          if (d.size() < 200) continue;
          std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
          if (d[d.size() / 2] <= 3.0) seen_near.insert(id);
        }
      }
      // Map frame -> world frame (the tour's first pose is the map origin).
      const auto& maps = builder.maps();
      const auto& g = maps.geometry;
      const core::Pose2 start = tour.front();
      auto to_world = [&](const core::CellIndex& cell) {
        const Eigen::Vector2d p = g.position(cell);
        const double c = std::cos(start.yaw_rad), s = std::sin(start.yaw_rad);
        return Eigen::Vector2d(start.position_m.x() + c * p.x() - s * p.y(),
                               start.position_m.y() + s * p.x() + c * p.y());
      };
      auto footprint_distance = [&](const sim::SceneObject& obj, const Eigen::Vector2d& p) {
        double d = 1e9;
        for (const auto& part : obj.parts) d = std::min(d, obj.partBox(part).footprintDistance(p));
        return d;
      };
      const auto [lo, hi] = builder.touchedBounds();
      std::map<int, std::array<int, 3>> iou;        // label -> inter, union, gt cells
      std::map<int, std::array<int, 2>> precision;  // label -> correct, total (conf > 0.7)
      for (int r = lo.row; r <= hi.row; ++r) {
        for (int c = lo.col; c <= hi.col; ++c) {
          const Eigen::Vector2d p = to_world({r, c});
          const bool observed = maps.explored(r, c) || maps.obstacle(r, c);
          const int label = maps.multi_label(r, c);
          std::set<int> inside, near_tol, near_half;  // labels of seen-near objects
          bool correct = false;
          for (const auto& obj : scene.objects) {
            const int l = core::labelId(obj.category).value_or(-1);
            const double d = footprint_distance(obj, p);
            if (label >= 0 && l == label && d <= g.resolution()) correct = true;
            if (!seen_near.count(obj.id)) continue;
            if (d <= 0.0) inside.insert(l);
            if (d <= g.resolution()) near_tol.insert(l);
            if (d <= 0.5) near_half.insert(l);
          }
          std::set<int> labels = inside;
          if (label >= 0) labels.insert(label);
          for (int l : labels) {
            const bool gt = observed && inside.count(l);
            const bool mapped = label == l && near_half.count(l);
            if (!gt && !mapped) continue;
            auto& row = iou[l];
            row[0] += mapped && near_tol.count(l) && (gt || observed);
            row[1] += 1;
            row[2] += gt;
          }
          if (label >= 0 && maps.multi_confidence(r, c) > 0.7) {
            precision[label][0] += correct;
            precision[label][1] += 1;
          }
        }
      }
      nlohmann::json j;
      j["scene"] = o->scene;
      j["preset"] = o->preset;
      j["frames"] = tour.size();
      j["sci_mean"] = sci_sum / tour.size();
      j["objects_seen_within_3m"] = seen_near.size();
      nlohmann::json per = nlohmann::json::object();
      int correct_all = 0, total_all = 0;
      for (const auto& [l, row] : iou) {
        if (row[2] == 0) continue;  // no seen-near object of this label
        per[core::objectLabels()[l]]["iou"] = row[1] ? static_cast<double>(row[0]) / row[1] : 0.0;
        per[core::objectLabels()[l]]["gt_cells"] = row[2];
      }
      for (const auto& [l, row] : precision) {
        per[core::objectLabels()[l]]["precision_conf_gt_0_7"] =
            static_cast<double>(row[0]) / row[1];
        per[core::objectLabels()[l]]["cells_conf_gt_0_7"] = row[1];
        correct_all += row[0];
        total_all += row[1];
      }
      j["per_label"] = per;
      j["precision_conf_gt_0_7"] = total_all ? static_cast<double>(correct_all) / total_all : 0.0;
      viz::saveMapPngs(builder, o->out);
      core::writeFileAtomic((fs::path(o->out) / "map_stats.json").string(), j.dump(2) + "\n");
      std::cout << "map: " << tour.size() << " frames, " << seen_near.size()
                << " objects seen within 3 m, precision(conf > 0.7) "
                << j["precision_conf_gt_0_7"].get<double>() << "; wrote " << o->out
                << "/map_stats.json and layer PNGs\n";
      return 0;
    };
  });
}

void addMapBench(CLI::App& bench, Action& action) {
  struct Options {
    MapBenchOptions bench;
    std::string out;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = bench.add_subcommand(
      "map", "Fusion map update time per 640x480 frame (room tours of houses 1..N), one core");
  cmd->add_option("--frames", o->bench.frames, "Frames per house (default 200)");
  cmd->add_option("--houses", o->bench.houses, "Houses, seeds 1..N (default 3)");
  cmd->add_option("--size-m", o->bench.size_m, "Map side [m] (default 60)");
  cmd->add_option("--profile", o->bench.profile, "House generator profile: default or mp3d");
  cmd->add_option("--out", o->out, "Also write the JSON here");
  cmd->callback([o, &action] {
    action = [o] {
      emitJson(mapBench(o->bench), o->out);
      return 0;
    };
  });
}

nlohmann::json mapBench(const MapBenchOptions& o) {
  if (o.frames < 1 || o.houses < 1 || !(o.size_m > 1.0)) {
    throw core::InputError("--frames/--houses/--size-m", "", "expected positive values");
  }
  perception::SimulatedDetector detector(perception::detectorPreset("default"));
  perception::SimulatedVlm vlm(defaultRelatedness());
  mapping::FusionMapConfig config;
  config.size_m = o.size_m;
  const sim::HousePriors& priors = sim::housePriorsForProfile(o.profile);
  std::vector<double> ms;
  double frontier_cells = 0;
  for (int h = 1; h <= o.houses; ++h) {
    const sim::Scene scene = sim::generateHouse(static_cast<std::uint64_t>(h),
                                                sim::houseConfigForPriors(priors), priors);
    const sim::Renderer renderer(scene, {});
    // Frames of the scripted room tour (open views of every room), repeated to --frames.
    const auto tour = roomTour(scene);
    mapping::FusionMapBuilder builder(config);
    builder.reset(*core::labelId("toilet"));
    sim::RenderedFrame frame;
    for (int i = 0; i < o.frames; ++i) {
      core::Observation obs = observe(renderer, tour.front(), tour[i % tour.size()], i, frame);
      const auto det = detector.detect(obs, core::allLabelIds());
      const double s = vlm.score(obs, *core::labelId("toilet")).score;
      const auto t0 = std::chrono::steady_clock::now();
      builder.update(obs, det.detections, s);
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    for (const auto& f : builder.frontiers()) frontier_cells += f.cells.size();
  }
  auto q = [&](double p) { return core::quantile(ms, p); };
  nlohmann::json j;
  j["frames"] = ms.size();
  j["width"] = 640;
  j["height"] = 480;
  j["profile"] = o.profile;
  j["map_size_m"] = o.size_m;
  j["map_cells"] = std::pow(std::lround(o.size_m / config.cell_size_m), 2);
  j["map_update_ms_median"] = q(0.5);
  j["map_update_ms_p90"] = q(0.9);
  j["map_update_ms_max"] = q(1.0);
  j["threads"] = 1;
  j["final_frontier_cells_mean"] = frontier_cells / o.houses;
  return j;
}

}  // namespace sonar::apps
