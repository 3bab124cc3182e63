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

}  // namespace hippo
