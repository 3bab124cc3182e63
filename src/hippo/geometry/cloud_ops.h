#pragma once
// Point-cloud steps of the dreamer (paper §III-A): back-projection of the
// masked depth, the SOR filter of Eq. 2 and oriented bounding boxes for the
// scale of Eq. 1.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "hippo/types/frame.h"
#include "hippo/types/mesh.h"

namespace hippo {

// Camera-frame points of the masked pixels with valid depth, with colour.
PointCloud BackprojectMasked(const RgbdFrame& frame, const MaskImage& mask, int stride = 1);

// The mesh's vertices with their normals (computed when the mesh has none):
// the model cloud of the Open3D baselines.
PointCloud VertexCloud(const Mesh& mesh);

enum class SorMode {
  kEq2,  // the paper's Eq. 2: ‖p − μ_N(p)‖ > k σ (distance to the neighbours' centroid)
  kMeanDistance,  // classic SOR (PCL, Open3D): mean distance to the N neighbours > mean + k std
};
const char* ToString(SorMode m);  // "eq2", "mean-distance"
SorMode SorModeFromString(const std::string& s);

struct SorOptions {
  bool enabled = true;
  SorMode mode = SorMode::kEq2;
  int neighbours = 20;  // N in Eq. 2
  // k in Eq. 2. The paper uses k = 300 with its σ; with σ the standard
  // deviation over the cloud of ‖p − μ_N(p)‖ (our reading of Eq. 2), k ≈ 3
  // removes edge and flying pixels while keeping the surface (tests measure it).
  double k = 3.0;
  // σ as median + 1.4826 MAD of ‖p − μ‖ instead of the plain standard
  // deviation, which the outliers themselves inflate.
  bool robust_sigma = false;
  void Check() const;
};

// Eq. 2: drop p when ‖p − μ‖ > k σ, μ the mean of p's N nearest neighbours
// and σ the (robust, see SorOptions) spread of those distances over the cloud.
// Returns the kept indices.
std::vector<size_t> SorInliers(const PointCloud& cloud, const SorOptions& options);
PointCloud SorFilter(const PointCloud& cloud, const SorOptions& options);

struct Obb {
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns, right-handed
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();  // full side lengths [m]
  double MaxSide() const { return extent.maxCoeff(); }
};

enum class ObbMethod {
  kPca,        // principal axes (what Open3D 0.16's GetOrientedBoundingBox does)
  kMinVolume,  // for each PCA axis as "height", the minimum-area rectangle of
               // the projection (rotating calipers); the smallest volume wins
};
const char* ToString(ObbMethod m);  // "pca", "min-volume"
ObbMethod ObbMethodFromString(const std::string& s);

// Throws InputError on fewer than 4 points.
Obb ComputeObb(const std::vector<Eigen::Vector3d>& points,
               ObbMethod method = ObbMethod::kMinVolume);

// Minimum-area enclosing rectangle of 2-D points (rotating calipers over the
// convex hull): returns centre, unit direction of the first side, and sizes.
struct Rect2 {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d dir = Eigen::Vector2d::UnitX();
  Eigen::Vector2d size = Eigen::Vector2d::Zero();
};
Rect2 MinAreaRect(const std::vector<Eigen::Vector2d>& points);
std::vector<Eigen::Vector2d> ConvexHull2(std::vector<Eigen::Vector2d> points);

}  // namespace hippo
