#pragma once
// The pipeline over a scene of any layout (what `hippo track` and `hippo
// demo` run): masks from the dataset, a mask folder or tabletop
// segmentation, or the first frame's only; the dreamer on the first frame
// that shows the object; tracking and updates over all later frames, or
// over frames as a camera driver writes them (follow).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hippo/io/scene.h"
#include "hippo/io/results_csv.h"
#include "hippo/pipeline/pipeline.h"

namespace hippo {

// Where each frame's object mask comes from.
enum class MaskSource {
  kDataset,   // "gt": the layout's mask of obj_id in every frame (BOP mask_visib, masks/)
  kFirst,     // "first": the layout's mask of the start frame only (else the
              // tabletop segmenter's); later frames none: the tracker's render
  kTabletop,  // "tabletop": the tabletop segmenter, prompted by the tracked pose
  kFolder,    // "folder": <mask_dir>/<im_id:06d>.png
};
const char* ToString(MaskSource s);
MaskSource MaskSourceFromString(const std::string& s);
// What `--mask auto` means: the layout's masks where it has them in every
// frame (BOP), its first frame's (FoundationPose), tabletop (TUM: none).
MaskSource DefaultMaskSource(SceneLayout layout);

// Frames taken as a camera driver writes them into the scene folder.
struct FollowOptions {
  bool enabled = false;
  double idle_timeout_s = 10;  // stop when no new frame came for this long [s]
  // A listed frame that cannot be read yet (its files still being written)
  // is retried for this long, then skipped as frame_unreadable [s].
  double frame_wait_s = 1.0;
  // When frames queue up behind tracking (a busy computer), track the
  // newest and skip the older ones (status skipped_stale): latency stays
  // bounded instead of growing with the backlog.
  bool latest_only = false;
  void Check() const;
};

struct RunSceneOptions {
  int obj_id = 1;
  MaskSource mask = MaskSource::kDataset;
  std::string mask_dir;  // kFolder
  // The CLI's --mask value: "gt", "first", "tabletop", "auto" (the
  // layout's default) or a folder (sets mask_dir).
  void SetMask(const std::string& value, SceneLayout layout = SceneLayout::kBop);
  std::string MaskName() const;  // the same back: "gt", "first", "tabletop" or mask_dir
  // A pixel on the object in the start frame, for the tabletop segmenter
  // (--prompt u,v); without it the segmenter picks the most central object.
  std::optional<Eigen::Vector2d> prompt_px;
  int min_mask_px = 100;    // smaller masks count as "object not seen"
  // > 0: frames are handed over no faster than a camera at this rate [Hz].
  // 0 replays as fast as tracking runs, which makes a mesh update span many
  // more frames than it would live (≈ 60 instead of ≈ 8 at 30 Hz).
  double camera_fps = 0;
  // A frame (or its mask file) that cannot be read: false skips it (status
  // frame_unreadable, the run goes on and ends partial); true throws at once.
  bool strict = false;
  FollowOptions follow;
  PipelineOptions pipeline;
  void Check() const;
};

struct SceneFrameRecord {
  int im_id = 0;
  std::string name;         // Scene::FrameName
  bool unreadable = false;  // the frame or its mask could not be read (message says why)
  bool skipped = false;     // follow.latest_only passed it over for a newer frame
  std::string message;
  bool started = false;   // the pipeline had started and tracked it (else result is empty)
  bool has_pose = false;  // a pose was written for this frame
  FrameResult result;     // result.status: the tracker's, once started
  // "not_started", or the tracker's status (timings.json, the report).
  const char* StatusName() const {
    return unreadable ? "frame_unreadable"
           : skipped  ? "skipped_stale"
           : started  ? ToString(result.status)
                      : "not_started";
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
  int skipped = 0;                          // frames passed over: SceneFrameRecord::skipped
  std::vector<SceneFrameRecord> frames;
  std::vector<PoseResult> poses;  // BOP results, frames with a pose
  std::vector<MeshVersion> versions;
  std::vector<Pipeline::GatedUpdate> gated;  // updates the quality gate kept out
};

struct RunSceneCallbacks {
  // After each frame: frames done, frames listed so far (may be empty).
  std::function<void(int, int)> progress;
  // After each frame, before the next is read: its record and the pipeline
  // (whose mesh() is the one the frame was tracked with). For poses
  // streamed out while the camera runs.
  std::function<void(const SceneFrameRecord&, const Pipeline&)> frame;
};

RunSceneResult RunScene(const Scene& scene, const RunSceneOptions& options,
                        const RunSceneCallbacks& callbacks = {});

// The mask of `im_id` from the chosen source (empty image when absent).
// `before_start`: the pipeline has not started yet (kFirst gives masks then
// only); `prompt_px`: the tabletop segmenter's prompt (may be null).
MaskImage SceneMask(const Scene& scene, int im_id, const RgbdFrame& frame, const RunSceneOptions& options,
                    bool before_start, const Eigen::Vector2d* prompt_px);

}  // namespace hippo
