#pragma once

#include <map>
#include <string>
#include <vector>

#include "sonar/perception/detector.hpp"

namespace sonar::perception {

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
};

/// Presets: "clean" (exactly the ground truth) and "default" (the noise model above).
/// Throws core::InputError for another name.
SimulatedDetectorConfig detectorPreset(const std::string& name);

/// SIMULATED detector: labels, boxes and masks derived from the frame's ground truth with
/// seeded errors. Deterministic given reset(seed) and the frame's step number.
class SimulatedDetector : public Detector {
 public:
  explicit SimulatedDetector(const SimulatedDetectorConfig& config);
  void reset(std::uint64_t seed) override { seed_ = seed; }
  DetectionResult detect(const core::Observation& observation,
                         const std::vector<int>& prompt_labels) override;
  std::string name() const override {
    return config_.exact ? "simulated-clean" : "simulated-default";
  }

 private:
  SimulatedDetectorConfig config_;
  std::vector<std::vector<int>> confusable_;  ///< By label id.
  std::uint64_t seed_ = 0;
};

}  // namespace sonar::perception
