#include "sonar/perception/simulated_detector.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <set>
#include <tuple>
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

// Index of instance `id` (first seen with `label`) in `instances`, which it joins in order of
// first appearance.
template <class Entry>
std::size_t instanceIndex(std::unordered_map<int, std::size_t>& index,
                          std::vector<Entry>& instances, int id, int label) {
  auto it = index.find(id);
  if (it == index.end()) {
    it = index.emplace(id, instances.size()).first;
    instances.push_back({});
    instances.back().id = id;
    instances.back().label = label;
  }
  return it->second;
}

/// Calls f(row, begin, end, id) for each run [begin, end) of one object id (>= 0) along the
/// rows of `ids`: one call per run, not per pixel.
template <typename F>
void forEachIdRun(const core::ImageI32& ids, F&& f) {
  for (int r = 0; r < ids.height; ++r) {
    const std::int32_t* row = &ids.at(r, 0);
    for (int c = 0; c < ids.width;) {
      const int id = row[c];
      int end = c + 1;
      while (end < ids.width && row[end] == id) ++end;
      if (id >= 0) f(r, c, end, id);
      c = end;
    }
  }
}

double clampConfidence(double c) { return std::clamp(c, 0.05, 0.99); }

// Median of an instance's depths [m] (reorders them); 5 m, the far clip, when the frame has none.
double medianDepth(std::vector<float>& depths) {
  if (depths.empty()) return 5.0;
  std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
  return depths[depths.size() / 2];
}

// A hallucination: an ellipse filling `box` (hallucinated masks look like blobs, not rectangles).
core::Detection blobDetection(int label, double confidence, const core::BoxPx& box) {
  core::Detection d;
  d.label = label;
  d.confidence = confidence;
  d.box = box;
  const int bw = box.width(), bh = box.height();
  d.mask = core::Image<std::uint8_t>(bw, bh, 1, 0);
  for (int r = 0; r < bh; ++r) {
    for (int c = 0; c < bw; ++c) {
      const double u = (c + 0.5) / bw - 0.5, v = (r + 0.5) / bh - 0.5;
      d.mask.at(r, c) = u * u + v * v <= 0.25 ? 1 : 0;
    }
  }
  return d;
}

// Moves the detection's box to `box`, keeping the mask's image pixels (cropped or zero-padded).
void reframe(core::Detection& d, const core::BoxPx& box) {
  core::Image<std::uint8_t> mask(box.width(), box.height(), 1, 0);
  for (int r = std::max(box.y0, d.box.y0); r < std::min(box.y1, d.box.y1); ++r) {
    for (int c = std::max(box.x0, d.box.x0); c < std::min(box.x1, d.box.x1); ++c)
      mask.at(r - box.y0, c - box.x0) = d.mask.at(r - d.box.y0, c - d.box.x0);
  }
  d.box = box;
  d.mask = std::move(mask);
}

