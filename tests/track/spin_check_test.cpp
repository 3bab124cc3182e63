// The spin check (track/spin_check.h): a pose turned about the object's up
// axis, which the local refiner does not bring back, is turned back when the
// confident appearance shows the turn; an untextured can, whose turn nothing
// shows, is left alone and reported ambiguous.
#include "hippo/track/spin_check.h"

#include <gtest/gtest.h>
#include <open3d/geometry/TriangleMesh.h>

#include "../test_data.h"
#include "hippo/geometry/rotation.h"
#include "hippo/io/mesh_io.h"
#include "hippo/io/scene.h"
#include "hippo/synth/procedural.h"
#include "hippo/synth/synth.h"
#include "hippo/util/error.h"

namespace hippo {
namespace {

Scene Orbit(const Mesh& mesh, const std::string& name, int frames) {
  const auto dir = test::TempDir(name) / "scene";
  SynthOptions so;
  so.trajectory.num_frames = frames;
  so.depth_noise.enabled = so.color_noise.enabled = true;
  SynthesizeScene(mesh, so, dir);
  return Scene::Open(dir);
}

// The painted mug (YCB-V 14), GT mesh, seen from four sides (its handle to
// the camera, to each side, hidden): the pose turned 40 or 35 degrees about
// its axis stays off after the tracker's refinement (the appearance basin is
// a few degrees; the first step may turn 20); the check brings it within
// 5 degrees of the truth.
TEST(SpinCheck, TurnsBackASlippedPaintedMug) {
  const std::filesystem::path path = "ycbv_models/obj_000014.ply";
  HIPPO_REQUIRE_SHARED(path);
  Mesh mug = ReadMesh(test::SharedData() / path);
  PaintProcedural(&mug);
  const Scene scene = Orbit(mug, "spin_check_mug", 36);
  const Refiner refiner(mug, RefineOptions());
  for (const int k : {0, 9, 18, 27}) {
    const RgbdFrame frame = scene.LoadFrame(k);
    const MaskImage mask = *scene.ObjectMask(k, 1);
    const Eigen::Isometry3d gt = scene.gt().at(k)[0].cam_from_model;
    for (const double deg : {40.0, -35.0}) {
      const RefineResult r = refiner.Refine(frame, TurnedAboutZ(gt, refiner.center(), deg), &mask);
      ASSERT_TRUE(r.has_pose()) << k;
      const double before = RotationErrorDeg(r.cam_from_obj, gt);
      EXPECT_GT(before, 10.0) << "view " << k
                              << ": the refiner came back alone, the test shows nothing";
      // With the screen (the default) and without it (every turn refined).
      for (const int keep : {SpinCheckOptions().screen_keep, 0}) {
        SpinCheckOptions o;
        o.screen_keep = keep;
        const SpinCheckResult c = CheckSpin(refiner, frame, &mask, r.cam_from_obj, o);
        const double after = RotationErrorDeg(c.cam_from_obj, gt);
        std::cout << "[ measured ] mug view " << k << ", turned " << deg << " deg, screen keep "
                  << keep << ": " << before << " deg after refining, " << after
                  << " deg after the check (turn " << c.turn_deg << ", score " << c.tracked_score
                  << " -> " << c.fit.score << ", " << c.hypotheses << " refinements)\n";
        EXPECT_TRUE(c.turned) << "view " << k << ", " << deg << ", keep " << keep;
        EXPECT_LT(after, 5.0) << "view " << k << ", " << deg << ", keep " << keep;
        // A track whose colours have matched far better than any turn does
        // (the NCC floor): the same turn is not taken.
        const SpinCheckResult floored = CheckSpin(refiner, frame, &mask, r.cam_from_obj, o, 2.0);
        EXPECT_FALSE(floored.turned) << "view " << k << ", " << deg << ", keep " << keep;
      }
    }
    // At the right pose the check keeps it.
    const SpinCheckResult at_gt = CheckSpin(refiner, frame, &mask, gt, SpinCheckOptions());
    EXPECT_FALSE(at_gt.turned) << "view " << k << ": turned " << at_gt.turn_deg;
  }
}

// A grey cylinder: every turn fits the same, no appearance decides; the
// check turns nothing and says the turn is ambiguous.
TEST(SpinCheck, LeavesAnUntexturedCanAlone) {
  Mesh can = *open3d::geometry::TriangleMesh::CreateCylinder(0.035, 0.1, 48, 8);
  can.Translate(Eigen::Vector3d(0, 0, 0.05));  // standing on z = 0, its axis along z
  can.PaintUniformColor(Eigen::Vector3d(0.6, 0.6, 0.6));
  can.ComputeVertexNormals();
  const Scene scene = Orbit(can, "spin_check_grey_can", 12);
  const Refiner refiner(can, RefineOptions());
  for (const int k : {0, 5}) {
    const RgbdFrame frame = scene.LoadFrame(k);
    const MaskImage mask = *scene.ObjectMask(k, 1);
    const Eigen::Isometry3d gt = scene.gt().at(k)[0].cam_from_model;
    const Eigen::Isometry3d start = TurnedAboutZ(gt, refiner.center(), 40);
    const SpinCheckResult c = CheckSpin(refiner, frame, &mask, start, SpinCheckOptions());
    EXPECT_FALSE(c.turned) << "view " << k << ": turned " << c.turn_deg;
    EXPECT_TRUE(c.ambiguous) << "view " << k;
    // The tracked pose, every turn screened, the kept ones refined in full.
    const SpinCheckOptions o;
    EXPECT_EQ(c.hypotheses, 1 + int(o.angles_deg.size()) + o.screen_keep);
    ASSERT_EQ(int(c.refined_deg.size()), o.screen_keep);
  }
}

// The screen's choice, with the screen scores of the model-free painted
// mug's check at frame 60 of issue 18's 3.4 deg orbit (seed 0, the pose 70
// deg off): the best three were neighbours (-60, -45, -30), and -60 refined
// into a worse basin than -90, which the 30 deg spacing keeps.
// A grey can lying on its side (its axis along the object frame's x): the
// check turns about that axis, not about z; with axis_share 0 about z.
TEST(SpinCheck, TurnsALyingCanAboutItsOwnAxis) {
  Mesh can = *open3d::geometry::TriangleMesh::CreateCylinder(0.035, 0.1, 48, 8);
  can.Rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix(),
             Eigen::Vector3d::Zero());
  can.Translate(Eigen::Vector3d(0, 0, 0.035));  // resting on z = 0
  can.PaintUniformColor(Eigen::Vector3d(0.6, 0.6, 0.6));
  can.ComputeVertexNormals();
  const Scene scene = Orbit(can, "spin_check_lying_can", 4);
  const Refiner refiner(can, RefineOptions());
  const RgbdFrame frame = scene.LoadFrame(0);
  const MaskImage mask = *scene.ObjectMask(0, 1);
  const Eigen::Isometry3d gt = scene.gt().at(0)[0].cam_from_model;
  const SpinCheckResult c = CheckSpin(refiner, frame, &mask, gt, SpinCheckOptions());
  std::cout << "[ measured ] lying can: axis " << c.axis.transpose() << ", share "
            << refiner.symmetry().Share() << "\n";
  EXPECT_GT(std::abs(c.axis.x()), 0.99);
  SpinCheckOptions z_only;
  z_only.axis_share = 0;
  EXPECT_GT(CheckSpin(refiner, frame, &mask, gt, z_only).axis.z(), 0.999);
}

TEST(SpinCheck, ScreenKeepsTurnsApart) {
  const std::vector<double> angles = {-90, -60, -45, -30, -15, 15, 30, 45, 60, 90};
  const std::vector<double> scores = {0.564, 0.710, 0.647, 0.604, 0.538,
                                      0.409, 0.396, 0.390, 0.400, 0.454};
  EXPECT_EQ(KeptTurns(angles, scores, 3, 30), (std::vector<double>{-60, -30, -90}));
  EXPECT_EQ(KeptTurns(angles, scores, 3, 0), (std::vector<double>{-60, -45, -30}));
  // Fewer turns that far apart than slots: the next best fill up.
  EXPECT_EQ(KeptTurns(angles, scores, 3, 140), (std::vector<double>{-60, 90, -45}));
  EXPECT_EQ(KeptTurns(angles, scores, 12, 30).size(), angles.size());
  // A half turn and its opposite are 0 deg apart, not 360.
  EXPECT_EQ(KeptTurns({-180, 180, 90}, {0.9, 0.8, 0.1}, 2, 30), (std::vector<double>{-180, 90}));
  EXPECT_THROW(KeptTurns(angles, {0.5}, 3, 30), InputError);
  // A turn whose screen failed (< 0) is never kept, also to fill up.
  EXPECT_EQ(KeptTurns({-30, 30, 90}, {0.9, -1, 0.2}, 3, 30), (std::vector<double>{-30, 90}));
}

TEST(SpinCheck, OptionsAreChecked) {
  SpinCheckOptions o;
  o.Check();
  o.angles_deg = {0};
  EXPECT_THROW(o.Check(), InputError);
  o = SpinCheckOptions();
  o.gap_frames = 0;
  EXPECT_THROW(o.Check(), InputError);
  o = SpinCheckOptions();
  o.drop = 1;
  EXPECT_THROW(o.Check(), InputError);
  o = SpinCheckOptions();
  o.tie = o.margin;  // no turn could ever be taken
  EXPECT_THROW(o.Check(), InputError);
  o = SpinCheckOptions();
  o.screen_keep = -1;
  EXPECT_THROW(o.Check(), InputError);
  o = SpinCheckOptions();
  o.screen_crop_px = 8;
  EXPECT_THROW(o.Check(), InputError);
}

}  // namespace
}  // namespace hippo
