#pragma once
// A RealSense-D435-like depth noise model and RGB noise. Stereo depth error
// grows with z²: σ_z = subpixel · z² / (f · B) (the standard stereo RMS
// error formula); disparity is quantised to `disparity_step_px`; pixels at
// depth discontinuities drop out, as stereo matching fails there.
#include <cstdint>

#include "hippo/types/image.h"

namespace hippo {

struct DepthNoiseOptions {
  bool enabled = false;
  double focal_px = 390;          // depth imager focal length at 640 px [px]
  double baseline_m = 0.05;       // stereo baseline [m]
  double subpixel = 0.08;         // RMS disparity error [px]
  double disparity_step_px = 1.0 / 32;  // disparity quantisation [px]
  double edge_jump_m = 0.02;      // a neighbour this much farther marks an edge [m]
  double edge_dropout = 0.5;      // probability that an edge pixel is lost
  double random_dropout = 0.002;  // probability that any pixel is lost
  double min_depth_m = 0.1, max_depth_m = 6.0;  // valid range [m]
  void Check() const;
};

struct ColorNoiseOptions {
  bool enabled = false;
  double sigma = 2.0;  // Gaussian noise std [0..255 grey levels]
  void Check() const;
};

// Both functions are deterministic for a given seed.
void AddDepthNoise(const DepthNoiseOptions& options, uint64_t seed, DepthImage* depth);
void AddColorNoise(const ColorNoiseOptions& options, uint64_t seed, ColorImage* color);

}  // namespace hippo
