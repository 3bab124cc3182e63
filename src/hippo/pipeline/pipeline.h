#pragma once
// The whole system of paper Fig. 2 as one stateful object: the dreamer on
// the first frame, the tracker on every frame, the viewpoint sphere picking
// keyframes, and mesh updates on a background thread whose result is swapped
// into the tracker (DESIGN.md §1). The CLI (`hippo track`, `hippo demo`) and
// the Python module drive this same class.
#include <Eigen/Geometry>
#include <future>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hippo/dreamer/dreamer.h"
#include "hippo/track/tracker.h"
#include "hippo/update/color_fusion.h"
#include "hippo/update/mesh_update.h"
#include "hippo/update/update_gate.h"
#include "hippo/update/viewpoint_sphere.h"

namespace hippo {

struct PipelineOptions {
  DreamerOptions dreamer;
  TrackerOptions tracker;
  ViewpointOptions viewpoints;
  UpdateOptions update;
  bool updates = true;          // false: track with the dreamer's mesh only
  // When an update started at frame k is swapped into the tracker:
  //  −1 (default): at the first frame after it is done: tracking never
  //       waits (paper §III-C; what a live camera needs);
  //  ≥ 0: at frame k + swap_after_frames, waiting for it if it is not done
  //       (reproducible: the same frames see the same mesh on every run).
  int swap_after_frames = -1;
  // OpenMP threads of the update worker (Open3D's normal estimation and the
  // mesher run OpenMP loops inside): 1 leaves the other cores to the tracker,
  // whose fine-grained loops stall whenever a core is taken (issue 20's
  // load bench); 0 = all of OpenMP's.
  int update_threads = 1;
  // An update is swapped in only when it explains the recent keyframes'
  // depth about as well as the mesh in use (update/update_gate.h).
  GateOptions gate;
  // Tracked frames paint their colours onto the mesh (issue 18; a textured
  // mesh is left as it is).
  ColorFusionOptions fusion;
  // A confidently tracked frame also becomes a keyframe when at least this
  // share of the mesh vertices it sees was never measured by a keyframe
  // (their geometry is still the prior's), at most once every
  // `new_surface_gap` frames: a spin the viewpoint sphere does not register
  // (a drifting turn about a symmetry axis) still brings updates. 0: off.
  double new_surface_share = 0.3;
  int new_surface_gap = 10;
  void Check() const;
  nlohmann::json ToJson() const;
};

struct FrameResult {
  int frame_index = 0;          // 0 = the frame Start() was given
  Eigen::Isometry3d cam_from_obj = Eigen::Isometry3d::Identity();
  double score = 0;
  TrackStatus status = TrackStatus::kLost;
  std::string message;          // the tracker's (why the refiner stopped early or gave no pose)
  FitScore fit;
  bool keyframe = false;        // this frame was taken for a mesh update
  int viewpoint = -1;           // its viewpoint on the sphere
  int mesh_version = 0;         // the mesh the tracker used (0 = the dreamer's)
  double track_ms = 0;          // tracker time
  int threads = 0;              // the tracker's team this frame (TrackerOptions::threads)
  double wait_ms = 0;           // time spent waiting for an update to swap in
  bool waited = false;          // the swap had to wait for an unfinished update
  // Colour fusion (PipelineOptions::fusion), when this frame was fused:
  double fuse_ms = 0;           // its time (on the tracking thread, after the pose)
  double new_surface_share = -1;  // share of the seen vertices no keyframe measured (-1: not fused)
  double color_residual = -1;   // mean |observed − fused| intensity on confident vertices (-1: none)
  bool surface_keyframe = false;  // the keyframe came from new_surface_share, not the sphere
  bool ambiguous = false;     // TrackResult::ambiguous (tied answers: re-registration, spin check)
  bool spin_checked = false;  // TrackResult::spin_checked
  double spin_turn_deg = 0;   // TrackResult::spin_turn_deg (0: the tracked pose stayed)
};

// One mesh the tracker used, and how it came about.
struct MeshVersion {
  int version = 0;
  std::shared_ptr<const Mesh> mesh;   // object frame, metres
  // Colour confidence per vertex of `mesh` (geometry/vertex_confidence.h),
  // in [0, 1]. The mesh's colours and this confidence are those fused from
  // the tracked frames until the next version replaced it.
  std::shared_ptr<const std::vector<float>> confidence;
  int newest_keyframe = 0;            // frame index of its newest keyframe
  int keyframes = 0;                  // keyframes that went into it
  int started_frame = 0, swapped_frame = 0;
  UpdateResult stats;                 // no mesh copy: `mesh` holds it
};

class Pipeline {
 public:
  explicit Pipeline(const PipelineOptions& options);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // Dreams the mesh from the first frame (mask: the object's), starts the
  // track at the dreamer's pose and refines it on that frame (first()). A
  // failed dream (status != ok) leaves the pipeline unstarted, so a later
  // frame can be tried.
  DreamerResult Start(const RgbdFrame& frame, const MaskImage& mask);
  const FrameResult& first() const { return first_; }
  // Tracks the next frame. `mask` (optional) is the segmenter's: it helps
  // the score, re-registration when lost, and the keyframe's points.
  // Throws InputError before a successful Start().
  FrameResult Track(const RgbdFrame& frame, const MaskImage* mask = nullptr);
  // Waits for the update in flight and swaps it in (end of a sequence).
  void Finish();

