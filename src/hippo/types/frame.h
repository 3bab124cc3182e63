#pragma once
#include "hippo/types/camera.h"
#include "hippo/types/image.h"

namespace hippo {

// One RGB-D observation. Depth is in metres (0 = invalid); the mask is
// optional (empty when the frame carries none).
struct RgbdFrame {
  int im_id = -1;
  Intrinsics camera;
  ColorImage color;
  DepthImage depth;
  MaskImage mask;

  // Throws InputError when images and intrinsics disagree in size.
  void Check() const;
};

// Depth in metres from raw sensor counts: counts × depth_scale_mm / 1000
// (BOP's `depth_scale`), correctly rounded to float; every reader (the scene
// layouts, the Python module) goes through it, so frames are identical.
DepthImage DepthFromRaw(const Image<uint16_t>& raw, double depth_scale_mm);

}  // namespace hippo
