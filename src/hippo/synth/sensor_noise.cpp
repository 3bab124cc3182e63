#include "hippo/synth/sensor_noise.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "hippo/util/error.h"

namespace hippo {

void DepthNoiseOptions::Check() const {
  Require(focal_px > 0 && baseline_m > 0, "depth noise", "focal_px and baseline_m must be > 0");
  Require(subpixel >= 0 && disparity_step_px >= 0, "depth noise", "subpixel and step must be >= 0");
  Require(edge_dropout >= 0 && edge_dropout <= 1 && random_dropout >= 0 && random_dropout <= 1,
          "depth noise", "dropout probabilities must be in [0, 1]");
  Require(min_depth_m >= 0 && max_depth_m > min_depth_m, "depth noise", "bad valid depth range");
}

void ColorNoiseOptions::Check() const {
  Require(sigma >= 0 && sigma < 128, "colour noise", "sigma must be in [0, 128)");
}

void AddDepthNoise(const DepthNoiseOptions& o, uint64_t seed, DepthImage* depth) {
  if (!o.enabled) return;
  o.Check();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const DepthImage clean = *depth;
  const int w = depth->width, h = depth->height;
  const double fb = o.focal_px * o.baseline_m;  // disparity = fb / z
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double z = clean.at(x, y);
      float& out = depth->at(x, y);
      const double g = gauss(rng), u = uni(rng);  // drawn for every pixel: stable streams
      if (z <= 0) continue;
      bool edge = false;
      for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const double zn = clean.at(nx, ny);
        edge |= zn <= 0 || zn - z > o.edge_jump_m;
      }
      if ((edge && u < o.edge_dropout) || u > 1.0 - o.random_dropout) {
        out = 0;
        continue;
      }
      double d = fb / z + o.subpixel * g;  // noise lives in disparity
      if (o.disparity_step_px > 0) d = std::round(d / o.disparity_step_px) * o.disparity_step_px;
      const double zn = d > 0 ? fb / d : 0;
      out = (zn >= o.min_depth_m && zn <= o.max_depth_m) ? float(zn) : 0.f;
    }
  }
}

void AddColorNoise(const ColorNoiseOptions& o, uint64_t seed, ColorImage* color) {
  if (!o.enabled) return;
  o.Check();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, o.sigma);
  for (uint8_t& v : color->data) v = uint8_t(std::clamp(std::lround(v + gauss(rng)), 0L, 255L));
}

}  // namespace hippo
