#include "hippo/track/sequence.h"

#include <chrono>

#include "hippo/util/error.h"
#include "hippo/util/timer.h"

namespace hippo {

void SequenceOptions::Check() const {
  Require(obj_id > 0, "track", "obj_id must be > 0");
  tracker.Check();
}

SequenceResult TrackSceneFromGt(const Scene& scene, const Mesh& mesh, const SequenceOptions& o) {
  o.Check();
  const auto frames = scene.FramesShowing(o.obj_id);
  Tracker tracker(mesh, o.tracker);
  if (o.init_register) {
    const RgbdFrame f0 = scene.LoadFrame(frames[0].first);
    const std::optional<MaskImage> m0 = scene.ObjectMask(frames[0].first, o.obj_id);
    Require(m0.has_value(), scene.dir().string(), "--init register needs the first GT frame's mask");
    const RegisterResult r = tracker.Start(f0, *m0);
    Require(r.ok(), scene.dir().string(),
            std::string("registration on the first frame failed: ") + ToString(r.status));
  } else {
    tracker.Reset(scene.gt().at(frames[0].first)[frames[0].second].cam_from_model);
  }
  SequenceResult res;
  for (const auto& [im, k] : frames) {
    const RgbdFrame f = scene.LoadFrame(im);
    std::optional<MaskImage> mask;
    if (o.use_gt_mask) mask = scene.ObjectMask(im, o.obj_id);
    const auto t0 = std::chrono::steady_clock::now();
    const TrackResult t = tracker.Track(f, mask ? &*mask : nullptr);
    const double ms = MsSince(t0);
    res.poses.push_back({scene.scene_id(), im, o.obj_id, t.score, t.cam_from_obj, ms * 1e-3});
    res.status.push_back(t.status);
    res.ms.push_back(ms);
    res.threads.push_back(tracker.last_threads());
  }
  return res;
}

}  // namespace hippo
