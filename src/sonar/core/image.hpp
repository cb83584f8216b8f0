#pragma once

#include <cassert>
#include <cstdint>
#include <vector>

namespace sonar::core {

/// A dense row-major image with interleaved channels: pixel (row, col), channel k lives at
/// data[(row * width + col) * channels + k]. Row 0 is the top of the picture.
template <typename T>
struct Image {
  int width = 0;
  int height = 0;
  int channels = 1;
  std::vector<T> data;

  Image() = default;
  Image(int w, int h, int c, T fill = T{})
      : width(w), height(h), channels(c), data(static_cast<std::size_t>(w) * h * c, fill) {}

  bool empty() const { return data.empty(); }
  T& at(int row, int col, int k = 0) {
    assert(row >= 0 && row < height && col >= 0 && col < width && k >= 0 && k < channels);
    return data[(static_cast<std::size_t>(row) * width + col) * channels + k];
  }
  const T& at(int row, int col, int k = 0) const {
    assert(row >= 0 && row < height && col >= 0 && col < width && k >= 0 && k < channels);
    return data[(static_cast<std::size_t>(row) * width + col) * channels + k];
  }
};

using ImageRgb8 = Image<std::uint8_t>;  ///< 3 channels, R G B.
using ImageF32 = Image<float>;          ///< 1 channel.
using ImageI32 = Image<std::int32_t>;   ///< 1 channel.

}  // namespace sonar::core