  bool started() const { return tracker_ != nullptr; }
  std::shared_ptr<const Mesh> mesh() const { return versions_.empty() ? nullptr : versions_.back().mesh; }
  const std::vector<MeshVersion>& versions() const { return versions_; }
  // Updates the gate kept out (their stats; the tracker kept its mesh).
  struct GatedUpdate {
    int started_frame = 0, gated_frame = 0;
    GateResult gate;
  };
  const std::vector<GatedUpdate>& gated() const { return gated_; }
  const PointCloud& prior() const { return prior_obj_; }  // object frame
  const PipelineOptions& options() const { return options_; }
  int frames() const { return next_frame_; }

 private:
  struct RawKeyframe {
    RgbdFrame frame;
    MaskImage mask;  // empty: derive from the render
    Eigen::Isometry3d cam_from_obj;
    int frame_index;
  };
  struct Job {
    std::future<void> done;
    int started_frame = 0;
    // Filled by the worker:
    std::vector<std::shared_ptr<const Keyframe>> keyframes;
    UpdateResult result;
    GateResult gate;
    std::shared_ptr<const Refiner> refiner;
    std::vector<float> color_confidence;  // after TransferColors
  };
  void StartJob();
  // Keyframes so far: made, waiting for the worker, and the first frame's.
  size_t KeyframeCount() const {
    return keyframes_.size() + pending_.size() + (first_keyframe_.valid() ? 1 : 0);
  }
  FrameResult TrackOnly(const RgbdFrame& frame, const MaskImage* mask);
  void SwapIn(double* wait_ms);
  void Fuse(const RgbdFrame& frame, const MaskImage* mask, FrameResult* out);
  void StoreFusedColors();  // into versions_.back()

  PipelineOptions options_;
  std::unique_ptr<Tracker> tracker_;
  ViewpointSphere sphere_;
  PointCloud prior_obj_;
  std::vector<std::shared_ptr<const Keyframe>> keyframes_;
  std::vector<RawKeyframe> pending_;
  std::unique_ptr<Job> job_;
  // The first frame's keyframe, made on a worker thread while the next
  // frames are tracked (with the update's meshing volume), taken by the
  // first job.
  std::shared_future<std::shared_ptr<const Keyframe>> first_keyframe_;
  std::vector<MeshVersion> versions_;
  std::vector<GatedUpdate> gated_;
  int next_frame_ = 0;
  FrameResult first_;
  ColorFusion fusion_;  // empty: no fusion (off, or a textured mesh)
  int fused_frames_ = 0, last_keyframe_ = 0;
};

}  // namespace hippo
