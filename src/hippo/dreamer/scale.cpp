#include "hippo/dreamer/scale.h"

#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>

#include "hippo/types/camera.h"
#include "hippo/util/enum_names.h"
#include "hippo/util/error.h"
#include "hippo/util/parallel.h"

namespace hippo {

HIPPO_ENUM_NAMES(AlignMethod, "scale: method", {AlignMethod::kObbIcp, "obb-icp"},
                 {AlignMethod::kSimilarity, "similarity"})

namespace reg = open3d::pipelines::registration;

void ScaleOptions::Check() const {
  Require(icp_max_dist_m > 0 && icp_iterations >= 0, "scale", "bad ICP settings");
  Require(trim >= 0 && trim < 0.2, "scale", "trim must be in [0, 0.2)");
}

PointCloud ApplyScale(const PointCloud& cloud, const ScaleResult& sr) {
  PointCloud out = cloud;
  for (auto& p : out.points_) p = sr.cam_from_scaled * (p / sr.s);
  for (auto& n : out.normals_) n = sr.cam_from_scaled.linear() * n;
  return out;
}

namespace {
double TrimmedMaxSide(const std::vector<Eigen::Vector3d>& pts, const Obb& box, const ScaleOptions& o) {
  if (o.trim <= 0) return box.MaxSide();
  double best = 0;
  std::vector<double> t(pts.size());
  for (int a = 0; a < 3; ++a) {
    for (size_t i = 0; i < pts.size(); ++i) t[i] = box.axes.col(a).dot(pts[i]);
    const size_t lo = size_t(o.trim * (t.size() - 1)), hi = t.size() - 1 - lo;
    std::nth_element(t.begin(), t.begin() + lo, t.end());
    const double tlo = t[lo];
    std::nth_element(t.begin(), t.begin() + hi, t.end());
    best = std::max(best, t[hi] - tlo);
  }
  return best;
}
}  // namespace

ScaleResult RecoverScale(const PointCloud& first_view, const PointCloud& measured,
                         const Intrinsics& camera, const ScaleOptions& o) {
  o.Check();
  Require(first_view.points_.size() >= 10, "scale recovery", "first-view cloud has too few points");
  Require(measured.points_.size() >= 10, "scale recovery", "measured cloud has too few points");
  ScaleResult r;
  // Eq. 1: s = g_max / r_max from the OBBs of the two views of the same surface.
  // Both side lengths along the measured cloud's OBB axes: the estimated
  // first view is the same surface in the same camera frame, only scaled
  // about the camera centre, so its box has the same axes, and the few
  // outliers that survive SOR cannot tilt it.
  const Obb box = ComputeObb(measured.points_, o.obb);
  Obb first_box = box;
  if (o.trim <= 0) first_box = ComputeObb(first_view.points_, o.obb);
  r.g_max = TrimmedMaxSide(first_view.points_, first_box, o);
  r.r_max = TrimmedMaxSide(measured.points_, box, o);
  Require(r.r_max > 0 && r.g_max > 0, "scale recovery", "degenerate bounding box");
  r.s = r.g_max / r.r_max;

  PointCloud target = measured;
  Eigen::Matrix4d init = Eigen::Matrix4d::Identity();
  if (o.method == AlignMethod::kSimilarity) {
    // A point and its scaled copy project to the same pixel, so pixels pair
    // the estimated and the measured points; Umeyama fits s, R, t to the pairs.
    std::map<std::pair<int, int>, Eigen::Vector3d> by_pixel;
    for (const auto& p : measured.points_) {
      const Eigen::Vector2d uv = camera.Project(p);
      by_pixel[{int(std::lround(uv.x())), int(std::lround(uv.y()))}] = p;
    }
    std::vector<Eigen::Vector3d> src, dst;
    for (const auto& p : first_view.points_) {
      if (p.z() <= 0) continue;
      const Eigen::Vector2d uv = camera.Project(p);
      auto it = by_pixel.find({int(std::lround(uv.x())), int(std::lround(uv.y()))});
      if (it != by_pixel.end()) src.push_back(p), dst.push_back(it->second);
    }
    if (src.size() >= 10) {
      Eigen::Matrix3Xd S(3, src.size()), D(3, dst.size());
      for (size_t i = 0; i < src.size(); ++i) S.col(i) = src[i], D.col(i) = dst[i];
      const Eigen::Matrix4d T = Eigen::umeyama(S, D, true);
      const double c = T.block<3, 3>(0, 0).col(0).norm();
      r.s = 1.0 / c;
      init.block<3, 3>(0, 0) = T.block<3, 3>(0, 0) / c;
      init.block<3, 1>(0, 3) = T.block<3, 1>(0, 3);
    }
    target.EstimateNormals(open3d::geometry::KDTreeSearchParamKNN(20));
  }
  PointCloud source = first_view;
  for (auto& p : source.points_) p /= r.s;
  if (o.method == AlignMethod::kObbIcp) {
    init.block<3, 1>(0, 3) = measured.GetCenter() - source.GetCenter();
  }
  if (o.icp_iterations > 0) {
    const reg::ICPConvergenceCriteria crit(1e-7, 1e-7, o.icp_iterations);
    const SerialOpenMpScope serial;  // reproducible first pose
    reg::RegistrationResult icp;
    if (o.method == AlignMethod::kObbIcp) {
      icp = reg::RegistrationICP(source, target, o.icp_max_dist_m, init,
                                 reg::TransformationEstimationPointToPoint(false), crit);
    } else {
      icp = reg::RegistrationICP(source, target, o.icp_max_dist_m, init,
                                 reg::TransformationEstimationPointToPlane(), crit);
    }
    init = icp.transformation_;
    r.icp_fitness = icp.fitness_;
    r.icp_rmse = icp.inlier_rmse_;
  }
  r.cam_from_scaled.matrix() = init;
  return r;
}

}  // namespace hippo
