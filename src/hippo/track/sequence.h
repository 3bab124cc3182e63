#pragma once
// Model-based tracking over a BOP scene (`hippo track-only`), and the
// Open3D 0.16 point-to-plane ICP tracker used as the baseline in benchmarks.
#include <string>
#include <vector>

#include "hippo/io/bop.h"
#include "hippo/io/results_csv.h"
#include "hippo/track/tracker.h"

namespace hippo {

struct SequenceOptions {
  int obj_id = 1;
  bool use_gt_mask = false;   // pass the dataset mask to the tracker (score, silhouette, re-registration)
  bool init_register = false; // start by global registration (with the GT mask) instead of the GT pose
  TrackerOptions tracker;
  void Check() const;
};

struct SequenceResult {
  std::vector<PoseResult> poses;     // one per frame showing the object
  std::vector<std::string> status;   // tracker status per frame
  std::vector<double> ms;            // tracking time per frame (no I/O) [ms]
};

// Starts from the GT pose of the first frame that shows the object, or by
// registration on it (init_register).
SequenceResult TrackSceneFromGt(const BopScene& scene, const Mesh& mesh, const SequenceOptions& options);

// Baselines: Open3D RegistrationICP (point-to-plane) between the masked depth
// (GT mask, `voxel_m` voxels) and the model's vertices, from the previous pose.
enum class IcpTarget {
  kModel,     // observed → model: the model's mesh normals, nothing estimated per frame (the lean one)
  kObserved,  // model → observed: the observation's normals estimated per frame (Open3D's tutorial recipe)
};
SequenceResult TrackSceneIcpBaseline(const BopScene& scene, const Mesh& mesh, int obj_id,
                                     IcpTarget target = IcpTarget::kModel, double voxel_m = 0.003,
                                     double max_dist_m = 0.02);

}  // namespace hippo
