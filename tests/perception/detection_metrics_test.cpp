#include "sonar/perception/detection_metrics.hpp"

#include <gtest/gtest.h>

#include "sonar/core/categories.hpp"

namespace sonar::perception {
namespace {

core::Detection det(int label, double confidence, core::BoxPx box) {
  core::Detection d;
  d.label = label;
  d.confidence = confidence;
  d.box = box;
  d.mask = core::Image<std::uint8_t>(box.width(), box.height(), 1, 1);
  return d;
}

FrameTruth truth(std::vector<GroundTruthBox> boxes) {
  FrameTruth t;
  t.category_present.assign(core::kNumGoalCategories, false);
  for (const auto& b : boxes) t.category_present[b.label] = true;
  t.boxes = std::move(boxes);
  return t;
}

const int kBed = *core::labelId("bed");
const int kChair = *core::labelId("chair");
const int kTowel = *core::labelId("towel");
const std::vector<int> kPromptBedChair = {kBed, kChair};

TEST(DetectionMetrics, PerfectBoxesGiveApOne) {
  DetectionMetrics m;
  for (int f = 0; f < 5; ++f) {
    const core::BoxPx a{10 + f, 10, 60, 50}, b{100, 20, 140, 90 + f};
    m.addFrame(truth({{kBed, a}, {kChair, b}}), {det(kBed, 0.3 + 0.1 * f, a), det(kChair, 0.9, b)},
               kPromptBedChair);
  }
  const auto by = m.apByCategory();
  ASSERT_EQ(by.size(), 2u);
  EXPECT_DOUBLE_EQ(by.at(kBed).ap, 1.0);
  EXPECT_EQ(by.at(kBed).ground_truth, 5);
  EXPECT_DOUBLE_EQ(m.apMean(), 1.0);
  EXPECT_DOUBLE_EQ(m.ap50Mean(), 1.0);
}

TEST(DetectionMetrics, ABoxOfIou058CountsAtThresholds050And055Only) {
  // Truth 100 x 100; the detection is the same height and shifted right so that
  // IoU = (100 - s) / (100 + s) = 0.58 for s = 26.582..., i.e. 0.5 < IoU < 0.6.
  const core::BoxPx gt{0, 0, 100, 100}, shifted{27, 0, 127, 100};
  const double iou = boxIou(gt, shifted);
  ASSERT_GT(iou, 0.55);
  ASSERT_LT(iou, 0.6);
  DetectionMetrics m;
  m.addFrame(truth({{kBed, gt}}), {det(kBed, 0.8, shifted)}, {kBed});
  const ApResult r = m.apByCategory().at(kBed);
  EXPECT_DOUBLE_EQ(r.ap_by_iou[0], 1.0);
  EXPECT_DOUBLE_EQ(r.ap_by_iou[1], 1.0);
  for (int t = 2; t < DetectionMetrics::kIouThresholds; ++t) EXPECT_EQ(r.ap_by_iou[t], 0.0) << t;
  EXPECT_NEAR(r.ap, 2.0 / 10.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.ap50, 1.0);
}

TEST(DetectionMetrics, AFalsePositiveRankedFirstHalvesPrecision) {
  // One truth box; a wrong box at 0.9 above the right one at 0.8: precision 1/2 at recall 1
  // and the envelope is 1/2 everywhere, so AP = 0.5. Ranked below, it costs nothing.
  const core::BoxPx gt{10, 10, 50, 50}, elsewhere{200, 200, 240, 240};
  DetectionMetrics above, below;
  above.addFrame(truth({{kBed, gt}}), {det(kBed, 0.9, elsewhere), det(kBed, 0.8, gt)}, {kBed});
  below.addFrame(truth({{kBed, gt}}), {det(kBed, 0.7, elsewhere), det(kBed, 0.8, gt)}, {kBed});
  EXPECT_NEAR(above.apMean(), 0.5, 1e-12);
  EXPECT_NEAR(below.apMean(), 1.0, 1e-12);
  // Two truths in two frames, hits at 0.9 and 0.5 with a miss at 0.7 between them:
  // precision 1, 1/2, 2/3 at recall 1/2, 1/2, 1 -> envelope 1 up to recall 0.5 (51 points)
  // and 2/3 above (50 points).
  DetectionMetrics two;
  two.addFrame(truth({{kBed, gt}}), {det(kBed, 0.9, gt), det(kBed, 0.7, elsewhere)}, {kBed});
  two.addFrame(truth({{kBed, gt}}), {det(kBed, 0.5, gt)}, {kBed});
  EXPECT_NEAR(two.apMean(), (51.0 + 50.0 * 2.0 / 3.0) / 101.0, 1e-12);
}

TEST(DetectionMetrics, DuplicatesAndOtherCategoriesAreFalsePositivesAndIgnoredBoxesDropOut) {
  const core::BoxPx gt{10, 10, 50, 50}, tiny{100, 100, 104, 104};
  DetectionMetrics m;
  // A duplicate of a matched box is a false positive; a chair box on the bed is a chair FP;
  // a detection of an ignored (too small) instance is neither.
  m.addFrame(truth({{kBed, gt}, {kBed, tiny, true}}),
             {det(kBed, 0.9, gt), det(kBed, 0.95, tiny), det(kBed, 0.8, gt), det(kChair, 0.99, gt)},
             kPromptBedChair);
  const auto by = m.apByCategory();
  ASSERT_EQ(by.count(kChair), 0u);  // no chair ground truth: not averaged
  // Bed ranking: 0.95 dropped, 0.9 hit, 0.8 duplicate -> precision 1 up to recall 1: AP 1.
  EXPECT_NEAR(by.at(kBed).ap, 1.0, 1e-12);
  EXPECT_EQ(by.at(kBed).ground_truth, 1);
  // Greedy matching by confidence: a loose box (IoU 0.58) at 0.95 takes the truth where it can
  // (thresholds 0.50, 0.55), making the tight one (IoU 0.99) at 0.9 a duplicate there (AP 1
  // at those thresholds: the hit comes first); above, the loose one misses and ranks first
  // (AP 1/2). AP = (2 * 1 + 8 * 0.5) / 10.
  const core::BoxPx big{0, 0, 100, 100};
  DetectionMetrics dup;
  dup.addFrame(truth({{kBed, big}}),
               {det(kBed, 0.9, {1, 0, 100, 100}), det(kBed, 0.95, {27, 0, 127, 100})}, {kBed});
  EXPECT_NEAR(dup.apMean(), 0.6, 1e-12);
}

TEST(DetectionMetrics, AbsentConfidentRateCountsPromptedAbsentGoalCategories) {
  DetectionMetrics m;  // threshold 0.4
  const core::BoxPx b{0, 0, 20, 20};
  // Frame 1: bed present; chair and towel prompted and absent; a chair at 0.45 (confident),
  // a towel at 0.39 (not). Frame 2: nothing present, the bed hallucinated at 0.4 exactly.
  // A non-goal label prompted (door) never counts.
  const std::vector<int> prompts = {kBed, kChair, kTowel, *core::labelId("door")};
  m.addFrame(truth({{kBed, b}}), {det(kChair, 0.45, b), det(kTowel, 0.39, b)}, prompts);
  m.addFrame(truth({}), {det(kBed, 0.4, b), det(kBed, 0.9, b)}, prompts);
  EXPECT_EQ(m.absentPairs(), 2 + 3);
  EXPECT_NEAR(m.absentConfidentRate(), 2.0 / 5.0, 1e-12);
}

TEST(DetectionMetrics, FrameTruthBoxesComeFromTheInstanceImage) {
  core::GroundTruthFrame f;
  f.object_id = core::ImageI32(20, 10, 1, -1);
  f.object_label = core::ImageI32(20, 10, 1, -1);
  const int door = *core::labelId("door");
  // Instance 3 (bed) in two pieces; instance 5 (towel, 2 px); instance 7 a door (not a goal).
  for (auto [r, c, id, label] : std::vector<std::array<int, 4>>{{1, 1, 3, kBed},
                                                                {2, 2, 3, kBed},
                                                                {6, 9, 3, kBed},
                                                                {8, 18, 5, kTowel},
                                                                {8, 19, 5, kTowel},
                                                                {0, 0, 7, door}}) {
    f.object_id.at(r, c) = id;
    f.object_label.at(r, c) = label;
  }
  const FrameTruth t = frameTruth(f, 3);
  ASSERT_EQ(t.boxes.size(), 2u);
  EXPECT_EQ(t.boxes[0].label, kBed);
  EXPECT_EQ(t.boxes[0].box.x0, 1);
  EXPECT_EQ(t.boxes[0].box.y0, 1);
  EXPECT_EQ(t.boxes[0].box.x1, 10);
  EXPECT_EQ(t.boxes[0].box.y1, 7);
  EXPECT_FALSE(t.boxes[0].ignore);
  EXPECT_TRUE(t.boxes[1].ignore);  // 2 px < 3
  EXPECT_TRUE(t.category_present[kTowel]);
  EXPECT_FALSE(t.category_present[kChair]);
}

}  // namespace
}  // namespace sonar::perception
