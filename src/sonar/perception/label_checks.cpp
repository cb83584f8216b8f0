#include "sonar/perception/label_checks.hpp"

namespace sonar::perception {

std::vector<double> scoreDetectedLabels(VlmScorer& vlm, const core::Observation& obs,
                                        const std::vector<core::Detection>& detections,
                                        std::size_t labels, int known_label, double known_score,
                                        int* failures) {
  std::vector<double> scores(labels, -1.0);
  std::vector<bool> asked(labels, false);
  for (const core::Detection& d : detections) {
    if (d.label < 0 || static_cast<std::size_t>(d.label) >= labels) continue;
    const auto l = static_cast<std::size_t>(d.label);
    if (asked[l]) continue;
    asked[l] = true;
    if (d.label == known_label && known_score >= 0.0) {
      scores[l] = known_score;
      continue;
    }
    const VlmResult r = vlm.score(obs, d.label);
    if (r.status == core::PerceptionStatus::kOk)
      scores[l] = r.score;
    else if (failures != nullptr)
      ++*failures;
  }
  return scores;
}

}  // namespace sonar::perception
