#include "hippo/pipeline/pipeline.h"

#include <omp.h>

#include <chrono>

#include "hippo/geometry/sdf_grid.h"
#include "hippo/geometry/vertex_confidence.h"
#include "hippo/util/error.h"
#include "hippo/util/timer.h"

namespace hippo {

void PipelineOptions::Check() const {
  gate.Check();
  dreamer.Check();
  tracker.Check();
  viewpoints.Check();
  update.Check();
  Require(swap_after_frames >= -1, "pipeline", "swap_after_frames must be >= -1");
  Require(update_threads >= 0, "pipeline", "update_threads must be >= 0");
  fusion.Check();
  Require(new_surface_share >= 0 && new_surface_share <= 1, "pipeline", "new_surface_share must be in [0, 1]");
  Require(new_surface_gap >= 1, "pipeline", "new_surface_gap must be >= 1");
}

nlohmann::json PipelineOptions::ToJson() const {
  const RefineOptions& r = tracker.refine;
  return {
      {"dreamer", dreamer.ToJson()},
      {"tracker",
       {{"iterations", r.iterations},
        {"crop", r.crop.size},
        {"depth_band_m", r.crop.depth_band_m},
        {"coarse_to_fine", r.coarse_to_fine},
        {"use_color", r.use_color},
        {"color_levels", r.color_levels},
        {"level_iterations", r.level_iterations},
        {"color_weight", r.color_weight},
        {"color_fine_weight", r.color_fine_weight},
        {"max_rotation_step_deg", r.max_rotation_step_deg},
        {"fine_rotation_step_deg", r.fine_rotation_step_deg},
        {"rotation_damping", r.rotation_damping},
        {"unseen_color_weight", r.unseen_color_weight},
        {"silhouette_weight", r.silhouette_weight},
        {"silhouette_rotates", r.silhouette_rotates},
        {"lost_score", tracker.lost_score},
        {"recover_score", tracker.recover_score},
        {"relative_scores", tracker.relative_scores},
        {"bad_frames_to_lose", tracker.bad_frames_to_lose},
        {"reregister_when_lost", tracker.reregister_when_lost},
        {"velocity_gain", tracker.velocity_gain},
        {"spin_check",
         {{"drop", tracker.spin.drop},
          {"margin", tracker.spin.margin},
          {"ncc_margin", tracker.spin.ncc_margin},
          {"ncc_floor_share", tracker.spin.ncc_floor_share},
          {"gap_frames", tracker.spin.gap_frames},
          {"angles_deg", tracker.spin.angles_deg},
          {"distinct_deg", tracker.spin.distinct_deg},
          {"tie", tracker.spin.tie},
          {"screen_keep", tracker.spin.screen_keep},
          {"screen_crop_px", tracker.spin.screen_crop_px},
          {"screen_apart_deg", tracker.spin.screen_apart_deg},
          {"axis_share", tracker.spin.axis_share}}},
        {"threads", tracker.threads}}},
      {"viewpoints", {{"count", viewpoints.count}, {"tolerance_deg", viewpoints.tolerance_deg}}},
      {"update",
       {{"enabled", updates},
        {"mode", ToString(update.mode)},
        {"max_points", update.max_points},
        {"stride", update.stride},
        {"replace_radius_m", update.replace_radius_m},
        {"free_space_tol_m", update.free_space_tol_m},
        {"far_carve_views", update.far_carve_views},
        {"fuse_prior_weight", update.fuse_prior_weight},
        {"outside_margin_px", update.outside_margin_px},
        {"fuse_min_piece", update.fuse_min_piece},
        {"fuse_piece_support", update.fuse_piece_support},
        {"mesh_resolution", update.meshing.resolution},
        {"swap_after_frames", swap_after_frames},
        {"threads", update_threads},
        {"gate", gate.enabled},
        {"gate_tolerance", gate.tolerance},
        {"new_surface_share", new_surface_share},
        {"new_surface_gap", new_surface_gap}}},
      {"fusion",
       {{"enabled", fusion.enabled},
        {"every_frames", fusion.every_frames},
        {"depth_tol_m", fusion.depth_tol_m},
        {"min_cos", fusion.min_cos},
        {"max_weight", fusion.max_weight},
        {"refresh_fused", fusion.refresh_fused}}}};
}

Pipeline::Pipeline(const PipelineOptions& options)
    : options_(options), sphere_(options.viewpoints) {
  options_.Check();
}

Pipeline::~Pipeline() {
  if (job_ && job_->done.valid()) job_->done.wait();
  if (first_keyframe_.valid()) first_keyframe_.wait();
}

DreamerResult Pipeline::Start(const RgbdFrame& frame, const MaskImage& mask) {
  Finish();
  DreamerResult d = Dream(frame, mask, options_.dreamer);
  if (!d.ok()) return d;
  tracker_ = std::make_unique<Tracker>(d.mesh, options_.tracker, d.vertex_confidence);
  tracker_->Reset(d.cam_from_obj);
  sphere_.Start(d.cam_from_obj);
  prior_obj_ = d.prior;
  prior_obj_.Transform(d.cam_from_obj.inverse().matrix());
  keyframes_.clear();
  pending_.clear();
  versions_.clear();
  MeshVersion v0;
  v0.mesh = std::make_shared<const Mesh>(d.mesh);
  v0.confidence = std::make_shared<const std::vector<float>>(d.vertex_confidence);
  versions_.push_back(std::move(v0));
  fusion_ = options_.fusion.enabled && !HasTexture(d.mesh)
                ? ColorFusion(d.mesh, d.vertex_confidence, options_.fusion)
                : ColorFusion();
  fused_frames_ = 0;
  last_keyframe_ = 0;
  // The first frame's points are in the prior already; they join every
  // update as the first keyframe (paper: all measured points).
  first_ = TrackOnly(frame, &mask);
  next_frame_ = 1;
  if (!options_.updates) return d;
  // Made now on a worker thread, with the volume the update meshes in: the
  // first update's worker steps were ≈ 100 ms (20 %) longer than later ones'
  // for these two alone (docs/recon-table.md, live at 30 Hz).
  const UpdateOptions uo = options_.update;
  const int threads = options_.update_threads;
  first_keyframe_ =
      std::async(std::launch::async, [frame, mask, pose = first_.cam_from_obj, uo, threads] {
        if (threads > 0) omp_set_num_threads(threads);
        PrepareMeshFromGrid(uo.meshing.resolution);
        return std::make_shared<const Keyframe>(MakeKeyframe(frame, mask, pose, 0, uo));
      });
  return d;
}

void Pipeline::StartJob() {
  job_ = std::make_unique<Job>();
  job_->started_frame = next_frame_;
  // The worker owns copies of everything it reads: the tracker keeps going.
  auto raw = std::make_shared<std::vector<RawKeyframe>>(std::move(pending_));
  pending_.clear();
  auto done = std::make_shared<std::vector<std::shared_ptr<const Keyframe>>>(keyframes_);
  // The first job takes the first frame's keyframe (waiting for it there:
  // when the dreamer was slow, frames come in a burst and the sphere's
  // first keyframe can be due before it is made).
  std::shared_future<std::shared_ptr<const Keyframe>> first = std::move(first_keyframe_);
  auto mesh = versions_.back().mesh;
  Job* job = job_.get();
  const PointCloud* prior = &prior_obj_;  // not changed while a job runs (Start() waits)
  const UpdateOptions uo = options_.update;
  const RefineOptions ro = options_.tracker.refine;
  const int threads = options_.update_threads;
  const GateOptions go = options_.gate;
  // The colours fused so far go over to the new mesh (a copy: fusion goes on).
  auto fused = std::make_shared<const ColorFusion>(fusion_);
  job_->done = std::async(std::launch::async, [job, raw, done, first, mesh, prior, uo, ro, threads,
                                               go, fused] {
    if (threads > 0) omp_set_num_threads(threads);  // this thread's OpenMP teams only
    auto t = std::chrono::steady_clock::now();
    if (first.valid()) done->insert(done->begin(), first.get());
    for (const RawKeyframe& k : *raw) {
      const MaskImage mask =
          k.mask.empty() ? MaskFromRender(k.frame, *mesh, k.cam_from_obj) : k.mask;
      done->push_back(std::make_shared<const Keyframe>(
          MakeKeyframe(k.frame, mask, k.cam_from_obj, k.frame_index, uo)));
    }
    const double keyframes_ms = MsSince(t);
    job->keyframes = *done;
    job->result = UpdateMesh(*prior, job->keyframes, uo);
    // The worker's other steps beside UpdateMesh's (timings.json's steps_ms).
    std::map<std::string, double>& ms = job->result.timings_ms;
    ms["keyframes"] = keyframes_ms;
    if (!job->result.ok()) return;
    t = std::chrono::steady_clock::now();
    job->color_confidence = job->result.vertex_confidence;
    if (!fused->empty())
      job->color_confidence = TransferColors(*fused, ConfidenceRadius(job->result.mesh), &job->result.mesh,
                                             job->result.vertex_confidence);
    ms["colors"] = MsSince(t);
    t = std::chrono::steady_clock::now();
    job->gate = GateUpdate(*mesh, job->result.mesh, job->keyframes, go);
    ms["gate"] = MsSince(t);
    t = std::chrono::steady_clock::now();
    if (job->gate.accepted)
      job->refiner = std::make_shared<const Refiner>(job->result.mesh, ro, job->color_confidence);
    ms["refiner"] = MsSince(t);
  });
}

void Pipeline::SwapIn(double* wait_ms) {
  const auto t = std::chrono::steady_clock::now();
  job_->done.get();
  if (wait_ms) *wait_ms += MsSince(t);
  keyframes_ = std::move(job_->keyframes);
  if (job_->result.ok() && !job_->gate.accepted)
    gated_.push_back({job_->started_frame, next_frame_, job_->gate});
  if (job_->result.ok() && job_->gate.accepted) {
    tracker_->SwapRefiner(job_->refiner);
    StoreFusedColors();
    MeshVersion v;
    v.version = int(versions_.size());
    v.mesh = std::make_shared<const Mesh>(std::move(job_->result.mesh));
    if (!fusion_.empty())
      fusion_ = ColorFusion(*v.mesh, job_->result.vertex_confidence, options_.fusion, job_->color_confidence);
    fused_frames_ = 0;
    v.confidence = std::make_shared<const std::vector<float>>(std::move(job_->color_confidence));
    job_->result.mesh = Mesh();
    v.newest_keyframe = keyframes_.empty() ? 0 : keyframes_.back()->frame_index;
    v.keyframes = int(keyframes_.size());
    v.started_frame = job_->started_frame;
    v.swapped_frame = next_frame_;
    v.stats = std::move(job_->result);
    versions_.push_back(std::move(v));
  }
  job_.reset();
}

FrameResult Pipeline::TrackOnly(const RgbdFrame& frame, const MaskImage* mask) {
  FrameResult out;
  out.frame_index = next_frame_;
  const auto t = SteadyClock::now();
  const TrackResult tr = tracker_->Track(frame, mask);
  out.track_ms = MsSince(t);
  out.threads = tracker_->last_threads();
  out.cam_from_obj = tr.cam_from_obj;
  out.score = tr.score;
  out.status = tr.status;
  out.message = tr.message;
  out.fit = tr.fit;
  out.ambiguous = tr.ambiguous;
  out.spin_checked = tr.spin_checked;
  out.spin_turn_deg = tr.spin_turn_deg;
  out.mesh_version = versions_.back().version;
  return out;
}

FrameResult Pipeline::Track(const RgbdFrame& frame, const MaskImage* mask) {
  Require(started(), "pipeline", "Track() called before a successful Start()");
  // A finished update goes in before this frame is tracked.
  double wait_ms = 0;
  bool waited = false;
  if (job_) {
    const bool ready = job_->done.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
    const bool due = options_.swap_after_frames >= 0
                         ? next_frame_ >= job_->started_frame + options_.swap_after_frames
                         : ready;
    waited = due && !ready;
    if (due) SwapIn(&wait_ms);
  }
  if (!job_ && !pending_.empty() && KeyframeCount() > 1) StartJob();

  FrameResult out = TrackOnly(frame, mask);
  out.wait_ms = wait_ms;
  out.waited = waited;
  if (out.status == TrackStatus::kTracking) Fuse(frame, mask, &out);

  // Viewpoint sphere (§III-C): only a confident track adds measurements.
  if (options_.updates && out.status == TrackStatus::kTracking) {
    int v = sphere_.Keyframe(out.cam_from_obj);
    if (v < 0 && options_.new_surface_share > 0 && out.new_surface_share >= options_.new_surface_share &&
        next_frame_ - last_keyframe_ >= options_.new_surface_gap) {
      v = sphere_.Nearest(out.cam_from_obj);
      out.surface_keyframe = true;
    }
    if (v >= 0) {
      sphere_.Occupy(v);
      out.keyframe = true;
      out.viewpoint = v;
      last_keyframe_ = next_frame_;
      // The surface it sees is measured from now on (its update is coming).
      if (out.new_surface_share >= 0) fusion_.MarkLastVisibleMeasured();
      pending_.push_back({frame, mask ? *mask : MaskImage(), out.cam_from_obj, next_frame_});
      if (!job_) StartJob();
    }
  }
  ++next_frame_;
  return out;
}

void Pipeline::Fuse(const RgbdFrame& frame, const MaskImage* mask, FrameResult* out) {
  if (fusion_.empty() || next_frame_ % options_.fusion.every_frames != 0) return;
  const auto t = SteadyClock::now();
  const ColorFusionResult f = fusion_.Fuse(frame, out->cam_from_obj, mask);
  out->new_surface_share = f.newly_seen_share;
  out->color_residual = f.residual;
  // The refiner renders the fused colours from the next frame on.
  if (++fused_frames_ % options_.fusion.refresh_fused == 0)
    tracker_->SwapColors(fusion_.colors(), fusion_.confidence());
  out->fuse_ms = MsSince(t);
}

void Pipeline::StoreFusedColors() {
  if (fusion_.empty() || versions_.empty()) return;
  MeshVersion& v = versions_.back();
  auto mesh = std::make_shared<Mesh>(*v.mesh);
  mesh->vertex_colors_ = fusion_.colors();
  v.mesh = std::move(mesh);
  v.confidence = std::make_shared<const std::vector<float>>(fusion_.confidence());
}

void Pipeline::Finish() {
  if (first_keyframe_.valid()) first_keyframe_.wait();  // no update ever started
  if (job_) {
    SwapIn(nullptr);
    // Keyframes that arrived while that update ran get their own update.
    if (!pending_.empty() && KeyframeCount() > 1 && options_.updates) {
      StartJob();
      SwapIn(nullptr);
    }
  }
  StoreFusedColors();
}

}  // namespace hippo
