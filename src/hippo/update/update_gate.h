#pragma once
// The quality gate of a mesh update (issue 19 item 3): an update is swapped
// in only when it explains the recent keyframes' measured depth at least
// about as well as the mesh in use. It catches an update that opens or
// loses measured surface (the tomato soup can whose lid went missing at 16
// loop16 frames: Chamfer 0.78 → 7.68).
#include <memory>
#include <vector>

#include "hippo/types/mesh.h"
#include "hippo/update/mesh_update.h"

namespace hippo {

struct GateOptions {
  bool enabled = true;
  int recent_keyframes = 4;   // the newest keyframes that judge
  double inlier_m = 0.004;    // a measured point is explained when the render is this close [m]
  // Accept when the candidate explains at least (current − tolerance): the
  // share's sampling noise, so that equal meshes always pass.
  double tolerance = 0.01;
  int max_points_per_keyframe = 2000;  // measured points tested per keyframe (every k-th)
  void Check() const;
};

struct GateResult {
  double current = 0, candidate = 0;  // shares of measured points explained, [0, 1]
  bool accepted = true;
};

// The share of the newest keyframes' measured points (object frame) that
// `mesh`, rendered at each keyframe's pose (half resolution), explains: the
// render's depth at the point's pixel within inlier_m of the point's depth.
double DepthExplained(const Mesh& mesh, const std::vector<std::shared_ptr<const Keyframe>>& keyframes,
                      const GateOptions& options);

GateResult GateUpdate(const Mesh& current, const Mesh& candidate,
                      const std::vector<std::shared_ptr<const Keyframe>>& keyframes, const GateOptions& options);

}  // namespace hippo
