#include "hippo/update/viewpoint_sphere.h"

#include <algorithm>
#include <cmath>

#include "hippo/util/error.h"

namespace hippo {

void ViewpointOptions::Check() const {
  Require(count >= 1 && count <= 100000, "viewpoints", "count must be in [1, 100000], got " + std::to_string(count));
  Require(tolerance_deg > 0 && tolerance_deg <= 180, "viewpoints", "tolerance_deg must be in (0, 180]");
}

std::vector<Eigen::Vector3d> FibonacciSphere(int n) {
  std::vector<Eigen::Vector3d> out;
  if (n <= 0) return out;
  if (n == 1) return {Eigen::Vector3d::UnitZ()};
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;  // band centres: equal areas
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * i;
    out.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return out;
}

ViewpointSphere::ViewpointSphere(const ViewpointOptions& options) : options_(options) {
  options_.Check();
  points_ = FibonacciSphere(options_.count);
  occupied_.assign(points_.size(), false);
}

Eigen::Vector3d ViewpointSphere::Direction(const Eigen::Isometry3d& cam_from_obj) const {
  // The camera looks along +z; the direction towards it from the object is
  // −z of the camera, expressed in the object frame (rotation only, §III-C).
  const Eigen::Vector3d d = cam_from_obj.linear().transpose() * Eigen::Vector3d(0, 0, -1);
  return align_ * d;
}

void ViewpointSphere::Start(const Eigen::Isometry3d& cam_from_obj) {
  std::fill(occupied_.begin(), occupied_.end(), false);
  align_.setIdentity();
  const Eigen::Vector3d d = Direction(cam_from_obj);
  align_ = Eigen::Quaterniond::FromTwoVectors(d, points_[0]).toRotationMatrix();
  occupied_[0] = true;
}

int ViewpointSphere::Nearest(const Eigen::Isometry3d& cam_from_obj, double* angle_deg) const {
  const Eigen::Vector3d d = Direction(cam_from_obj);
  int best = 0;
  double best_dot = -2;
  for (size_t i = 0; i < points_.size(); ++i) {
    const double c = points_[i].dot(d);
    if (c > best_dot) best_dot = c, best = int(i);
  }
  if (angle_deg) *angle_deg = std::acos(std::clamp(best_dot, -1.0, 1.0)) * 180.0 / M_PI;
  return best;
}

int ViewpointSphere::Keyframe(const Eigen::Isometry3d& cam_from_obj) const {
  double angle = 0;
  const int v = Nearest(cam_from_obj, &angle);
  if (occupied_[v] || angle > options_.tolerance_deg) return -1;
  return v;
}

int ViewpointSphere::occupied_count() const { return int(std::count(occupied_.begin(), occupied_.end(), true)); }

}  // namespace hippo
