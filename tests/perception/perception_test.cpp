#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "sonar/core/categories.hpp"
#include "sonar/core/rng.hpp"
#include "sonar/perception/simulated_detector.hpp"
#include "sonar/perception/simulated_vlm.hpp"
#include "sonar/sim/house_generator.hpp"
#include "sonar/sim/house_priors.hpp"
#include "sonar/sim/navigability.hpp"
#include "sonar/sim/renderer.hpp"
#include "test_util.hpp"

namespace sonar::perception {
namespace {

core::Observation render(const sim::Scene& scene, const core::Pose2& pose, int step = 0) {
  const sim::Renderer renderer(scene, {});
  return sim::observationFromFrame(renderer.render(pose), step);
}

// Poses in house 1 that look at furniture (fixed for the tests).
std::vector<core::Pose2> poses() {
  std::vector<core::Pose2> out;
  for (const auto& [x, y, yaw] : std::vector<std::tuple<double, double, double>>{{18.4, 8.0, 3.5},
                                                                                 {18.0, 2.0, 1.05},
                                                                                 {11.5, 6.0, 1.9},
                                                                                 {5.0, 3.0, -1.75},
                                                                                 {9.0, 4.5, 0.0}}) {
    core::Pose2 p;
    p.position_m = {x, y};
    p.yaw_rad = yaw;
    out.push_back(p);
  }
  return out;
}

const sim::Scene& house() {
  static const sim::Scene kHouse = sim::generateHouse(1, {});
  return kHouse;
}

RelatednessTable table() {
  return RelatednessTable::fromLabelGivenRoom(sim::labelGivenRoomType(sim::defaultHousePriors()));
}

TEST(SimulatedDetector, CleanPresetIsExactlyTheGroundTruth) {
  SimulatedDetector detector(detectorPreset("clean"));
  for (const auto& pose : poses()) {
    const core::Observation obs = render(house(), pose);
    const auto result = detector.detect(obs, core::allLabelIds());
    std::map<int, int> pixels;  // object id -> pixels
    for (int id : obs.ground_truth.object_id.data) {
      if (id >= 0) ++pixels[id];
    }
    ASSERT_EQ(result.detections.size(), pixels.size());
    for (const auto& d : result.detections) {
      EXPECT_EQ(d.confidence, 1.0);
      // The mask is exactly one instance's pixels, with its label.
      int id = -1, covered = 0;
      for (int r = d.box.y0; r < d.box.y1; ++r) {
        for (int c = d.box.x0; c < d.box.x1; ++c) {
          if (!d.covers(r, c)) continue;
          ++covered;
          const int here = obs.ground_truth.object_id.at(r, c);
          if (id < 0) id = here;
          ASSERT_EQ(here, id);
          ASSERT_EQ(obs.ground_truth.object_label.at(r, c), d.label);
        }
      }
      EXPECT_EQ(covered, pixels.at(id));
    }
  }
}

TEST(SimulatedDetector, NeverReportsAnObjectWithoutALabel) {
  // Every object of house 1 as an unlabelled `other` obstacle (as imported houses have them):
  // seen by the camera, never detected.
  sim::Scene scene = house();
  for (auto& o : scene.objects) o.category = std::string(core::kUnlabelledCategory);
  SimulatedDetector clean(detectorPreset("clean")), noisy(detectorPreset("default"));
  noisy.reset(3);
  for (const auto& pose : poses()) {
    const core::Observation obs = render(scene, pose);
    int object_pixels = 0;
    for (int id : obs.ground_truth.object_id.data) object_pixels += id >= 0;
    ASSERT_GT(object_pixels, 0);
    EXPECT_TRUE(clean.detect(obs, core::allLabelIds()).detections.empty());
    for (const auto& d : noisy.detect(obs, core::allLabelIds()).detections) {
      EXPECT_GE(d.label, 0);  // only hallucinations, each with a real label
      EXPECT_LT(d.label, static_cast<int>(core::objectLabels().size()));
    }
  }
}

TEST(SimulatedDetector, DefaultPresetIsSeededAndOnlyReportsPrompts) {
  SimulatedDetector a(detectorPreset("default")), b(detectorPreset("default"));
  const core::Observation obs = render(house(), poses()[0], 7);
  a.reset(11);
  b.reset(11);
  const std::vector<int> prompts = {*core::labelId("sofa"), *core::labelId("cushion"),
                                    *core::labelId("table"), *core::labelId("picture"),
                                    *core::labelId("plant")};
  const auto ra = a.detect(obs, prompts), rb = b.detect(obs, prompts);
  ASSERT_EQ(ra.detections.size(), rb.detections.size());
  for (std::size_t i = 0; i < ra.detections.size(); ++i) {
    EXPECT_EQ(ra.detections[i].label, rb.detections[i].label);
    EXPECT_EQ(ra.detections[i].confidence, rb.detections[i].confidence);
    EXPECT_EQ(ra.detections[i].mask.data, rb.detections[i].mask.data);
  }
  for (const auto& d : ra.detections)
    EXPECT_TRUE(std::count(prompts.begin(), prompts.end(), d.label));
  b.reset(12);
  const auto rc = b.detect(obs, prompts);
  bool differs = rc.detections.size() != ra.detections.size();
  for (std::size_t i = 0; !differs && i < ra.detections.size(); ++i) {
    differs = ra.detections[i].confidence != rc.detections[i].confidence;
  }
  EXPECT_TRUE(differs);
}

TEST(SimulatedDetector, MasksBleedOntoTheBackgroundButMostlyCoverTheObject) {
  SimulatedDetector detector(detectorPreset("default"));
  detector.reset(3);
  int bled = 0, total = 0;
  double inside_share = 0.0;
  int step = 0;
  for (const auto& pose : poses()) {
    const core::Observation obs = render(house(), pose, step++);
    for (const auto& d : detector.detect(obs, core::allLabelIds()).detections) {
      std::map<int, int> under;
      int area = 0;
      for (int r = d.box.y0; r < d.box.y1; ++r) {
        for (int c = d.box.x0; c < d.box.x1; ++c) {
          if (d.covers(r, c)) {
            ++under[obs.ground_truth.object_id.at(r, c)];
            ++area;
          }
        }
      }
      int most = 0;
      for (const auto& [id, n] : under) {
        if (id >= 0) most = std::max(most, n);
      }
      if (most == 0) continue;  // a hallucination
      ++total;
      bled += most < area;
      inside_share += static_cast<double>(most) / area;
    }
  }
  ASSERT_GT(total, 5);
  EXPECT_GT(bled, total / 2);
  EXPECT_GT(inside_share / total, 0.6);
}

TEST(SimulatedDetector, DefaultPresetOutputIsPinned) {
  // Every number the project reports was measured with `default`: its output on five frames of
  // house 1 (40 sets of draws each) is pinned (values from the preset as of docs/perception.md's
  // measurements; a change of any default number or draw changes them). Update only on purpose,
  // with the docs.
  SimulatedDetector detector(detectorPreset("default"));
  detector.reset(3);
  long count = 0, area = 0, coords = 0;
  double confidence = 0.0;
  for (const auto& pose : poses()) {
    core::Observation obs = render(house(), pose);
    for (int step = 0; step < 40; ++step) {  // the same frame, 40 sets of draws
      obs.step = step;
      for (const auto& d : detector.detect(obs, core::allLabelIds()).detections) {
        ++count;
        area += d.maskArea();
        coords += d.label + d.box.x0 + 3 * d.box.y0 + 5 * d.box.x1 + 7 * d.box.y1;
        confidence += d.confidence;
      }
    }
  }
  std::printf("default fingerprint: %ld %ld %ld %.12f\n", count, area, coords, confidence);
  EXPECT_EQ(count, 927);
  EXPECT_EQ(area, 20680291);
  EXPECT_EQ(coords, 4874160);
  EXPECT_NEAR(confidence, 715.381316731766, 1e-8);
}

TEST(SimulatedVlm, ScoreIgnoresObjectsOutsideTheFrame) {
  sim::Scene scene = house();
  const core::Pose2 pose = poses()[0];
  const core::Observation before = render(scene, pose, 4);
  std::set<int> visible(before.ground_truth.object_id.data.begin(),
                        before.ground_truth.object_id.data.end());
  // Remove half of the unseen objects and move the others by 30 cm.
  std::vector<sim::SceneObject> kept;
  int k = 0;
  for (auto o : scene.objects) {
    if (visible.count(o.id)) {
      kept.push_back(o);
    } else if (k++ % 2 == 0) {
      o.position.x() += 0.3;
      kept.push_back(o);
    }
  }
  scene.objects = kept;
  const core::Observation after = render(scene, pose, 4);
  SimulatedVlm a(table()), b(table());
  a.reset(9);
  b.reset(9);
  for (int target = 0; target < core::kNumGoalCategories; ++target) {
    EXPECT_EQ(a.score(before, target).score, b.score(after, target).score) << target;
  }
}

TEST(SimulatedVlm, VisibleTargetScoresHigherThanContextAlone) {
  const RelatednessTable t = table();
  SimulatedVlmConfig quiet;
  quiet.logit_noise_sd = 0.0;
  SimulatedVlm vlm(t, quiet);
  // A synthetic frame: bathroom walls everywhere, a toilet patch or not.
  core::Observation obs;
  obs.ground_truth.object_label = core::ImageI32(64, 48, 1, -1);
  obs.ground_truth.room_type = core::ImageI32(64, 48, 1, 1);  // bathroom
  obs.ground_truth.object_id = core::ImageI32(64, 48, 1, -1);
  const int toilet = *core::labelId("toilet"), bed = *core::labelId("bed");
  const double context = vlm.score(obs, toilet).score;
  EXPECT_GT(context, vlm.score(obs, bed).score);  // a bathroom suggests a toilet, not a bed
  for (int r = 20; r < 40; ++r) {
    for (int c = 10; c < 30; ++c) {
      obs.ground_truth.object_label.at(r, c) = toilet;
      obs.ground_truth.room_type.at(r, c) = -1;
    }
  }
  obs.step = 1;  // a new frame
  EXPECT_GT(vlm.score(obs, toilet).score, context + 0.2);
}

TEST(SimulatedVlm, WithTheRealisticDetectorItSharesItsLookAlikesAndHardCategories) {
  const RelatednessTable t = table();
  const int bed = *core::labelId("bed"), sofa = *core::labelId("sofa"),
            plant = *core::labelId("plant");
  // A living-room frame with a sofa filling a patch.
  core::Observation obs;
  obs.ground_truth.object_label = core::ImageI32(64, 48, 1, -1);
  obs.ground_truth.room_type = core::ImageI32(64, 48, 1, 2);
  obs.ground_truth.object_id = core::ImageI32(64, 48, 1, -1);
  for (int r = 20; r < 40; ++r) {
    for (int c = 10; c < 40; ++c) obs.ground_truth.object_label.at(r, c) = sofa;
  }
  const SimulatedVlmConfig plain = vlmFor(detectorPreset("default"));
  EXPECT_TRUE(plain.lookalikes.empty());
  EXPECT_EQ(plain.lookalike_weight, 0.0);
  const SimulatedVlmConfig shared = vlmFor(detectorPreset("realistic"));
  ASSERT_EQ(shared.lookalikes.size(), core::objectLabels().size());
  // The detector may report a sofa as a bed: so may the VLM, less surely than a bed itself.
  const SimulatedVlm a(t, plain), b(t, shared);
  const double sofa_as_bed = b.evidenceLogit(obs, bed);
  EXPECT_NEAR(sofa_as_bed - a.evidenceLogit(obs, bed),
              3.8 * 0.6 * (1.0 - std::exp(-(600.0 / 3072.0) / 0.004)), 1e-9);
  for (int r = 20; r < 40; ++r) {
    for (int c = 10; c < 40; ++c) obs.ground_truth.object_label.at(r, c) = bed;
  }
  obs.step = 1;  // a new frame (the VLM counts a frame's pixels once)
  EXPECT_GT(b.evidenceLogit(obs, bed), sofa_as_bed + 1.0);
  // A category the detector finds hard (recall_scale < 1) counts less when seen.
  for (int r = 20; r < 40; ++r) {
    for (int c = 10; c < 40; ++c) obs.ground_truth.object_label.at(r, c) = plant;
  }
  obs.step = 2;
  EXPECT_LT(b.evidenceLogit(obs, plant), a.evidenceLogit(obs, plant));
}

TEST(Relatedness, DerivedFromRoomPriors) {
  const RelatednessTable t = table();
  const int toilet = *core::labelId("toilet"), sink = *core::labelId("sink"),
            bed = *core::labelId("bed");
  EXPECT_NEAR(t.label_similarity[toilet][toilet], 1.0, 1e-12);
  EXPECT_EQ(t.label_similarity[toilet][sink], t.label_similarity[sink][toilet]);
  EXPECT_GT(t.label_similarity[toilet][sink], 0.6);
  EXPECT_LT(t.label_similarity[toilet][bed], 0.1);
  EXPECT_EQ(core::roomTypeNames()[t.typicalRoom(toilet)], "bathroom");
  EXPECT_EQ(core::roomTypeNames()[t.typicalRoom(bed)], "bedroom");
  // Room type ids agree between sim and core.
  for (sim::RoomType type : sim::allRoomTypes()) {
    EXPECT_EQ(core::roomTypeNames()[static_cast<int>(type)], sim::roomTypeName(type));
  }
}

}  // namespace
}  // namespace sonar::perception
