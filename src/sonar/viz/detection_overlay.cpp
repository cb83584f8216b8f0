#include "sonar/viz/detection_overlay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "sonar/core/categories.hpp"

namespace sonar::viz {

cv::Mat toBgr(const core::ImageRgb8& rgb) {
  const cv::Mat in(rgb.height, rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data.data()));
  cv::Mat out;
  cv::cvtColor(in, out, cv::COLOR_RGB2BGR);
  return out;
}

namespace {
cv::Scalar computeLabelColor(int label) {
  const double hue = std::fmod(label * 0.61803398875, 1.0) * 180.0;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 220, 240)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const auto v = bgr.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(v[0]), static_cast<double>(v[1]), static_cast<double>(v[2])};
}
}  // namespace

cv::Scalar labelColor(int label) {
  // Panels colour every map cell by label: look the colour up instead of converting each time.
  static const std::vector<cv::Scalar> table = [] {
    std::vector<cv::Scalar> t;
    for (int l = 0; l < 256; ++l) t.push_back(computeLabelColor(l));
    return t;
  }();
  return label >= 0 && label < static_cast<int>(table.size()) ? table[label]
                                                              : computeLabelColor(label);
}

cv::Mat drawDetections(const core::ImageRgb8& rgb, const std::vector<core::Detection>& detections,
                       const std::string& caption, const cv::Size& size) {
  cv::Mat img = toBgr(rgb);
  const bool scaled = size.width > 0 && size.height > 0 && size != img.size();
  const double sx = scaled ? static_cast<double>(size.width) / img.cols : 1.0;
  const double sy = scaled ? static_cast<double>(size.height) / img.rows : 1.0;
  if (scaled) cv::resize(img, img, size, 0, 0, cv::INTER_LINEAR);
  // A detection's box in the output picture.
  auto outBox = [&](const core::Detection& d) {
    const int x0 = static_cast<int>(d.box.x0 * sx), y0 = static_cast<int>(d.box.y0 * sy);
    const int x1 = std::max(x0 + 1, static_cast<int>(d.box.x1 * sx));
    const int y1 = std::max(y0 + 1, static_cast<int>(d.box.y1 * sy));
    return cv::Rect(x0, y0, x1 - x0, y1 - y0);
  };
  for (const auto& d : detections) {
    if (d.mask.empty()) continue;
    // Tint the masked pixels: 55 % picture, 45 % label colour.
    const cv::Rect box = outBox(d);
    if ((box & cv::Rect(0, 0, img.cols, img.rows)) != box) continue;  // not inside the frame
    cv::Mat mask(d.mask.height, d.mask.width, CV_8UC1,
                 const_cast<std::uint8_t*>(d.mask.data.data()));
    if (scaled) cv::resize(mask, mask, box.size(), 0, 0, cv::INTER_NEAREST);
    cv::Mat roi = img(box), tinted;
    cv::addWeighted(roi, 0.55, cv::Mat(roi.size(), roi.type(), labelColor(d.label)), 0.45, 0.0,
                    tinted);
    tinted.copyTo(roi, mask);
  }
  for (const auto& d : detections) {
    const cv::Scalar col = labelColor(d.label);
    const cv::Rect box = outBox(d);
    cv::rectangle(img, box.tl(), box.br() - cv::Point(1, 1), col, scaled ? 1 : 2);
    char text[96];
    const std::string name = d.label >= 0 && d.label < static_cast<int>(core::objectLabels().size())
                                 ? core::objectLabels()[d.label]
                                 : "?";
    std::snprintf(text, sizeof(text), "%s %.2f", name.c_str(), d.confidence);
    const cv::Point at(box.x + 2, std::max(14, box.y - 4));
    // Plain text on a dark box (anti-aliased outlined text is ~40x slower; videos draw this
    // every step).
    int baseline = 0;
    const cv::Size extent = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &baseline);
    cv::rectangle(img, {at.x - 1, at.y - extent.height - 2},
                  {at.x + extent.width + 1, at.y + baseline}, {0, 0, 0}, cv::FILLED);
    cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, col, 1, cv::LINE_8);
  }
  if (!caption.empty()) {
    cv::putText(img, caption, {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 4, cv::LINE_AA);
    cv::putText(img, caption, {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {255, 255, 255}, 1,
                cv::LINE_AA);
  }
  return img;
}

}  // namespace sonar::viz
