#pragma once
// The render-and-compare crop (FoundationPose's `box_3d` crop, paper §III-B):
// a square window around the projected object centre, ± radius × pad,
// warped to size × size pixels. Rendering happens directly with the crop's
// intrinsics; the observed frame is resampled into the same pixels.
#include <Eigen/Geometry>

#include "hippo/types/frame.h"
#include "hippo/types/mesh.h"

namespace hippo {

struct CropOptions {
  int size = 160;     // crop side [px]
  double pad = 1.2;   // window half side = radius × pad (projected)
  // The observed depth is interpolated bilinearly where its four source
  // pixels are valid and span less than this [m] (one surface), and taken
  // from the nearest pixel elsewhere (edges, holes); 0: the nearest pixel
  // everywhere. The refiner's coarse pass always takes the nearest pixel. Issue 18's GT-mesh
  // benchmark: ADD 0.114 -> 0.077 mm mean on LINEMOD 5 at 1.2 deg a frame (docs/tracker-tuning.md).
  // 1 cm: above a slanted surface's step between pixels and the D435's noise at 1 m (4 mm), below
  // the 2 cm jumps that mark an object's outline.
  double depth_band_m = 0.01;
  void Check() const;
};

struct Crop {
  bool valid = false;      // false: centre behind the camera or window off the image
  Intrinsics camera;       // intrinsics of the crop image (size × size)
  double u0 = 0, v0 = 0;   // window corner in the full image [px]
  double scale = 1;        // crop px per image px
  double depth_band_m = 0;  // CropOptions::depth_band_m
};

// Window around `center_obj` (object frame) of radius `radius_m`.
Crop MakeCrop(const Intrinsics& camera, const Eigen::Isometry3d& cam_from_obj,
              const Eigen::Vector3d& center_obj, double radius_m, const CropOptions& options);

struct CropObservation {
  DepthImage depth;  // resampled [m] (CropOptions::depth_band_m)
  Image<float> gray; // bilinear intensity in [0, 1]
  MaskImage mask;    // resampled mask, empty if none given
};

CropObservation WarpToCrop(const RgbdFrame& frame, const Crop& crop, const MaskImage* mask = nullptr);
// The same into `out`, reusing its buffers.
void WarpToCrop(const RgbdFrame& frame, const Crop& crop, const MaskImage* mask, CropObservation* out);

}  // namespace hippo
