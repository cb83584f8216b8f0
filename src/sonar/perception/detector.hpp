#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sonar/core/detection.hpp"
#include "sonar/core/observation.hpp"

namespace sonar::perception {

/// What a detector returns for one frame. Failures (a dead service, a timeout) come back as a
/// status with no detections, never as an exception, so the step loop keeps going.
struct DetectionResult {
  std::vector<core::Detection> detections;
  core::PerceptionStatus status = core::PerceptionStatus::kOk;
  std::string error;        ///< Empty when status is kOk.
  double latency_ms = 0.0;  ///< Time the backend took.
};

/// Open-vocabulary detector + segmenter (GroundingDINO + Mobile-SAM in the paper).
class Detector {
 public:
  virtual ~Detector() = default;
  /// Called at the start of each episode; seeds any randomness.
  virtual void reset(std::uint64_t /*seed*/) {}
  /// Detections of the prompted labels (core::objectLabels() ids) in the frame.
  virtual DetectionResult detect(const core::Observation& observation,
                                 const std::vector<int>& prompt_labels) = 0;
  virtual std::string name() const = 0;
  /// Whether detect() reads the frame's RGB image (a simulated backend reads only the ground
  /// truth, and the simulator may then leave RGB unshaded).
  virtual bool usesRgb() const { return true; }
};

/// What a VLM scorer returns for one frame.
struct VlmResult {
  double score = 0.0;  ///< S in [0, 1]: likelihood the target is present or ahead.
  core::PerceptionStatus status = core::PerceptionStatus::kOk;
  std::string error;
  double latency_ms = 0.0;
};

/// Frame-level target likelihood (SmolVLM-500M asked "is there a <target> ahead?").
class VlmScorer {
 public:
  virtual ~VlmScorer() = default;
  virtual void reset(std::uint64_t /*seed*/) {}
  virtual VlmResult score(const core::Observation& observation, int target_label) = 0;
  virtual std::string name() const = 0;
  /// Whether score() reads the frame's RGB image (see Detector::usesRgb).
  virtual bool usesRgb() const { return true; }
};

}  // namespace sonar::perception
