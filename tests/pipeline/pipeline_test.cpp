// The whole pipeline on generated sequences with known ground truth.
#include <gtest/gtest.h>

#include "../test_data.h"
#include "hippo/eval/mesh_metrics.h"
#include "hippo/eval/sequence_eval.h"
#include "hippo/geometry/vertex_confidence.h"
#include "hippo/pipeline/run_scene.h"
#include "hippo/synth/procedural.h"
#include "hippo/synth/synth.h"
#include "hippo/util/timer.h"

namespace hippo {
namespace {

// A noisy 90-frame orbit of the demo object (rendered once per process).
const std::filesystem::path& Orbit() {
  static const std::filesystem::path dir = [] {
    const auto d = test::TempDir("pipeline_orbit") / "scene";
    SynthOptions o;
    o.trajectory.kind = TrajectoryKind::kOrbit;
    o.trajectory.num_frames = 90;
    o.depth_noise.enabled = true;
    o.color_noise.enabled = true;
    SynthesizeScene(MakeDemoObject(), o, d);
    return d;
  }();
  return dir;
}

TEST(Pipeline, TracksAndUpdatesAnOrbit) {
  const Scene scene = Scene::Open(Orbit());
  RunSceneOptions o;
  // Swaps at a fixed frame lag: whether an asynchronous update lands before
  // the last frame depends on the machine's load (at 30 FPS it had not, in
  // about one loaded ctest -j2 run of five); AsyncSwapsNeverWait covers the
  // live mode and `hippo bench` its timing.
  o.pipeline.swap_after_frames = 10;
  const RunSceneResult r = RunScene(scene, o);
  EXPECT_EQ(r.status, RunStatus::kOk) << r.message;
  ASSERT_EQ(r.poses.size(), 90u);
  int keyframes = 0;
  for (const auto& f : r.frames) keyframes += f.result.keyframe;
  EXPECT_GE(keyframes, 3);
  EXPECT_GE(r.versions.size(), 3u);
  // Later frames track with updated meshes.
  EXPECT_GT(r.frames.back().result.mesh_version, 0);
  PoseEvalOptions po;
  po.align_first_frame = true;
  const PoseEvalResult e = EvaluatePoses(scene.gt(), r.poses, MakeDemoObject(), po);
  EXPECT_GT(e.add_auc, 93.0);
  EXPECT_GT(e.adds_auc, 95.0);
}

// Tracked frames paint the dreamer's mesh: with updates off, the final mesh's
// colours on the side the first frame did not see come closer to the GT
// surface's than the prior's invented ones, and without fusion they stay.
TEST(Pipeline, ColourFusionPaintsTheUnseenSide) {
  const Scene scene = Scene::Open(Orbit());
  const Mesh gt = MakeDemoObject();
  auto unseen_error = [&](bool fusion) {
    RunSceneOptions o;
    o.pipeline.updates = false;
    o.pipeline.fusion.enabled = fusion;
    const RunSceneResult r = RunScene(scene, o);
    EXPECT_EQ(r.status, RunStatus::kOk) << r.message;
    const Eigen::Isometry3d gt_from_pred =
        GtFromPred(scene.gt().at(r.start_im_id)[0].cam_from_model, r.frames.front().result.cam_from_obj);
    std::vector<Eigen::Vector3d> seen;
    for (size_t i = 0; i < r.dream.vertex_confidence.size(); ++i)
      if (r.dream.vertex_confidence[i] > 0.5f) seen.push_back(gt_from_pred * r.dream.mesh.vertices_[i]);
    const double radius = ConfidenceRadius(r.dream.mesh);
    const ColorError prior = CompareVertexColors(TransformedCopy(r.dream.mesh, gt_from_pred), gt, seen, radius);
    const ColorError last = CompareVertexColors(TransformedCopy(*r.versions.back().mesh, gt_from_pred), gt, seen, radius);
    std::cout << "[ measured ] fusion " << fusion << ": unseen-side RGB error " << prior.unseen << " -> "
              << last.unseen << ", seen side " << prior.seen << " -> " << last.seen << "\n";
    EXPECT_GT(prior.unseen_vertices, 100);
    return std::make_pair(prior.unseen, last.unseen);
  };
  const auto [prior, fused] = unseen_error(true);
  EXPECT_LT(fused, 0.8 * prior);
  const auto [prior2, kept] = unseen_error(false);
  EXPECT_DOUBLE_EQ(kept, prior2);
}

// A keyframe also comes when the frame sees surface no keyframe measured,
// even where the viewpoint sphere gives none (here: a tolerance no view
// meets).
TEST(Pipeline, NewSurfaceBringsKeyframesTheSphereDoesNot) {
  const Scene scene = Scene::Open(Orbit());
  auto keyframes = [&](double share) {
    RunSceneOptions o;
    o.pipeline.viewpoints.tolerance_deg = 1e-3;
    o.pipeline.new_surface_share = share;
    o.pipeline.swap_after_frames = 10;
    const RunSceneResult r = RunScene(scene, o);
    EXPECT_EQ(r.status, RunStatus::kOk) << r.message;
    int n = 0, surface = 0;
    for (const auto& f : r.frames) n += f.result.keyframe, surface += f.result.surface_keyframe;
    EXPECT_EQ(n, surface);
    return n;
  };
  EXPECT_GE(keyframes(0.3), 2);
  EXPECT_EQ(keyframes(0), 0);
}

// swap_after_frames >= 0: the same frames see the same meshes, so two runs
// give the same poses to the last bit; and every version holds the first frame.
TEST(Pipeline, ReproducibleSwaps) {
  const Scene scene = Scene::Open(Orbit());
  RunSceneOptions o;
  o.pipeline.swap_after_frames = 5;
  const RunSceneResult a = RunScene(scene, o), b = RunScene(scene, o);
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (size_t i = 0; i < a.poses.size(); ++i)
    ASSERT_TRUE(a.poses[i].cam_from_obj.matrix() == b.poses[i].cam_from_obj.matrix()) << i;
  ASSERT_EQ(a.versions.size(), b.versions.size());
  for (size_t i = 1; i < a.versions.size(); ++i)
    EXPECT_EQ(a.versions[i].swapped_frame, a.versions[i].started_frame + 5);
  // The first frame's keyframe is made on a worker thread at Start(); every
  // update still fuses it with all keyframes the sphere chose up to the
  // version's newest (paper §III-C: all measured points).
  ASSERT_GE(a.versions.size(), 2u);
  for (size_t v = 1; v < a.versions.size(); ++v) {
    ASSERT_GT(a.versions[v].newest_keyframe, 0);
    int chosen = 0;
    for (const auto& f : a.frames)
      chosen += f.result.keyframe && f.result.frame_index <= a.versions[v].newest_keyframe;
    EXPECT_EQ(a.versions[v].keyframes, chosen + 1) << "version " << v;
  }
}

// swap_after_frames = −1 (live cameras): tracking never waits for an update.
TEST(Pipeline, AsyncSwapsNeverWait) {
  const Scene scene = Scene::Open(Orbit());
  RunSceneOptions o;
  o.pipeline.swap_after_frames = -1;
  const RunSceneResult r = RunScene(scene, o);
  EXPECT_EQ(r.status, RunStatus::kOk);
  // A swap takes only finished updates (how long taking one lasts is a
  // benchmark's business: `hippo track` reports wait_ms per frame).
  for (const auto& f : r.frames) EXPECT_FALSE(f.result.waited) << f.im_id;
  EXPECT_GE(r.versions.size(), 2u);
}

TEST(Pipeline, ObjectNeverSeenIsAStatus) {
  const Scene scene = Scene::Open(Orbit());
  RunSceneOptions o;
  o.obj_id = 77;  // not in the scene
  const RunSceneResult r = RunScene(scene, o);
  EXPECT_EQ(r.status, RunStatus::kObjectNeverSeen);
  EXPECT_TRUE(r.poses.empty());
}

TEST(Pipeline, CameraRatePacesTheReplay) {
  const Scene scene = Scene::Open(Orbit());
  RunSceneOptions o;
  o.camera_fps = 200;  // the orbit's frames, handed over at most at 200 Hz
  const auto t = SteadyClock::now();
  const RunSceneResult r = RunScene(scene, o);
  // A lower bound only (sleep_until never wakes early): frame n is not taken
  // before n / 200 s.
  EXPECT_GE(MsSince(t), 1000.0 * (scene.ImageIds().size() - 1) / o.camera_fps);
  EXPECT_EQ(r.status, RunStatus::kOk);
  RunSceneOptions bad;
  bad.camera_fps = -1;
  test::ExpectInputErrorContaining([&] { bad.Check(); }, {"camera_fps"});
}

TEST(Pipeline, TrackBeforeStartThrows) {
  Pipeline p{PipelineOptions()};
  RgbdFrame f;
  test::ExpectInputErrorContaining([&] { p.Track(f); }, {"pipeline", "Start"});
  PipelineOptions bad;
  bad.swap_after_frames = -3;
  test::ExpectInputErrorContaining([&] { Pipeline q(bad); }, {"swap_after_frames"});
}

}  // namespace
}  // namespace hippo
