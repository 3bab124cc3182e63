#pragma once
// The viewpoint sphere of paper §III-C (Fig. 3): N viewpoints spread
// uniformly on the unit sphere around the object. A frame is a keyframe when
// the camera's view direction, taken from the rotation relative to the first
// frame, is nearest to a viewpoint that is still unoccupied and within an
// angular tolerance of it. The first frame occupies its nearest viewpoint.
#include <Eigen/Geometry>
#include <vector>

namespace hippo {

struct ViewpointOptions {
  int count = 36;                // N (paper: 36); 1 = no mesh updates
  double tolerance_deg = 20.0;   // a view this far from its nearest viewpoint is not a keyframe
  void Check() const;
};

// Exactly n unit vectors on a Fibonacci spiral (golden-angle increments,
// equal-area latitude bands): the spacing is near-uniform for every n.
std::vector<Eigen::Vector3d> FibonacciSphere(int n);

class ViewpointSphere {
 public:
  explicit ViewpointSphere(const ViewpointOptions& options);

  // The first frame's pose: its view direction is aligned with viewpoint 0
  // (the paper aligns it with an arbitrary viewpoint), which is occupied.
  void Start(const Eigen::Isometry3d& cam_from_obj);
  // The viewpoint index if this pose is a keyframe, else -1. Does not occupy.
  int Keyframe(const Eigen::Isometry3d& cam_from_obj) const;
  // Marks a viewpoint occupied (after its mesh update was started).
  void Occupy(int viewpoint) { occupied_.at(viewpoint) = true; }

  // Nearest viewpoint and the angle to it [deg] of a pose.
  int Nearest(const Eigen::Isometry3d& cam_from_obj, double* angle_deg = nullptr) const;
  int occupied_count() const;
  const std::vector<Eigen::Vector3d>& viewpoints() const { return points_; }

 private:
  // Unit direction from the object towards the camera, in the object frame,
  // rotated so that the first frame's direction is viewpoint 0.
  Eigen::Vector3d Direction(const Eigen::Isometry3d& cam_from_obj) const;

  ViewpointOptions options_;
  std::vector<Eigen::Vector3d> points_;
  std::vector<bool> occupied_;
  Eigen::Matrix3d align_ = Eigen::Matrix3d::Identity();
};

}  // namespace hippo
