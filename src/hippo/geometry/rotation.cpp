#include "hippo/geometry/rotation.h"

#include <cmath>

namespace hippo {

double RotationErrorDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle() * 180 / M_PI;
}

double RotationErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return RotationErrorDeg(a.linear(), b.linear());
}

}  // namespace hippo
