#include "sonar/viz/map_images.hpp"

#include <filesystem>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sonar/core/json_reader.hpp"
#include "sonar/viz/detection_overlay.hpp"

namespace sonar::viz {

cv::Rect mapCrop(const mapping::FusionMapBuilder& builder, int margin) {
  const auto [lo, hi] = builder.touchedBounds();
  const auto& g = builder.maps().geometry;
  if (hi.row < 0) return {0, 0, std::min(g.cols(), 100), std::min(g.rows(), 100)};
  const int c0 = std::max(0, lo.col - margin), r0 = std::max(0, lo.row - margin);
  const int c1 = std::min(g.cols() - 1, hi.col + margin),
            r1 = std::min(g.rows() - 1, hi.row + margin);
  return {c0, r0, c1 - c0 + 1, r1 - r0 + 1};
}

namespace {
// Image row of a map row: +y (rows) point up in pictures.
int imageRow(const cv::Rect& crop, int row) { return crop.y + crop.height - 1 - row; }
}  // namespace

cv::Mat drawOccupancy(const mapping::FusionMaps& maps, const cv::Rect& crop,
                      const core::CellIndex* agent) {
  cv::Mat img(crop.height, crop.width, CV_8UC3);
  for (int r = crop.y; r < crop.y + crop.height; ++r) {
    for (int c = crop.x; c < crop.x + crop.width; ++c) {
      cv::Vec3b px(128, 128, 128);
      if (maps.explored(r, c)) px = {255, 255, 255};
      if (maps.obstacle(r, c)) px = {0, 0, 0};
      if (maps.frontier(r, c)) px = {0, 0, 230};
      img.at<cv::Vec3b>(imageRow(crop, r), c - crop.x) = px;
    }
  }
  if (agent && crop.contains({agent->col, agent->row})) {
    cv::circle(img, {agent->col - crop.x, imageRow(crop, agent->row)}, 4, {230, 120, 0}, -1);
  }
  return img;
}

cv::Mat drawMultiObject(const mapping::FusionMaps& maps, const cv::Rect& crop) {
  cv::Mat img(crop.height, crop.width, CV_8UC3, cv::Scalar(30, 30, 30));
  for (int r = crop.y; r < crop.y + crop.height; ++r) {
    for (int c = crop.x; c < crop.x + crop.width; ++c) {
      auto& px = img.at<cv::Vec3b>(imageRow(crop, r), c - crop.x);
      if (maps.explored(r, c)) px = {70, 70, 70};
      const int label = maps.multi_label(r, c);
      if (label == mapping::kNoLabel) continue;
      const cv::Scalar col = labelColor(label);
      const double a = 0.35 + 0.65 * maps.multi_confidence(r, c);
      px = {static_cast<uchar>(a * col[0]), static_cast<uchar>(a * col[1]),
            static_cast<uchar>(a * col[2])};
    }
  }
  return img;
}

cv::Mat drawScalar(const mapping::FusionMaps::FloatLayer& layer, const cv::Rect& crop,
                   float max_value) {
  cv::Mat gray(crop.height, crop.width, CV_8UC1);
  for (int r = crop.y; r < crop.y + crop.height; ++r) {
    for (int c = crop.x; c < crop.x + crop.width; ++c) {
      gray.at<uchar>(imageRow(crop, r), c - crop.x) =
          static_cast<uchar>(std::clamp(layer(r, c) / max_value, 0.0f, 1.0f) * 255.0f);
    }
  }
  cv::Mat color;
  cv::applyColorMap(gray, color, cv::COLORMAP_INFERNO);
  return color;
}

void saveMapPngs(const mapping::FusionMapBuilder& builder, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const auto& maps = builder.maps();
  const cv::Rect crop = mapCrop(builder);
  auto write = [&](const cv::Mat& img, const std::string& name) {
    cv::Mat big;
    cv::resize(img, big, cv::Size(), 2.0, 2.0, cv::INTER_NEAREST);
    std::vector<unsigned char> bytes;
    cv::imencode(".png", big, bytes);
    core::writeFileAtomic((std::filesystem::path(dir) / name).string(),
                          std::string(bytes.begin(), bytes.end()));
  };
  write(drawOccupancy(maps, crop), "obstacle_explored_frontier.png");
  write(drawMultiObject(maps, crop), "semantic_multi.png");
  write(drawScalar(maps.target_confidence, crop), "confidence_target.png");
  write(drawScalar(maps.value, crop), "value.png");
  write(drawScalar(builder.smoothedValue(), crop), "value_smoothed.png");
}

}  // namespace sonar::viz
