#include "hippo/geometry/masks.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "hippo/util/error.h"

namespace hippo {

void MaskCleanupOptions::Check() const {
  Require(erode_px >= 0 && erode_px <= 50, "mask cleanup", "erode_px must be in [0, 50]");
  Require(outlier_mad > 0 && outlier_min_m >= 0 && connect_step_m >= 0, "mask cleanup",
          "bad outlier settings");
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
          "mask is " + std::to_string(mask.width) + "x" + std::to_string(mask.height) +
              ", depth is " + std::to_string(f.depth.width) + "x" + std::to_string(f.depth.height));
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
  // Pixels beyond tol but with depth: candidates for the grown set.
  std::vector<uint8_t> far(out.data.size(), 0);
  int lo_u = out.width, hi_u = -1, lo_v = out.height, hi_v = -1;
  for (size_t i = 0; i < out.data.size(); ++i) {
    if (!out.data[i]) continue;
    const int u = int(i % out.width), v = int(i / out.width);
    lo_u = std::min(lo_u, u), hi_u = std::max(hi_u, u), lo_v = std::min(lo_v, v),
    hi_v = std::max(hi_v, v);
    const float d = f.depth.data[i];
    if (d > 0 && std::abs(d - med) > tol) far[i] = 1;
    if (d <= 0 || std::abs(d - med) > tol) out.data[i] = 0;
  }
  if (o.connect_step_m <= 0) return out;
  // Growth from the kept pixels through smooth depth, never further from the
  // median than the silhouette is wide or tall (in metres at that depth): an
  // object is about as deep as it is large.
  const double size_m =
      std::hypot(hi_u - lo_u + 1, hi_v - lo_v + 1) * med / std::max(1e-9, f.camera.fx);
  std::vector<int> todo;
  for (size_t i = 0; i < out.data.size(); ++i)
    if (out.data[i]) todo.push_back(int(i));
  while (!todo.empty()) {
    const int i = todo.back();
    todo.pop_back();
    const int u = i % out.width, v = i / out.width;
    const float di = f.depth.data[size_t(i)];
    for (const auto& [du, dv] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
      const int uu = u + du, vv = v + dv;
      if (uu < 0 || vv < 0 || uu >= out.width || vv >= out.height) continue;
      const int j = vv * out.width + uu;
      if (!far[size_t(j)]) continue;
      const float dj = f.depth.data[size_t(j)];
      if (std::abs(dj - di) > o.connect_step_m || std::abs(dj - med) > size_m) continue;
      far[size_t(j)] = 0, out.data[size_t(j)] = 255;
      todo.push_back(j);
    }
  }
  return out;
}

}  // namespace hippo
