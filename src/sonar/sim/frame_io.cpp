#include "sonar/sim/frame_io.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sonar/core/error.hpp"
#include "sonar/core/json_reader.hpp"
#include "sonar/sim/topdown.hpp"

namespace sonar::sim {

std::array<std::uint8_t, 3> instanceColor(int object_id) {
  // Golden-angle hues give neighbouring ids distinct colours.
  const double hue = std::fmod(object_id * 137.50776, 360.0) / 60.0;
  const double x = 1.0 - std::abs(std::fmod(hue, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hue)) {
    case 0:
      r = 1, g = x;
      break;
    case 1:
      r = x, g = 1;
      break;
    case 2:
      g = 1, b = x;
      break;
    case 3:
      g = x, b = 1;
      break;
    case 4:
      r = x, b = 1;
      break;
    default:
      r = 1, b = x;
      break;
  }
  auto byte = [](double v) { return static_cast<std::uint8_t>(std::lround(60 + 195 * v)); };
  return {byte(r), byte(g), byte(b)};
}

void writeFramePngs(const core::ImageRgb8& rgb, const core::ImageF32& depth,
                    const core::GroundTruthFrame& truth, const Scene& scene,
                    const std::string& dir) {
  const int w = rgb.width, h = rgb.height;
  cv::Mat bgr(h, w, CV_8UC3), depth_mm(h, w, CV_16UC1), depth_vis(h, w, CV_8UC1),
      semantic(h, w, CV_8UC3);
  std::map<int, cv::Vec3b> room_colors;
  for (const auto& room : scene.rooms) {
    const cv::Scalar c = roomTypeColor(room.type);
    room_colors[room.id] =
        cv::Vec3b(static_cast<uchar>(0.55 * c[0]), static_cast<uchar>(0.55 * c[1]),
                  static_cast<uchar>(0.55 * c[2]));
  }
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      bgr.at<cv::Vec3b>(r, c) = {rgb.at(r, c, 2), rgb.at(r, c, 1), rgb.at(r, c, 0)};
      depth_mm.at<std::uint16_t>(r, c) =
          static_cast<std::uint16_t>(std::lround(1000.0f * depth.at(r, c)));
      // For people: near is bright, 5 m and beyond is black.
      depth_vis.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(
          std::lround(255.0 * std::clamp(1.0 - depth.at(r, c) / 5.0, 0.0, 1.0)));
      const int object = truth.object_id.at(r, c);
      if (object >= 0) {
        const auto col = instanceColor(object);
        semantic.at<cv::Vec3b>(r, c) = {col[2], col[1], col[0]};
      } else {
        const auto it = room_colors.find(truth.room_id.at(r, c));
        semantic.at<cv::Vec3b>(r, c) = it == room_colors.end() ? cv::Vec3b(0, 0, 0) : it->second;
      }
    }
  }
  const std::filesystem::path base(dir);
  writePng(bgr, (base / "rgb.png").string());
  writePng(depth_mm, (base / "depth.png").string());
  writePng(semantic, (base / "semantic.png").string());
  writePng(depth_vis, (base / "depth_vis.png").string());
}

}  // namespace sonar::sim
