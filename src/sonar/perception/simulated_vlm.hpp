#pragma once

#include <vector>

#include "sonar/perception/detector.hpp"

namespace sonar::perception {

/// Commonsense relatedness derived from the house priors: P(label | room type) for every room
/// type (rows, core::roomTypeNames() order) and label (columns, core::objectLabels() order), and
/// the similarity of two labels' room profiles (cosine of their P(label | room) columns).
struct RelatednessTable {
  std::vector<std::vector<double>> label_given_room;
  std::vector<std::vector<double>> label_similarity;

  /// Builds the similarity from P(label | room type).
  static RelatednessTable fromLabelGivenRoom(std::vector<std::vector<double>> label_given_room);
  /// The room type where the label is most likely.
  int typicalRoom(int label) const;
};

/// Evidence weights and noise of the simulated VLM (docs/perception.md).
struct SimulatedVlmConfig {
  double bias = -3.0;           ///< Logit with no evidence.
  double target_weight = 3.8;   ///< × visibility of the target itself.
  double related_weight = 1.4;  ///< × best (similarity · visibility) of another object.
  double room_weight = 2.0;     ///< × best (P(target | room type) · visibility of that room).
  double object_visibility_fraction = 0.004;  ///< v(a) = 1 − exp(−a / this), a = pixel share.
  double room_visibility_fraction = 0.08;     ///< Same for a room type's share of surface pixels.
  int min_object_pixels = 30;                 ///< Smaller instances are not evidence.
  double logit_noise_sd = 1.6;                ///< Seeded Gaussian noise on the logit.
  /// What a VLM shares with a detector (the `realistic` preset; vlmFor()). Empty or 0: the
  /// target term is the target's own visibility, as above.
  /// - lookalikes[t]: labels whose objects look like label t (a detector reports them as t);
  ///   the target term is max(v(t), lookalike_weight · v(l)) over those l.
  /// - target_scale[t]: multiplies label t's target term (small or rare objects are hard for
  ///   the VLM as for the detector).
  std::vector<std::vector<int>> lookalikes;
  double lookalike_weight = 0.0;
  std::vector<double> target_scale;
};

struct SimulatedDetectorConfig;
/// The VLM that goes with a detector preset: for `realistic`, look-alikes from the detector's
/// `confusions` (weight 0.6) and the target term scaled by the category's recall_scale; for the
/// other presets the plain SimulatedVlmConfig{}.
SimulatedVlmConfig vlmFor(const SimulatedDetectorConfig& detector);

/// SIMULATED SmolVLM scorer. It sees only the frame's ground-truth label and room-type images:
/// which labels are visible and how much, and which room types the floor and walls show. It
/// never reads the scene or the episode's goal positions. Deterministic given reset(seed),
/// the frame's step and the target.
class SimulatedVlm : public VlmScorer {
 public:
  SimulatedVlm(const RelatednessTable& table, const SimulatedVlmConfig& config = {});
  void reset(std::uint64_t seed) override { seed_ = seed; }
  VlmResult score(const core::Observation& observation, int target_label) override;
  std::string name() const override { return "simulated-smolvlm"; }
  bool usesRgb() const override { return false; }  // ground-truth labels and room types only

  /// The logit before noise, for tests and statistics.
  double evidenceLogit(const core::Observation& observation, int target_label) const;
  /// The seeded noisy logit whose sigmoid score() returns (for `sonar serve-perception`, which
  /// sends it as log-odds so the score crosses the chat protocol bit for bit). Needs the frame's
  /// ground truth and a known target, like score().
  double noisyLogit(const core::Observation& observation, int target_label) const;

 private:
  /// Label and room-type pixel counts of a frame, computed once per frame for all targets.
  struct FrameCounts {
    const void* key = nullptr;
    int step = -1;
    std::vector<int> label_pixels, room_pixels;
    int surface_pixels = 0, image_pixels = 0;
  };
  const FrameCounts& counts(const core::Observation& observation) const;

  RelatednessTable table_;
  SimulatedVlmConfig config_;
  std::uint64_t seed_ = 0;
  mutable FrameCounts counts_;
};

}  // namespace sonar::perception
