#pragma once
// Least-squares planes z = a + b u + c v through the trusted depths (mask on,
// depth > 0) of any square window, in O(1) per window from summed-area
// tables of the nine moments. The dreamer's hull extrapolates the depth
// bound of the eroded mask rim with it.
#include <array>
#include <vector>

#include "hippo/types/image.h"

namespace hippo {

class TrustedPlanes {
 public:
  // Only the pixels of the box [u0, u1) x [v0, v1) count (default: all).
  TrustedPlanes(const DepthImage& depth, const MaskImage& trusted, int u0 = 0, int v0 = 0,
                int u1 = 1 << 30, int v1 = 1 << 30);
  // The plane of the trusted pixels within r px of (u, v) (a square window),
  // evaluated at (u, v); `fallback` when they are fewer than 6 or on a line.
  // The result is at most max_step from `fallback`.
  double DepthAt(int u, int v, int r, double fallback, double max_step) const;

 private:
  using Moments = std::array<double, 9>;
  const Moments& At(int x, int y) const { return sums_[size_t(y) * w_ + x]; }  // table coords
  int u0_, v0_, w_, h_;  // the box's corner; the tables' size (box + 1)
  std::vector<Moments> sums_;
};

}  // namespace hippo
