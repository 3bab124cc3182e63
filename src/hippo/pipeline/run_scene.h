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

// Where each frame's object mask comes from.
enum class MaskSource {
  kDataset,   // "gt": the scene's mask_visib of obj_id
  kTabletop,  // "tabletop": the tabletop segmenter, prompted by the tracked pose
  kFolder,    // "folder": <mask_dir>/<im_id:06d>.png
};
const char* ToString(MaskSource s);
MaskSource MaskSourceFromString(const std::string& s);

struct RunSceneOptions {
  int obj_id = 1;
  MaskSource mask = MaskSource::kDataset;
  std::string mask_dir;  // kFolder
  // The CLI's --mask value: "gt", "tabletop" or a folder (sets mask_dir).
  void SetMask(const std::string& gt_tabletop_or_folder);
  std::string MaskName() const;  // the same back: "gt", "tabletop" or mask_dir
  int min_mask_px = 100;    // smaller masks count as "object not seen"
  // > 0: frames are handed over no faster than a camera at this rate [Hz].
  // 0 replays as fast as tracking runs, which makes a mesh update span many
  // more frames than it would live (≈ 60 instead of ≈ 8 at 30 Hz).
  double camera_fps = 0;
  // A frame (or its mask file) that cannot be read: false skips it (status
  // frame_unreadable, the run goes on and ends partial); true throws at once.
  bool strict = false;
  PipelineOptions pipeline;
  void Check() const;
};

struct SceneFrameRecord {
  int im_id = 0;
  bool unreadable = false;  // the frame or its mask could not be read (message says why)
  std::string message;
  bool started = false;   // the pipeline had started and tracked it (else result is empty)
  bool has_pose = false;  // a pose was written for this frame
  FrameResult result;     // result.status: the tracker's, once started
  // "not_started", or the tracker's status (timings.json, the report).
  const char* StatusName() const {
    return unreadable ? "frame_unreadable" : started ? ToString(result.status) : "not_started";
  }
  int mask_px = 0;
  double load_ms = 0, mask_ms = 0;
  // The process after this frame (util/process.h): a long run must hold them flat.
  double rss_mib = 0;
  int open_files = -1, process_threads = -1;
};

enum class RunStatus {
  kOk,              // every frame from the start on has a pose
  kPartial,         // some frames after the start were lost or could not be read
  kObjectNeverSeen, // no poses at all: no mask showed the object
  kDreamFailed,     // ... the dreamer failed on every frame that did
  kPriorFailed,     // ... the external prior failed
};
const char* ToString(RunStatus s);
RunStatus RunStatusFromString(const std::string& s);

struct RunSceneResult {
  RunStatus status = RunStatus::kOk;
  std::string message;  // why, when status != kOk
  int start_im_id = -1;
  DreamerResult dream;                      // of the start frame (clouds cleared)
  std::vector<std::string> dream_attempts;  // why earlier frames did not start
  int unreadable = 0;                       // frames skipped: SceneFrameRecord::unreadable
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
