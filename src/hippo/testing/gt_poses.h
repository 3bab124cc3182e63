#pragma once
// Shared by `hippo bench update|recon` and the mesh update tests: the
// dreamer's prior and a synthetic scene's GT poses in the dreamer's object
// frame, so that keyframes can be made at exact poses.
#include <Eigen/Geometry>

#include "hippo/dreamer/dreamer.h"
#include "hippo/io/scene.h"

namespace hippo {

// The dreamer's complete cloud in its object frame: what UpdateMesh takes.
inline PointCloud PriorInObjectFrame(const DreamerResult& d) {
  PointCloud prior = d.prior;
  prior.Transform(d.cam_from_obj.inverse().matrix());
  return prior;
}

// Image k's pose of the dreamer's object frame, from the GT relative pose
// between image 0 (where the dreamer's pose is cam0_from_obj) and image k.
inline Eigen::Isometry3d GtRelative(const Scene& s, int k, const Eigen::Isometry3d& cam0_from_obj) {
  return s.gt().at(k)[0].cam_from_model * s.gt().at(0)[0].cam_from_model.inverse() * cam0_from_obj;
}

}  // namespace hippo
