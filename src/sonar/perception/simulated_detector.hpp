#pragma once

#include <map>
#include <string>
#include <vector>

#include "sonar/perception/detector.hpp"

namespace sonar::perception {

/// Per-category difficulty of the `realistic` model (docs/perception.md). Small, thin or rare
/// categories (towel, clothes, cushion, picture, plant, stool, ...) are found less often and
/// confused more; large distinctive ones (bed, toilet, sofa, bathtub) are easy. Unitless.
struct CategoryDifficulty {
  double recall_scale = 1.0;     ///< Multiplies the detection probability.
  double confusion_scale = 1.0;  ///< Multiplies the per-instance and per-frame confusion rates.
  double hallucination_weight = 1.0;  ///< Multiplies how often this label is hallucinated.
};

/// The `realistic` noise model: mistakes calibrated to published open-vocabulary detector
/// behaviour (GroundingDINO-T: COCO zero-shot AP 48.4, LVIS minival AP 28.8 with APr / APc / APf
/// 18.8 / 24.2 / 34.7; fires on absent prompted classes, often confidently). It reads only the
/// frame. Probabilities are in [0, 1]; "share" is a fraction of the image's pixels.
///
/// Detection probability of an instance's true label:
///   p_max · recall_scale(label) · instance_factor · area · range · truncation · occlusion,
/// with instance_factor a per-(episode, instance) constant in [1 - instance_recall_spread, 1]
/// (some objects are hard from every viewpoint). A detection's confidence is
/// N(confidence_lo + (confidence_hi - confidence_lo) · quality, confidence_sd), quality being
/// the product of the geometric factors; below report_threshold it is not reported.
///
/// False positives tied to the frame's content and persistent through an episode: each
/// instance (goal or not) is, with probability alias_probability · confusion_scale(label),
/// "seen as" another label for the whole episode (a look-alike from `confusions` with probability
/// alias_lookalike_share, else a goal category drawn by hallucination_weight), with its own
/// confidence level ~ N(alias_confidence_mean, alias_confidence_instance_sd). In each frame it is
/// visible it is then reported as that label with probability
/// alias_report_probability · (geometric detection factors), confidence jittered by
/// alias_confidence_frame_sd; when prompted it takes the true label's place with probability
/// alias_replace_probability, else both are reported.
/// Per-frame ones: a look-alike label with probability frame_confusion_probability ·
/// confusion_scale at a true detection's confidence, and background hallucinations on a wall or
/// floor patch, one draw per (frame, label) with probability
/// background_hallucination_probability · hallucination_weight(label).
struct RealisticDetectorConfig {
  double p_max = 0.98;              ///< Detection probability of a perfectly seen easy object.
  double area_half_share = 0.0012;  ///< area factor = a / (a + this), a = the instance's share.
  double full_range_m = 3.0;        ///< range factor = 1 up to this median depth [m] ...
  double range_slope_per_m = 0.3;   ///< ... then falls by this per metre [1/m] ...
  double range_floor = 0.25;        ///< ... down to this.
  /// Truncation: an instance whose box touches the image border gets the factor
  /// truncation_floor + (1 - truncation_floor) · min(1, a / truncation_full_share).
  double truncation_floor = 0.35;
  double truncation_full_share = 0.03;  ///< Share above which a cut-off instance is not harder.
  /// Occlusion, from the frame: fill = visible pixels / box area; the fill factor is
  /// occlusion_floor + (1 - occlusion_floor) · min(1, fill / occlusion_full_fill).
  double occlusion_full_fill = 0.35;
  double occlusion_floor = 0.35;
  /// Split masks: with s the share of the instance's pixels in its largest 4-connected piece,
  /// the split factor is split_floor + (1 - split_floor) · s.
  double split_floor = 0.3;
  double instance_recall_spread = 0.2;  ///< Per-instance detectability in [1 - this, 1].
  double confidence_lo = 0.36;          ///< Mean confidence of a true detection at quality 0 ...
  double confidence_hi = 0.82;          ///< ... and at quality 1 ...
  double confidence_sd = 0.1;           ///< ... with this spread.
  double report_threshold = 0.35;       ///< Not reported below (GroundingDINO's box threshold).
  /// Loose boxes: each edge moves outward by N(bias, sd) of the box's width or height (the
  /// mask stays the dilated, shifted instance).
  double box_edge_bias_frac = 0.03;
  double box_edge_sd_frac = 0.04;
  double alias_probability = 0.3;  ///< An instance is "seen as" another label (× confusion_scale).
  double alias_lookalike_share = 0.6;      ///< Of those, a look-alike from `confusions` ...
                                           ///< (else a goal category by hallucination_weight).
  double alias_report_probability = 0.85;  ///< Per frame visible, × the geometric factors.
  /// When the alias fires and is prompted, it takes the true label's place with this
  /// probability; otherwise both are reported (two boxes on one object, as GroundingDINO does).
  double alias_replace_probability = 0.35;
  double alias_confidence_mean = 0.58;         ///< Mean of an instance's alias confidence level,
  double alias_confidence_instance_sd = 0.13;  ///< its spread between instances,
  double alias_confidence_frame_sd = 0.06;     ///< and its jitter from frame to frame.
  double frame_confusion_probability = 0.07;   ///< Per frame: a look-alike (× confusion_scale).
  double background_hallucination_probability = 0.03;  ///< Per (frame, label) × weight.
  double hallucination_confidence_mean = 0.43;  ///< Confidence of a background hallucination,
  double hallucination_confidence_sd = 0.08;    ///< and its spread.
  int hallucination_min_px = 20;                ///< Side of a hallucinated patch [px], at least
  int hallucination_max_px = 140;               ///< ... and at most.
  /// By label name; labels not listed have the neutral CategoryDifficulty{}.
  std::map<std::string, CategoryDifficulty> difficulty;
};

/// Noise model of the simulated GroundingDINO + Mobile-SAM detector (docs/perception.md).
/// It reads only the frame: the ground-truth instance and label images and the depth.
struct SimulatedDetectorConfig {
  int min_pixels = 40;  ///< Instances smaller than this are never detected.
  // Detection probability: p_max · area_factor · distance_factor.
  double p_max = 0.97;
  double area_half_fraction = 0.0015;  ///< area_factor = a / (a + this), a = pixel share.
  double full_range_m = 3.0;           ///< distance_factor = 1 up to here (median depth) ...
  double range_slope_per_m = 0.35;     ///< ... then falls by this per metre ...
  double range_floor = 0.3;            ///< ... down to this.
  // Confidence of a correct label: normal around lo + (hi - lo) · quality, quality =
  // area_factor · distance_factor, clipped to [0.05, 0.99].
  double confidence_lo = 0.55;
  double confidence_hi = 0.93;
  double confidence_sd = 0.07;
  // Label confusion between look-alike categories, at lower confidence.
  double confusion_probability = 0.15;
  double confused_confidence_mean = 0.48;
  double confused_confidence_sd = 0.1;
  // Hallucinations: Poisson number per frame of detections of a random prompted label on a
  // random patch of the image.
  double hallucinations_per_frame = 0.5;
  double hallucination_confidence_mean = 0.45;
  double hallucination_confidence_sd = 0.1;
  // Mask errors: dilation by 0..max_dilation_px and a shift of up to max_shift_px, so masks
  // bleed onto the background behind the object.
  int max_dilation_px = 3;
  int max_shift_px = 2;
  /// Look-alike labels (by name) an object of a label may be reported as.
  std::map<std::string, std::vector<std::string>> confusions;
  bool exact = false;  ///< The `clean` preset: ground truth, confidence 1, exact masks.
  /// The `realistic` preset: the model of `realistic_model` replaces the one above; min_pixels,
  /// the mask errors and `confusions` are shared.
  bool realistic = false;
  RealisticDetectorConfig realistic_model;
};

/// Presets: "clean" (exactly the ground truth), "default" (the noise model above) and
/// "realistic" (RealisticDetectorConfig). Throws core::InputError naming `flag` for another name.
SimulatedDetectorConfig detectorPreset(const std::string& name,
                                       const std::string& flag = "--preset");

/// SIMULATED detector: labels, boxes and masks derived from the frame's ground truth with
/// seeded errors. Deterministic given reset(seed) and the frame's step number.
class SimulatedDetector : public Detector {
 public:
  explicit SimulatedDetector(const SimulatedDetectorConfig& config);
  void reset(std::uint64_t seed) override { seed_ = seed; }
  DetectionResult detect(const core::Observation& observation,
                         const std::vector<int>& prompt_labels) override;
  std::string name() const override {
    if (config_.realistic) return "simulated-realistic";
    return config_.exact ? "simulated-clean" : "simulated-default";
  }
  bool usesRgb() const override { return false; }  // ground-truth ids and depth only

 private:
  DetectionResult detectRealistic(const core::Observation& observation,
                                  const std::vector<int>& prompt_labels);

  SimulatedDetectorConfig config_;
  std::vector<std::vector<int>> confusable_;    ///< By label id.
  std::vector<CategoryDifficulty> difficulty_;  ///< By label id (realistic model).
  std::uint64_t seed_ = 0;
};

}  // namespace sonar::perception
