#include "hippo/track/crop.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "hippo/util/error.h"
#include "hippo/util/parallel.h"

namespace hippo {

void CropOptions::Check() const {
  Require(size >= 16 && size <= 1024, "crop", "size must be in [16, 1024]");
  Require(pad >= 1.0 && pad <= 4.0, "crop", "pad must be in [1, 4]");
  Require(depth_band_m >= 0 && depth_band_m <= 1, "crop", "depth_band_m must be in [0, 1] m");
}

Crop MakeCrop(const Intrinsics& K, const Eigen::Isometry3d& cam_from_obj, const Eigen::Vector3d& center_obj,
              double radius, const CropOptions& o) {
  o.Check();
  Crop c;
  const Eigen::Vector3d p = cam_from_obj * center_obj;
  if (!(p.z() > 1e-3) || !p.allFinite() || !(radius > 0)) return c;
  const Eigen::Vector2d uv = K.Project(p);
  const double half = o.pad * radius * std::max(K.fx, K.fy) / p.z();
  if (!(half > 1) || uv.x() + half < 0 || uv.y() + half < 0 || uv.x() - half > K.width - 1 ||
      uv.y() - half > K.height - 1)
    return c;
  c.u0 = uv.x() - half;
  c.v0 = uv.y() - half;
  c.scale = o.size / (2 * half);
  // Crop pixel i has its centre at image coordinate u0 + (i + 0.5) / scale - 0.5.
  c.camera.fx = K.fx * c.scale;
  c.camera.fy = K.fy * c.scale;
  c.camera.cx = c.scale * (K.cx - c.u0 + 0.5) - 0.5;
  c.camera.cy = c.scale * (K.cy - c.v0 + 0.5) - 0.5;
  c.camera.width = c.camera.height = o.size;
  c.depth_band_m = o.depth_band_m;
  c.valid = true;
  return c;
}

CropObservation WarpToCrop(const RgbdFrame& f, const Crop& c, const MaskImage* mask) {
  CropObservation out;
  WarpToCrop(f, c, mask, &out);
  return out;
}

void WarpToCrop(const RgbdFrame& f, const Crop& c, const MaskImage* mask, CropObservation* out) {
  const int n = c.camera.width;
  auto reset = [n](auto& im, int channels) {
    im.width = im.height = n, im.channels = channels;
    im.data.assign(size_t(n) * n, 0);
  };
  reset(out->depth, 1);
  reset(out->gray, 1);
  if (mask && !mask->empty()) {
    reset(out->mask, 1);
  } else {
    out->mask = MaskImage();
  }
  const int W = f.depth.width, H = f.depth.height;
  const bool color = !f.color.empty();
  const uint8_t* rgb = color ? f.color.data.data() : nullptr;
  // Luma of an RGB pixel ×255 (BT.601, as Luma()).
  const int CW = color ? f.color.width : 0;
  auto luma = [rgb, CW](int x, int y) {
    const uint8_t* p = rgb + (size_t(y) * CW + x) * 3;
    return 0.299f * p[0] + 0.587f * p[1] + 0.114f * p[2];
  };
  // The sampling of a column is the same in every row: tabulate it once.
  struct Column {
    int ui, x0;  // nearest and left bilinear source column (ui < 0: outside)
    float fx;
  };
  thread_local std::vector<Column> cols;
  cols.resize(n);
  for (int i = 0; i < n; ++i) {
    const double u = c.u0 + (i + 0.5) / c.scale - 0.5;
    const int ui = int(std::floor(u + 0.5));
    const int x0 = std::clamp(int(std::floor(u)), 0, W - 2);
    cols[i] = {ui >= 0 && ui < W ? ui : -1, x0, float(std::clamp(u - x0, 0.0, 1.0))};
  }
  const Column* col = cols.data();
  ParallelBlocks(n, kCropBlocks, [&](int, int j0, int j1) {
    for (int j = j0; j < j1; ++j) {
      const double v = c.v0 + (j + 0.5) / c.scale - 0.5;
      const int vi = int(std::floor(v + 0.5));
      if (vi < 0 || vi >= H) continue;
      const int y0 = std::clamp(int(std::floor(v)), 0, H - 2);
      const float fy = float(std::clamp(v - y0, 0.0, 1.0));
      for (int i = 0; i < n; ++i) {
        const Column& k = col[i];
        if (k.ui < 0) continue;
        // Bilinear where the four source pixels are valid and lie within the
        // band (one surface), else the nearest pixel (an edge, a hole): the
        // nearest pixel's depth put at the crop pixel's centre is off by up
        // to half a pixel of the surface's slope, and at a crop's usual
        // scale (0.7 crop px per image px) it skips half the pixels.
        float z = f.depth.at(k.ui, vi);
        if (c.depth_band_m > 0 && z > 0) {
          const float a = f.depth.at(k.x0, y0), b = f.depth.at(k.x0 + 1, y0);
          const float e = f.depth.at(k.x0, y0 + 1), d = f.depth.at(k.x0 + 1, y0 + 1);
          const auto [lo, hi] = std::minmax({a, b, e, d});
          if (lo > 0 && hi - lo < c.depth_band_m) {
            const float fx = k.fx;
            z = (1 - fx) * (1 - fy) * a + fx * (1 - fy) * b + (1 - fx) * fy * e + fx * fy * d;
          }
        }
        out->depth.at(i, j) = z;
        if (!out->mask.empty()) out->mask.at(i, j) = mask->at(k.ui, vi);
        if (color) {
          const int x0 = k.x0;
          const float fx = k.fx;
          out->gray.at(i, j) = ((1 - fx) * (1 - fy) * luma(x0, y0) + fx * (1 - fy) * luma(x0 + 1, y0) +
                                (1 - fx) * fy * luma(x0, y0 + 1) + fx * fy * luma(x0 + 1, y0 + 1)) /
                               255.f;
        }
      }
    }
  });
}

}  // namespace hippo
