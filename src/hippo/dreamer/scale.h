#pragma once
// Scale recovery (paper Eq. 1) and alignment of an up-to-scale prior to the
// measured partial cloud.
#include <Eigen/Geometry>
#include <string>

#include "hippo/geometry/cloud_ops.h"
#include "hippo/types/mesh.h"

namespace hippo {

enum class AlignMethod {
  kObbIcp,     // the paper: s = g_max / r_max (Eq. 1), centroids, then point-to-point ICP
  kSimilarity, // Umeyama similarity on pixel correspondences, then point-to-plane ICP
};
const char* ToString(AlignMethod m);  // "obb-icp", "similarity"
AlignMethod AlignMethodFromString(const std::string& s);

struct ScaleOptions {
  AlignMethod method = AlignMethod::kObbIcp;
  ObbMethod obb = ObbMethod::kMinVolume;
  // Side lengths from the trim..1-trim quantiles along the OBB axes rather
  // than the extreme points: Gaussian noise inflates extremes (≈3σ per side).
  double trim = 0.01;
  double icp_max_dist_m = 0.01;  // ICP correspondence distance [m]
  int icp_iterations = 30;
  void Check() const;
};

struct ScaleResult {
  double s = 1.0;       // Eq. 1: estimated units per metre (prior / s is metric)
  double g_max = 0, r_max = 0;
  Eigen::Isometry3d cam_from_scaled = Eigen::Isometry3d::Identity();  // applied after / s
  double icp_fitness = 0, icp_rmse = 0;
};

// `first_view`: the estimated points of the original view (up to scale);
// `measured`: the measured partial cloud (metres). Both SOR-filtered already.
// `camera` is used by kSimilarity to pair points that fall on one pixel.
ScaleResult RecoverScale(const PointCloud& first_view, const PointCloud& measured,
                         const struct Intrinsics& camera, const ScaleOptions& options);

// Applies x ↦ cam_from_scaled · (x / s) to points and normals.
PointCloud ApplyScale(const PointCloud& cloud, const ScaleResult& scale);

}  // namespace hippo
