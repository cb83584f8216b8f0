#include "sonar/perception/simulated_vlm.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "sonar/core/categories.hpp"
#include "sonar/core/rng.hpp"
#include "sonar/perception/simulated_detector.hpp"

namespace sonar::perception {

RelatednessTable RelatednessTable::fromLabelGivenRoom(std::vector<std::vector<double>> table) {
  RelatednessTable t;
  t.label_given_room = std::move(table);
  const std::size_t labels = t.label_given_room.empty() ? 0 : t.label_given_room.front().size();
  t.label_similarity.assign(labels, std::vector<double>(labels, 0.0));
  for (std::size_t a = 0; a < labels; ++a) {
    for (std::size_t b = 0; b < labels; ++b) {
      double ab = 0, aa = 0, bb = 0;
      for (const auto& row : t.label_given_room) {
        ab += row[a] * row[b];
        aa += row[a] * row[a];
        bb += row[b] * row[b];
      }
      t.label_similarity[a][b] = aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : 0.0;
    }
  }
  return t;
}

int RelatednessTable::typicalRoom(int label) const {
  int best = 0;
  for (std::size_t r = 0; r < label_given_room.size(); ++r) {
    if (label_given_room[r][label] > label_given_room[best][label]) best = static_cast<int>(r);
  }
  return best;
}

SimulatedVlmConfig vlmFor(const SimulatedDetectorConfig& detector) {
  SimulatedVlmConfig c;
  if (!detector.realistic) return c;
  const auto n = core::objectLabels().size();
  c.lookalike_weight = 0.6;
  c.lookalikes.assign(n, {});
  c.target_scale.assign(n, 1.0);
  for (const auto& [name, seen_as] : detector.confusions) {
    const auto object = core::labelId(name);
    if (!object) continue;
    for (const std::string& t : seen_as) {
      if (const auto target = core::labelId(t)) c.lookalikes[*target].push_back(*object);
    }
  }
  for (const auto& [name, d] : detector.realistic_model.difficulty) {
    if (const auto label = core::labelId(name)) c.target_scale[*label] = d.recall_scale;
  }
  return c;
}

SimulatedVlm::SimulatedVlm(const RelatednessTable& table, const SimulatedVlmConfig& config)
    : table_(table), config_(config) {}

const SimulatedVlm::FrameCounts& SimulatedVlm::counts(const core::Observation& obs) const {
  const auto& labels = obs.ground_truth.object_label;
  const auto& rooms = obs.ground_truth.room_type;
  // One frame is scored for many targets: count its pixels once (keyed by buffer and step).
  if (counts_.key == labels.data.data() && counts_.step == obs.step) return counts_;
  counts_.key = labels.data.data();
  counts_.step = obs.step;
  counts_.label_pixels.assign(table_.label_similarity.size(), 0);
  counts_.room_pixels.assign(table_.label_given_room.size(), 0);
  counts_.surface_pixels = 0;
  counts_.image_pixels = static_cast<int>(labels.data.size());
  // By runs of pixels with one label and one room type (walls and floors give long ones): the
  // same counts as pixel by pixel, with one increment per run.
  const std::size_t n = labels.data.size();
  for (std::size_t i = 0; i < n;) {
    const int l = labels.data[i], r = rooms.data[i];
    std::size_t j = i + 1;
    while (j < n && labels.data[j] == l && rooms.data[j] == r) ++j;
    const int run = static_cast<int>(j - i);
    if (l >= 0 && static_cast<std::size_t>(l) < counts_.label_pixels.size())
      counts_.label_pixels[l] += run;
    if (r >= 0 && static_cast<std::size_t>(r) < counts_.room_pixels.size()) {
      counts_.room_pixels[r] += run;
      counts_.surface_pixels += run;
    }
    i = j;
  }
  return counts_;
}

double SimulatedVlm::evidenceLogit(const core::Observation& obs, int target) const {
  const FrameCounts& fc = counts(obs);
  const std::size_t n_labels = fc.label_pixels.size();
  const std::vector<int>& label_pixels = fc.label_pixels;
  const std::vector<int>& room_pixels = fc.room_pixels;
  const int surface_pixels = fc.surface_pixels;
  const double image = std::max(1, fc.image_pixels);
  auto visibility = [&](int pixels, double total, double scale) {
    return pixels <= 0 ? 0.0 : 1.0 - std::exp(-(pixels / total) / scale);
  };
  auto seen = [&](int label) {
    return label_pixels[label] >= config_.min_object_pixels
               ? visibility(label_pixels[label], image, config_.object_visibility_fraction)
               : 0.0;
  };
  double target_v = seen(target);
  if (static_cast<std::size_t>(target) < config_.lookalikes.size()) {
    for (const int l : config_.lookalikes[target])
      target_v = std::max(target_v, config_.lookalike_weight * seen(l));
  }
  if (static_cast<std::size_t>(target) < config_.target_scale.size())
    target_v *= config_.target_scale[target];
  double related = 0.0;
  for (std::size_t l = 0; l < n_labels; ++l) {
    if (static_cast<int>(l) == target || label_pixels[l] < config_.min_object_pixels) continue;
    related = std::max(related,
                       table_.label_similarity[target][l] *
                           visibility(label_pixels[l], image, config_.object_visibility_fraction));
  }
  double room = 0.0;
  for (std::size_t r = 0; r < room_pixels.size(); ++r) {
    room = std::max(room, table_.label_given_room[r][target] *
                              visibility(room_pixels[r], std::max(1, surface_pixels),
                                         config_.room_visibility_fraction));
  }
  return config_.bias + config_.target_weight * target_v + config_.related_weight * related +
         config_.room_weight * room;
}

double SimulatedVlm::noisyLogit(const core::Observation& obs, int target) const {
  core::Rng rng(core::mixSeed(
      seed_, static_cast<std::uint64_t>(obs.step) * 131 + static_cast<std::uint64_t>(target)));
  return evidenceLogit(obs, target) + config_.logit_noise_sd * rng.normal(0.0, 1.0);
}

VlmResult SimulatedVlm::score(const core::Observation& obs, int target) {
  const auto t0 = std::chrono::steady_clock::now();
  VlmResult result;
  if (obs.ground_truth.object_label.empty() || target < 0 ||
      static_cast<std::size_t>(target) >= table_.label_similarity.size()) {
    result.status = core::PerceptionStatus::kUnavailable;
    result.error = "simulated VLM needs the frame's ground truth and a known target";
    return result;
  }
  const double logit = noisyLogit(obs, target);
  result.score = 1.0 / (1.0 + std::exp(-logit));
  result.latency_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace sonar::perception
