#include "hippo/pipeline/run_scene.h"

#include <chrono>
#include <cmath>
#include <deque>
#include <thread>

#include "hippo/io/image_io.h"
#include "hippo/geometry/masks.h"
#include "hippo/segment/segment.h"
#include "hippo/util/enum_names.h"
#include "hippo/util/error.h"
#include "hippo/util/folder_watch.h"
#include "hippo/util/process.h"
#include "hippo/util/timer.h"

namespace hippo {

HIPPO_ENUM_NAMES(MaskSource, "mask source", {MaskSource::kDataset, "gt"}, {MaskSource::kFirst, "first"},
                 {MaskSource::kTabletop, "tabletop"}, {MaskSource::kFolder, "folder"})
HIPPO_ENUM_NAMES(RunStatus, "run status", {RunStatus::kOk, "ok"}, {RunStatus::kPartial, "partial"},
                 {RunStatus::kObjectNeverSeen, "object_never_seen"},
                 {RunStatus::kDreamFailed, "dream_failed"},
                 {RunStatus::kPriorFailed, "prior_failed"})

MaskSource DefaultMaskSource(SceneLayout layout) {
  switch (layout) {
    case SceneLayout::kBop: return MaskSource::kDataset;
    case SceneLayout::kFoundationPose: return MaskSource::kFirst;
    case SceneLayout::kTum: return MaskSource::kTabletop;
  }
  return MaskSource::kDataset;
}

void RunSceneOptions::SetMask(const std::string& v, SceneLayout layout) {
  // Any value but the source names is a folder.
  mask_dir.clear();
  if (v == "auto") {
    mask = DefaultMaskSource(layout);
  } else if (v == ToString(MaskSource::kDataset) || v == ToString(MaskSource::kFirst) ||
             v == ToString(MaskSource::kTabletop)) {
    mask = MaskSourceFromString(v);
  } else {
    mask = MaskSource::kFolder;
    mask_dir = v;
  }
}

std::string RunSceneOptions::MaskName() const {
  return mask == MaskSource::kFolder ? mask_dir : ToString(mask);
}

void FollowOptions::Check() const {
  Require(std::isfinite(idle_timeout_s) && idle_timeout_s > 0, "follow", "idle_timeout_s must be > 0");
  Require(std::isfinite(frame_wait_s) && frame_wait_s >= 0, "follow", "frame_wait_s must be >= 0");
}

void RunSceneOptions::Check() const {
  Require(mask != MaskSource::kFolder || !mask_dir.empty(), "run",
          "mask source is empty (gt | tabletop | folder)");
  Require(min_mask_px >= 1, "run", "min_mask_px must be >= 1");
  Require(camera_fps >= 0 && camera_fps <= 1000, "run",
          "camera_fps must be in [0, 1000] (0: as fast as possible)");
  Require(!prompt_px || (std::isfinite(prompt_px->x()) && std::isfinite(prompt_px->y())), "run",
          "the prompt pixel must be finite");
  follow.Check();
  pipeline.Check();
}

MaskImage SceneMask(const Scene& scene, int im_id, const RgbdFrame& frame, const RunSceneOptions& o,
                    bool before_start, const Eigen::Vector2d* prompt_px) {
  const int w = frame.camera.width, h = frame.camera.height;
  const auto tabletop = [&] {
    Prompt prompt;
    if (prompt_px)
      prompt.pixel = Eigen::Vector2i(int(std::lround(prompt_px->x())), int(std::lround(prompt_px->y())));
    const TabletopResult t = SegmentTabletop(frame, prompt);
    return t.mask.empty() ? MaskImage(w, h, 1, 0) : t.mask;
  };
  const auto sized = [&](MaskImage m, const std::string& where) {
    Require(m.SameSize(w, h), where, "mask size differs from the frame");
    return m;
  };
  if (o.mask == MaskSource::kDataset || (o.mask == MaskSource::kFirst && before_start)) {
    if (std::optional<MaskImage> m = scene.ObjectMask(im_id, o.obj_id))
      return sized(std::move(*m), scene.dir().string() + " image " + scene.FrameName(im_id));
    // first: a layout without a mask of this frame (TUM) starts from the segmenter.
    return o.mask == MaskSource::kFirst ? tabletop() : MaskImage(w, h, 1, 0);
  }
  if (o.mask == MaskSource::kFirst) return MaskImage();  // the tracker's own render
  if (o.mask == MaskSource::kTabletop) return tabletop();
  const std::filesystem::path file = std::filesystem::path(o.mask_dir) / BopImageName(im_id);
  if (!std::filesystem::exists(file)) return MaskImage(w, h, 1, 0);
  return sized(ReadMaskImage(file), file.string());
}

namespace {
// Three small /proc reads per frame, outside the tracker's time.
void SampleProcess(SceneFrameRecord* rec) {
  rec->rss_mib = CurrentRssMiB();
  rec->open_files = OpenFileCount();
  rec->process_threads = ThreadCount();
}

// The per-frame loop of RunScene, one frame at a time, so that replaying a
// folder and following a camera driver share every line of it.
class SceneRunner {
 public:
  SceneRunner(const RunSceneOptions& o, const RunSceneCallbacks& cb) : o_(o), cb_(cb), pipe_(o.pipeline) {
    if (o.prompt_px) prompt_ = *o.prompt_px, have_prompt_ = true;
  }

