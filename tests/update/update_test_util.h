#pragma once
// Shared by the mesh update tests: loop16 keyframes in the dreamer's object
// frame, at their GT poses (hippo/testing/gt_poses.h).
#include <memory>

#include "hippo/dreamer/dreamer.h"
#include "hippo/io/scene.h"
#include "hippo/testing/gt_poses.h"
#include "hippo/update/mesh_update.h"

namespace hippo::test {

using hippo::GtRelative;
using hippo::PriorInObjectFrame;

// Loop16 image `id` as a keyframe at its GT pose in the dreamer's frame.
inline std::shared_ptr<const Keyframe> GtKeyframe(const Scene& scene, int id,
                                                  const DreamerResult& d, const UpdateOptions& o,
                                                  int frame_index) {
  return std::make_shared<const Keyframe>(MakeKeyframe(scene.LoadFrame(id), scene.LoadMask(id, 0),
                                                       GtRelative(scene, id, d.cam_from_obj),
                                                       frame_index, o));
}

}  // namespace hippo::test
