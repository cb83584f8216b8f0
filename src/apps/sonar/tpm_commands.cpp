#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "apps/sonar/agent_factory.hpp"
#include "apps/sonar/benches.hpp"
#include "apps/sonar/commands.hpp"
#include "sonar/core/categories.hpp"
#include "sonar/core/error.hpp"
#include "sonar/core/geometry.hpp"
#include "sonar/core/json_reader.hpp"
#include "sonar/core/rng.hpp"
#include "sonar/core/statistics.hpp"
#include "sonar/eval/dataset_maker.hpp"
#include "sonar/eval/sharding.hpp"
#include "sonar/mapping/fusion_map_builder.hpp"
#include "sonar/perception/label_checks.hpp"
#include "sonar/perception/simulated_detector.hpp"
#include "sonar/perception/simulated_vlm.hpp"
#include "sonar/prediction/map_encoding.hpp"
#include "sonar/prediction/target_prediction_module.hpp"
#include "sonar/sim/agent_body.hpp"
#include "sonar/sim/geodesic.hpp"
#include "sonar/sim/house_generator.hpp"
#include "sonar/sim/navigability.hpp"
#include "sonar/sim/renderer.hpp"
#include "sonar/sim/topdown.hpp"
#include "sonar/sim/view_points.hpp"

