#include "hippo/pipeline/run_scene.h"

#include <chrono>
#include <thread>

#include "hippo/io/image_io.h"
#include "hippo/geometry/masks.h"
#include "hippo/segment/segment.h"
#include "hippo/util/enum_names.h"
#include "hippo/util/error.h"
#include "hippo/util/process.h"
#include "hippo/util/timer.h"

namespace hippo {

HIPPO_ENUM_NAMES(MaskSource, "mask source", {MaskSource::kDataset, "gt"},
                 {MaskSource::kTabletop, "tabletop"}, {MaskSource::kFolder, "folder"})
HIPPO_ENUM_NAMES(RunStatus, "run status", {RunStatus::kOk, "ok"}, {RunStatus::kPartial, "partial"},
                 {RunStatus::kObjectNeverSeen, "object_never_seen"},
                 {RunStatus::kDreamFailed, "dream_failed"},
                 {RunStatus::kPriorFailed, "prior_failed"})

void RunSceneOptions::SetMask(const std::string& v) {
  // Any value but the source names is a folder.
  const bool named = v == ToString(MaskSource::kDataset) || v == ToString(MaskSource::kTabletop);
  mask = named ? MaskSourceFromString(v) : MaskSource::kFolder;
  mask_dir = named ? "" : v;
}

std::string RunSceneOptions::MaskName() const {
  return mask == MaskSource::kFolder ? mask_dir : ToString(mask);
}

void RunSceneOptions::Check() const {
  Require(mask != MaskSource::kFolder || !mask_dir.empty(), "run",
          "mask source is empty (gt | tabletop | folder)");
  Require(min_mask_px >= 1, "run", "min_mask_px must be >= 1");
  Require(camera_fps >= 0 && camera_fps <= 1000, "run",
          "camera_fps must be in [0, 1000] (0: as fast as possible)");
  pipeline.Check();
}

MaskImage SceneMask(const BopScene& scene, int im_id, const RgbdFrame& frame,
                    const RunSceneOptions& o, const Eigen::Vector2d* prompt_px) {
  const int w = frame.camera.width, h = frame.camera.height;
  if (o.mask == MaskSource::kDataset) {
    const auto k = scene.GtIndex(im_id, o.obj_id);
    if (!k) return MaskImage(w, h, 1, 0);
    return scene.LoadMask(im_id, *k, true);
  }
  if (o.mask == MaskSource::kTabletop) {
    Prompt prompt;
    if (prompt_px)
      prompt.pixel =
          Eigen::Vector2i(int(std::lround(prompt_px->x())), int(std::lround(prompt_px->y())));
    const TabletopResult t = SegmentTabletop(frame, prompt);
    return t.mask.empty() ? MaskImage(w, h, 1, 0) : t.mask;
  }
  const std::filesystem::path file = std::filesystem::path(o.mask_dir) / BopImageName(im_id);
  if (!std::filesystem::exists(file)) return MaskImage(w, h, 1, 0);
  MaskImage m = ReadMaskImage(file);
  Require(m.SameSize(w, h), file.string(), "mask size differs from the frame");
  return m;
}

namespace {
// Three small /proc reads per frame, outside the tracker's time.
void SampleProcess(SceneFrameRecord* rec) {
  rec->rss_mib = CurrentRssMiB();
  rec->open_files = OpenFileCount();
  rec->process_threads = ThreadCount();
}
}  // namespace

RunSceneResult RunScene(const BopScene& scene, const RunSceneOptions& o,
                        const std::function<void(int, int)>& progress) {
  o.Check();
  if (o.mask == MaskSource::kFolder)
    Require(std::filesystem::is_directory(o.mask_dir), o.mask_dir, "mask folder does not exist");
  RunSceneResult res;
  Pipeline pipe(o.pipeline);
  const std::vector<int> ids = scene.ImageIds();
  Eigen::Vector2d prompt;
  bool have_prompt = false;
  const auto replay_start = std::chrono::steady_clock::now();
  for (size_t n = 0; n < ids.size(); ++n) {
    const int im = ids[n];
    if (o.camera_fps > 0)
      std::this_thread::sleep_until(replay_start +
                                    std::chrono::duration<double>(double(n) / o.camera_fps));
    SceneFrameRecord rec;
    rec.im_id = im;
    auto t = std::chrono::steady_clock::now();
    RgbdFrame frame;
    MaskImage mask;
    try {
      frame = scene.LoadFrame(im);
      rec.load_ms = MsSince(t);
      t = std::chrono::steady_clock::now();
      mask = SceneMask(scene, im, frame, o, have_prompt ? &prompt : nullptr);
      rec.mask_ms = MsSince(t);
    } catch (const InputError& e) {
      // A camera driver's torn or missing file: skip the frame, not the run.
      if (o.strict) throw;
      rec.unreadable = true;
      rec.message = e.what();
      ++res.unreadable;
      SampleProcess(&rec);
      res.frames.push_back(std::move(rec));
      if (progress) progress(int(n + 1), int(ids.size()));
      continue;
    }
    rec.mask_px = CountMask(mask);
    const bool seen = rec.mask_px >= o.min_mask_px;
    if (!pipe.started()) {
      if (seen && res.status != RunStatus::kPriorFailed) {
        DreamerResult d = pipe.Start(frame, mask);
        if (d.ok()) {
          res.start_im_id = im;
          d.partial = PointCloud();
          d.prior = PointCloud();
          res.dream = std::move(d);
          rec.result = pipe.first();
        } else {
          res.dream_attempts.push_back("im " + std::to_string(im) + ": " + ToString(d.status) +
                                       ": " + d.message);
          if (d.status == DreamStatus::kPriorFailed) {
            res.status = RunStatus::kPriorFailed;
            res.message = d.message;
          }
        }
      }
    } else {
      rec.result = pipe.Track(frame, seen ? &mask : nullptr);
    }
    if (pipe.started()) {
      rec.started = true;
      rec.has_pose = rec.result.status != TrackStatus::kLost;
      if (rec.has_pose) {
        PoseResult p;
        p.scene_id = scene.scene_id();
        p.im_id = im;
        p.obj_id = o.obj_id;
        p.score = rec.result.score;
        p.cam_from_obj = rec.result.cam_from_obj;
        p.time_s = (rec.result.track_ms + rec.result.wait_ms + rec.mask_ms) / 1000.0;
        res.poses.push_back(p);
        // The next tabletop prompt: the object's centre, projected.
        const Eigen::Vector3d c = rec.result.cam_from_obj * Eigen::Vector3d::Zero();
        if (c.z() > 0) prompt = frame.camera.Project(c), have_prompt = true;
      }
    }
    SampleProcess(&rec);
    res.frames.push_back(std::move(rec));
    if (progress) progress(int(n + 1), int(ids.size()));
  }
  pipe.Finish();
  res.versions = pipe.versions();
  if (!pipe.started()) {
    if (res.status != RunStatus::kPriorFailed) {
      res.status = res.dream_attempts.empty() ? RunStatus::kObjectNeverSeen : RunStatus::kDreamFailed;
      res.message = res.dream_attempts.empty()
                        ? "no frame shows the object (mask source: " + o.MaskName() + ")"
                        : res.dream_attempts.back();
    }
    return res;
  }
  int lost = 0;
  const SceneFrameRecord* first_unreadable = nullptr;
  for (const auto& f : res.frames) {
    if (f.started && f.result.status == TrackStatus::kLost) ++lost;
    if (f.unreadable && !first_unreadable) first_unreadable = &f;
  }
  std::vector<std::string> why;
  if (lost > 0) why.push_back(std::to_string(lost) + " frames after the start have no pose (track lost)");
  if (first_unreadable)
    why.push_back(std::to_string(res.unreadable) + " frames could not be read and were skipped (first: " +
                  first_unreadable->message + ")");
  if (!why.empty()) {
    res.status = RunStatus::kPartial;
    res.message = why[0] + (why.size() > 1 ? "; " + why[1] : "");
  }
  return res;
}

}  // namespace hippo
