#pragma once
// Model-based tracking over a BOP scene (`hippo track-only`).
#include <string>
#include <vector>

#include "hippo/io/scene.h"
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
  std::vector<TrackStatus> status;   // tracker status per frame
  std::vector<double> ms;            // tracking time per frame (no I/O) [ms]
  std::vector<int> threads;          // the tracker's team per frame (TrackerOptions::threads)
};

// Starts from the GT pose of the first frame that shows the object, or by
// registration on it (init_register).
SequenceResult TrackSceneFromGt(const Scene& scene, const Mesh& mesh, const SequenceOptions& options);

}  // namespace hippo
