// Scene layouts (issue 21): BOP, FoundationPose/BundleSDF and TUM RGB-D
// folders read alike: one synthetic sequence written in each gives the same
// frames and, through the whole pipeline, the same poses to the last bit.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "../test_data.h"
#include "hippo/io/image_io.h"
#include "hippo/io/scene.h"
#include "hippo/pipeline/run_scene.h"
#include "hippo/synth/procedural.h"
#include "hippo/synth/synth.h"
#include "hippo/util/files.h"

namespace hippo {
namespace {

namespace fs = std::filesystem;

struct Layouts {
  fs::path bop, fp, tum, tum_masks;
};

// 24 noisy orbit frames of the demo object at 1 mm depth units (so that FP's
// mm and TUM's 1/5000 m hold the same depths), then the same in FP and TUM.
const Layouts& Converted() {
  static const Layouts l = [] {
    const fs::path root = test::TempDir("layouts");
    SynthOptions o;
    o.trajectory.kind = TrajectoryKind::kOrbit;
    o.trajectory.num_frames = 24;
    o.depth_noise.enabled = o.color_noise.enabled = true;
    o.depth_scale = 1.0;
    Layouts out{root / "bop", root / "fp", root / "tum", root / "tum_masks"};
    SynthesizeScene(MakeDemoObject(), o, out.bop);
    const Scene bop = Scene::Open(out.bop);
    WriteSceneAs(bop, bop.ImageIds(), o.obj_id, SceneLayout::kFoundationPose, out.fp);
    WriteSceneAs(bop, bop.ImageIds(), o.obj_id, SceneLayout::kTum, out.tum, out.tum_masks);
    return out;
  }();
  return l;
}

SceneOptions TumCamera() {
  SceneOptions o;
  o.camera_file = (Converted().tum / "camera.json").string();
  return o;
}

TEST(SceneLayouts, DetectsEachLayout) {
  const Layouts& l = Converted();
  EXPECT_EQ(DetectLayout(l.bop), SceneLayout::kBop);
  EXPECT_EQ(DetectLayout(l.fp), SceneLayout::kFoundationPose);
  EXPECT_EQ(DetectLayout(l.tum), SceneLayout::kTum);
  EXPECT_EQ(FindScenes(l.fp), std::vector<fs::path>{l.fp});
}

TEST(SceneLayouts, FolderOfNoLayoutNamesWhatEachNeeds) {
  const fs::path dir = test::TempDir("no_layout");
  fs::create_directories(dir / "rgb");
  test::ExpectInputErrorContaining([&] { Scene::Open(dir); },
                                   {dir.string(), "scene_camera.json", "cam_K.txt", "rgb.txt", "depth.txt"});
  test::ExpectInputErrorContaining([&] { FindScenes(dir); }, {dir.string(), "cam_K.txt"});
}

TEST(SceneLayouts, SameFramesInEveryLayout) {
  const Layouts& l = Converted();
  const Scene bop = Scene::Open(l.bop), fp = Scene::Open(l.fp), tum = Scene::Open(l.tum, TumCamera());
  ASSERT_EQ(fp.ImageIds(), bop.ImageIds());
  ASSERT_EQ(tum.ImageIds(), bop.ImageIds());
  for (int im : {0, 13, 23}) {
    const RgbdFrame a = bop.LoadFrame(im), b = fp.LoadFrame(im), c = tum.LoadFrame(im);
    EXPECT_EQ(a.color.data, b.color.data);
    EXPECT_EQ(a.color.data, c.color.data);
    EXPECT_EQ(a.depth.data, b.depth.data) << "image " << im;
    EXPECT_EQ(a.depth.data, c.depth.data) << "TUM's 1/5000 m must give the same floats, image " << im;
    EXPECT_EQ(a.camera.K(), c.camera.K());
    ASSERT_TRUE(fp.ObjectMask(im, 1).has_value());
    EXPECT_EQ(bop.ObjectMask(im, 1)->data, fp.ObjectMask(im, 1)->data);
    EXPECT_FALSE(tum.ObjectMask(im, 1).has_value());
    // annotated_poses/ is FP's GT.
    EXPECT_TRUE(fp.gt().at(im)[0].cam_from_model.isApprox(bop.gt().at(im)[0].cam_from_model, 1e-15));
  }
  EXPECT_EQ(tum.FrameName(1), "1.033333");
  EXPECT_EQ(fp.FrameName(1), "000001");
}

TEST(SceneLayouts, TumAssociatesNearestTimestampsOnce) {
  const fs::path dir = test::TempDir("tum_assoc");
  fs::create_directories(dir / "rgb");
  fs::create_directories(dir / "depth");
  // rgb at 30 Hz; depth offset by 4 ms, one depth missing (frame 2), one
  // extra depth within the tolerance of frame 3 but farther than its own.
  WriteFileAtomic(dir / "rgb.txt", "# color\n0.000000 rgb/a.png\n0.033333 rgb/b.png\n0.066667 rgb/c.png\n"
                                   "0.100000 rgb/d.png\n");
  WriteFileAtomic(dir / "depth.txt", "# depth\r\n0.004000 depth/a.png\r\n0.037000 depth/b.png\r\n"
                                     "0.090000 depth/x.png\r\n0.104000 depth/d.png\r\n");
  const Scene s = Scene::Open(dir);
  ASSERT_EQ(s.ImageIds(), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(s.FrameName(0), "0.000000");
  EXPECT_EQ(s.FrameName(2), "0.100000");
  EXPECT_EQ(s.DepthFile(2).filename(), "d.png");
  // c (0.0667) pairs with nothing: x at 0.090 is 23 ms away.
  SceneOptions wide;
  wide.tum_max_dt_s = 0.05;
  const Scene w = Scene::Open(dir, wide);
  ASSERT_EQ(w.ImageIds().size(), 4u);
  EXPECT_EQ(w.DepthFile(2).filename(), "x.png");
  EXPECT_EQ(w.DepthFile(3).filename(), "d.png");
  // TUM's default camera.
  EXPECT_DOUBLE_EQ(s.cameras().at(0).K(0, 0), 525.0);
  EXPECT_DOUBLE_EQ(s.cameras().at(0).K(1, 2), 239.5);
}

TEST(SceneLayouts, MalformedFilesNameTheFile) {
  const Layouts& l = Converted();
  const fs::path dir = test::TempDir("bad_layouts");
  fs::copy(l.fp, dir / "fp", fs::copy_options::recursive);
  WriteFileAtomic(dir / "fp" / "cam_K.txt", "600 0 320\n0 600 nan\n0 0 1\n");
  test::ExpectInputErrorContaining([&] { Scene::Open(dir / "fp"); }, {"cam_K.txt", "nan"});
  WriteFileAtomic(dir / "fp" / "cam_K.txt", "600 0 320 0 600 240\n");
  test::ExpectInputErrorContaining([&] { Scene::Open(dir / "fp"); }, {"cam_K.txt", "9 numbers"});
  fs::create_directories(dir / "tum");
  WriteFileAtomic(dir / "tum" / "rgb.txt", "0.1 rgb/a.png\nbroken\n");
  WriteFileAtomic(dir / "tum" / "depth.txt", "0.1 depth/a.png\n");
  test::ExpectInputErrorContaining([&] { Scene::Open(dir / "tum"); }, {"rgb.txt", "line 2"});
  WriteFileAtomic(dir / "tum" / "rgb.txt", "0.1 ../../etc/passwd\n");
  test::ExpectInputErrorContaining([&] { Scene::Open(dir / "tum"); }, {"rgb.txt", "inside"});
  WriteFileAtomic(dir / "cam.json", "{\"fx\": 500, \"fy\": -1, \"cx\": 1, \"cy\": 1}");
  SceneOptions o;
  o.camera_file = (dir / "cam.json").string();
  test::ExpectInputErrorContaining([&] { Scene::Open(l.tum, o); }, {"cam.json", "fx and fy"});
  // A frame whose depth is missing is the load's error, naming the file.
  fs::remove(dir / "fp" / "depth" / "000003.png");
  WriteFileAtomic(dir / "fp" / "cam_K.txt", "600 0 320\n0 600 240\n0 0 1\n");
  const Scene s = Scene::Open(dir / "fp");
  test::ExpectInputErrorContaining([&] { s.LoadFrame(3); }, {"000003.png"});
}

RunSceneOptions Reproducible(MaskSource mask, const std::string& mask_dir = "") {
  RunSceneOptions o;
  o.mask = mask;
  o.mask_dir = mask_dir;
  o.pipeline.swap_after_frames = 4;  // the same frames see the same meshes
  o.pipeline.tracker.threads = 1;
  return o;
}

void ExpectSamePoses(const RunSceneResult& a, const RunSceneResult& b, const std::string& what) {
  ASSERT_EQ(a.poses.size(), b.poses.size()) << what;
  for (size_t i = 0; i < a.poses.size(); ++i) {
    EXPECT_EQ(a.poses[i].im_id, b.poses[i].im_id) << what;
    EXPECT_TRUE(a.poses[i].cam_from_obj.matrix() == b.poses[i].cam_from_obj.matrix())
        << what << ", frame " << i << ":\n"
        << a.poses[i].cam_from_obj.matrix() << "\nvs\n"
        << b.poses[i].cam_from_obj.matrix();
  }
}

TEST(SceneLayouts, IdenticalPosesFromAllThreeLayouts) {
  const Layouts& l = Converted();
  const RunSceneResult bop = RunScene(Scene::Open(l.bop), Reproducible(MaskSource::kDataset));
  ASSERT_EQ(bop.status, RunStatus::kOk) << bop.message;
  ASSERT_EQ(bop.poses.size(), 24u);
  ExpectSamePoses(bop, RunScene(Scene::Open(l.fp), Reproducible(MaskSource::kDataset)), "FoundationPose");
  ExpectSamePoses(bop,
                  RunScene(Scene::Open(l.tum, TumCamera()),
                           Reproducible(MaskSource::kFolder, l.tum_masks.string())),
                  "TUM");
}

TEST(SceneLayouts, FirstFrameMaskOnly) {
  const Layouts& l = Converted();
  const RunSceneResult bop = RunScene(Scene::Open(l.bop), Reproducible(MaskSource::kFirst));
  ASSERT_EQ(bop.status, RunStatus::kOk) << bop.message;
  for (size_t i = 1; i < bop.frames.size(); ++i) EXPECT_EQ(bop.frames[i].mask_px, 0) << "frame " << i;
  // FP's default is the first mask; only the first frame's file is needed.
  const fs::path fp = test::TempDir("fp_first") / "fp";
  fs::copy(l.fp, fp, fs::copy_options::recursive);
  for (int im = 1; im < 24; ++im) fs::remove(fp / "masks" / (BopImageName(im, ".png")));
  RunSceneOptions o = Reproducible(MaskSource::kDataset);
  o.SetMask("auto", SceneLayout::kFoundationPose);
  EXPECT_EQ(o.mask, MaskSource::kFirst);
  ExpectSamePoses(bop, RunScene(Scene::Open(fp), o), "FoundationPose, first mask only");
  // Per-frame masks are not what holds the track here: the first-only poses
  // stay within 1 cm / a few degrees of ground truth.
  const Scene scene = Scene::Open(l.bop);
  for (const PoseResult& p : bop.poses) {
    const Eigen::Isometry3d gt = scene.gt().at(p.im_id)[0].cam_from_model;
    EXPECT_LT((p.cam_from_obj.translation() - gt.translation()).norm(), 0.01) << "image " << p.im_id;
  }
}

// A camera driver writing the FP folder at 30 fps while hippo follows it:
// every frame is taken, none skipped, with the poses of the batch run.
TEST(SceneLayouts, FollowTakesFramesAsTheyAreWritten) {
  const Layouts& l = Converted();
  const fs::path live = test::TempDir("follow") / "live";
  for (const char* sub : {"rgb", "depth", "masks"}) fs::create_directories(live / sub);
  fs::copy_file(l.fp / "cam_K.txt", live / "cam_K.txt");
  const auto copy_frame = [&](int n) {
    const std::string name = BopImageName(n, ".png");
    // rgb first, then depth written in place (not renamed): hippo must wait
    // for the depth to be complete.
    fs::copy_file(l.fp / "rgb" / name, live / "rgb" / name);
    if (n == 0) fs::copy_file(l.fp / "masks" / name, live / "masks" / name);
    fs::copy_file(l.fp / "depth" / name, live / "depth" / name);
  };
  copy_frame(0);
  std::thread writer([&] {
    for (int n = 1; n < 24; ++n) {
      std::this_thread::sleep_for(std::chrono::milliseconds(33));
      copy_frame(n);
    }
  });
  RunSceneOptions o = Reproducible(MaskSource::kFirst);
  o.follow.enabled = true;
  o.follow.idle_timeout_s = 1.0;
  int streamed = 0;
  RunSceneCallbacks cb;
  cb.frame = [&](const SceneFrameRecord& f, const Pipeline&) { streamed += f.has_pose; };
  const RunSceneResult r = RunScene(Scene::Open(live), o, cb);
  writer.join();
  EXPECT_EQ(r.status, RunStatus::kOk) << r.message;
  EXPECT_EQ(r.unreadable, 0);
  EXPECT_EQ(streamed, 24);
  ExpectSamePoses(RunScene(Scene::Open(l.bop), Reproducible(MaskSource::kFirst)), r, "followed");
}

// --latest: with the whole sequence already waiting, the start frame is
// tracked, then only the newest: every frame in between is skipped_stale.
TEST(SceneLayouts, FollowLatestSkipsTheBacklog) {
  RunSceneOptions o = Reproducible(MaskSource::kFirst);
  o.follow.enabled = o.follow.latest_only = true;
  o.follow.idle_timeout_s = 0.2;
  const RunSceneResult r = RunScene(Scene::Open(Converted().fp), o);
  ASSERT_EQ(r.frames.size(), 24u);
  EXPECT_EQ(r.skipped, 22);
  EXPECT_TRUE(r.frames[0].started);
  for (int i = 1; i <= 22; ++i) EXPECT_STREQ(r.frames[size_t(i)].StatusName(), "skipped_stale") << i;
  EXPECT_TRUE(r.frames[23].started);
  EXPECT_NE(r.status, RunStatus::kPartial) << "skipping on purpose is not a loss: " << r.message;
}

}  // namespace
}  // namespace hippo
