#include "sonar/viz/step_panel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "sonar/viz/detection_overlay.hpp"
#include "sonar/viz/map_images.hpp"

namespace sonar::viz {

namespace {

constexpr int kTopW = 360, kTopH = 270, kTile = 192;

/// Square crop (in cells) around the mapped area, so every tile has the same scale.
cv::Rect squareCrop(const mapping::FusionMapBuilder& b) {
  const cv::Rect r = mapCrop(b, 20);
  const auto& g = b.maps().geometry;
  const int side = std::min(std::max(r.width, r.height), std::min(g.rows(), g.cols()));
  const int cx = r.x + r.width / 2, cy = r.y + r.height / 2;
  const int x = std::clamp(cx - side / 2, 0, g.cols() - side);
  const int y = std::clamp(cy - side / 2, 0, g.rows() - side);
  return {x, y, side, side};
}

/// Map position -> pixel in a tile drawn from `crop` and resized to kTile.
struct TileFrame {
  core::GridGeometry geometry;
  cv::Rect crop;
  cv::Point operator()(const Eigen::Vector2d& p) const {
    const double s = static_cast<double>(kTile) / crop.width;
    const double col = (p.x() - geometry.origin().x()) / geometry.resolution() - crop.x;
    const double row = (p.y() - geometry.origin().y()) / geometry.resolution() - crop.y;
    return {static_cast<int>(std::lround(col * s)),
            static_cast<int>(std::lround((crop.height - row) * s))};
  }
};

/// A tile drawn by sampling the map cell under each tile pixel (cheaper than drawing the
/// whole crop at 5 cm and shrinking it). `colour(row, col)` gives a cell's colour.
template <typename Pixel = cv::Vec3b, typename F>
cv::Mat sampleTile(const cv::Rect& crop, F&& colour) {
  cv::Mat tile(kTile, kTile, cv::traits::Type<Pixel>::value);
  const double s = static_cast<double>(crop.width) / kTile;
  for (int y = 0; y < kTile; ++y) {
    const int row = crop.y + crop.height - 1 - std::min(crop.height - 1, static_cast<int>(y * s));
    auto* out = tile.ptr<Pixel>(y);
    for (int x = 0; x < kTile; ++x) {
      out[x] = colour(row, crop.x + std::min(crop.width - 1, static_cast<int>(x * s)));
    }
  }
  return tile;
}

cv::Vec3b occupancyColour(const mapping::FusionMaps& m, int r, int c) {
  if (m.frontier(r, c)) return {0, 0, 230};
  if (m.obstacle(r, c)) return {0, 0, 0};
  if (m.explored(r, c)) return {255, 255, 255};
  return {128, 128, 128};
}

void drawAgent(cv::Mat& tile, const TileFrame& f, const core::Pose2& pose) {
  const cv::Point c = f(pose.position_m);
  const Eigen::Vector2d tip =
      pose.position_m + 0.5 * Eigen::Vector2d(std::cos(pose.yaw_rad), std::sin(pose.yaw_rad));
  cv::arrowedLine(tile, c, f(tip), {255, 160, 0}, 2, cv::LINE_AA, 0, 0.4);
  cv::circle(tile, c, 4, {255, 160, 0}, -1, cv::LINE_AA);
}

void label(cv::Mat& img, const std::string& text, cv::Point at, double scale = 0.45) {
  // White on a dark box, without anti-aliasing: an anti-aliased outlined label costs ~0.4 ms,
  // this ~0.01 ms, and a panel has about twenty.
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  cv::rectangle(img, {at.x - 2, at.y - size.height - 3}, {at.x + size.width + 2, at.y + baseline},
                {0, 0, 0}, cv::FILLED);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, {255, 255, 255}, 1, cv::LINE_8);
}

void polyline(cv::Mat& tile, const TileFrame& f, const std::vector<Eigen::Vector2d>& pts,
              const cv::Scalar& colour, int thickness) {
  std::vector<cv::Point> px;
  px.reserve(pts.size());
  for (const auto& p : pts) px.push_back(f(p));
  if (px.size() >= 2) cv::polylines(tile, px, false, colour, thickness, cv::LINE_AA);
}

cv::Mat depthImage(const core::ImageF32& depth) {
  // Near is bright; 0..5 m over the colour map.
  const cv::Mat d(depth.height, depth.width, CV_32FC1, const_cast<float*>(depth.data.data()));
  cv::Mat small, gray, colour;
  cv::resize(d, small, {kTopW, kTopH}, 0, 0, cv::INTER_NEAREST);
  small.convertTo(gray, CV_8UC1, -255.0 / 5.0, 255.0);
  cv::applyColorMap(gray, colour, cv::COLORMAP_VIRIDIS);
  return colour;
}

}  // namespace

