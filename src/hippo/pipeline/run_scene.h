#pragma once
// The pipeline over a BOP scene (what `hippo track` and `hippo demo` run):
// masks from the dataset, a mask folder or tabletop segmentation; the
// dreamer on the first frame that shows the object; tracking and updates
// over all later frames.
#include <functional>
#include <string>
#include <vector>

#include "hippo/io/bop.h"
#include "hippo/io/results_csv.h"
#include "hippo/pipeline/pipeline.h"

namespace hippo {

struct RunSceneOptions {
  int obj_id = 1;
  std::string mask = "gt";  // gt (mask_visib) | tabletop | a folder of <im_id:06d>.png
  int min_mask_px = 100;    // smaller masks count as "object not seen"
  // > 0: frames are handed over no faster than a camera at this rate [Hz].
  // 0 replays as fast as tracking runs, which makes a mesh update span many
  // more frames than it would live (≈ 60 instead of ≈ 8 at 30 Hz).
  double camera_fps = 0;
  PipelineOptions pipeline;
  void Check() const;
};

struct SceneFrameRecord {
  int im_id = 0;
  std::string status;     // not_started | tracking | uncertain | lost
  bool has_pose = false;  // a pose was written for this frame
  FrameResult result;
  int mask_px = 0;
  double load_ms = 0, mask_ms = 0;
};

struct RunSceneResult {
  // ok: every frame from the start on has a pose; partial: some were lost;
  // object_never_seen / dream_failed / prior_failed: no poses at all.
  std::string status = "ok";
  std::string message;
  int start_im_id = -1;
  DreamerResult dream;                      // of the start frame (clouds cleared)
  std::vector<std::string> dream_attempts;  // why earlier frames did not start
  std::vector<SceneFrameRecord> frames;
  std::vector<PoseResult> poses;  // BOP results, frames with a pose
  std::vector<MeshVersion> versions;
};

// `progress(done, total)` is called after each frame (may be empty).
RunSceneResult RunScene(const BopScene& scene, const RunSceneOptions& options,
                        const std::function<void(int, int)>& progress = {});

// The mask of `im_id` from the chosen source (empty image when absent).
MaskImage SceneMask(const BopScene& scene, int im_id, const RgbdFrame& frame,
                    const RunSceneOptions& options, const Eigen::Vector2d* prompt_px);

}  // namespace hippo
