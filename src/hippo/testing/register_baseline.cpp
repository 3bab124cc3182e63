#include "hippo/testing/register_baseline.h"

#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/pipelines/registration/CorrespondenceChecker.h>
#include <open3d/pipelines/registration/Feature.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>
#include <open3d/utility/Random.h>

#include "hippo/geometry/cloud_ops.h"

namespace hippo {

FpfhRegisterResult RegisterFpfhRansac(const Mesh& mesh, const RgbdFrame& frame,
                                      const MaskImage& mask, double voxel_m) {
  namespace reg = open3d::pipelines::registration;
  using open3d::geometry::KDTreeSearchParamHybrid;
  FpfhRegisterResult res;
  const auto source = VertexCloud(mesh).VoxelDownSample(voxel_m);
  const auto target = BackprojectMasked(frame, mask).VoxelDownSample(voxel_m);
  if (source->points_.size() < 10 || target->points_.size() < 10) {
    res.status = RegisterStatus::kTooLittleDepthInMask;
    res.message = std::to_string(target->points_.size()) + " observed and " +
                  std::to_string(source->points_.size()) + " model voxels";
    return res;
  }
  // The recipe of Open3D's global registration tutorial: normals at 2 voxels,
  // FPFH at 5, matches and ICP at 1.5 voxels.
  source->NormalizeNormals();
  target->EstimateNormals(KDTreeSearchParamHybrid(2 * voxel_m, 30));
  target->OrientNormalsTowardsCameraLocation(Eigen::Vector3d::Zero());
  const auto fs = reg::ComputeFPFHFeature(*source, KDTreeSearchParamHybrid(5 * voxel_m, 100));
  const auto ft = reg::ComputeFPFHFeature(*target, KDTreeSearchParamHybrid(5 * voxel_m, 100));
  const double d = 1.5 * voxel_m;
  const reg::CorrespondenceCheckerBasedOnEdgeLength edge(0.9);
  const reg::CorrespondenceCheckerBasedOnDistance dist(d);
  open3d::utility::random::Seed(0);  // the same hypotheses every run
  const auto ransac = reg::RegistrationRANSACBasedOnFeatureMatching(
      *source, *target, *fs, *ft, true, d, reg::TransformationEstimationPointToPoint(false), 3,
      {edge, dist}, reg::RANSACConvergenceCriteria(100000, 0.999));
  const auto icp = reg::RegistrationICP(*source, *target, d, ransac.transformation_,
                                        reg::TransformationEstimationPointToPlane(),
                                        reg::ICPConvergenceCriteria(1e-6, 1e-6, 30));
  res.cam_from_obj.matrix() = icp.transformation_;
  res.status = RegisterStatus::kOk;
  res.fitness = icp.fitness_;
  return res;
}

}  // namespace hippo