namespace sonar::apps {

namespace fs = std::filesystem;

namespace {

struct DataOptions {
  std::string split = "train", out;
  int runs = 1, steps = 400, every = 8, jobs = 2, houses = 0, skip = 0;
  std::uint64_t seed = 11;
  std::string shard, detector;
  bool vlm_checked = false;
  double vlm_check_min_score = 0.0;
  prediction::TpmInputConfig input;
};

/// One exploring walk in a house: ground truth chooses where to walk (random goals followed
/// along the geodesic field); the maps are built from the agent's own simulated perception.
std::vector<prediction::TpmSample> collectHouse(const eval::SplitSpec& split, std::size_t house,
                                                int run, const DataOptions& o) {
  const std::uint64_t house_seed = split.house_seeds.at(house);
  const sim::Scene scene = eval::splitHouse(split, house);
  sim::RendererConfig rconfig;
  rconfig.threads = 1;
  const sim::Renderer renderer(scene, rconfig);
  const sim::NavGrid grid = sim::buildNavGrid(scene, {});
  const sim::CollisionWorld world(scene, {});
  sim::ViewPointConfig vpc;
  vpc.stride_cells = 2;
  const auto view_points = sim::computeViewPoints(scene, grid, vpc);
  const std::vector<core::CellIndex> cells = sim::mainComponentCells(grid);
  core::Rng rng(core::mixSeed(core::mixSeed(o.seed, house_seed), static_cast<std::uint64_t>(run)));
  auto random_cell = [&] {
    return grid.geometry.position(cells[rng.uniformInt(0, static_cast<int>(cells.size()) - 1)]);
  };
  // The split's perception: the hard splits' maps come from the realistic detector.
  const perception::SimulatedDetectorConfig detector_config =
      perception::detectorPreset(o.detector.empty() ? split.detector : o.detector, "--detector");
  perception::SimulatedDetector detector(detector_config);
  perception::SimulatedVlm vlm(relatednessForProfile(split.profile),
                               perception::vlmFor(detector_config));
  detector.reset(rng.nextU64());
  vlm.reset(rng.nextU64());
  const std::vector<int> prompts = core::allLabelIds();
  mapping::FusionMapConfig map_config;
  map_config.vlm_checked_semantics = o.vlm_checked;
  map_config.vlm_check_min_score = o.vlm_check_min_score;
  mapping::FusionMapBuilder builder(map_config);
  const int goal_label = rng.uniformInt(0, core::kNumGoalCategories - 1);
  builder.reset(goal_label);
  sim::AgentBody body(world, {});
  core::Pose2 start;
  start.position_m = random_cell();
  start.yaw_rad = rng.uniform(-M_PI, M_PI);
  body.reset(start);
  const double c0 = std::cos(start.yaw_rad), s0 = std::sin(start.yaw_rad);
  auto to_map = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d d = p - start.position_m;
    return Eigen::Vector2d(c0 * d.x() + s0 * d.y(), -s0 * d.x() + c0 * d.y());
  };
  std::vector<prediction::TpmSample> samples;
  std::unique_ptr<sim::GeodesicField> goal_field;
  int goal_steps = 0;
  std::map<std::pair<long, long>, int> visits;
  sim::RenderedFrame frame;
  for (int step = 0; step < o.steps; ++step) {
    const core::Pose2 pose = body.pose();
    renderer.render(pose, frame);
    core::Observation obs;
    obs.depth = frame.depth;
    obs.ground_truth = frame.ground_truth;
    obs.step = step;
    obs.gps_m = to_map(pose.position_m);
    obs.compass_rad = body.relativeYaw();
    const auto det = detector.detect(obs, prompts);
    const double goal_score = vlm.score(obs, goal_label).score;
    builder.update(obs, det.detections, goal_score,
                   o.vlm_checked ? perception::scoreDetectedLabels(vlm, obs, det.detections,
                                                                   core::objectLabels().size(),
                                                                   goal_label, goal_score)
                                 : std::vector<double>{});

    if (step >= 15 && step % o.every == 0) {
      prediction::TpmSample s;
      const Eigen::Vector2d agent_map = obs.gps_m;
      s.input = prediction::encodeMaps(builder.maps(), agent_map, o.input);
      s.house_seed = static_cast<std::uint32_t>(house_seed);
      const sim::GeodesicField from_agent(grid, {pose.position_m});
      std::array<double, core::kNumGoalCategories> best;
      best.fill(sim::GeodesicField::kUnreachable);
      for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const int label = core::labelId(scene.objects[i].category).value_or(-1);
        if (!core::isGoalCategory(label)) continue;
        for (const auto& vp : view_points[i]) {
          const auto d = from_agent.at(vp);
          if (d && *d < best[label]) {
            best[label] = *d;
            s.target_offset_m[label] =
                (to_map(scene.objects[i].position.head<2>()) - agent_map).cast<float>();
            s.present[label] = 1;
          }
        }
      }
      // Baselines (b) and (c) from the agent's own frontier map.
      double nearest = 1e18;
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      int n = 0;
      for (const auto& f : builder.frontiers()) {
        for (const auto& cell : f.cells) {
          const Eigen::Vector2d p = builder.maps().geometry.position(cell) - agent_map;
          sum += p;
          ++n;
          if (p.squaredNorm() < nearest) {
            nearest = p.squaredNorm();
            s.nearest_frontier_m = p.cast<float>();
          }
        }
      }
      if (n > 0) {
        s.has_frontier = 1;
        s.frontier_centroid_m = (sum / n).cast<float>();
      }
      samples.push_back(std::move(s));
    }

    // Walk: a new random goal when reached, stuck or after 80 steps.
    if (!goal_field || goal_steps > 80 || goal_field->at(pose.position_m).value_or(0.0) < 0.4) {
      goal_field =
          std::make_unique<sim::GeodesicField>(grid, std::vector<Eigen::Vector2d>{random_cell()});
      goal_steps = 0;
      visits.clear();
    }
    ++goal_steps;
    auto key = [](const Eigen::Vector2d& p) {
      return std::make_pair(std::lround(p.x() / 0.05), std::lround(p.y() / 0.05));
    };
    ++visits[key(pose.position_m)];
    int best_k = 0;
    double best_v = 1e18;
    for (int k = -5; k <= 6; ++k) {
      const double yaw = pose.yaw_rad + k * M_PI / 6.0;
      const Eigen::Vector2d q =
          pose.position_m + 0.25 * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
      if (!world.bodyFits(q)) continue;
      const auto it = visits.find(key(q));
      const double v = goal_field->at(q).value_or(1e9) +
                       0.3 * (it == visits.end() ? 0 : it->second) + 1e-3 * std::abs(k);
      if (v < best_v) {
        best_v = v;
        best_k = k;
      }
    }
    body.apply(best_k == 0 ? core::Action::kMoveForward
                           : (best_k > 0 ? core::Action::kTurnLeft : core::Action::kTurnRight));
  }
  return samples;
}

