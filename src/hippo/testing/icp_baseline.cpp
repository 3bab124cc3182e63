#include "hippo/testing/icp_baseline.h"

#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>

#include <chrono>

#include "hippo/geometry/cloud_ops.h"
#include "hippo/util/timer.h"

namespace hippo {

SequenceResult TrackSceneIcpBaseline(const Scene& scene, const Mesh& mesh, int obj_id,
                                     IcpTarget which, double voxel_m, double max_dist_m) {
  namespace reg = open3d::pipelines::registration;
  const auto frames = scene.FramesShowing(obj_id);
  const PointCloud model = VertexCloud(mesh);
  Eigen::Isometry3d pose = scene.gt().at(frames[0].first)[frames[0].second].cam_from_model;
  SequenceResult res;
  for (const auto& [im, k] : frames) {
    const RgbdFrame f = scene.LoadFrame(im);
    const MaskImage mask = scene.LoadMask(im, k, true);
    const auto t0 = std::chrono::steady_clock::now();
    const auto observed = BackprojectMasked(f, mask).VoxelDownSample(voxel_m);
    PointCloud placed = model;
    placed.Transform(pose.matrix());
    const reg::ICPConvergenceCriteria stop(1e-6, 1e-6, 30);
    if (observed->points_.size() >= 10 && which == IcpTarget::kModel) {
      // ICP moves the observation onto the model at the current estimate,
      // T · observed ≈ model(pose), so the object is at T⁻¹ · pose.
      const auto icp =
          reg::RegistrationICP(*observed, placed, max_dist_m, Eigen::Matrix4d::Identity(),
                               reg::TransformationEstimationPointToPlane(), stop);
      Eigen::Isometry3d T;
      T.matrix() = icp.transformation_;
      pose = T.inverse() * pose;
    } else if (observed->points_.size() >= 10) {
      // The model moves onto the observation: T · model(pose) ≈ observed.
      observed->EstimateNormals(open3d::geometry::KDTreeSearchParamHybrid(3 * voxel_m, 30));
      observed->OrientNormalsTowardsCameraLocation(Eigen::Vector3d::Zero());
      const auto icp =
          reg::RegistrationICP(placed, *observed, max_dist_m, Eigen::Matrix4d::Identity(),
                               reg::TransformationEstimationPointToPlane(), stop);
      Eigen::Isometry3d T;
      T.matrix() = icp.transformation_;
      pose = T * pose;
    }
    const double ms = MsSince(t0);
    res.poses.push_back({scene.scene_id(), im, obj_id, 1.0, pose, ms * 1e-3});
    res.status.push_back(TrackStatus::kTracking);
    res.ms.push_back(ms);
  }
  return res;
}

}  // namespace hippo
