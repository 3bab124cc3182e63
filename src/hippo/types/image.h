#pragma once
// A plain row-major, interleaved image. Own type rather than Open3D's byte
// buffer so that pixels are typed (float depth, uint8 colour) everywhere.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace hippo {

template <typename T>
struct Image {
  int width = 0, height = 0, channels = 1;
  std::vector<T> data;

  Image() = default;
  Image(int w, int h, int c = 1, T fill = T())
      : width(w), height(h), channels(c), data(size_t(w) * h * c, fill) {}

  bool empty() const { return data.empty(); }
  bool SameSize(int w, int h) const { return width == w && height == h; }
  T& at(int x, int y, int c = 0) { return data[(size_t(y) * width + x) * channels + c]; }
  const T& at(int x, int y, int c = 0) const {
    return data[(size_t(y) * width + x) * channels + c];
  }
};

using ColorImage = Image<uint8_t>;  // RGB, 3 channels
using DepthImage = Image<float>;    // metres, 0 = no measurement
using MaskImage = Image<uint8_t>;   // 1 channel, non-zero = object

// Luma (ITU-R BT.601 weights) of an RGB pixel, in [0, 1].
inline double Luma(const ColorImage& c, int x, int y) {
  return (0.299 * c.at(x, y, 0) + 0.587 * c.at(x, y, 1) + 0.114 * c.at(x, y, 2)) / 255.0;
}

}  // namespace hippo
