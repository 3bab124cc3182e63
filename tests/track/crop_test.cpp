// The crop's depth resampling (crop.h): on one surface the crop pixel gets
// the depth at its own centre, across an outline never a mix of the two
// sides.
#include "hippo/track/crop.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hippo {
namespace {

// A 640 x 480 frame whose depth is z(u) = z0 + slope * u [m] for u < step_u
// and `far` beyond (an outline), and the crop of a 10 cm sphere 0.6 m ahead:
// about 0.66 crop px per image px.
struct Plane {
  double z0 = 0.55, slope = 0.0005;  // 0.5 mm a pixel: a surface at about 45 degrees
  int step_u = 1000;                 // no outline
  double far = 0.9;
  double At(double u) const { return u < step_u - 0.5 ? z0 + slope * u : far; }
};

RgbdFrame PlaneFrame(const Plane& p) {
  RgbdFrame f;
  f.camera.width = 640, f.camera.height = 480, f.camera.fx = f.camera.fy = 600;
  f.camera.cx = 319.5, f.camera.cy = 239.5;
  f.depth = DepthImage(640, 480, 1, 0.f);
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) f.depth.at(u, v) = float(p.At(u));
  return f;
}

Crop CropAhead(const RgbdFrame& f, double band_m) {
  CropOptions o;
  o.depth_band_m = band_m;
  Eigen::Isometry3d cam_from_obj = Eigen::Isometry3d::Identity();
  cam_from_obj.translation() = Eigen::Vector3d(0.01, 0.004, 0.6);  // off the pixel grid
  const Crop c = MakeCrop(f.camera, cam_from_obj, Eigen::Vector3d::Zero(), 0.1, o);
  EXPECT_TRUE(c.valid);
  EXPECT_LT(c.scale, 0.8);
  return c;
}

// The image column of crop column i's centre.
double SourceU(const Crop& c, int i) { return c.u0 + (i + 0.5) / c.scale - 0.5; }

TEST(TrackCrop, DepthOnASlantedSurfaceIsTheDepthAtThePixelCentre) {
  const Plane p;
  const RgbdFrame f = PlaneFrame(p);
  double worst_bilinear = 0, worst_nearest = 0;
  for (double band : {0.01, 0.0}) {
    const Crop c = CropAhead(f, band);
    const CropObservation obs = WarpToCrop(f, c);
    const int n = c.camera.width;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double e = std::abs(obs.depth.at(i, j) - p.At(SourceU(c, i)));
        (band > 0 ? worst_bilinear : worst_nearest) =
            std::max(band > 0 ? worst_bilinear : worst_nearest, e);
      }
  }
  // Float rounding only, against up to half a pixel's slope (0.25 mm).
  EXPECT_LT(worst_bilinear, 2e-6);
  EXPECT_GT(worst_nearest, 0.2 * p.slope)
      << "nearest sampling showed no error: the test shows nothing";
}

TEST(TrackCrop, DepthAcrossAnOutlineIsNeverAMix) {
  Plane p;
  p.step_u = 320;
  const RgbdFrame f = PlaneFrame(p);
  const Crop c = CropAhead(f, 0.01);
  const CropObservation obs = WarpToCrop(f, c);
  int near_px = 0, far_px = 0;
  for (int i = 0; i < c.camera.width; ++i) {
    const double z = obs.depth.at(i, c.camera.height / 2), u = SourceU(c, i);
    if (std::abs(z - p.far) < 1e-5) {
      ++far_px;
      EXPECT_GT(u, p.step_u - 1.5) << i;  // the far side, or the nearest pixel's
    } else {
      ++near_px;
      // The near plane: its depth at this centre, or the nearest pixel's beside the step.
      EXPECT_LT(std::abs(z - p.At(std::min(u, p.step_u - 1.0))), p.slope + 1e-6) << i;
    }
  }
  EXPECT_GT(near_px, 20);
  EXPECT_GT(far_px, 20);
}

TEST(TrackCrop, OptionsAreChecked) {
  CropOptions o;
  o.depth_band_m = -0.01;
  EXPECT_ANY_THROW(o.Check());
  o.depth_band_m = 0;
  EXPECT_NO_THROW(o.Check());
}

}  // namespace
}  // namespace hippo
