// Refiner and tracker on synthetic scenes with known ground truth.
#include "hippo/track/refiner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <tuple>

#include "../test_data.h"
#include "hippo/eval/pose_metrics.h"
#include "hippo/eval/sequence_eval.h"
#include "hippo/geometry/rotation.h"
#include "hippo/io/mesh_io.h"
#include "hippo/io/scene.h"
#include "hippo/synth/procedural.h"
#include "hippo/synth/synth.h"
#include "hippo/track/sequence.h"
#include "hippo/track/tracker.h"
#include "hippo/util/error.h"

namespace hippo {
namespace {

struct RenderedScene {
  std::filesystem::path dir;
  Mesh model;
};

const std::filesystem::path kSugarBox = "ycb_textured/004_sugar_box/004_sugar_box_textured.obj";

// A `frames`-frame orbit (640x480) of the YCB sugar box, or of the demo
// object when `demo`, rendered once per process.
const RenderedScene& Orbit(bool noise, bool demo = false, int frames = 12) {
  static std::map<std::tuple<bool, bool, int>, RenderedScene> cache;
  RenderedScene& s = cache[{noise, demo, frames}];
  if (s.dir.empty()) {
    s.dir = test::TempDir(std::string("track_") + (demo ? "demo" : "sugar") +
                          (noise ? "_noisy_" : "_clean_") + std::to_string(frames)) /
            "scene";
    SynthOptions o;
    o.trajectory.num_frames = frames;
    o.depth_noise.enabled = o.color_noise.enabled = noise;
    s.model = demo ? MakeDemoObject() : ReadMesh(test::SharedData() / kSugarBox);
    SynthesizeScene(s.model, o, s.dir);
  }
  return s;
}

Eigen::Isometry3d Perturb(const Eigen::Isometry3d& gt, const Eigen::Vector3d& center_obj,
                          double deg, double metres, std::mt19937* rng) {
  std::normal_distribution<double> g(0, 1);
  const Eigen::Vector3d axis = Eigen::Vector3d(g(*rng), g(*rng), g(*rng)).normalized();
  const Eigen::Vector3d dt = Eigen::Vector3d(g(*rng), g(*rng), g(*rng)).normalized() * metres;
  const Eigen::Vector3d c = gt * center_obj;
  Eigen::Isometry3d T = gt;
  T.pretranslate(-c);
  T.prerotate(Eigen::AngleAxisd(deg * M_PI / 180, axis));
  T.pretranslate(c + dt);
  return T;
}

// Mean ADD [mm] after one Refine() from a 10°/2 cm perturbation, over frames.
double MeanAddAfterRefine(bool noise, int iterations, double* worst_mm, bool demo = false) {
  const RenderedScene& s = Orbit(noise, demo);
  const Scene scene = Scene::Open(s.dir);
  RefineOptions o;
  o.iterations = iterations;
  const Refiner refiner(s.model, o);
  const PoseErrorModel err(ModelPointsForMetrics(s.model));
  std::mt19937 rng(3);
  double sum = 0;
  *worst_mm = 0;
  for (int k = 0; k < 12; ++k) {
    const RgbdFrame f = scene.LoadFrame(k);
    const Eigen::Isometry3d gt = scene.gt().at(k)[0].cam_from_model;
    const MaskImage mask = scene.LoadMask(k, 0, true);  // the segmenter's job in the pipeline
    const RefineResult r = refiner.Refine(f, Perturb(gt, refiner.center(), 10, 0.02, &rng), &mask);
    EXPECT_TRUE(r.has_pose()) << ToString(r.status);
    const double add = err.Add(r.cam_from_obj, gt) * 1e3;
    sum += add;
    *worst_mm = std::max(*worst_mm, add);
  }
  return sum / 12;
}

// The bound: one Refine() (5 iterations, with the object mask) from a
// 10°/2 cm perturbation ends below 2 mm ADD noise-free, 5 mm with D435 noise.
TEST(TrackRefiner, ConvergesFromTenDegreesTwoCentimetresNoiseFree) {
  HIPPO_REQUIRE_SHARED(kSugarBox);
  double worst;
  const double mean = MeanAddAfterRefine(false, 5, &worst);
  std::cout << "[ measured ] sugar box, noise-free, 5 iterations: mean ADD " << mean
            << " mm, worst " << worst << " mm\n";
  EXPECT_LT(worst, 2.0);
}

TEST(TrackRefiner, ConvergesWithD435Noise) {
  HIPPO_REQUIRE_SHARED(kSugarBox);
  double worst;
  const double mean = MeanAddAfterRefine(true, 5, &worst);
  std::cout << "[ measured ] sugar box, D435 noise, 5 iterations: mean ADD " << mean
            << " mm, worst " << worst << " mm\n";
  EXPECT_LT(worst, 5.0);
}

// The demo box: flat faces seen head-on slide without the silhouette term.
TEST(TrackRefiner, ConvergesOnTheDemoBox) {
  double worst;
  const double mean = MeanAddAfterRefine(false, 5, &worst, /*demo=*/true);
  std::cout << "[ measured ] demo box, noise-free, 5 iterations: mean ADD " << mean << " mm, worst "
            << worst << " mm\n";
  EXPECT_LT(worst, 2.0);
}

TEST(TrackRefiner, TracksAnOrbitFromTheFirstGtPose) {
  HIPPO_REQUIRE_SHARED(kSugarBox);
  const RenderedScene& s = Orbit(true, false, 90);
  const Scene scene = Scene::Open(s.dir);
  SequenceOptions o;
  o.use_gt_mask = true;
  const SequenceResult r = TrackSceneFromGt(scene, s.model, o);
  ASSERT_EQ(r.poses.size(), 90u);
  PoseEvalOptions po;
  const PoseEvalResult e = EvaluatePoses(scene.gt(), r.poses, s.model, po);
  std::cout << "[ measured ] sugar box, 90-frame noisy orbit: ADD AUC " << e.add_auc
            << ", ADD-S AUC " << e.adds_auc << "\n";
  EXPECT_GT(e.add_auc, 95.0);
  EXPECT_GT(e.adds_auc, 95.0);
  for (const TrackStatus st : r.status) EXPECT_NE(st, TrackStatus::kLost);
}

// Largest rotation error [deg] over a tracked sequence.
double MaxRotationErrorDeg(const Scene& scene, const SequenceResult& r) {
  double worst = 0;
  for (const PoseResult& p : r.poses) {
    const Eigen::Isometry3d gt = scene.gt().at(p.im_id)[0].cam_from_model;
    worst = std::max(worst, RotationErrorDeg(gt, p.cam_from_obj));
  }
  return worst;
}

// A prior is right where the first view saw the object and guessed where it
// did not: here the demo box tracked with a mesh 25 % too thin along its
// 6 cm side, over an orbit that shows every side. The silhouette of the
// thin mesh is too narrow when the camera looks along the long faces, and
// the outline then pulls the pose round; the last iteration must leave
// rotation to depth and colour.
TEST(TrackRefiner, AWrongUnseenDepthDoesNotTurnThePose) {
  const RenderedScene& s = Orbit(false, /*demo=*/true, 120);
  const Scene scene = Scene::Open(s.dir);
  Mesh thin = s.model;
  for (auto& v : thin.vertices_) v.y() *= 0.75;
  SequenceOptions o;
  o.use_gt_mask = true;
  const SequenceResult r = TrackSceneFromGt(scene, thin, o);
  const double worst = MaxRotationErrorDeg(scene, r);
  o.tracker.refine.silhouette_rotates = true;
  const double worst_rotating = MaxRotationErrorDeg(scene, TrackSceneFromGt(scene, thin, o));
  std::cout << "[ measured ] demo box, mesh 25 % thin, 120-frame orbit: max rotation error "
            << worst << " deg (" << worst_rotating
            << " deg with the silhouette turning the pose)\n";
  // Measured: 1.1° (5.0° when the silhouette turns the pose).
  EXPECT_LT(worst, 2.5);
  // The ablation: the switch is what holds it (a test that cannot tell the
  // two settings apart would not test the switch).
  EXPECT_GT(worst_rotating, worst + 1.5);
}

TEST(TrackRefiner, BadInputIsAStatusOrAnError) {
  const RenderedScene& s = Orbit(false, /*demo=*/true);
  const Scene scene = Scene::Open(s.dir);
  RgbdFrame f = scene.LoadFrame(0);
  const Eigen::Isometry3d gt = scene.gt().at(0)[0].cam_from_model;
  const Refiner refiner(s.model, RefineOptions{});
  // A pose with NaN.
  Eigen::Isometry3d nan_pose = gt;
  nan_pose.translation().x() = std::nan("");
  EXPECT_EQ(refiner.Refine(f, nan_pose).status, RefineStatus::kPoseNotFinite);
  // The object behind the camera: no crop.
  Eigen::Isometry3d behind = gt;
  behind.translation().z() = -1;
  EXPECT_FALSE(refiner.Refine(f, behind).has_pose());
  // Far off to the side: the crop is outside the image.
  Eigen::Isometry3d aside = gt;
  aside.translation().x() += 5;
  EXPECT_EQ(refiner.Refine(f, aside).status, RefineStatus::kCropOutsideImage);
  EXPECT_FALSE(refiner.Refine(f, aside).has_pose());
  // All-zero depth: valid call, nothing to fit, score 0, pose unchanged.
  std::fill(f.depth.data.begin(), f.depth.data.end(), 0.f);
  const RefineResult r = refiner.Refine(f, gt);
  EXPECT_DOUBLE_EQ(r.fit.depth_inlier, 0.0);
  EXPECT_TRUE(r.cam_from_obj.isApprox(gt));
  // A mesh without faces.
  Mesh no_faces = s.model;
  no_faces.triangles_.clear();
  EXPECT_THROW(Refiner(no_faces, RefineOptions{}), InputError);
}

// Occluded for 10 frames (a board in front of the object, no mask), then
// visible again: the tracker declares the track lost and re-registers from
// the mask within 3 frames.
TEST(TrackTracker, RecoversAfterTenOccludedFrames) {
  HIPPO_REQUIRE_SHARED(kSugarBox);
  const RenderedScene& s = Orbit(true, false, 90);
  const Scene scene = Scene::Open(s.dir);
  TrackerOptions o;
  Tracker tracker(s.model, o);
  tracker.Reset(scene.gt().at(0)[0].cam_from_model);
  const PoseErrorModel err(ModelPointsForMetrics(s.model));
  bool lost_seen = false;
  int recovered_at = -1;
  for (int k = 0; k < 60; ++k) {
    RgbdFrame f = scene.LoadFrame(k);
    MaskImage mask = scene.LoadMask(k, 0, true);
    const bool occluded = k >= 30 && k < 40;
    if (occluded) {
      for (size_t i = 0; i < mask.data.size(); ++i)
        if (mask.data[i]) f.depth.data[i] *= 0.7f;  // the board, nearer than the object
      std::fill(mask.data.begin(), mask.data.end(), 0);
    }
    const TrackResult t = tracker.Track(f, &mask);
    if (occluded && t.status == TrackStatus::kLost) lost_seen = true;
    const double adds = err.Adds(t.cam_from_obj, scene.gt().at(k)[0].cam_from_model);
    if (k >= 40 && recovered_at < 0 && adds < 0.01 && t.status == TrackStatus::kTracking)
      recovered_at = k;
    if (k < 30) EXPECT_LT(adds, 0.01) << "frame " << k;
  }
  std::cout << "[ measured ] lost during the occlusion: " << lost_seen << ", recovered at frame "
            << recovered_at << "\n";
  EXPECT_TRUE(lost_seen);
  EXPECT_GE(recovered_at, 40);
  EXPECT_LE(recovered_at, 42);
}

// A noisy scene of the demo object, `frames` frames on `trajectory`, made once.
const std::filesystem::path& DemoTrackScene(const std::string& trajectory, int frames) {
  static std::map<std::pair<std::string, int>, std::filesystem::path> scenes;
  std::filesystem::path& dir = scenes[{trajectory, frames}];
  if (dir.empty()) {
    dir = test::TempDir("track_demo_" + trajectory + "_" + std::to_string(frames)) / "scene";
    SynthOptions so;
    so.trajectory.kind = TrajectoryKindFromString(trajectory);
    so.trajectory.num_frames = frames;
    so.trajectory.seed = 3;
    so.depth_noise.enabled = so.color_noise.enabled = true;
    SynthesizeScene(MakeDemoObject(), so, dir);
  }
  return dir;
}

// TrackerOptions::relative_scores: a mesh 25 % too large (a poor prior)
// explains even its first frame poorly. Judged by the fixed scores, the track
// at the right pose turns uncertain (no keyframe would come); judged by
// shares of the first frame's score it stays tracking, and an object that
// leaves the view is still lost.
TEST(TrackTracker, ScoresAreSharesOfTheFirstFramesScore) {
  const Scene scene = Scene::Open(DemoTrackScene("orbit", 40));
  Mesh big = MakeDemoObject();
  const Eigen::Vector3d c = 0.5 * (big.GetMinBound() + big.GetMaxBound());
  for (auto& v : big.vertices_) v = c + 1.25 * (v - c);
  auto run = [&](bool relative, double* first_score) {
    TrackerOptions o;
    o.relative_scores = relative;
    Tracker tracker(big, o);
    tracker.Reset(scene.gt().at(0)[0].cam_from_model);
    int tracking = 0;
    for (int k = 0; k < 8; ++k) {
      const MaskImage mask = scene.LoadMask(k, 0, true);
      const TrackResult t = tracker.Track(scene.LoadFrame(k), &mask);
      if (k == 0) *first_score = t.score;
      tracking += t.status == TrackStatus::kTracking;
    }
    // The object leaves: no depth where it was, an empty mask.
    bool lost = false;
    for (int k = 8; k < 14; ++k) {
      RgbdFrame f = scene.LoadFrame(k);
      std::fill(f.depth.data.begin(), f.depth.data.end(), 0.f);
      const MaskImage none(f.camera.width, f.camera.height, 1, 0);
      lost |= tracker.Track(f, &none).status == TrackStatus::kLost;
    }
    return std::make_pair(tracking, lost);
  };
  double s0 = 0;
  const auto [absolute_tracking, absolute_lost] = run(false, &s0);
  const auto [relative_tracking, relative_lost] = run(true, &s0);
  std::cout << "[ measured ] first score " << s0 << "; frames tracking of 8: absolute "
            << absolute_tracking << ", relative " << relative_tracking << "\n";
  EXPECT_LT(s0, TrackerOptions().recover_score);  // the case this is about
  EXPECT_EQ(absolute_tracking, 0);
  EXPECT_EQ(relative_tracking, 8);
  EXPECT_TRUE(absolute_lost);
  EXPECT_TRUE(relative_lost);
}

// The tracker's team size (one thread, two, or chosen per frame) changes the
// time, never a pose: every loop sums its per-block partials in block order.
TEST(TrackTracker, SamePosesOnAnyTeamSize) {
  const Scene scene = Scene::Open(DemoTrackScene("orbit", 40));
  const Mesh model = MakeDemoObject();
  std::vector<SequenceResult> runs;
  for (const int threads : {1, 2, 0}) {
    SequenceOptions o;
    o.use_gt_mask = true;
    o.tracker.threads = threads;
    runs.push_back(TrackSceneFromGt(scene, model, o));
  }
  ASSERT_EQ(runs[0].poses.size(), 40u);
  for (const SequenceResult& r : runs) {
    ASSERT_EQ(r.poses.size(), runs[0].poses.size());
    for (size_t i = 0; i < r.poses.size(); ++i)
      ASSERT_TRUE(r.poses[i].cam_from_obj.matrix() == runs[0].poses[i].cam_from_obj.matrix()) << i;
  }
  for (const int t : runs[0].threads) EXPECT_EQ(t, 1);
  for (const int t : runs[1].threads) EXPECT_EQ(t, 2);
}

// Mean ADD [mm] of the demo object tracked from the first GT pose through a
// noisy scene of `frames` frames on `trajectory`, and the largest departure of
// a tracked rotation from orthonormality.
double MeanAddOfDemoTrack(const std::string& trajectory, int frames, bool constant_velocity,
                          double* worst_orthonormality) {
  const Mesh model = MakeDemoObject();
  const Scene scene = Scene::Open(DemoTrackScene(trajectory, frames));
  SequenceOptions o;
  o.use_gt_mask = true;
  o.tracker.velocity_gain = constant_velocity ? TrackerOptions().velocity_gain : 0.0;
  // One depth-only Gauss–Newton step per render, so that where a frame starts shows: the
  // full refiner converges from the previous pose at 24° a frame.
  o.tracker.refine.color_levels = 1, o.tracker.refine.level_iterations = 1, o.tracker.refine.use_color = false;
  const SequenceResult r = TrackSceneFromGt(scene, model, o);
  const PoseErrorModel err(ModelPointsForMetrics(model));
  double sum = 0;
  *worst_orthonormality = 0;
  for (const PoseResult& p : r.poses) {
    sum += err.Add(p.cam_from_obj, scene.gt().at(p.im_id)[0].cam_from_model) * 1e3;
    const Eigen::Matrix3d R = p.cam_from_obj.linear();
    *worst_orthonormality =
        std::max(*worst_orthonormality, (R.transpose() * R - Eigen::Matrix3d::Identity()).norm());
  }
  return sum / r.poses.size();
}

// A whole turn in 30 frames (12° a frame), one refiner step a frame:
// starting each frame from the last frame's motion lands far nearer than the
// previous pose does, and the
// composed rotations stay rotations (before they were re-projected, their
// error doubled every frame and the track turned away after 35 frames).
TEST(TrackTracker, ConstantVelocityFollowsAFastOrbit) {
  double ortho_with, ortho_without;
  const double with = MeanAddOfDemoTrack("orbit", 30, true, &ortho_with);
  const double without = MeanAddOfDemoTrack("orbit", 30, false, &ortho_without);
  std::cout << "[ measured ] demo object, 12 deg a frame: mean ADD " << with
            << " mm from the moved pose, " << without << " mm from the previous pose\n";
  EXPECT_LT(with, 0.6 * without);
  EXPECT_LT(ortho_with, 1e-9);
}

// A shaking hand: the frame-to-frame motion is new every frame, so the
// tracker must notice that the moved pose guesses worse and not use it.
TEST(TrackTracker, ConstantVelocityCostsNothingOnAShakingHand) {
  double ortho;
  const double with = MeanAddOfDemoTrack("handheld", 60, true, &ortho);
  const double without = MeanAddOfDemoTrack("handheld", 60, false, &ortho);
  std::cout << "[ measured ] demo object, hand shake: mean ADD " << with << " mm with, " << without
            << " mm without the constant-velocity guess\n";
  EXPECT_LT(with, 1.1 * without);
}

struct SpinResult {
  double max_rot_deg = 0, add_auc = 0;
};

SpinResult TrackCan(const Scene& scene, const Mesh& can, const RefineOptions& refine) {
  SequenceOptions o;
  o.use_gt_mask = true;
  o.tracker.refine = refine;
  o.tracker.threads = 1;
  const SequenceResult r = TrackSceneFromGt(scene, can, o);
  return {MaxRotationErrorDeg(scene, r), EvaluatePoses(scene.gt(), r.poses, can, PoseEvalOptions{}).add_auc};
}

// Depth alone cannot see a can spin about its axis; the appearance term must
// hold the rotation error below 5° in every frame of a noisy orbit at 1.2°,
// 3.4° and 6.8° a frame (300, 106 and 53 frames: issue 18's protocol), with
// ADD AUC ≥ 99 at 3.4° and ≥ 97 at 6.8°. The ablation `without` (the
// appearance term off, or on the crop only) breaks the bound on the same 6.8°
// sequence, so the term and its pyramid are what hold it.
void ExpectSpinHeld(const Mesh& can, const std::string& name, const RefineOptions& without_options,
                    const std::string& without_name) {
  const int frames[3] = {300, 106, 53};
  const double min_auc[3] = {99, 99, 97};
  for (int k = 0; k < 3; ++k) {
    const auto dir = test::TempDir("track_" + name + std::to_string(frames[k])) / "scene";
    SynthOptions so;
    so.trajectory.num_frames = frames[k];
    so.depth_noise.enabled = so.color_noise.enabled = true;
    SynthesizeScene(can, so, dir);
    const Scene scene = Scene::Open(dir);
    const SpinResult with = TrackCan(scene, can, TrackerOptions().refine);
    std::cout << "[ measured ] " << name << ", " << 360.0 / frames[k] << " deg a frame, noisy: max rotation error "
              << with.max_rot_deg << " deg, ADD AUC " << with.add_auc;
    EXPECT_LT(with.max_rot_deg, 5.0) << frames[k] << " frames";
    EXPECT_GE(with.add_auc, min_auc[k]) << frames[k] << " frames";
    if (k == 2) {
      const SpinResult without = TrackCan(scene, can, without_options);
      std::cout << "; " << without_name << ": " << without.max_rot_deg << " deg, ADD AUC " << without.add_auc;
      EXPECT_GT(without.max_rot_deg, 5.0) << without_name << " held the spin too: the ablation shows nothing";
    }
    std::cout << "\n";
  }
}

TEST(TrackTracker, ColourHoldsTheSpinOfACan) {
  const std::filesystem::path mesh =
      "ycb_textured/005_tomato_soup_can/005_tomato_soup_can_textured.obj";
  HIPPO_REQUIRE_SHARED(mesh);
  // The fine geometry of this scan (its seam and rims) holds the spin with
  // depth alone (2.2° at 6.8° a frame); the appearance term on the crop only,
  // with its few-pixel basin, pulls it away (179°): the pyramid is needed.
  RefineOptions crop_only = TrackerOptions().refine;
  crop_only.color_levels = 1;
  ExpectSpinHeld(ReadMesh(test::SharedData() / mesh), "tomato soup can", crop_only, "appearance on the crop only");
}

// The second can, 002 master chef can: ../shared holds its geometry
// but not its texture image, so its label is painted here, with a brightness
// that changes with the angle about the can's axis and repeats nowhere in a
// turn.
TEST(TrackTracker, ColourHoldsTheSpinOfAPaintedChefCan) {
  const std::filesystem::path mesh = "ycbv_models/obj_000001.ply";
  HIPPO_REQUIRE_SHARED(mesh);
  Mesh can = ReadMesh(test::SharedData() / mesh);
  can.textures_.clear();
  can.triangle_uvs_.clear();
  can.vertex_colors_.resize(can.vertices_.size());
  for (size_t i = 0; i < can.vertices_.size(); ++i) {
    const Eigen::Vector3d& p = can.vertices_[i];  // BOP frame: the axis is z
    const double az = std::atan2(p.y(), p.x());
    // Brightness is what the photometric term compares.
    const double l = std::clamp(
        0.5 + 0.25 * std::sin(4 * az) + 0.2 * std::sin(9 * az + 2 + 40 * p.z()), 0.05, 0.95);
    can.vertex_colors_[i] = {l, 0.9 * l, 0.7 * l};
  }
  RefineOptions depth_only = TrackerOptions().refine;
  depth_only.use_color = false;
  ExpectSpinHeld(can, "master chef can (painted)", depth_only, "depth only");
}

// The painted mug (YCB-V 14, `synth --paint`) on issue 18's 3.4 deg orbit:
// once its handle goes behind the body only the smooth paint constrains
// the spin, and with the old damping floor (1 % of the mean rotation
// curvature) a biased step turned it 20 deg a frame from frame 52 (ADD AUC
// 73.2). RefineOptions::rotation_damping holds it. The failure needs the
// coarse mesh of the quadric decimation alone: on the clustered one
// (coarse_clustering, the default since) the old floor held this mug too
// (0.64 deg), so the ablation runs both floors on the unclustered mesh, and
// the default is checked as well.
TEST(TrackTracker, DampingHoldsAPaintedMugWhoseHandleHides) {
  const std::filesystem::path mesh = "ycbv_models/obj_000014.ply";
  HIPPO_REQUIRE_SHARED(mesh);
  Mesh mug = ReadMesh(test::SharedData() / mesh);
  PaintProcedural(&mug);
  const auto dir = test::TempDir("track_painted_mug") / "scene";
  SynthOptions so;
  so.trajectory.num_frames = 106;
  so.depth_noise.enabled = so.color_noise.enabled = true;
  SynthesizeScene(mug, so, dir);
  const Scene scene = Scene::Open(dir);
  const SpinResult by_default = TrackCan(scene, mug, TrackerOptions().refine);
  RefineOptions unclustered = TrackerOptions().refine;
  unclustered.coarse_clustering = false;
  const SpinResult with = TrackCan(scene, mug, unclustered);
  RefineOptions old = unclustered;
  old.rotation_damping = 0.01;
  const SpinResult without = TrackCan(scene, mug, old);
  std::cout << "[ measured ] painted mug, 3.4 deg a frame: max rotation error "
            << by_default.max_rot_deg << " deg, ADD AUC " << by_default.add_auc
            << "; unclustered coarse mesh " << with.max_rot_deg << " deg, ADD AUC " << with.add_auc
            << ", and with the damping floor 0.01: " << without.max_rot_deg << " deg, ADD AUC "
            << without.add_auc << "\n";
  EXPECT_LT(by_default.max_rot_deg, 5.0);
  EXPECT_GE(by_default.add_auc, 99.0);
  EXPECT_LT(with.max_rot_deg, 5.0);
  EXPECT_GE(with.add_auc, 99.0);
  EXPECT_GT(without.max_rot_deg, 5.0) << "the old floor held the mug too: the test shows nothing";
}

}  // namespace
}  // namespace hippo
