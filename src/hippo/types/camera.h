#pragma once
// Pinhole camera intrinsics, OpenCV convention (DESIGN.md §2): x right, y down,
// z forward; pixel (u, v) has its centre at integer coordinates.
#include <Eigen/Core>

namespace hippo {

struct Intrinsics {
  double fx = 0, fy = 0;  // focal lengths [px]
  double cx = 0, cy = 0;  // principal point [px]
  int width = 0, height = 0;  // image size [px]

  // Throws InputError when a value is zero, negative, NaN or infinite.
  void Check() const;

  Eigen::Matrix3d K() const;
  static Intrinsics FromK(const Eigen::Matrix3d& K, int width, int height);

  Eigen::Vector2d Project(const Eigen::Vector3d& p_cam) const {
    return {fx * p_cam.x() / p_cam.z() + cx, fy * p_cam.y() / p_cam.z() + cy};
  }
  Eigen::Vector3d Backproject(double u, double v, double z) const {
    return {(u - cx) * z / fx, (v - cy) * z / fy, z};
  }
};

}  // namespace hippo