// The instance's pixels shifted by (dx, dy) and dilated by `dilation` px (bleeding onto the
// background behind it), as the detection's mask; its box is the mask's bounds. False when
// nothing is left inside the image.
bool maskDetection(const core::ImageI32& ids, int id, const core::BoxPx& box, int dilation, int dx,
                   int dy, core::Detection& d) {
  const int w = ids.width, h = ids.height;
  const int pad = dilation + std::max(std::abs(dx), std::abs(dy));
  d.box = {std::max(0, box.x0 - pad), std::max(0, box.y0 - pad), std::min(w, box.x1 + pad),
           std::min(h, box.y1 + pad)};
  const int bw = d.box.width(), bh = d.box.height();
  std::vector<std::uint8_t> shifted(static_cast<std::size_t>(bw) * bh, 0), tmp(shifted.size(), 0);
  for (int r = box.y0; r < box.y1; ++r) {
    for (int c = box.x0; c < box.x1; ++c) {
      const int rr = r + dy - d.box.y0, cc = c + dx - d.box.x0;
      if (ids.at(r, c) == id && rr >= 0 && rr < bh && cc >= 0 && cc < bw) shifted[rr * bw + cc] = 1;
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
  if (tight.empty()) return false;
  reframe(d, tight);
  return true;
}

}  // namespace

SimulatedDetectorConfig detectorPreset(const std::string& name, const std::string& flag) {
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
  if (name == "realistic") {
    c.realistic = true;
    // {recall_scale, confusion_scale, hallucination_weight}: LVIS's rare / common / frequent
    // spread (APr / APc / APf 18.8 / 24.2 / 34.7) mapped onto how small, thin or unusual each
    // category looks in a house (docs/perception.md).
    c.realistic_model.difficulty = {{"bed", {1.0, 0.5, 0.5}},
                                    {"toilet", {1.0, 0.5, 0.5}},
                                    {"sofa", {1.0, 0.6, 0.6}},
                                    {"bathtub", {1.0, 0.6, 0.5}},
                                    {"tv_monitor", {0.95, 0.8, 1.0}},
                                    {"chair", {0.92, 1.0, 1.2}},
                                    {"sink", {0.92, 1.0, 0.8}},
                                    {"table", {0.9, 1.0, 1.0}},
                                    {"fireplace", {0.88, 1.0, 0.6}},
                                    {"counter", {0.88, 1.1, 0.8}},
                                    {"shower", {0.85, 1.0, 0.6}},
                                    {"cabinet", {0.85, 1.2, 1.2}},
                                    {"chest_of_drawers", {0.85, 1.2, 0.8}},
                                    {"seating", {0.82, 1.3, 1.0}},
                                    {"gym_equipment", {0.82, 1.2, 0.6}},
                                    {"stool", {0.8, 1.3, 1.0}},
                                    {"picture", {0.8, 1.3, 1.8}},
                                    {"plant", {0.8, 1.2, 1.6}},
                                    {"cushion", {0.78, 1.4, 1.4}},
                                    {"towel", {0.75, 1.4, 1.4}},
                                    {"clothes", {0.75, 1.5, 1.2}}};
    return c;
  }
  throw core::InputError(flag, "", "expected clean, default or realistic, got '" + name + "'");
}

SimulatedDetector::SimulatedDetector(const SimulatedDetectorConfig& config)
    : config_(config),
      confusable_(core::objectLabels().size()),
      difficulty_(core::objectLabels().size()) {
  for (const auto& [name, d] : config.realistic_model.difficulty) {
    const auto id = core::labelId(name);
    if (!id) throw core::InputError("detector config", "difficulty." + name, "unknown label");
    difficulty_[*id] = d;
  }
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
  if (config_.realistic) return detectRealistic(obs, prompt_labels);
  const std::set<int> prompts(prompt_labels.begin(), prompt_labels.end());
  const int w = ids.width, h = ids.height;

  // Visible instances, in id order so draws do not depend on hash order.
  std::unordered_map<int, std::size_t> index;
  std::vector<Instance> instances;
  forEachIdRun(ids, [&](int r, int c, int end, int id) {
    Instance& in = instances[instanceIndex(index, instances, id, labels.at(r, c))];
    in.pixels += end - c;
    in.box = {std::min(in.box.x0, c), std::min(in.box.y0, r), std::max(in.box.x1, end),
              std::max(in.box.y1, r + 1)};
    if (!obs.depth.empty()) {
      const float* d = &obs.depth.at(r, 0);
      in.depths.insert(in.depths.end(), d + c, d + end);
    }
  });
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
      const double depth = medianDepth(in.depths);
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

    core::Detection d;
    d.label = label;
    d.confidence = confidence;
    if (!maskDetection(ids, in.id, in.box, dilation, dx, dy, d)) continue;
    result.detections.push_back(std::move(d));
  }

  if (!config_.exact && !prompt_labels.empty()) {
    const int n = poisson(rng, config_.hallucinations_per_frame);
    for (int k = 0; k < n; ++k) {
      const int label =
          prompt_labels[rng.uniformInt(0, static_cast<int>(prompt_labels.size()) - 1)];
      const double confidence =
          clampConfidence(config_.hallucination_confidence_mean +
                          config_.hallucination_confidence_sd * rng.normal(0.0, 1.0));
      const int bw = rng.uniformInt(20, 140), bh = rng.uniformInt(20, 140);
      const int x0 = rng.uniformInt(0, w - bw), y0 = rng.uniformInt(0, h - bh);
      result.detections.push_back(blobDetection(label, confidence, {x0, y0, x0 + bw, y0 + bh}));
    }
  }
  result.latency_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

namespace {

// Streams of the realistic model's seeds: per episode and instance (what an object looks like
// for the whole episode), per frame and instance, per frame and label (background).
constexpr std::uint64_t kEpisodeInstanceStream = 0x7265616c69737431ULL;
constexpr std::uint64_t kFrameInstanceStream = 0x7265616c69737432ULL;
constexpr std::uint64_t kFrameBackgroundStream = 0x7265616c69737433ULL;

// One visible instance with what the realistic model reads from the frame.
struct RealisticInstance {
  int id = -1;
  int label = -1;
  int pixels = 0;
  int largest_piece = 0;  ///< Pixels of its largest 4-connected piece.
  core::BoxPx box{1 << 30, 1 << 30, -1, -1};
  std::vector<float> depths;
};

// A horizontal stretch of one instance's pixels in one row.
struct Run {
  int row, c0, c1;
  std::size_t instance;
};

std::size_t findRoot(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

// Visible instances in id order, with their 4-connected pieces from a union-find over runs
// (cheaper than a per-pixel flood fill: a frame has a few thousand runs).
std::vector<RealisticInstance> realisticInstances(const core::Observation& obs) {
  const auto& ids = obs.ground_truth.object_id;
  const auto& labels = obs.ground_truth.object_label;
  const int h = ids.height;
  std::unordered_map<int, std::size_t> index;
  std::vector<RealisticInstance> instances;
  std::vector<Run> runs;
  std::vector<std::size_t> row_start(static_cast<std::size_t>(h) + 1, 0);
  int next_row = 0;  // rows up to here have their first run index in row_start
  forEachIdRun(ids, [&](int r, int c, int end, int id) {
    while (next_row <= r) row_start[next_row++] = runs.size();
    const std::size_t k = instanceIndex(index, instances, id, labels.at(r, c));
    RealisticInstance& in = instances[k];
    in.pixels += end - c;
    in.box = {std::min(in.box.x0, c), std::min(in.box.y0, r), std::max(in.box.x1, end),
              std::max(in.box.y1, r + 1)};
    if (!obs.depth.empty()) {
      const float* d = &obs.depth.at(r, 0);
      in.depths.insert(in.depths.end(), d + c, d + end);
    }
    runs.push_back({r, c, end, k});
  });
  while (next_row <= h) row_start[next_row++] = runs.size();
  std::vector<std::size_t> parent(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) parent[i] = i;
  for (int r = 1; r < h; ++r) {
    // Both rows' runs are sorted by column: walk them together.
    std::size_t a = row_start[r], b = row_start[r - 1];
    while (a < row_start[r + 1] && b < row_start[r]) {
      const Run &ra = runs[a], &rb = runs[b];
      if (ra.c0 < rb.c1 && rb.c0 < ra.c1 && ra.instance == rb.instance)
        parent[findRoot(parent, a)] = findRoot(parent, b);
      if (ra.c1 < rb.c1) {
        ++a;
      } else {
        ++b;
      }
    }
  }
  std::vector<int> piece(runs.size(), 0);
  for (std::size_t i = 0; i < runs.size(); ++i)
    piece[findRoot(parent, i)] += runs[i].c1 - runs[i].c0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    auto& in = instances[runs[i].instance];
    in.largest_piece = std::max(in.largest_piece, piece[i]);
  }
  std::sort(instances.begin(), instances.end(),
            [](const RealisticInstance& a, const RealisticInstance& b) { return a.id < b.id; });
  return instances;
}

// Loosens a box: each edge moves outward by its `edges` share of the box's size (left, top,
// right, bottom), clipped to the image.
core::BoxPx looseBox(const core::BoxPx& b, const std::array<double, 4>& edges, int w, int h) {
  const double bw = b.width(), bh = b.height();
  core::BoxPx out;
  out.x0 = std::clamp(static_cast<int>(std::lround(b.x0 - bw * edges[0])), 0, w - 1);
  out.y0 = std::clamp(static_cast<int>(std::lround(b.y0 - bh * edges[1])), 0, h - 1);
  out.x1 = std::clamp(static_cast<int>(std::lround(b.x1 + bw * edges[2])), out.x0 + 1, w);
  out.y1 = std::clamp(static_cast<int>(std::lround(b.y1 + bh * edges[3])), out.y0 + 1, h);
  return out;
}

}  // namespace

DetectionResult SimulatedDetector::detectRealistic(const core::Observation& obs,
                                                   const std::vector<int>& prompt_labels) {
  const auto t0 = std::chrono::steady_clock::now();
  const RealisticDetectorConfig& m = config_.realistic_model;
  DetectionResult result;
  const auto& ids = obs.ground_truth.object_id;
  const int w = ids.width, h = ids.height;
  const int n_labels = static_cast<int>(core::objectLabels().size());
  std::vector<bool> prompted(n_labels, false);
  for (int l : prompt_labels) {
    if (l >= 0 && l < n_labels) prompted[l] = true;
  }
  std::vector<double> goal_weights(core::kNumGoalCategories);
  for (int g = 0; g < core::kNumGoalCategories; ++g)
    goal_weights[g] = difficulty_[g].hallucination_weight;

  const double image_pixels = static_cast<double>(w) * h;
  const std::uint64_t frame_seed = core::mixSeed(seed_, static_cast<std::uint64_t>(obs.step));
  std::vector<RealisticInstance> instances = realisticInstances(obs);
  for (auto& in : instances) {
    // Too small to detect, or an object without a label (an imported house's `other`).
    if (in.pixels < config_.min_pixels || in.label < 0) continue;
    const CategoryDifficulty& diff = difficulty_[in.label];
    const auto& lookalikes = confusable_[in.label];

    // What this object looks like for the whole episode. Each instance has its own generator,
    // so one object's draws never shift another's, in this frame or any other.
    core::Rng episode(core::mixSeed(core::mixSeed(seed_, kEpisodeInstanceStream),
                                    static_cast<std::uint64_t>(in.id)));
    const double instance_factor = 1.0 - m.instance_recall_spread * episode.uniform01();
    const bool aliased = episode.uniform01() < m.alias_probability * diff.confusion_scale;
    const bool alias_lookalike =
        episode.uniform01() < m.alias_lookalike_share && !lookalikes.empty();
    const int lookalike_pick =
        lookalikes.empty() ? 0 : episode.uniformInt(0, static_cast<int>(lookalikes.size()) - 1);
    std::vector<double> weights = goal_weights;
    if (in.label < core::kNumGoalCategories) weights[in.label] = 0.0;
    const int goal_pick = static_cast<int>(episode.weightedIndex(weights));
    const double alias_level =
        episode.normal(m.alias_confidence_mean, m.alias_confidence_instance_sd);
    const int alias = !aliased ? -1 : alias_lookalike ? lookalikes[lookalike_pick] : goal_pick;

    // What the frame shows of it.
    const double a = in.pixels / image_pixels;
    const double area_factor = a / (a + m.area_half_share);
    const double depth = medianDepth(in.depths);
    const double range_factor =
        std::max(m.range_floor, 1.0 - m.range_slope_per_m * std::max(0.0, depth - m.full_range_m));
    const bool at_border = in.box.x0 == 0 || in.box.y0 == 0 || in.box.x1 == w || in.box.y1 == h;
    const double truncation_factor =
        at_border ? m.truncation_floor +
                        (1.0 - m.truncation_floor) * std::min(1.0, a / m.truncation_full_share)
                  : 1.0;
    const double fill =
        in.pixels / (static_cast<double>(in.box.width()) * static_cast<double>(in.box.height()));
    const double fill_factor =
        m.occlusion_floor + (1.0 - m.occlusion_floor) * std::min(1.0, fill / m.occlusion_full_fill);
    const double split_factor =
        m.split_floor + (1.0 - m.split_floor) * in.largest_piece / static_cast<double>(in.pixels);
    const double seen = area_factor * range_factor * truncation_factor * fill_factor * split_factor;
    const double quality = diff.recall_scale * instance_factor * seen;

    core::Rng rng(core::mixSeed(core::mixSeed(frame_seed, kFrameInstanceStream),
                                static_cast<std::uint64_t>(in.id)));
    const bool alias_fires = alias >= 0 && rng.uniform01() < m.alias_report_probability * seen;
    const double alias_confidence =
        clampConfidence(alias_level + m.alias_confidence_frame_sd * rng.normal(0.0, 1.0));
    const bool detected = rng.uniform01() < m.p_max * quality;
    const bool confused = rng.uniform01() < m.frame_confusion_probability * diff.confusion_scale &&
                          !lookalikes.empty();
    const int pick =
        lookalikes.empty() ? 0 : rng.uniformInt(0, static_cast<int>(lookalikes.size()) - 1);
    const double true_confidence =
        clampConfidence(m.confidence_lo + (m.confidence_hi - m.confidence_lo) * quality +
                        m.confidence_sd * rng.normal(0.0, 1.0));
    const int dilation = rng.uniformInt(0, config_.max_dilation_px);
    const int dx = rng.uniformInt(-config_.max_shift_px, config_.max_shift_px);
    const int dy = rng.uniformInt(-config_.max_shift_px, config_.max_shift_px);

    const bool replaces = rng.uniform01() < m.alias_replace_probability;
    std::array<double, 4> alias_edges{}, true_edges{};
    for (auto& e : alias_edges) e = rng.normal(m.box_edge_bias_frac, m.box_edge_sd_frac);
    for (auto& e : true_edges) e = rng.normal(m.box_edge_bias_frac, m.box_edge_sd_frac);

    // The alias box, and the true label's (unless the alias took its place).
    const bool alias_reported = alias_fires && prompted[alias];
    const std::array<std::tuple<bool, int, double, const std::array<double, 4>*>, 2> outputs = {
        {{alias_reported, alias, alias_confidence, &alias_edges},
         {detected && !(alias_reported && replaces), confused ? lookalikes[pick] : in.label,
          true_confidence, &true_edges}}};
    for (const auto& [fires, label, confidence, edges] : outputs) {
      if (!fires || !prompted[label] || confidence < m.report_threshold) continue;
      core::Detection d;
      d.label = label;
      d.confidence = confidence;
      if (!maskDetection(ids, in.id, in.box, dilation, dx, dy, d)) continue;
      reframe(d, looseBox(d.box, *edges, w, h));
      result.detections.push_back(std::move(d));
    }
  }

  // Background hallucinations: one independent draw per (frame, label), on a wall or floor patch.
  for (int l = 0; l < n_labels; ++l) {
    if (!prompted[l]) continue;
    core::Rng rng(core::mixSeed(core::mixSeed(frame_seed, kFrameBackgroundStream),
                                static_cast<std::uint64_t>(l)));
    if (rng.uniform01() >=
        m.background_hallucination_probability * difficulty_[l].hallucination_weight)
      continue;
    const double confidence = clampConfidence(m.hallucination_confidence_mean +
                                              m.hallucination_confidence_sd * rng.normal(0.0, 1.0));
    if (confidence < m.report_threshold) continue;
    const int bw = std::min(w, rng.uniformInt(m.hallucination_min_px, m.hallucination_max_px));
    const int bh = std::min(h, rng.uniformInt(m.hallucination_min_px, m.hallucination_max_px));
    // Centre on a background pixel (a few tries; a frame full of objects takes the last one).
    int x0 = 0, y0 = 0;
    for (int attempt = 0; attempt < 8; ++attempt) {
      x0 = rng.uniformInt(0, w - bw);
      y0 = rng.uniformInt(0, h - bh);
      if (ids.at(y0 + bh / 2, x0 + bw / 2) < 0) break;
    }
    result.detections.push_back(blobDetection(l, confidence, {x0, y0, x0 + bw, y0 + bh}));
  }
  result.latency_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace sonar::perception
