#pragma once
// Mask operations every stage uses: a segmenter's mask is cleaned (edge
// erosion, depth-outlier rejection) before its depth is trusted, because
// depth at mask edges mixes object and background (paper §III-A).
#include "hippo/types/frame.h"

namespace hippo {

struct MaskCleanupOptions {
  int erode_px = 2;             // erode the mask edge by this many pixels
  double outlier_mad = 4.0;     // drop depth further than this many MADs from the median
  double outlier_min_m = 0.03;  // ... but never closer than this [m]
  // ... unless joined to the kept pixels by steps of at most this depth
  // between 4-neighbours [m] (0: off), within the silhouette's metric size of
  // the median: a top or side seen at a grazing angle recedes far behind the
  // median depth, smoothly; a stray background pixel jumps.
  double connect_step_m = 0.01;
  void Check() const;
};

// Erodes the mask and removes pixels without depth or with outlying depth.
MaskImage CleanMask(const RgbdFrame& frame, const MaskImage& mask,
                    const MaskCleanupOptions& options = {});

int CountMask(const MaskImage& mask);
bool MaskTouchesBorder(const MaskImage& mask);

}  // namespace hippo
