#include "sonar/perception/detection_metrics.hpp"

#include <algorithm>
#include <numeric>

#include "sonar/core/categories.hpp"

namespace sonar::perception {

FrameTruth frameTruth(const core::GroundTruthFrame& frame, int min_pixels) {
  const auto& ids = frame.object_id;
  const auto& labels = frame.object_label;
  FrameTruth out;
  out.category_present.assign(core::kNumGoalCategories, false);
  struct Acc {
    int label = -1, pixels = 0;
    core::BoxPx box{1 << 30, 1 << 30, -1, -1};
  };
  std::map<int, Acc> inst;  // by id: boxes come out in id order
  for (int r = 0; r < ids.height; ++r) {
    for (int c = 0; c < ids.width; ++c) {
      const int id = ids.at(r, c), label = labels.at(r, c);
      if (id < 0 || !core::isGoalCategory(label)) continue;
      out.category_present[label] = true;
      Acc& a = inst[id];
      a.label = label;
      ++a.pixels;
      a.box = {std::min(a.box.x0, c), std::min(a.box.y0, r), std::max(a.box.x1, c + 1),
               std::max(a.box.y1, r + 1)};
    }
  }
  for (const auto& [id, a] : inst) out.boxes.push_back({a.label, a.box, a.pixels < min_pixels});
  return out;
}

double boxIou(const core::BoxPx& a, const core::BoxPx& b) {
  const double iw = std::max(0, std::min(a.x1, b.x1) - std::max(a.x0, b.x0));
  const double ih = std::max(0, std::min(a.y1, b.y1) - std::max(a.y0, b.y0));
  const double inter = iw * ih;
  const double area_a = a.empty() ? 0.0 : static_cast<double>(a.width()) * a.height();
  const double area_b = b.empty() ? 0.0 : static_cast<double>(b.width()) * b.height();
  const double uni = area_a + area_b - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

double interpolatedAp(const std::vector<bool>& tp, int ground_truth) {
  const std::size_t n = tp.size();
  std::vector<double> precision(n), recall(n);
  int hits = 0;
  for (std::size_t i = 0; i < n; ++i) {
    hits += tp[i];
    precision[i] = static_cast<double>(hits) / static_cast<double>(i + 1);
    recall[i] = static_cast<double>(hits) / ground_truth;
  }
  // The precision envelope: the best precision at this recall or any higher one.
  for (std::size_t i = n; i-- > 1;) precision[i - 1] = std::max(precision[i - 1], precision[i]);
  double sum = 0.0;
  for (int k = 0; k <= 100; ++k) {
    const double r = k / 100.0;
    const auto it = std::lower_bound(recall.begin(), recall.end(), r);
    if (it != recall.end()) sum += precision[it - recall.begin()];
  }
  return sum / 101.0;
}

DetectionMetrics::DetectionMetrics(double absent_confidence)
    : absent_confidence_(absent_confidence),
      scored_(core::kNumGoalCategories),
      ground_truth_(core::kNumGoalCategories, 0),
      detections_(core::kNumGoalCategories, 0) {}

void DetectionMetrics::addFrame(const FrameTruth& truth,
                                const std::vector<core::Detection>& detections,
                                const std::vector<int>& prompted) {
  for (const auto& g : truth.boxes) {
    if (!g.ignore) ++ground_truth_[g.label];
  }
  // Rank this frame's goal-category detections by confidence (stable: input order for ties).
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    if (core::isGoalCategory(detections[i].label)) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return detections[a].confidence > detections[b].confidence;
  });
  for (std::size_t i : order) ++detections_[detections[i].label];
  for (int t = 0; t < kIouThresholds; ++t) {
    const double threshold = 0.5 + 0.05 * t;
    std::vector<bool> matched(truth.boxes.size(), false);
    for (std::size_t i : order) {
      const core::Detection& d = detections[i];
      // Best unmatched non-ignored box; an ignored box only when there is none.
      int best = -1, best_ignored = -1;
      double best_iou = threshold, best_ignored_iou = threshold;
      for (std::size_t g = 0; g < truth.boxes.size(); ++g) {
        const GroundTruthBox& gt = truth.boxes[g];
        if (gt.label != d.label || matched[g]) continue;
        const double iou = boxIou(d.box, gt.box);
        if (gt.ignore) {
          if (iou >= best_ignored_iou) {
            best_ignored_iou = iou;
            best_ignored = static_cast<int>(g);
          }
        } else if (iou >= best_iou) {
          best_iou = iou;
          best = static_cast<int>(g);
        }
      }
      if (best >= 0) {
        matched[best] = true;
        scored_[d.label][t].push_back({d.confidence, true});
      } else if (best_ignored >= 0) {
        matched[best_ignored] = true;  // neither a hit nor a false positive
      } else {
        scored_[d.label][t].push_back({d.confidence, false});
      }
    }
  }
  for (int label : prompted) {
    if (!core::isGoalCategory(label) || truth.category_present[label]) continue;
    ++absent_pairs_;
    for (const auto& d : detections) {
      if (d.label == label && d.confidence >= absent_confidence_) {
        ++absent_confident_;
        break;
      }
    }
  }
}

std::map<int, ApResult> DetectionMetrics::apByCategory() const {
  std::map<int, ApResult> out;
  for (int c = 0; c < core::kNumGoalCategories; ++c) {
    if (ground_truth_[c] == 0) continue;
    ApResult r;
    r.ground_truth = ground_truth_[c];
    r.detections = detections_[c];
    for (int t = 0; t < kIouThresholds; ++t) {
      std::vector<Scored> s = scored_[c][t];
      // Across frames by confidence; stable, so ties keep frame order.
      std::stable_sort(s.begin(), s.end(), [](const Scored& a, const Scored& b) {
        return a.confidence > b.confidence;
      });
      std::vector<bool> tp(s.size());
      for (std::size_t i = 0; i < s.size(); ++i) tp[i] = s[i].tp;
      r.ap_by_iou.push_back(interpolatedAp(tp, ground_truth_[c]));
    }
    r.ap = std::accumulate(r.ap_by_iou.begin(), r.ap_by_iou.end(), 0.0) / kIouThresholds;
    r.ap50 = r.ap_by_iou[0];
    out[c] = r;
  }
  return out;
}

double DetectionMetrics::apMean() const {
  const auto by = apByCategory();
  double sum = 0.0;
  for (const auto& [c, r] : by) sum += r.ap;
  return by.empty() ? 0.0 : sum / by.size();
}

double DetectionMetrics::ap50Mean() const {
  const auto by = apByCategory();
  double sum = 0.0;
  for (const auto& [c, r] : by) sum += r.ap50;
  return by.empty() ? 0.0 : sum / by.size();
}

double DetectionMetrics::absentConfidentRate() const {
  return absent_pairs_ ? static_cast<double>(absent_confident_) / absent_pairs_ : 0.0;
}

}  // namespace sonar::perception