cv::Mat lossCurve(const std::vector<prediction::EpochLog>& log) {
  const int w = 640, h = 400, pad = 50;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  double hi = 0.0;
  for (const auto& e : log) hi = std::max({hi, e.train_loss, e.val_loss});
  auto pt = [&](int i, double v) {
    const double x = log.size() > 1 ? static_cast<double>(i) / (log.size() - 1) : 0.0;
    return cv::Point(pad + static_cast<int>(x * (w - 2 * pad)),
                     h - pad - static_cast<int>(v / hi * (h - 2 * pad)));
  };
  cv::rectangle(img, {pad, pad}, {w - pad, h - pad}, {0, 0, 0}, 1);
  for (std::size_t i = 1; i < log.size(); ++i) {
    cv::line(img, pt(i - 1, log[i - 1].train_loss), pt(i, log[i].train_loss), {200, 80, 30}, 2,
             cv::LINE_AA);
    cv::line(img, pt(i - 1, log[i - 1].val_loss), pt(i, log[i].val_loss), {30, 30, 220}, 2,
             cv::LINE_AA);
  }
  cv::putText(img, "TPM loss per epoch (blue: train, red: validation)", {pad, 30},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(img, "max " + std::to_string(hi), {pad + 5, pad + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              {0, 0, 0}, 1, cv::LINE_AA);
  return img;
}

}  // namespace

void addTpmCommands(CLI::App& app, Action& action) {
  CLI::App* tpm = app.add_subcommand("tpm", "Target Prediction Module: make-data, train, evaluate");
  tpm->require_subcommand(1);

  auto d = std::make_shared<DataOptions>();
  CLI::App* make = tpm->add_subcommand(
      "make-data", "Map snapshots and nearest-target labels from exploring walks");
  make->add_option("--split", d->split,
                   "Houses of this split (default train; train_hard for the hard benchmark)");
  make->add_option("--runs", d->runs, "Walks per house (default 1)");
  make->add_option("--steps", d->steps, "Steps per walk (default 400)");
  make->add_option("--every", d->every, "Snapshot every N steps (default 8)");
  make->add_option("--houses", d->houses, "Use only the first N houses of the split");
  make->add_option("--skip", d->skip,
                   "Leave out the split's first N houses (e.g. train_hard --skip 11: not the "
                   "dev_hard houses)");
  make->add_option("--shard", d->shard,
                   "Only shard K of N (K/N) of the walks, chosen by \"house seed:walk\" id; "
                   "train on all shards' files together");
  make->add_option("--crop-cells", d->input.crop_cells, "TPM crop side in cells (default 64)");
  make->add_option("--cell-size", d->input.cell_size_m, "TPM cell size [m] (default 0.4)");
  make->add_option("--jobs", d->jobs,
                   "Worker threads (default 2; output is identical for any value)");
  make->add_option("--seed", d->seed, "Walk seed (default 11)");
  make->add_option("--detector", d->detector,
                   "Simulated detector preset: default, clean or realistic (default: the "
                   "split's, realistic on the hard splits)");
  make->add_flag("--vlm-checked", d->vlm_checked,
                 "Weigh each label's cells by the VLM's mean score for it (the agent's "
                 "map.vlm_checked_semantics)");
  make->add_option("--vlm-check-min-score", d->vlm_check_min_score,
                   "With --vlm-checked: cells whose mean VLM score is below this read as "
                   "unlabelled (default 0: confidence times the mean; map.vlm_check_min_score)");
  make->add_option("--out", d->out, "Sample file")->required();
  make->callback([d, &action] {
    action = [d] {
      const eval::SplitSpec split = eval::splitSpec(d->split);
      if (d->runs < 1 || d->steps < 20 || d->every < 1 || d->jobs < 1 || d->skip < 0) {
        throw core::InputError("--runs/--steps/--every/--jobs/--skip", "",
                               "expected positive values (steps >= 20, skip >= 0)");
      }
      if (!prediction::TpmInputConfig::validCrop(d->input.crop_cells))
        throw core::InputError("--crop-cells", "", prediction::TpmInputConfig::kCropRule);
      if (!d->detector.empty()) perception::detectorPreset(d->detector, "--detector");
      if (!(d->vlm_check_min_score >= 0.0 && d->vlm_check_min_score < 1.0))
        throw core::InputError("--vlm-check-min-score", "", "expected a score in [0, 1)");
      if (!(d->input.cell_size_m >= 0.05 && d->input.cell_size_m <= 2.0))
        throw core::InputError("--cell-size", "", "expected 0.05..2 m");
      const int count = static_cast<int>(split.house_seeds.size());
      if (d->skip >= count)
        throw core::InputError("--skip", "",
                               "leaves none of the split's " + std::to_string(count) + " houses");
      const int last = d->houses > 0 ? std::min(count, d->skip + d->houses) : count;
      const eval::Shard shard = d->shard.empty() ? eval::Shard{} : eval::parseShard(d->shard);
      std::vector<std::pair<std::size_t, int>> work;
      for (int h = d->skip; h < last; ++h) {
        for (int r = 0; r < d->runs; ++r) {
          const std::string id = std::to_string(split.house_seeds[h]) + ":" + std::to_string(r);
          if (eval::inShard(id, shard)) work.emplace_back(static_cast<std::size_t>(h), r);
        }
      }
      std::vector<std::vector<prediction::TpmSample>> parts(work.size());
      std::atomic<std::size_t> next{0};
      std::mutex print;
      std::atomic<int> done{0};
      auto worker = [&] {
        for (std::size_t i = next++; i < work.size(); i = next++) {
          parts[i] = collectHouse(split, work[i].first, work[i].second, *d);
          std::lock_guard<std::mutex> lock(print);
          std::cerr << "\rtpm make-data: " << ++done << "/" << work.size() << " walks"
                    << std::flush;
        }
      };
      std::vector<std::thread> threads;
      for (int j = 1; j < d->jobs; ++j) threads.emplace_back(worker);
      worker();
      for (auto& t : threads) t.join();
      std::cerr << "\n";
      std::vector<prediction::TpmSample> all;
      for (auto& p : parts)
        all.insert(all.end(), std::make_move_iterator(p.begin()), std::make_move_iterator(p.end()));
      prediction::writeSamples(all, d->input, d->out);
      std::cout << "wrote " << d->out << ": " << all.size() << " snapshots from " << work.size()
                << " walks in " << last - d->skip << " " << d->split << " houses"
                << (shard.sharded() ? " (shard " + shard.text() + ")" : "") << "\n";
      return 0;
    };
  });

  struct TrainOptions {
    std::vector<std::string> data;
    std::string val, out;
    prediction::TpmTrainConfig config;
  };
  auto t = std::make_shared<TrainOptions>();
  CLI::App* train = tpm->add_subcommand(
      "train", "Train the TPM on CPU (Adam); checkpoint, manifest, loss CSV/PNG");
  train->add_option("--data", t->data, "Training sample files (one or more)")->required();
  train->add_option("--val", t->val, "Validation samples")->required();
  train->add_option("--epochs", t->config.epochs, "Epochs (default 12)");
  train->add_option("--batch-size", t->config.batch_size, "Batch size (default 64)");
  train->add_option("--lr", t->config.learning_rate, "Adam learning rate (default 2e-3)");
  train->add_option("--seed", t->config.seed, "Seed (default 1)");
  train->add_option("--threads", t->config.threads, "Torch threads (default 2)");
  train->add_option("--max-batches", t->config.max_batches, "Stop after N batches (smoke tests)");
  train->add_option("--out", t->out, "Output folder (tpm.pt, manifest.json, loss.csv, loss.png)")
      ->required();
  train->callback([t, &action] {
    action = [t] {
      if (t->config.epochs < 1 || t->config.batch_size < 1)
        throw core::InputError("--epochs/--batch-size", "", "expected positive integers");
      // The encoding is the data's: every file must have been made for the same one.
      const prediction::TpmInputConfig input = prediction::readSampleInput(t->data.front());
      std::vector<prediction::TpmSample> train_samples;
      for (const auto& file : t->data) {
        auto part = prediction::readSamples(file, input);
        train_samples.insert(train_samples.end(), std::make_move_iterator(part.begin()),
                             std::make_move_iterator(part.end()));
      }
      const auto val_samples = prediction::readSamples(t->val, input);
      fs::create_directories(t->out);
      const auto t0 = std::chrono::steady_clock::now();
      std::string csv = "epoch,train_loss,val_loss,val_median_error_m,seconds\n";
      const auto log = prediction::trainTpm(
          train_samples, val_samples, input, t->config, (fs::path(t->out) / "tpm.pt").string(),
          [&](const prediction::EpochLog& e) {
            std::cerr << "epoch " << e.epoch << ": train " << e.train_loss << " val " << e.val_loss
                      << " median error " << e.val_median_error_m << " m (" << e.seconds << " s)\n";
          });
      for (const auto& e : log) {
        csv += std::to_string(e.epoch) + "," + std::to_string(e.train_loss) + "," +
               std::to_string(e.val_loss) + "," + std::to_string(e.val_median_error_m) + "," +
               std::to_string(e.seconds) + "\n";
      }
      core::writeFileAtomic((fs::path(t->out) / "loss.csv").string(), csv);
      sim::writePng(lossCurve(log), (fs::path(t->out) / "loss.png").string());
      const auto means = prediction::meanOffsets(train_samples);
      nlohmann::json m;
      m["data"] = t->data;
      m["val"] = t->val;
      m["train_samples"] = train_samples.size();
      m["val_samples"] = val_samples.size();
      m["epochs"] = log.size();
      m["batch_size"] = t->config.batch_size;
      m["learning_rate"] = t->config.learning_rate;
      m["seed"] = t->config.seed;
      m["final_train_loss"] = log.back().train_loss;
      m["final_val_loss"] = log.back().val_loss;
      m["final_val_median_error_m"] = log.back().val_median_error_m;
      m["train_minutes"] =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 60.0;
      m["input"] = {{"crop_cells", input.crop_cells},
                    {"cell_size_m", input.cell_size_m},
                    {"channels", prediction::TpmInputConfig::channels()}};
      nlohmann::json offs = nlohmann::json::object();
      for (int k = 0; k < core::kNumGoalCategories; ++k)
        offs[core::goalCategories()[k]] = {means[k].x(), means[k].y()};
      m["train_mean_offset_m"] = offs;
      core::writeFileAtomic((fs::path(t->out) / "manifest.json").string(), m.dump(2) + "\n");
      std::cout << "wrote " << t->out << "/tpm.pt: " << log.size() << " epochs, val median error "
                << log.back().val_median_error_m << " m\n";
      return 0;
    };
  });

  struct EvalOptions {
    std::string data, checkpoint = defaultTpmCheckpoint(), out;
  };
  auto e = std::make_shared<EvalOptions>();
  CLI::App* ev =
      tpm->add_subcommand("evaluate", "Distance errors of the TPM and baselines on snapshots");
  ev->add_option("--data", e->data, "Samples (val houses)")->required();
  ev->add_option("--checkpoint", e->checkpoint, "Checkpoint (default models/tpm/tpm.pt)");
  ev->add_option("--out", e->out, "Also write the JSON here");
  ev->callback([e, &action] {
    action = [e] {
      const prediction::TargetPredictor predictor(e->checkpoint, 2);
      const auto samples = prediction::readSamples(e->data, predictor.inputConfig());
      const std::string manifest_path =
          (fs::path(e->checkpoint).parent_path() / "manifest.json").string();
      const auto manifest = core::readJsonFile(manifest_path);
      std::array<Eigen::Vector2f, core::kNumGoalCategories> means;
      const core::JsonReader offsets(manifest, manifest_path, "");
      for (int k = 0; k < core::kNumGoalCategories; ++k) {
        const auto v = offsets.field("train_mean_offset_m").field(core::goalCategories()[k]).vec2();
        means[k] = v.cast<float>();
      }
      auto j = prediction::evaluateTpm(predictor, samples, means);
      j["checkpoint"] = e->checkpoint;
      j["data"] = e->data;
      emitJson(j, e->out);
      return 0;
    };
  });
}

void addTpmBench(CLI::App& bench, Action& action) {
  auto checkpoint = std::make_shared<std::string>(defaultTpmCheckpoint());
  auto frames = std::make_shared<int>(200);
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = bench.add_subcommand(
      "tpm", "TPM inference time for one map crop (encode + network), one core");
  cmd->add_option("--checkpoint", *checkpoint, "Checkpoint (default models/tpm/tpm.pt)");
  cmd->add_option("--frames", *frames, "Timed predictions (default 200)");
  cmd->add_option("--out", *out, "Also write the JSON here");
  cmd->callback([checkpoint, frames, out, &action] {
    action = [checkpoint, frames, out] {
      emitJson(tpmBench(*checkpoint, *frames), *out);
      return 0;
    };
  });
}

nlohmann::json tpmBench(const std::string& checkpoint, int frames) {
  if (frames < 1) throw core::InputError("--frames", "", "expected a positive integer");
  const prediction::TargetPredictor predictor(checkpoint, 1);
  // Maps from a short walk of house 1, so the crop holds real content.
  const sim::Scene scene = sim::generateHouse(1, {});
  const sim::Renderer renderer(scene, {});
  mapping::FusionMapBuilder builder;
  builder.reset(0);
  core::Pose2 pose;
  pose.position_m = {18.4, 8.0};
  sim::RenderedFrame f;
  for (int k = 0; k < 12; ++k) {
    pose.yaw_rad = k * M_PI / 6;
    renderer.render(pose, f);
    core::Observation obs;
    obs.depth = f.depth;
    obs.compass_rad = pose.yaw_rad;
    obs.step = k;
    builder.update(obs, {}, 0.5);
  }
  std::vector<double> encode_ms, total_ms;
  for (int i = 0; i < frames; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto input = prediction::encodeMaps(builder.maps(), {0.0, 0.0}, predictor.inputConfig());
    const auto t1 = std::chrono::steady_clock::now();
    const auto offsets = predictor.predictOffsets(input);
    const auto t2 = std::chrono::steady_clock::now();
    if (!std::isfinite(offsets[0].x())) throw std::runtime_error("non-finite prediction");
    encode_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    total_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t0).count());
  }
  const auto q = [](const std::vector<double>& v, double p) { return core::quantile(v, p); };
  nlohmann::json j;
  j["frames"] = frames;
  j["threads"] = 1;
  j["tpm_inference_ms_median"] = q(total_ms, 0.5);
  j["tpm_inference_ms_p90"] = q(total_ms, 0.9);
  j["encode_ms_median"] = q(encode_ms, 0.5);
  return j;
}

}  // namespace sonar::apps
