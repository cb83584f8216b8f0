#pragma once

#include <cstddef>
#include <vector>

#include "sonar/perception/detector.hpp"

namespace sonar::perception {

/// The VLM's word on a frame's detections: for every label some detection reports, the VLM's
/// score of that label on the same frame (one question per label), indexed by label id up to
/// `labels`; -1 for the labels no detection reports and for questions that failed (each
/// failure counted in `*failures` when given). `known_label` / `known_score`: a question already
/// asked of this frame (the target's, for the value map), reused instead of asked again.
std::vector<double> scoreDetectedLabels(VlmScorer& vlm, const core::Observation& observation,
                                        const std::vector<core::Detection>& detections,
                                        std::size_t labels, int known_label = -1,
                                        double known_score = -1.0, int* failures = nullptr);

}  // namespace sonar::perception
