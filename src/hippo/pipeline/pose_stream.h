#pragma once
// One JSON line per frame while the camera runs (`hippo track
// --stream-poses`): what a grasp planner consumes, as in the paper's
// grasping demo (§IV-E): the pose, its status and score, and the object's
// oriented bounding box in the camera frame, taken from the mesh the frame
// was tracked with.
#include <memory>
#include <nlohmann/json.hpp>

#include "hippo/geometry/cloud_ops.h"
#include "hippo/pipeline/run_scene.h"

namespace hippo {

class PoseStream {
 public:
  // {"im_id", "frame", "status", "score", "mesh_version", "track_ms",
  //  "cam_from_obj": 4×4 row-major [m] or null, "box": {"center": [m],
  //  "cam_from_box": 3×3 row-major, "size": full side lengths [m]} or null}.
  // The box is recomputed only when the mesh changes.
  nlohmann::ordered_json Line(const SceneFrameRecord& frame, const Pipeline& pipeline);

 private:
  std::shared_ptr<const Mesh> boxed_;  // the mesh `box_` belongs to
  Obb box_;                            // object frame
};

}  // namespace hippo
