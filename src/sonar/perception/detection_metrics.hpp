#pragma once

#include <array>
#include <map>
#include <vector>

#include "sonar/core/detection.hpp"
#include "sonar/core/observation.hpp"

namespace sonar::perception {

/// One ground-truth object box of a frame for detection metrics.
struct GroundTruthBox {
  int label = -1;       ///< Goal category id (0..20).
  core::BoxPx box;      ///< Bounds of every pixel of the instance in the instance image.
  bool ignore = false;  ///< Too small to count (COCO's "ignore"): matching it is neither TP nor FP.
};

/// What one frame holds for detection metrics.
struct FrameTruth {
  std::vector<GroundTruthBox> boxes;
  /// By goal category id: some pixel of that category is in the frame.
  std::vector<bool> category_present;
};

/// Instances with fewer pixels are not ground truth for `sonar perceive --stats` (they are
/// `ignore` boxes): the default detector's min_pixels, the same for every preset.
inline constexpr int kGroundTruthMinPixels = 40;

/// Ground truth of a frame: one box per visible instance of a goal category; instances with
/// fewer than `min_pixels` pixels are `ignore` boxes. Unlabelled and non-goal objects are not
/// ground truth. Reads only the frame's instance and label images.
FrameTruth frameTruth(const core::GroundTruthFrame& frame, int min_pixels);

/// Intersection over union of two boxes (0 when both are empty).
double boxIou(const core::BoxPx& a, const core::BoxPx& b);

/// Average precision of one category, COCO style: detections ranked by confidence (stable for
/// ties: earlier frames and detections first), 101-point interpolated precision.
struct ApResult {
  std::vector<double> ap_by_iou;  ///< At IoU thresholds 0.50, 0.55, ..., 0.95.
  double ap = 0.0;                ///< Mean of ap_by_iou: AP@[.5:.95].
  double ap50 = 0.0;              ///< ap_by_iou[0].
  int ground_truth = 0;           ///< Non-ignored ground-truth boxes.
  int detections = 0;
};

/// Detection metrics over many frames: AP@[.5:.95] per goal category against ground-truth
/// instance boxes, and the rate of confident detections of prompted categories absent from the
/// frame. Not thread-safe.
class DetectionMetrics {
 public:
  /// IoU thresholds 0.50:0.05:0.95.
  static constexpr int kIouThresholds = 10;
  /// `absent_confidence`: a detection at least this confident counts as a confident
  /// hallucination of an absent category (VLFM keeps GroundingDINO detections >= 0.4).
  explicit DetectionMetrics(double absent_confidence = 0.4);

  /// Adds one frame. Each detection of a goal category is matched, per IoU threshold and in
  /// decreasing confidence, to the highest-IoU unmatched non-ignored ground-truth box of its
  /// category (else to an ignored one, which drops it); labels outside the goal set are not
  /// scored. `prompted`: the label ids the detector was asked for.
  void addFrame(const FrameTruth& truth, const std::vector<core::Detection>& detections,
                const std::vector<int>& prompted);

  /// Category id -> AP, for the categories with ground truth.
  std::map<int, ApResult> apByCategory() const;
  /// Mean AP@[.5:.95] over the categories with ground truth (0 when there are none).
  double apMean() const;
  /// Mean AP@0.5 over the same categories.
  double ap50Mean() const;
  /// Over (frame, prompted goal category absent from the frame) pairs: the share with at least
  /// one detection of it at confidence >= absent_confidence (0 with no pairs).
  double absentConfidentRate() const;
  long absentPairs() const { return absent_pairs_; }

 private:
  struct Scored {
    double confidence;
    bool tp;
  };
  double absent_confidence_;
  // By category: per IoU threshold the kept detections, and the non-ignored ground truth.
  std::vector<std::array<std::vector<Scored>, kIouThresholds>> scored_;
  std::vector<int> ground_truth_;
  std::vector<int> detections_;
  long absent_pairs_ = 0, absent_confident_ = 0;
};

/// COCO's 101-point interpolated AP of a ranked list (sorted by decreasing confidence):
/// mean over recall r in {0, 0.01, ..., 1} of the highest precision at recall >= r (0 where
/// recall r is never reached). `tp` flags in rank order; `ground_truth` > 0.
double interpolatedAp(const std::vector<bool>& tp, int ground_truth);

}  // namespace sonar::perception
