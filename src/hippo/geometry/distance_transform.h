#pragma once
// Exact Euclidean distance transforms of masks (Felzenszwalb & Huttenlocher
// 2012): the silhouette constraint of the dreamer's hull (paper §III-A) and
// the refiner's contour-to-mask term (§III-B) both measure distances to a
// mask boundary.
#include "hippo/types/image.h"

namespace hippo {

// Signed distance in pixels to the mask boundary, negative inside.
Image<float> SignedDistancePx(const MaskImage& mask);

}  // namespace hippo
