// The `realistic` simulated detector on small constructed frames whose instances are known.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>

#include "sonar/core/categories.hpp"
#include "sonar/perception/simulated_detector.hpp"
#include "test_util.hpp"

namespace sonar::perception {
namespace {

constexpr int kW = 320, kH = 240;

/// Pixels of one instance: a box, minus nothing (later blocks are drawn over earlier ones).
struct Block {
  int id;
  std::string label;
  core::BoxPx box;
};

core::Observation frame(const std::vector<Block>& blocks, int step = 0, float depth_m = 1.5f) {
  core::Observation obs;
  obs.step = step;
  obs.depth = core::ImageF32(kW, kH, 1, depth_m);
  obs.ground_truth.object_id = core::ImageI32(kW, kH, 1, -1);
  obs.ground_truth.object_label = core::ImageI32(kW, kH, 1, -1);
  obs.ground_truth.room_id = core::ImageI32(kW, kH, 1, -1);
  obs.ground_truth.room_type = core::ImageI32(kW, kH, 1, -1);
  for (const auto& b : blocks) {
    const int label = b.label.empty() ? -1 : *core::labelId(b.label);
    for (int r = b.box.y0; r < b.box.y1; ++r) {
      for (int c = b.box.x0; c < b.box.x1; ++c) {
        obs.ground_truth.object_id.at(r, c) = b.id;
        obs.ground_truth.object_label.at(r, c) = label;
      }
    }
  }
  return obs;
}

/// The instance most of the detection's mask lies on (-1: the background).
int instanceUnder(const core::Detection& d, const core::Observation& obs) {
  std::map<int, int> under;
  for (int r = d.box.y0; r < d.box.y1; ++r) {
    for (int c = d.box.x0; c < d.box.x1; ++c) {
      if (d.covers(r, c)) ++under[obs.ground_truth.object_id.at(r, c)];
    }
  }
  int best = -1, most = 0;
  for (const auto& [id, n] : under) {
    if (n > most) {
      most = n;
      best = id;
    }
  }
  return best;
}

double normalTail(double x, double mean, double sd) {
  return 0.5 * std::erfc((x - mean) / (sd * std::sqrt(2.0)));
}

/// Share of `episodes` seeds in which instance `id` of `blocks` is reported with its own label.
double recall(const std::vector<Block>& blocks, int id, int episodes, std::uint64_t base) {
  SimulatedDetector detector(detectorPreset("realistic"));
  const core::Observation obs = frame(blocks);
  const int label = *core::labelId(blocks.front().label);
  int found = 0;
  for (int e = 0; e < episodes; ++e) {
    detector.reset(base + e);
    for (const auto& d : detector.detect(obs, core::allLabelIds()).detections) {
      if (d.label == label && instanceUnder(d, obs) == id) {
        ++found;
        break;
      }
    }
  }
  return static_cast<double>(found) / episodes;
}

TEST(RealisticDetector, NameAndPresetErrors) {
  EXPECT_EQ(SimulatedDetector(detectorPreset("realistic")).name(), "simulated-realistic");
  EXPECT_EQ(SimulatedDetector(detectorPreset("default")).name(), "simulated-default");
  EXPECT_EQ(test::errorOf([] { detectorPreset("bogus", "--detector"); }),
            "--detector: expected clean, default or realistic, got 'bogus'");
}

TEST(RealisticDetector, HallucinatesAbsentCategoriesAtTheConfiguredRate) {
  const std::uint64_t base = test::testSeed(100);
  SCOPED_TRACE("seed " + std::to_string(base));
  const SimulatedDetectorConfig config = detectorPreset("realistic");
  const RealisticDetectorConfig& m = config.realistic_model;
  // An empty frame (walls and floor only): every goal category is absent and only background
  // hallucinations fire, one draw per (frame, label).
  double expected = 0.0;
  for (int g = 0; g < core::kNumGoalCategories; ++g) {
    const auto it = m.difficulty.find(core::goalCategories()[g]);
    const double weight = it == m.difficulty.end() ? 1.0 : it->second.hallucination_weight;
    expected += m.background_hallucination_probability * weight *
                normalTail(std::max(0.4, m.report_threshold), m.hallucination_confidence_mean,
                           m.hallucination_confidence_sd);
  }
  expected /= core::kNumGoalCategories;
  ASSERT_GT(expected, 0.005);  // the preset does hallucinate
  SimulatedDetector detector(config);
  const core::Observation empty = frame({});
  const int frames = 3000;
  long confident = 0;
  for (int f = 0; f < frames; ++f) {
    detector.reset(base + f);
    std::set<int> fired;
    for (const auto& d : detector.detect(empty, core::allLabelIds()).detections) {
      if (core::isGoalCategory(d.label) && d.confidence >= 0.4) fired.insert(d.label);
    }
    confident += static_cast<long>(fired.size());
  }
  const double pairs = static_cast<double>(frames) * core::kNumGoalCategories;
  const double rate = confident / pairs;
  EXPECT_NEAR(rate, expected, 4.0 * std::sqrt(expected * (1 - expected) / pairs) + 1e-4);

  // A frame of non-goal furniture: the objects themselves are also "seen as" goal categories,
  // so absent categories fire more often, and at confidences overlapping true detections'.
  std::vector<Block> furniture;
  const std::vector<std::string> kinds = {"door", "window",   "lamp",     "shelf",
                                          "desk", "wardrobe", "appliance"};
  for (int k = 0; k < static_cast<int>(kinds.size()); ++k)
    furniture.push_back({k + 1, kinds[k], {10 + 44 * k, 60, 48 + 44 * k, 140}});
  const core::Observation busy = frame(furniture);
  long busy_confident = 0, high = 0, fp = 0;
  for (int f = 0; f < frames; ++f) {
    detector.reset(base + f);
    std::set<int> fired;
    for (const auto& d : detector.detect(busy, core::allLabelIds()).detections) {
      if (!core::isGoalCategory(d.label) || d.confidence < 0.4) continue;
      fired.insert(d.label);
      ++fp;
      high += d.confidence >= 0.6;
    }
    busy_confident += static_cast<long>(fired.size());
  }
  EXPECT_GT(busy_confident / pairs, 2.0 * rate);
  ASSERT_GT(fp, 0);
  EXPECT_GT(static_cast<double>(high) / fp, 0.1) << "false positives are not a low band";
}

TEST(RealisticDetector, ConfusionRateFollowsTheConfig) {
  // A whole, near, large chair seen perfectly (every geometric factor 1) and an alias that is
  // always reported at 0.7: the share of episodes where the chair is read as another label is
  // alias_probability · confusion_scale(chair), a look-alike in alias_lookalike_share of them.
  const std::uint64_t base = test::testSeed(200);
  SCOPED_TRACE("seed " + std::to_string(base));
  SimulatedDetectorConfig config = detectorPreset("realistic");
  RealisticDetectorConfig& m = config.realistic_model;
  m.area_half_share = 0.0;
  m.p_max = 1.0;
  m.difficulty["chair"].recall_scale = 1.0;
  m.confidence_sd = 0.0;
  m.instance_recall_spread = 0.0;
  m.alias_report_probability = 1.0;
  m.alias_replace_probability = 1.0;
  m.alias_confidence_mean = 0.7;
  m.alias_confidence_instance_sd = 0.0;
  m.alias_confidence_frame_sd = 0.0;
  m.frame_confusion_probability = 0.0;
  m.background_hallucination_probability = 0.0;
  SimulatedDetector detector(config);
  const core::Observation obs = frame({{1, "chair", {130, 90, 190, 150}}}, 0, 1.0f);
  const int chair = *core::labelId("chair");
  const std::set<int> lookalikes = {*core::labelId("stool"), *core::labelId("seating")};
  const int episodes = 4000;
  int confused = 0, lookalike = 0;
  for (int e = 0; e < episodes; ++e) {
    detector.reset(base + e);
    const auto dets = detector.detect(obs, core::allLabelIds()).detections;
    ASSERT_EQ(dets.size(), 1u);  // the chair, under one label or the other
    if (dets[0].label == chair) continue;
    EXPECT_DOUBLE_EQ(dets[0].confidence, 0.7);
    ++confused;
    lookalike += lookalikes.count(dets[0].label) > 0;
  }
  const double p = m.alias_probability * m.difficulty.at("chair").confusion_scale;
  EXPECT_NEAR(static_cast<double>(confused) / episodes, p, 4.0 * std::sqrt(p * (1 - p) / episodes));
  ASSERT_GT(confused, 100);
  // A look-alike by the table, or a goal category drawn by hallucination weight that happens to
  // be one of them.
  double others = 0.0, lookalike_weight = 0.0;
  for (int g = 0; g < core::kNumGoalCategories; ++g) {
    if (g == chair) continue;
    const double w = m.difficulty.at(core::goalCategories()[g]).hallucination_weight;
    others += w;
    if (lookalikes.count(g)) lookalike_weight += w;
  }
  const double q =
      m.alias_lookalike_share + (1.0 - m.alias_lookalike_share) * lookalike_weight / others;
  EXPECT_NEAR(static_cast<double>(lookalike) / confused, q,
              4.0 * std::sqrt(q * (1 - q) / confused));
  // An alias that does not take the true label's place: the same episodes report both.
  m.alias_replace_probability = 0.0;
  SimulatedDetector both(config);
  int twice = 0;
  for (int e = 0; e < episodes; ++e) {
    both.reset(base + e);
    twice += both.detect(obs, core::allLabelIds()).detections.size() == 2;
  }
  EXPECT_EQ(twice, confused);
}

TEST(RealisticDetector, AConfusedInstanceKeepsItsLabelThroughAnEpisode) {
  const std::uint64_t base = test::testSeed(300);
  SCOPED_TRACE("seed " + std::to_string(base));
  std::vector<Block> chairs;
  for (int k = 0; k < 12; ++k) {
    const int x = 20 + 75 * (k % 4), y = 15 + 75 * (k / 4);
    chairs.push_back({k + 1, "chair", {x, y, x + 45, y + 45}});
  }
  const int chair = *core::labelId("chair");
  SimulatedDetector detector(detectorPreset("realistic"));
  const int episodes = 40, steps = 10;
  long wrong = 0, modal = 0, high = 0;
  std::vector<std::set<int>> confused_by_episode(episodes);  // instances mostly seen wrongly
  for (int e = 0; e < episodes; ++e) {
    detector.reset(base + e);
    std::map<int, std::map<int, int>> wrong_labels;  // instance -> label -> frames
    for (int s = 0; s < steps; ++s) {
      const core::Observation obs = frame(chairs, s);
      for (const auto& d : detector.detect(obs, core::allLabelIds()).detections) {
        const int id = instanceUnder(d, obs);
        if (id < 0 || d.label == chair) continue;
        ++wrong_labels[id][d.label];
        high += d.confidence >= 0.5;
      }
    }
    for (const auto& [id, counts] : wrong_labels) {
      int total = 0, most = 0;
      for (const auto& [label, n] : counts) {
        total += n;
        most = std::max(most, n);
      }
      if (total < 3) continue;  // occasional per-frame confusions
      wrong += total;
      modal += most;
      if (most >= steps / 2) confused_by_episode[e].insert(id);
    }
  }
  ASSERT_GT(wrong, 50);
  // The same wrong label in (nearly) every frame it is wrong ...
  EXPECT_GT(static_cast<double>(modal) / wrong, 0.85);
  // ... often confidently (alias levels ~ N(0.52, 0.1)) ...
  EXPECT_GT(static_cast<double>(high) / wrong, 0.4);
  // ... and another episode seed confuses other instances.
  int differ = 0, with_confusion = 0;
  for (int e = 0; e + 1 < episodes; ++e) {
    differ += confused_by_episode[e] != confused_by_episode[e + 1];
    with_confusion += !confused_by_episode[e].empty();
  }
  EXPECT_GT(with_confusion, episodes / 2);
  EXPECT_GE(differ, episodes - 5);
}

TEST(RealisticDetector, RecallFallsWithTruncationOcclusionAndCategoryDifficulty) {
  const std::uint64_t base = test::testSeed(400);
  SCOPED_TRACE("seed " + std::to_string(base));
  const int n = 1000;
  const double whole = recall({{1, "chair", {130, 90, 190, 150}}}, 1, n, base);
  // A lamp standing in front splits the chair in two 20-px-wide halves.
  const double split =
      recall({{1, "chair", {130, 90, 190, 150}}, {2, "lamp", {150, 80, 170, 160}}}, 1, n, base);
  EXPECT_GT(whole, split + 0.1) << whole << " vs " << split;
  // The same 12 x 60 sliver inside the image and cut by its left border.
  const double inside = recall({{1, "chair", {154, 90, 166, 150}}}, 1, n, base);
  const double border = recall({{1, "chair", {0, 90, 12, 150}}}, 1, n, base);
  EXPECT_GT(inside, border + 0.1) << inside << " vs " << border;
  EXPECT_GT(whole, inside);  // smaller, fewer detections
  // The same area (900 px) as a solid square and as a thin L (the rest of its box hidden).
  const double solid = recall({{1, "chair", {145, 105, 175, 135}}}, 1, n, base);
  const double ell =
      recall({{1, "chair", {130, 90, 190, 150}}, {-1, "", {138, 90, 190, 142}}}, 1, n, base);
  EXPECT_GT(solid, ell + 0.07) << solid << " vs " << ell;
  // Same pixels, different category: a bed is found far more often than a towel.
  const double bed = recall({{1, "bed", {130, 90, 190, 150}}}, 1, n, base);
  const double towel = recall({{1, "towel", {130, 90, 190, 150}}}, 1, n, base);
  EXPECT_GT(bed, towel + 0.25) << bed << " vs " << towel;
}

TEST(RealisticDetector, DeterministicAndOneObjectNeverShiftsAnother) {
  SimulatedDetector a(detectorPreset("realistic")), b(detectorPreset("realistic"));
  const std::vector<Block> one = {{1, "sofa", {40, 60, 160, 160}}};
  std::vector<Block> two = one;
  two.push_back({2, "plant", {220, 40, 280, 200}});
  auto of = [](const std::vector<core::Detection>& dets, const core::Observation& obs) {
    std::vector<std::tuple<int, double, int, int, int, int>> out;
    for (const auto& d : dets) {
      if (instanceUnder(d, obs) == 1)
        out.emplace_back(d.label, d.confidence, d.box.x0, d.box.y0, d.box.x1, d.box.y1);
    }
    return out;
  };
  int differs_by_step = 0, reported = 0;
  for (int s = 0; s < 50; ++s) {
    a.reset(7);
    b.reset(7);
    const core::Observation f1 = frame(one, s), f2 = frame(two, s);
    const auto r1 = of(a.detect(f1, core::allLabelIds()).detections, f1);
    EXPECT_EQ(r1, of(b.detect(f1, core::allLabelIds()).detections, f1));
    // Another object in view changes nothing about the sofa's detection.
    EXPECT_EQ(r1, of(b.detect(f2, core::allLabelIds()).detections, f2)) << s;
    const core::Observation next = frame(one, s + 1);
    differs_by_step += r1 != of(a.detect(next, core::allLabelIds()).detections, next);
    reported += !r1.empty();
  }
  EXPECT_GT(reported, 25);
  EXPECT_GT(differs_by_step, 25);  // frames of one episode are not copies of each other
}

}  // namespace
}  // namespace sonar::perception
