#include "hippo/track/align.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace hippo {
namespace {

Image<float> RandomImage(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.1f, 0.6f);
  Image<float> im(w, h, 1, 0.f);
  for (float& v : im.data) v = u(rng);
  return im;
}

// The appearance residual compares zero-mean normalised patches: an offset
// (exposure, white level) leaves it unchanged, and so does a gain (shading)
// wherever the patch's own contrast is well above the floor sigma0.
TEST(AlignAppearance, LocalNormalizeIgnoresOffsetAndGain) {
  const Image<float> a = RandomImage(40, 30, 7);
  Image<float> b = a;
  for (float& v : b.data) v = 1.7f * v + 0.2f;
  const std::vector<uint8_t> all;
  const Image<float> na = LocalNormalize(a, all, 3, 1e-4), nb = LocalNormalize(b, all, 3, 1e-4);
  double worst = 0;
  for (size_t i = 0; i < na.data.size(); ++i) worst = std::max(worst, double(std::abs(na.data[i] - nb.data[i])));
  EXPECT_LT(worst, 1e-3);
  // The floor matters where contrast is low: a flat patch stays near zero.
  Image<float> flat(20, 20, 1, 0.4f);
  flat.at(10, 10) = 0.41f;
  const Image<float> nf = LocalNormalize(flat, all, 3, 0.03);
  EXPECT_LT(std::abs(nf.at(10, 10)), 0.5);
  // Pixels outside `valid` are neither used nor written.
  std::vector<uint8_t> valid(a.data.size(), 1);
  valid[5] = 0;
  const Image<float> nv = LocalNormalize(a, valid, 3, 1e-4);
  EXPECT_EQ(nv.data[5], 0.f);
}

// Each pyramid level halves the image by 2×2 averaging and carries central
// differences: on a linear ramp the gradient is the slope times 2^level.
TEST(AlignAppearance, PyramidOfARampHasItsSlope) {
  Image<float> ramp(64, 64, 1, 0.f);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) ramp.at(x, y) = 0.01f * x - 0.02f * y;
  AppearancePyramid p;
  BuildPyramid(ramp, 3, &p);
  ASSERT_EQ(p.levels(), 3);
  for (int l = 0; l < 3; ++l) {
    const Image<float>& im = p.level[l];
    EXPECT_EQ(im.width, 64 >> l);
    const int c = im.width / 2;
    EXPECT_NEAR(im.at(c, c, 1), 0.01 * (1 << l), 1e-5) << "level " << l;
    EXPECT_NEAR(im.at(c, c, 2), -0.02 * (1 << l), 1e-5) << "level " << l;
  }
}

}  // namespace
}  // namespace hippo
