#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>

#include "apps/sonar/agent_factory.hpp"
#include "apps/sonar/commands.hpp"
#include "sonar/core/categories.hpp"
#include "sonar/core/error.hpp"
#include "sonar/core/geometry.hpp"
#include "sonar/core/json_reader.hpp"
#include "sonar/core/rng.hpp"
#include "sonar/eval/dataset_maker.hpp"
#include "sonar/perception/detection_metrics.hpp"
#include "sonar/perception/simulated_detector.hpp"
#include "sonar/perception/simulated_vlm.hpp"
#include "sonar/sim/house_generator.hpp"
#include "sonar/sim/house_priors.hpp"
#include "sonar/sim/navigability.hpp"
#include "sonar/sim/renderer.hpp"
#include "sonar/sim/scene_io.hpp"
#include "sonar/sim/topdown.hpp"
#include "sonar/viz/detection_overlay.hpp"

namespace sonar::apps {

namespace fs = std::filesystem;

perception::RelatednessTable defaultRelatedness() { return relatednessForProfile("default"); }

namespace {

int goalLabel(const std::string& name, const std::string& flag) {
  const auto id = core::labelId(name);
  if (!id || !core::isGoalCategory(*id))
    throw core::InputError(flag, "", "not a goal category: '" + name + "'");
  return *id;
}

// Area under the ROC curve by ranks (Mann-Whitney U), ties counted half.
double rocAuc(std::vector<std::pair<double, bool>> scored) {
  std::sort(scored.begin(), scored.end());
  double pos = 0, neg = 0, rank_sum = 0;
  for (std::size_t i = 0; i < scored.size();) {
    std::size_t j = i;
    while (j < scored.size() && scored[j].first == scored[i].first) ++j;
    const double avg_rank = 0.5 * (i + 1 + j);
    for (std::size_t k = i; k < j; ++k) {
      if (scored[k].second) {
        rank_sum += avg_rank;
        ++pos;
      } else {
        ++neg;
      }
    }
    i = j;
  }
  if (pos == 0 || neg == 0) return 0.5;
  return (rank_sum - pos * (pos + 1) / 2) / (pos * neg);
}

struct Stats {
  // Detector
  std::map<int, std::pair<int, int>> recall_by_range;  // bin -> (found, total), objects >= 1 %
  int near_found = 0, near_total = 0;
  int dets = 0, dets_tp = 0, dets_hi = 0, dets_hi_tp = 0;
  double conf_tp = 0, conf_fp = 0;
  perception::DetectionMetrics metrics;
  std::vector<double> detect_ms;
  // VLM
  std::vector<std::pair<double, bool>> vlm_scores;
  std::map<int, std::array<double, 4>> by_room;  // target -> typical sum, n, unrelated sum, n
};

void accumulate(const core::Observation& obs, const perception::DetectionResult& det,
                perception::SimulatedVlm& vlm, const perception::RelatednessTable& table,
                Stats& st) {
  st.metrics.addFrame(perception::frameTruth(obs.ground_truth, perception::kGroundTruthMinPixels),
                      det.detections, core::allLabelIds());
  st.detect_ms.push_back(det.latency_ms);
  const auto& ids = obs.ground_truth.object_id;
  const auto& labels = obs.ground_truth.object_label;
  const int n_pixels = ids.width * ids.height;
  struct Inst {
    int label = -1, pixels = 0;
    std::vector<float> depth;
    bool found = false;
  };
  std::map<int, Inst> inst;
  for (int i = 0; i < n_pixels; ++i) {
    const int id = ids.data[i];
    if (id < 0) continue;
    auto& in = inst[id];
    in.label = labels.data[i];
    ++in.pixels;
    in.depth.push_back(obs.depth.data[i]);
  }
  for (const auto& d : det.detections) {
    std::map<int, int> under;
    for (int r = 0; r < d.mask.height; ++r) {
      for (int c = 0; c < d.mask.width; ++c) {
        if (d.mask.at(r, c)) ++under[ids.at(d.box.y0 + r, d.box.x0 + c)];
      }
    }
    int majority = -1, most = -1;
    for (const auto& [id, n] : under) {
      if (n > most) {
        most = n;
        majority = id;
      }
    }
    const bool tp = majority >= 0 && inst.count(majority) && inst[majority].label == d.label;
    if (tp) inst[majority].found = true;
    ++st.dets;
    st.dets_tp += tp;
    (tp ? st.conf_tp : st.conf_fp) += d.confidence;
    if (d.confidence > 0.7) {
      ++st.dets_hi;
      st.dets_hi_tp += tp;
    }
  }
  std::vector<int> label_pixels(core::objectLabels().size(), 0);
  for (auto& [id, in] : inst) {
    if (in.label >= 0) label_pixels[in.label] += in.pixels;
    if (in.pixels < 0.01 * n_pixels) continue;
    std::nth_element(in.depth.begin(), in.depth.begin() + in.depth.size() / 2, in.depth.end());
    const double depth = in.depth[in.depth.size() / 2];
    const int bin = std::min(4, static_cast<int>(depth));
    st.recall_by_range[bin].first += in.found;
    st.recall_by_range[bin].second += 1;
    if (depth <= 3.0) {
      st.near_found += in.found;
      ++st.near_total;
    }
  }
  std::vector<int> room_pixels(core::roomTypeNames().size(), 0);
  for (int i = 0; i < n_pixels; ++i) {
    const int r = obs.ground_truth.room_type.data[i];
    if (r >= 0) ++room_pixels[r];
  }
  const int dominant = static_cast<int>(std::max_element(room_pixels.begin(), room_pixels.end()) -
                                        room_pixels.begin());
  for (int t = 0; t < core::kNumGoalCategories; ++t) {
    const double s = vlm.score(obs, t).score;
    const bool visible = label_pixels[t] >= 0.005 * n_pixels;
    if (visible || label_pixels[t] == 0) st.vlm_scores.emplace_back(s, visible);
    if (label_pixels[t] > 0 || room_pixels[dominant] == 0) continue;
    auto& row = st.by_room[t];
    if (dominant == table.typicalRoom(t)) {
      row[0] += s;
      row[1] += 1;
    } else if (table.label_given_room[dominant][t] < 0.05) {
      row[2] += s;
      row[3] += 1;
    }
  }
}

nlohmann::json statsJson(const Stats& st, int frames, const std::string& split,
                         const std::string& detector, const perception::RelatednessTable& table) {
  nlohmann::json j;
  j["frames"] = frames;
  j["split"] = split;
  nlohmann::json det;
  det["name"] = detector;
  det["recall_near"] = st.near_total ? static_cast<double>(st.near_found) / st.near_total : 0.0;
  det["near_objects"] = st.near_total;
  det["precision_conf_gt_0_7"] = st.dets_hi ? static_cast<double>(st.dets_hi_tp) / st.dets_hi : 0.0;
  det["precision_all"] = st.dets ? static_cast<double>(st.dets_tp) / st.dets : 0.0;
  det["detections"] = st.dets;
  det["mean_confidence_true"] = st.dets_tp ? st.conf_tp / st.dets_tp : 0.0;
  det["mean_confidence_false"] = st.dets > st.dets_tp ? st.conf_fp / (st.dets - st.dets_tp) : 0.0;
  nlohmann::json by_range = nlohmann::json::object();
  for (const auto& [bin, fr] : st.recall_by_range) {
    by_range[std::to_string(bin) + "-" + std::to_string(bin + 1) + "m"] = {
        {"recall", fr.second ? static_cast<double>(fr.first) / fr.second : 0.0},
        {"objects", fr.second}};
  }
  det["recall_by_median_depth_objects_ge_1pct"] = by_range;
  // AP@[.5:.95] against the goal-category instance boxes of >= kGroundTruthMinPixels pixels.
  det["ap_mean"] = st.metrics.apMean();
  det["ap50_mean"] = st.metrics.ap50Mean();
  nlohmann::json by_category = nlohmann::json::object();
  for (const auto& [c, r] : st.metrics.apByCategory()) {
    by_category[core::goalCategories()[c]] = {{"ap", r.ap},
                                              {"ap50", r.ap50},
                                              {"ground_truth", r.ground_truth},
                                              {"detections", r.detections}};
  }
  det["ap_by_category"] = by_category;
  det["ap_ground_truth_min_pixels"] = perception::kGroundTruthMinPixels;
  det["absent_confident_rate"] = st.metrics.absentConfidentRate();
  det["absent_confident_pairs"] = st.metrics.absentPairs();
  if (!st.detect_ms.empty()) {
    std::vector<double> ms = st.detect_ms;
    std::sort(ms.begin(), ms.end());
    det["detect_ms_median"] = ms[ms.size() / 2];
    det["detect_ms_mean"] = std::accumulate(ms.begin(), ms.end(), 0.0) / ms.size();
  }
  j["detector"] = det;
  nlohmann::json vlm;
  vlm["auc_visible"] = rocAuc(st.vlm_scores);
  vlm["scored_pairs"] = st.vlm_scores.size();
  nlohmann::json rooms = nlohmann::json::object();
  int higher = 0, compared = 0;
  for (const auto& [t, row] : st.by_room) {
    nlohmann::json r;
    r["typical_room"] = core::roomTypeNames()[table.typicalRoom(t)];
    r["mean_s_typical_room"] =
        row[1] > 0 ? nlohmann::json(row[0] / row[1]) : nlohmann::json(nullptr);
    r["frames_typical_room"] = static_cast<int>(row[1]);
    r["mean_s_unrelated_room"] =
        row[3] > 0 ? nlohmann::json(row[2] / row[3]) : nlohmann::json(nullptr);
    r["frames_unrelated_room"] = static_cast<int>(row[3]);
    if (row[1] > 0 && row[3] > 0) {
      ++compared;
      higher += row[0] / row[1] > row[2] / row[3];
    }
    rooms[core::goalCategories()[t]] = r;
  }
  vlm["target_not_visible_by_room"] = rooms;
  vlm["categories_higher_in_typical_room"] = higher;
  vlm["categories_compared"] = compared;
  j["vlm"] = vlm;
  return j;
}

}  // namespace

void addPerceiveCommands(CLI::App& app, Action& action) {
  struct Options {
    std::string scene, target, preset, detector, split = "val", out;
    double x = 0, y = 0, yaw_deg = 0;
    bool stats = false;
    int frames = 2000;
    std::uint64_t seed = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "perceive", "Run the simulated detector and VLM on one frame, or measure them (--stats)");
  cmd->add_option("--scene", o->scene, "Scene JSON (one frame)");
  cmd->add_option("--x", o->x, "Camera x [m]");
  cmd->add_option("--y", o->y, "Camera y [m]");
  cmd->add_option("--yaw", o->yaw_deg, "Heading [deg]");
  cmd->add_option("--target", o->target, "Goal category for the VLM score");
  cmd->add_option("--detector", o->detector, "Detector preset: default, clean or realistic");
  cmd->add_option("--preset", o->preset, "The same as --detector");
  cmd->add_option("--seed", o->seed, "Perception seed");
  cmd->add_flag("--stats", o->stats, "Measure over random poses in a split's houses");
  cmd->add_option("--split", o->split, "Split for --stats (default val)");
  cmd->add_option("--frames", o->frames, "Frames for --stats (default 2000)");
  cmd->add_option("--out", o->out, "Output folder (one frame) or JSON file (--stats)")->required();
  cmd->callback([o, &action] {
    action = [o] {
      const auto table = defaultRelatedness();
      if (!o->preset.empty() && !o->detector.empty() && o->preset != o->detector)
        throw core::InputError("--detector", "", "and --preset disagree; give one of them");
      const bool by_preset = !o->preset.empty();
      const std::string preset = by_preset             ? o->preset
                                 : o->detector.empty() ? "default"
                                                       : o->detector;
      const perception::SimulatedDetectorConfig detector_config =
          perception::detectorPreset(preset, by_preset ? "--preset" : "--detector");
      perception::SimulatedDetector detector(detector_config);
      perception::SimulatedVlm vlm(table, perception::vlmFor(detector_config));
      detector.reset(o->seed);
      vlm.reset(o->seed);
      sim::RendererConfig rconfig;
      if (!o->stats) {
        if (o->scene.empty()) throw core::InputError("--scene", "", "required without --stats");
        const int target = goalLabel(o->target, "--target");
        const sim::Scene scene = sim::loadScene(o->scene);
        const sim::Renderer renderer(scene, rconfig);
        core::Pose2 pose;
        pose.position_m = {o->x, o->y};
        pose.yaw_rad = core::degToRad(o->yaw_deg);
        sim::RenderedFrame frame = renderer.render(pose);
        const core::Observation obs = sim::observationFromFrame(frame, 0);
        const auto det = detector.detect(obs, core::allLabelIds());
        const auto s = vlm.score(obs, target);
        fs::create_directories(o->out);
        char caption[128];
        std::snprintf(caption, sizeof(caption), "VLM S(%s) = %.3f   %zu detections (%s)",
                      o->target.c_str(), s.score, det.detections.size(), detector.name().c_str());
        sim::writePng(viz::drawDetections(obs.rgb, det.detections, caption),
                      (fs::path(o->out) / "detections.png").string());
        nlohmann::json j;
        j["vlm_score"] = s.score;
        j["target"] = o->target;
        j["detections"] = nlohmann::json::array();
        for (const auto& d : det.detections) {
          j["detections"].push_back({{"label", core::objectLabels()[d.label]},
                                     {"confidence", d.confidence},
                                     {"box_xyxy", {d.box.x0, d.box.y0, d.box.x1, d.box.y1}},
                                     {"mask_pixels", d.maskArea()}});
        }
        core::writeFileAtomic((fs::path(o->out) / "detections.json").string(), j.dump(2) + "\n");
        std::cout << "VLM S(" << o->target << ") = " << s.score << "; " << det.detections.size()
                  << " detections; wrote " << o->out << "/detections.png and detections.json\n";
        return 0;
      }
      if (o->frames < 1) throw core::InputError("--frames", "", "expected a positive integer");
      const auto split = eval::splitSpec(o->split);
      // The VLM knows the commonsense of the split's houses (the mp3d priors on hard splits).
      const auto split_table = relatednessForProfile(split.profile);
      perception::SimulatedVlm split_vlm(split_table, perception::vlmFor(detector_config));
      split_vlm.reset(o->seed);
      const int houses = static_cast<int>(split.house_seeds.size());
      Stats st;
      core::Rng rng(core::mixSeed(o->seed, 4242));
      int frame_index = 0;
      for (int h = 0; h < houses; ++h) {
        const int count = o->frames / houses + (h < o->frames % houses ? 1 : 0);
        const sim::Scene scene = eval::splitHouse(split, h);
        const sim::Renderer renderer(scene, rconfig);
        const sim::NavGrid grid = sim::buildNavGrid(scene, {});
        const std::vector<core::CellIndex> cells = sim::mainComponentCells(grid);
        sim::RenderedFrame frame;
        for (int k = 0; k < count; ++k) {
          core::Pose2 pose;
          pose.position_m =
              grid.geometry.position(cells[rng.uniformInt(0, static_cast<int>(cells.size()) - 1)]);
          pose.yaw_rad = rng.uniform(-M_PI, M_PI);
          renderer.render(pose, frame);
          const core::Observation obs = sim::observationFromFrame(frame, frame_index++);
          accumulate(obs, detector.detect(obs, core::allLabelIds()), split_vlm, split_table, st);
        }
        std::cerr << "\rperceive: house " << h + 1 << "/" << houses << std::flush;
      }
      std::cerr << "\n";
      emitJson(statsJson(st, frame_index, o->split, detector.name(), split_table), o->out);
      return 0;
    };
  });
}

}  // namespace sonar::apps
