#pragma once
// Shared by the mesh update tests: the dreamer's prior and loop16 keyframes
// in the dreamer's object frame, at their GT poses.
#include <memory>

#include "hippo/dreamer/dreamer.h"
#include "hippo/io/scene.h"
#include "hippo/update/mesh_update.h"

namespace hippo::test {

// The dreamer's complete cloud in its object frame: what UpdateMesh takes.
inline PointCloud PriorInObjectFrame(const DreamerResult& d) {
  PointCloud prior = d.prior;
  prior.Transform(d.cam_from_obj.inverse().matrix());
  return prior;
}

// Keyframe k of a loop16 scene in the dreamer's object frame (GT relative pose).
inline Eigen::Isometry3d GtRelative(const Scene& s, int k, const Eigen::Isometry3d& cam0_from_obj) {
  return s.gt().at(k)[0].cam_from_model * s.gt().at(0)[0].cam_from_model.inverse() * cam0_from_obj;
}

// Loop16 image `id` as a keyframe at its GT pose in the dreamer's frame.
inline std::shared_ptr<const Keyframe> GtKeyframe(const Scene& scene, int id,
                                                  const DreamerResult& d, const UpdateOptions& o,
                                                  int frame_index) {
  return std::make_shared<const Keyframe>(MakeKeyframe(scene.LoadFrame(id), scene.LoadMask(id, 0),
                                                       GtRelative(scene, id, d.cam_from_obj),
                                                       frame_index, o));
}

}  // namespace hippo::test
