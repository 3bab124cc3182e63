#include "hippo/types/camera.h"

#include <cmath>
#include <string>

#include "hippo/util/error.h"

namespace hippo {

void Intrinsics::Check() const {
  auto finite_pos = [](double v) { return std::isfinite(v) && v > 0; };
  Require(finite_pos(fx) && finite_pos(fy), "intrinsics",
          "focal length must be finite and > 0 (fx=" + std::to_string(fx) +
              ", fy=" + std::to_string(fy) + ")");
  Require(std::isfinite(cx) && std::isfinite(cy), "intrinsics", "principal point must be finite");
  Require(width > 0 && height > 0, "intrinsics",
          "image size must be > 0 (" + std::to_string(width) + "x" + std::to_string(height) + ")");
}

Eigen::Matrix3d Intrinsics::K() const {
  Eigen::Matrix3d K;
  K << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return K;
}

Intrinsics Intrinsics::FromK(const Eigen::Matrix3d& K, int width, int height) {
  Intrinsics c;
  c.fx = K(0, 0);
  c.fy = K(1, 1);
  c.cx = K(0, 2);
  c.cy = K(1, 2);
  c.width = width;
  c.height = height;
  return c;
}

}  // namespace hippo
