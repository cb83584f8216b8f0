#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "sonar/perception/detector.hpp"
#include "sonar/perception/http_transport.hpp"
#include "sonar/perception/perception_protocol.hpp"

namespace sonar::perception {

/// Settings both HTTP backends share.
struct HttpFrameConfig {
  /// Category name → phrase the models are asked with (e.g. cushion → "pillow").
  std::map<std::string, std::string> synonyms;
  /// Send the SIMULATION-ONLY ground-truth fields (docs/perception-protocol.md) that
  /// `sonar serve-perception` needs; a real service ignores them, so turn them off there.
  bool simulation_fields = true;
  int jpeg_quality = 90;  ///< Of the frame sent, 1..100.
};

/// The default synonyms: categories whose names the models know by another word.
std::map<std::string, std::string> defaultSynonyms();

/// Checks a synonym table: every key a known category, no two categories asked with the same
/// phrase. Throws core::InputError naming `source` and the key.
void checkSynonyms(const std::map<std::string, std::string>& synonyms, const std::string& source);

/// The detector service (GroundingDINO + Mobile-SAM behind `POST /detect` and `POST /segment`).
struct HttpDetectorConfig {
  ServiceConfig service;
  double box_threshold = 0.35;   ///< GroundingDINO's box threshold, passed to the service.
  double text_threshold = 0.25;  ///< GroundingDINO's text threshold, passed to the service.
  HttpFrameConfig frame;
};

/// Detector client over the detect/segment protocol. Failures (after the transport's retries)
/// and malformed replies come back as a status with no detections: the frame is treated as
/// showing nothing. Deterministic given the service; not thread-safe.
class HttpDetector : public Detector {
 public:
  explicit HttpDetector(const HttpDetectorConfig& config);  ///< Throws InputError (bad URL).
  void reset(std::uint64_t seed) override;
  DetectionResult detect(const core::Observation& observation,
                         const std::vector<int>& prompt_labels) override;
  std::string name() const override { return "http-detector"; }

 private:
  DetectionResult fetch(const core::Observation& observation, const std::vector<int>& labels);
  DetectRequest detectRequest(const core::Observation& observation,
                              const std::vector<int>& labels) const;
  /// Masks for the boxes /detect returned, as detections of `labels` (indexed by phrase).
  DetectionResult segment(const SegmentRequest& request, const std::vector<BoxDetection>& boxes,
                          const std::vector<int>& labels);

  HttpDetectorConfig config_;
  HttpTransport transport_;
  std::uint64_t seed_ = 0;
};

/// The VLM service (SmolVLM behind an OpenAI-compatible `POST /v1/chat/completions`).
struct HttpVlmConfig {
  ServiceConfig service;
  std::string model = "SmolVLM-500M-Instruct";
  /// The question; "{target}" is replaced by the target's phrase.
  std::string prompt = "Seems like there is a {target} ahead. Is that true? Answer yes or no.";
  int top_logprobs = 10;  ///< How many alternatives of the answer token to ask for.
  HttpFrameConfig frame;
};

/// VLM client: S = P(yes) / (P(yes) + P(no)) of the one-token answer (docs/perception-protocol.md).
/// A failed or malformed call comes back as a status (the agent then treats S as missing).
class HttpVlm : public VlmScorer {
 public:
  explicit HttpVlm(const HttpVlmConfig& config);  ///< Throws InputError (bad URL).
  void reset(std::uint64_t seed) override;
  VlmResult score(const core::Observation& observation, int target_label) override;
  std::string name() const override { return "http-vlm"; }

 private:
  VlmResult fetch(const core::Observation& observation, int target_label);

  HttpVlmConfig config_;
  HttpTransport transport_;
  std::uint64_t seed_ = 0;
};

}  // namespace sonar::perception
