#pragma once
// The Open3D 0.16 point-to-plane ICP trackers that `hippo bench track` runs
// beside hippo's tracker on the same frames (DESIGN.md §5 baseline (a)). Not
// used by the pipeline.
#include "hippo/io/scene.h"
#include "hippo/track/sequence.h"

namespace hippo {

// Baselines: Open3D RegistrationICP (point-to-plane) between the masked depth
// (GT mask, `voxel_m` voxels) and the model's vertices, from the previous pose.
enum class IcpTarget {
  kModel,     // observed → model: the model's mesh normals, nothing estimated per frame (the lean one)
  kObserved,  // model → observed: the observation's normals estimated per frame (Open3D's tutorial recipe)
};
SequenceResult TrackSceneIcpBaseline(const Scene& scene, const Mesh& mesh, int obj_id,
                                     IcpTarget target = IcpTarget::kModel, double voxel_m = 0.003,
                                     double max_dist_m = 0.02);

}  // namespace hippo
