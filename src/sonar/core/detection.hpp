#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sonar/core/image.hpp"

namespace sonar::core {

/// Pixel rectangle [x0, x1) x [y0, y1) (x = column, y = row).
struct BoxPx {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

/// One detected object in an image: label, confidence, box and a per-pixel mask. The mask
/// covers the box: mask.at(r, c) != 0 means image pixel (box.y0 + r, box.x0 + c) is the object.
struct Detection {
  int label = -1;           ///< Label id (core::objectLabels()).
  double confidence = 0.0;  ///< In [0, 1].
  BoxPx box;
  Image<std::uint8_t> mask;  ///< box.width() x box.height(), 1 channel.

  bool covers(int row, int col) const {
    return col >= box.x0 && col < box.x1 && row >= box.y0 && row < box.y1 &&
           mask.at(row - box.y0, col - box.x0) != 0;
  }
  int maskArea() const {
    int n = 0;
    for (auto v : mask.data) n += v != 0;
    return n;
  }
};

/// How a perception call went. Real backends report timeouts and failures here instead of
/// throwing, so an evaluation never stops on a flaky service.
enum class PerceptionStatus { kOk, kTimeout, kUnavailable, kBadResponse };

}  // namespace sonar::core
