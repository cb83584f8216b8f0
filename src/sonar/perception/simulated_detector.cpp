#include "sonar/perception/simulated_detector.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <unordered_map>

#include "sonar/core/categories.hpp"
#include "sonar/core/error.hpp"
#include "sonar/core/rng.hpp"

namespace sonar::perception {

namespace {

struct Instance {
  int id = -1;
  int label = -1;
  int pixels = 0;
  core::BoxPx box{1 << 30, 1 << 30, -1, -1};
  std::vector<float> depths;
};

int poisson(core::Rng& rng, double mean) {
  // Knuth's method; means here are small.
  const double limit = std::exp(-mean);
  int k = 0;
  double p = rng.uniform01();
  while (p > limit) {
    ++k;
    p *= rng.uniform01();
  }
  return k;
}

double clampConfidence(double c) { return std::clamp(c, 0.05, 0.99); }

}  // namespace

SimulatedDetectorConfig detectorPreset(const std::string& name) {
  SimulatedDetectorConfig c;
  c.confusions = {{"chair", {"stool", "seating"}},
                  {"stool", {"chair", "seating"}},
                  {"seating", {"chair", "sofa", "stool"}},
                  {"sofa", {"seating", "bed"}},
                  {"cabinet", {"chest_of_drawers", "counter", "wardrobe", "shelf"}},
                  {"chest_of_drawers", {"cabinet", "counter"}},
                  {"counter", {"cabinet", "table", "chest_of_drawers"}},
                  {"picture", {"tv_monitor", "window"}},
                  {"tv_monitor", {"picture"}},
                  {"towel", {"clothes"}},
                  {"clothes", {"towel", "cushion"}},
                  {"cushion", {"clothes"}},
                  {"table", {"desk", "counter"}},
                  {"desk", {"table"}},
                  {"bathtub", {"shower", "sink"}},
                  {"shower", {"bathtub"}},
                  {"sink", {"counter", "bathtub"}},
                  {"bed", {"sofa"}},
                  {"wardrobe", {"cabinet"}},
                  {"shelf", {"cabinet"}},
                  {"fireplace", {"cabinet"}},
                  {"gym_equipment", {"table", "chair"}},
                  {"plant", {"lamp"}},
                  {"lamp", {"plant"}},
                  {"appliance", {"cabinet", "counter"}},
                  {"toilet", {"sink"}}};
  if (name == "default") return c;
  if (name == "clean") {
    c.exact = true;
    c.min_pixels = 1;
    return c;
  }
  throw core::InputError("--preset", "", "expected clean or default, got '" + name + "'");
}

SimulatedDetector::SimulatedDetector(const SimulatedDetectorConfig& config)
    : config_(config), confusable_(core::objectLabels().size()) {
  for (const auto& [from, tos] : config.confusions) {
    const auto f = core::labelId(from);
    if (!f) throw core::InputError("detector config", "confusions." + from, "unknown label");
    for (const auto& to : tos) {
      const auto t = core::labelId(to);
      if (!t)
        throw core::InputError("detector config", "confusions." + from,
                               "unknown label '" + to + "'");
      confusable_[*f].push_back(*t);
    }
  }
}

DetectionResult SimulatedDetector::detect(const core::Observation& obs,
                                          const std::vector<int>& prompt_labels) {
  const auto t0 = std::chrono::steady_clock::now();
  DetectionResult result;
  const auto& ids = obs.ground_truth.object_id;
  const auto& labels = obs.ground_truth.object_label;
  if (ids.empty()) {
    result.status = core::PerceptionStatus::kUnavailable;
    result.error = "simulated detector needs the frame's ground truth (rendering is off)";
    return result;
  }
  const std::set<int> prompts(prompt_labels.begin(), prompt_labels.end());
  const int w = ids.width, h = ids.height;

  // Visible instances, in id order so draws do not depend on hash order.
  std::unordered_map<int, std::size_t> index;
  std::vector<Instance> instances;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const int id = ids.at(r, c);
      if (id < 0) continue;
      auto it = index.find(id);
      if (it == index.end()) {
        it = index.emplace(id, instances.size()).first;
        instances.push_back({});
        instances.back().id = id;
        instances.back().label = labels.at(r, c);
      }
      Instance& in = instances[it->second];
      ++in.pixels;
      in.box = {std::min(in.box.x0, c), std::min(in.box.y0, r), std::max(in.box.x1, c + 1),
                std::max(in.box.y1, r + 1)};
      if (!obs.depth.empty()) in.depths.push_back(obs.depth.at(r, c));
    }
  }
  std::sort(instances.begin(), instances.end(),
            [](const Instance& a, const Instance& b) { return a.id < b.id; });

  core::Rng rng(core::mixSeed(seed_, static_cast<std::uint64_t>(obs.step)));
  const double image_pixels = static_cast<double>(w) * h;
  for (auto& in : instances) {
    // Too small to detect, or an object without a label (an imported house's `other`).
    if (in.pixels < config_.min_pixels || in.label < 0) continue;
    int label = in.label;
    double confidence = 1.0;
    int dilation = 0, dx = 0, dy = 0;
    if (!config_.exact) {
      const double a = in.pixels / image_pixels;
      const double area_factor = a / (a + config_.area_half_fraction);
      double depth = 5.0;
      if (!in.depths.empty()) {
        std::nth_element(in.depths.begin(), in.depths.begin() + in.depths.size() / 2,
                         in.depths.end());
        depth = in.depths[in.depths.size() / 2];
      }
      const double range_factor =
          std::max(config_.range_floor,
                   1.0 - config_.range_slope_per_m * std::max(0.0, depth - config_.full_range_m));
      const double quality = area_factor * range_factor;
      // Draw every random number whether or not the object is detected, so one object's
      // outcome does not shift the draws of the next.
      const bool detected = rng.uniform01() < config_.p_max * quality;
      const bool confused =
          rng.uniform01() < config_.confusion_probability && !confusable_[in.label].empty();
      const int pick = confusable_[in.label].empty()
                           ? 0
                           : rng.uniformInt(0, static_cast<int>(confusable_[in.label].size()) - 1);
      const double z = rng.normal(0.0, 1.0);
      dilation = rng.uniformInt(0, config_.max_dilation_px);
      dx = rng.uniformInt(-config_.max_shift_px, config_.max_shift_px);
      dy = rng.uniformInt(-config_.max_shift_px, config_.max_shift_px);
      if (!detected) continue;
      if (confused) {
        label = confusable_[in.label][pick];
        confidence =
            clampConfidence(config_.confused_confidence_mean + config_.confused_confidence_sd * z);
      } else {
        confidence = clampConfidence(config_.confidence_lo +
                                     (config_.confidence_hi - config_.confidence_lo) * quality +
                                     config_.confidence_sd * z);
      }
    }
    if (!prompts.count(label)) continue;

    // Mask: the instance's pixels, dilated and shifted (bleeding onto the background).
    core::Detection d;
    d.label = label;
    d.confidence = confidence;
    const int pad = dilation + std::max(std::abs(dx), std::abs(dy));
    d.box = {std::max(0, in.box.x0 - pad), std::max(0, in.box.y0 - pad),
             std::min(w, in.box.x1 + pad), std::min(h, in.box.y1 + pad)};
    const int bw = d.box.width(), bh = d.box.height();
    std::vector<std::uint8_t> shifted(static_cast<std::size_t>(bw) * bh, 0), tmp(shifted.size(), 0);
    for (int r = in.box.y0; r < in.box.y1; ++r) {
      for (int c = in.box.x0; c < in.box.x1; ++c) {
        const int rr = r + dy - d.box.y0, cc = c + dx - d.box.x0;
        if (ids.at(r, c) == in.id && rr >= 0 && rr < bh && cc >= 0 && cc < bw)
          shifted[rr * bw + cc] = 1;
      }
    }
    // Separable square dilation: rows, then columns.
    for (int r = 0; r < bh; ++r) {
      for (int c = 0; c < bw; ++c) {
        if (!shifted[r * bw + c]) continue;
        for (int k = std::max(0, c - dilation); k <= std::min(bw - 1, c + dilation); ++k)
          tmp[r * bw + k] = 1;
      }
    }
    d.mask = core::Image<std::uint8_t>(bw, bh, 1, 0);
    for (int r = 0; r < bh; ++r) {
      for (int c = 0; c < bw; ++c) {
        if (!tmp[r * bw + c]) continue;
        for (int k = std::max(0, r - dilation); k <= std::min(bh - 1, r + dilation); ++k)
          d.mask.at(k, c) = 1;
      }
    }
    // Shrink the box to the mask it ended with.
    core::BoxPx tight{d.box.x1, d.box.y1, d.box.x0, d.box.y0};
    for (int r = 0; r < d.mask.height; ++r) {
      for (int c = 0; c < d.mask.width; ++c) {
        if (!d.mask.at(r, c)) continue;
        tight = {std::min(tight.x0, d.box.x0 + c), std::min(tight.y0, d.box.y0 + r),
                 std::max(tight.x1, d.box.x0 + c + 1), std::max(tight.y1, d.box.y0 + r + 1)};
      }
    }
    if (tight.empty()) continue;
    core::Image<std::uint8_t> mask(tight.width(), tight.height(), 1, 0);
    for (int r = tight.y0; r < tight.y1; ++r) {
      for (int c = tight.x0; c < tight.x1; ++c)
        mask.at(r - tight.y0, c - tight.x0) = d.mask.at(r - d.box.y0, c - d.box.x0);
    }
    d.box = tight;
    d.mask = std::move(mask);
    result.detections.push_back(std::move(d));
  }

  if (!config_.exact && !prompt_labels.empty()) {
    const int n = poisson(rng, config_.hallucinations_per_frame);
    for (int k = 0; k < n; ++k) {
      core::Detection d;
      d.label = prompt_labels[rng.uniformInt(0, static_cast<int>(prompt_labels.size()) - 1)];
      d.confidence = clampConfidence(config_.hallucination_confidence_mean +
                                     config_.hallucination_confidence_sd * rng.normal(0.0, 1.0));
      const int bw = rng.uniformInt(20, 140), bh = rng.uniformInt(20, 140);
      const int x0 = rng.uniformInt(0, w - bw), y0 = rng.uniformInt(0, h - bh);
      d.box = {x0, y0, x0 + bw, y0 + bh};
      d.mask = core::Image<std::uint8_t>(bw, bh, 1, 0);
      // An ellipse inside the box: hallucinated masks look like blobs, not rectangles.
      for (int r = 0; r < bh; ++r) {
        for (int c = 0; c < bw; ++c) {
          const double u = (c + 0.5) / bw - 0.5, v = (r + 0.5) / bh - 0.5;
          d.mask.at(r, c) = u * u + v * v <= 0.25 ? 1 : 0;
        }
      }
      result.detections.push_back(std::move(d));
    }
  }
  result.latency_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace sonar::perception
