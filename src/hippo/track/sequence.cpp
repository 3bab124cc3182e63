#include "hippo/track/sequence.h"

#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>

#include <chrono>

#include "hippo/dreamer/cloud_ops.h"
#include "hippo/eval/surface_sampling.h"
#include "hippo/util/error.h"
#include "hippo/util/timer.h"

namespace hippo {

void SequenceOptions::Check() const {
  Require(obj_id > 0, "track", "obj_id must be > 0");
  tracker.Check();
}

namespace {

// Image ids showing the object, with their GT index, in order.
std::vector<std::pair<int, int>> FramesWithObject(const BopScene& scene, int obj_id) {
  std::vector<std::pair<int, int>> out;
  for (int im : scene.ImageIds())
    if (auto k = scene.GtIndex(im, obj_id)) out.emplace_back(im, *k);
  Require(!out.empty(), scene.dir().string(),
          "object " + std::to_string(obj_id) + " is in no GT frame");
  return out;
}

}  // namespace

SequenceResult TrackSceneFromGt(const BopScene& scene, const Mesh& mesh, const SequenceOptions& o) {
  o.Check();
  const auto frames = FramesWithObject(scene, o.obj_id);
  Tracker tracker(mesh, o.tracker);
  if (o.init_register) {
    const RgbdFrame f0 = scene.LoadFrame(frames[0].first);
    const RegisterResult r =
        tracker.Start(f0, scene.LoadMask(frames[0].first, frames[0].second, true));
    Require(r.valid, scene.dir().string(), "registration on the first frame failed: " + r.status);
  } else {
    tracker.Reset(scene.gt().at(frames[0].first)[frames[0].second].cam_from_model);
  }
  SequenceResult res;
  for (const auto& [im, k] : frames) {
    const RgbdFrame f = scene.LoadFrame(im);
    MaskImage mask;
    if (o.use_gt_mask) mask = scene.LoadMask(im, k, true);
    const auto t0 = std::chrono::steady_clock::now();
    const TrackResult t = tracker.Track(f, o.use_gt_mask ? &mask : nullptr);
    const double ms = MsSince(t0);
    res.poses.push_back({scene.scene_id(), im, o.obj_id, t.score, t.cam_from_obj, ms * 1e-3});
    res.status.push_back(ToString(t.status));
    res.ms.push_back(ms);
  }
  return res;
}

SequenceResult TrackSceneIcpBaseline(const BopScene& scene, const Mesh& mesh, int obj_id,
                                     IcpTarget which, double voxel_m, double max_dist_m) {
  namespace reg = open3d::pipelines::registration;
  const auto frames = FramesWithObject(scene, obj_id);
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
    res.status.push_back("tracking");
    res.ms.push_back(ms);
  }
  return res;
}

}  // namespace hippo