PanelCapture capturePanel(const PanelInput& in) {
  PanelCapture cap;
  cap.overlay = in;
  cap.overlay.observation = nullptr;
  cap.overlay.detections = nullptr;
  cap.overlay.builder = nullptr;
  if (in.observation) {
    cap.rgb = in.observation->rgb;
    cap.depth = in.observation->depth;
  }
  if (in.detections) cap.detections = *in.detections;
  if (!in.builder) return cap;
  const auto& m = in.builder->maps();
  const cv::Rect crop = squareCrop(*in.builder);
  auto& out = cap.maps;
  const auto& g = m.geometry;
  out.geometry = core::GridGeometry(g.origin() + Eigen::Vector2d(crop.x, crop.y) * g.resolution(),
                                    g.resolution(), crop.height, crop.width);
  auto cut = [&](const auto& layer) {
    return layer.block(crop.y, crop.x, crop.height, crop.width).eval();
  };
  out.obstacle = cut(m.obstacle);
  out.explored = cut(m.explored);
  out.frontier = cut(m.frontier);
  out.multi_label = cut(m.multi_label);
  out.multi_confidence = cut(m.multi_confidence);
  out.value = cut(m.value);
  cap.has_maps = true;
  return cap;
}

cv::Mat drawPanel(const PanelCapture& cap) {
  const PanelInput& in = cap.overlay;
  cv::Mat panel(kPanelHeight, kPanelWidth, CV_8UC3, cv::Scalar(24, 24, 24));
  // Top row: RGB with detections, depth, caption.
  if (!cap.rgb.empty()) {
    drawDetections(cap.rgb, cap.detections, "", {kTopW, kTopH})
        .copyTo(panel(cv::Rect(0, 0, kTopW, kTopH)));
    label(panel, "RGB + detections", {8, 20});
  }
  if (!cap.depth.empty()) {
    depthImage(cap.depth).copyTo(panel(cv::Rect(kTopW, 0, kTopW, kTopH)));
    label(panel, "depth", {kTopW + 8, 20});
  }
  {
    char buf[160];
    int y = 34;
    const int x = 2 * kTopW + 14;
    auto line = [&](const std::string& s, double scale = 0.48) {
      label(panel, s, {x, y}, scale);
      y += 30;
    };
    line("find: " + in.target, 0.65);
    std::snprintf(buf, sizeof buf, "step %d  %s", in.step, in.action.c_str());
    line(buf);
    std::snprintf(buf, sizeof buf, "SCI %.2f (%s)", in.sci, in.sci_class.c_str());
    line(buf);
    std::snprintf(buf, sizeof buf, "w_pred %.2f  w_vlm %.2f", in.w_pred, in.w_vlm);
    line(buf);
    line("lock: " + in.lock_state);
    if (!in.floor.empty()) line(in.floor);
  }
  if (!cap.has_maps) return panel;

  const auto& maps = cap.maps;
  const cv::Rect crop(0, 0, maps.geometry.cols(), maps.geometry.rows());
  const TileFrame f{maps.geometry, crop};
  const int y0 = kTopH;
  auto place = [&](const cv::Mat& tile, int k, const char* name) {
    tile.copyTo(panel(cv::Rect(k * kTile, y0, kTile, kTile)));
    label(panel, name, {k * kTile + 6, y0 + 16}, 0.42);
  };

  // 1: occupancy, frontiers, trajectory, path, waypoint, goal.
  const cv::Mat occ_base =
      sampleTile(crop, [&](int r, int c) { return occupancyColour(maps, r, c); });
  cv::Mat occ = occ_base.clone();
  polyline(occ, f, in.trajectory_m, {200, 120, 40}, 1);
  polyline(occ, f, in.path_m, {0, 170, 0}, 2);
  if (in.goal_m) cv::drawMarker(occ, f(*in.goal_m), {0, 140, 255}, cv::MARKER_CROSS, 14, 2);
  if (in.waypoint_m) cv::circle(occ, f(*in.waypoint_m), 4, {0, 200, 0}, -1);
  if (in.lock_m) cv::circle(occ, f(*in.lock_m), 9, {255, 0, 255}, 2, cv::LINE_AA);
  drawAgent(occ, f, in.pose);
  place(occ, 0, "map, path, frontiers");

  // 2: multi-object semantic map.
  cv::Mat sem = sampleTile(crop, [&](int r, int c) {
    const int l = maps.multi_label(r, c);
    if (l == mapping::kNoLabel)
      return maps.explored(r, c) ? cv::Vec3b(70, 70, 70) : cv::Vec3b(30, 30, 30);
    const cv::Scalar col = labelColor(l);
    const double a = 0.35 + 0.65 * maps.multi_confidence(r, c);
    return cv::Vec3b(static_cast<uchar>(a * col[0]), static_cast<uchar>(a * col[1]),
                     static_cast<uchar>(a * col[2]));
  });
  drawAgent(sem, f, in.pose);
  place(sem, 1, "objects (SMap_multi)");

  // 3: value map (raw V; the smoothed one differs by a 3x3 blur).
  cv::Mat val;
  cv::applyColorMap(sampleTile<uchar>(crop,
                                      [&](int r, int c) {
                                        return static_cast<uchar>(
                                            std::clamp(maps.value(r, c), 0.0f, 1.0f) * 255.0f);
                                      }),
                    val, cv::COLORMAP_INFERNO);
  drawAgent(val, f, in.pose);
  place(val, 2, "value map V");

  // 4: TPM distance map D over the tile, with the predicted points (computed at a quarter of
  // the tile's resolution and interpolated: it is smooth).
  constexpr int kCoarse = kTile / 4;
  cv::Mat coarse(kCoarse, kCoarse, CV_8UC1, cv::Scalar(0)), dist;
  if (!in.predicted_m.empty()) {
    const double s = static_cast<double>(crop.width) / kCoarse * maps.geometry.resolution();
    const Eigen::Vector2d corner = maps.geometry.origin();
    const double extent = s * kCoarse;
    for (int r = 0; r < kCoarse; ++r) {
      for (int c = 0; c < kCoarse; ++c) {
        const Eigen::Vector2d p = corner + Eigen::Vector2d((c + 0.5) * s, extent - (r + 0.5) * s);
        double d = std::numeric_limits<double>::infinity();
        for (const auto& q : in.predicted_m) d = std::min(d, (p - q).norm());
        coarse.at<uchar>(r, c) = static_cast<uchar>(255.0 * std::max(0.0, 1.0 - d / extent));
      }
    }
  }
  cv::resize(coarse, dist, {kTile, kTile}, 0, 0, cv::INTER_LINEAR);
  cv::Mat tpm;
  cv::applyColorMap(dist, tpm, cv::COLORMAP_MAGMA);
  for (const auto& q : in.predicted_m)
    cv::drawMarker(tpm, f(q), {255, 255, 255}, cv::MARKER_STAR, 14, 2);
  drawAgent(tpm, f, in.pose);
  place(tpm, 3, "TPM distance D");

  // 5: DAR scores on the frontier cells of the last choice, the chosen one marked.
  cv::Mat dar = occ_base * 0.5;
  if (!in.frontier_scores.empty()) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    std::size_t best = 0;
    for (std::size_t i = 0; i < in.frontier_scores.size(); ++i) {
      lo = std::min(lo, in.frontier_scores[i].score);
      hi = std::max(hi, in.frontier_scores[i].score);
      if (in.frontier_scores[i].score > in.frontier_scores[best].score) best = i;
    }
    static const cv::Mat jet = [] {
      cv::Mat ramp(256, 1, CV_8UC1), lut;
      for (int i = 0; i < 256; ++i) ramp.at<uchar>(i, 0) = static_cast<uchar>(i);
      cv::applyColorMap(ramp, lut, cv::COLORMAP_JET);
      return lut;
    }();
    for (const auto& fs : in.frontier_scores) {
      const int k = hi > lo ? static_cast<int>(255.0 * (fs.score - lo) / (hi - lo)) : 255;
      const auto v = jet.at<cv::Vec3b>(std::clamp(k, 0, 255), 0);
      const cv::Point p = f(fs.position_m);
      cv::rectangle(dar, {p.x - 1, p.y - 1}, {p.x + 1, p.y + 1}, cv::Scalar(v[0], v[1], v[2]),
                    cv::FILLED);
    }
    cv::drawMarker(dar, f(in.frontier_scores[best].position_m), {255, 255, 255},
                   cv::MARKER_TILTED_CROSS, 16, 2);
  }
  drawAgent(dar, f, in.pose);
  place(dar, 4, "DAR + choice");
  return panel;
}

cv::Mat drawStepPanel(const PanelInput& input) { return drawPanel(capturePanel(input)); }

}  // namespace sonar::viz
