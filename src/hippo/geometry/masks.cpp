#include "hippo/geometry/masks.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "hippo/util/error.h"

namespace hippo {

void MaskCleanupOptions::Check() const {
  Require(erode_px >= 0 && erode_px <= 50, "mask cleanup", "erode_px must be in [0, 50]");
  Require(outlier_mad > 0 && outlier_min_m >= 0, "mask cleanup", "bad outlier settings");
}

int CountMask(const MaskImage& mask) {
  return int(std::count_if(mask.data.begin(), mask.data.end(), [](uint8_t v) { return v != 0; }));
}

bool MaskTouchesBorder(const MaskImage& m) {
  for (int x = 0; x < m.width; ++x)
    if (m.at(x, 0) || m.at(x, m.height - 1)) return true;
  for (int y = 0; y < m.height; ++y)
    if (m.at(0, y) || m.at(m.width - 1, y)) return true;
  return false;
}

namespace {

// One pass of a separable square erosion, along x or along y.
MaskImage ErodeAlong(const MaskImage& m, int r, bool along_x) {
  MaskImage out = m;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) {
      bool all = true;
      for (int k = -r; k <= r && all; ++k) {
        const int xx = along_x ? x + k : x, yy = along_x ? y : y + k;
        all = xx >= 0 && yy >= 0 && xx < m.width && yy < m.height && m.at(xx, yy);
      }
      out.at(x, y) = all ? 255 : 0;
    }
  return out;
}

MaskImage Erode(const MaskImage& m, int r) {
  if (r <= 0) return m;
  return ErodeAlong(ErodeAlong(m, r, true), r, false);  // rows, then columns
}

}  // namespace

MaskImage CleanMask(const RgbdFrame& f, const MaskImage& mask, const MaskCleanupOptions& o) {
  o.Check();
  Require(mask.SameSize(f.depth.width, f.depth.height), "mask",
          "mask is " + std::to_string(mask.width) + "x" + std::to_string(mask.height) + ", depth is " +
              std::to_string(f.depth.width) + "x" + std::to_string(f.depth.height));
  MaskImage out = Erode(mask, o.erode_px);
  std::vector<float> z;
  for (size_t i = 0; i < out.data.size(); ++i) {
    if (out.data[i] && f.depth.data[i] > 0) z.push_back(f.depth.data[i]);
  }
  if (z.empty()) {
    std::fill(out.data.begin(), out.data.end(), 0);
    return out;
  }
  auto mid = z.begin() + z.size() / 2;
  std::nth_element(z.begin(), mid, z.end());
  const double med = *mid;
  std::vector<float> dev(z.size());
  for (size_t i = 0; i < z.size(); ++i) dev[i] = std::abs(z[i] - med);
  std::nth_element(dev.begin(), dev.begin() + dev.size() / 2, dev.end());
  const double tol = std::max(o.outlier_min_m, o.outlier_mad * 1.4826 * dev[dev.size() / 2]);
  for (size_t i = 0; i < out.data.size(); ++i) {
    const float d = f.depth.data[i];
    if (out.data[i] && (d <= 0 || std::abs(d - med) > tol)) out.data[i] = 0;
  }
  return out;
}

}  // namespace hippo