  // Reads and tracks one frame and records it. With `may_retry`, a frame
  // that cannot be read yet is not recorded and false is returned.
  bool Step(const Scene& scene, int im, bool may_retry, int listed);
  // Records a frame passed over for a newer one (follow.latest_only).
  void Skip(const Scene& scene, int im, int listed);
  RunSceneResult Finish();
  bool started() const { return pipe_.started(); }

 private:
  // Keeps the record and tells the callbacks.
  void Record(SceneFrameRecord rec, int listed);
  const RunSceneOptions& o_;
  const RunSceneCallbacks& cb_;
  Pipeline pipe_;
  RunSceneResult res_;
  Eigen::Vector2d prompt_ = Eigen::Vector2d::Zero();
  bool have_prompt_ = false;
};

bool SceneRunner::Step(const Scene& scene, int im, bool may_retry, int listed) {
  SceneFrameRecord rec;
  rec.im_id = im;
  auto t = std::chrono::steady_clock::now();
  RgbdFrame frame;
  MaskImage mask;
  try {
    rec.name = scene.FrameName(im);
    frame = scene.LoadFrame(im);
    rec.load_ms = MsSince(t);
    t = std::chrono::steady_clock::now();
    mask = SceneMask(scene, im, frame, o_, !pipe_.started(), have_prompt_ ? &prompt_ : nullptr);
    rec.mask_ms = MsSince(t);
  } catch (const InputError& e) {
    if (may_retry) return false;  // a camera driver still writing it
    // A torn or missing file: skip the frame, not the run.
    if (o_.strict) throw;
    rec.unreadable = true;
    rec.message = e.what();
    ++res_.unreadable;
    SampleProcess(&rec);
    Record(std::move(rec), listed);
    return true;
  }
  rec.mask_px = CountMask(mask);
  const bool seen = rec.mask_px >= o_.min_mask_px;
  if (!pipe_.started()) {
    if (seen && res_.status != RunStatus::kPriorFailed) {
      DreamerResult d = pipe_.Start(frame, mask);
      if (d.ok()) {
        res_.start_im_id = im;
        d.partial = PointCloud();
        d.prior = PointCloud();
        res_.dream = std::move(d);
        rec.result = pipe_.first();
      } else {
        res_.dream_attempts.push_back("im " + std::to_string(im) + ": " + ToString(d.status) + ": " +
                                      d.message);
        if (d.status == DreamStatus::kPriorFailed) {
          res_.status = RunStatus::kPriorFailed;
          res_.message = d.message;
        }
      }
    }
  } else {
    rec.result = pipe_.Track(frame, seen ? &mask : nullptr);
  }
  if (pipe_.started()) {
    rec.started = true;
    rec.has_pose = rec.result.status != TrackStatus::kLost;
    if (rec.has_pose) {
      PoseResult p;
      p.scene_id = scene.scene_id();
      p.im_id = im;
      p.obj_id = o_.obj_id;
      p.score = rec.result.score;
      p.cam_from_obj = rec.result.cam_from_obj;
      p.time_s = (rec.result.track_ms + rec.result.wait_ms + rec.mask_ms) / 1000.0;
      res_.poses.push_back(p);
      // The next tabletop prompt: the object's centre, projected.
      const Eigen::Vector3d c = rec.result.cam_from_obj * Eigen::Vector3d::Zero();
      if (c.z() > 0) prompt_ = frame.camera.Project(c), have_prompt_ = true;
    }
  }
  SampleProcess(&rec);
  Record(std::move(rec), listed);
  return true;
}

void SceneRunner::Skip(const Scene& scene, int im, int listed) {
  SceneFrameRecord rec;
  rec.im_id = im;
  rec.name = scene.FrameName(im);
  rec.skipped = true;  // not started: the pipeline never saw it (frame indices stay dense)
  ++res_.skipped;
  Record(std::move(rec), listed);
}

void SceneRunner::Record(SceneFrameRecord rec, int listed) {
  res_.frames.push_back(std::move(rec));
  if (cb_.frame) cb_.frame(res_.frames.back(), pipe_);
  if (cb_.progress) cb_.progress(int(res_.frames.size()), listed);
}

RunSceneResult SceneRunner::Finish() {
  pipe_.Finish();
  RunSceneResult res = std::move(res_);
  res.versions = pipe_.versions();
  res.gated = pipe_.gated();
  if (!pipe_.started()) {
    if (res.status != RunStatus::kPriorFailed) {
      res.status = res.dream_attempts.empty() ? RunStatus::kObjectNeverSeen : RunStatus::kDreamFailed;
      res.message = res.dream_attempts.empty()
                        ? "no frame shows the object (mask source: " + o_.MaskName() + ")"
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

// Frames as a camera driver writes them: each listed frame in order, the
// folder listed again whenever the queue runs dry, until nothing new came
// for idle_timeout_s.
void Follow(const Scene& scene, const RunSceneOptions& o, SceneRunner* runner) {
  using Clock = std::chrono::steady_clock;
  Scene live = scene;
  const std::filesystem::path d = scene.dir();
  FolderWatch watch({d, d / "rgb", d / "depth", d / "masks", d / "mask_visib"});
  std::deque<std::pair<int, Clock::time_point>> queue;  // image, when it was listed
  for (int id : live.ImageIds()) queue.emplace_back(id, Clock::now());
  int listed = int(queue.size());
  auto last_news = Clock::now();
  const auto seconds_since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  while (true) {
    if (!queue.empty()) {
      // Only once started: the first frame with the object must be found.
      while (o.follow.latest_only && queue.size() > 1 && runner->started()) {
        runner->Skip(live, queue.front().first, listed);
        queue.pop_front();
      }
      const auto [im, listed_at] = queue.front();
      if (runner->Step(live, im, seconds_since(listed_at) < o.follow.frame_wait_s, listed)) {
        queue.pop_front();
        last_news = Clock::now();
        continue;
      }
      watch.Wait(0.005);  // its files are still being written
    } else {
      const double idle = seconds_since(last_news);
      if (idle >= o.follow.idle_timeout_s) break;
      watch.Wait(std::min(0.05, o.follow.idle_timeout_s - idle));
    }
    for (int id : live.Refresh()) queue.emplace_back(id, Clock::now()), ++listed, last_news = Clock::now();
  }
}

}  // namespace


RunSceneResult RunScene(const Scene& scene, const RunSceneOptions& o, const RunSceneCallbacks& cb) {
  o.Check();
  if (o.mask == MaskSource::kFolder)
    Require(std::filesystem::is_directory(o.mask_dir), o.mask_dir, "mask folder does not exist");
  SceneRunner runner(o, cb);
  if (o.follow.enabled) {
    Follow(scene, o, &runner);
    return runner.Finish();
  }
  const std::vector<int> ids = scene.ImageIds();
  const auto replay_start = std::chrono::steady_clock::now();
  for (size_t n = 0; n < ids.size(); ++n) {
    if (o.camera_fps > 0)
      std::this_thread::sleep_until(replay_start + std::chrono::duration<double>(double(n) / o.camera_fps));
    runner.Step(scene, ids[n], false, int(ids.size()));
  }
  return runner.Finish();
}

}  // namespace hippo
