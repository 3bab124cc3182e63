// The spin check (track/spin_check.h): a pose turned about the object's up
// axis, which the local refiner does not bring back, is turned back when the
// confident appearance shows the turn; an untextured can, whose turn nothing
// shows, is left alone and reported ambiguous.
#include "hippo/track/spin_check.h"

#include <gtest/gtest.h>
#include <open3d/geometry/TriangleMesh.h>

#include "../test_data.h"
#include "hippo/io/mesh_io.h"
#include "hippo/io/scene.h"
#include "hippo/synth/procedural.h"
#include "hippo/synth/synth.h"
#include "hippo/util/error.h"

namespace hippo {
namespace {

double RotationErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle() * 180 / M_PI;
}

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
      const SpinCheckResult c =
          CheckSpin(refiner, frame, &mask, r.cam_from_obj, SpinCheckOptions());
      const double after = RotationErrorDeg(c.cam_from_obj, gt);
      std::cout << "[ measured ] mug view " << k << ", turned " << deg << " deg: " << before
                << " deg after refining, " << after << " deg after the check (turn " << c.turn_deg
                << ", score " << c.tracked_score << " -> " << c.fit.score << ")\n";
      EXPECT_GT(before, 10.0) << "view " << k
                              << ": the refiner came back alone, the test shows nothing";
      EXPECT_TRUE(c.turned) << "view " << k << ", " << deg;
      EXPECT_LT(after, 5.0) << "view " << k << ", " << deg;
      // A track whose colours have matched far better than any turn does
      // (the NCC floor): the same turn is not taken.
      const SpinCheckResult floored =
          CheckSpin(refiner, frame, &mask, r.cam_from_obj, SpinCheckOptions(), 2.0);
      EXPECT_FALSE(floored.turned) << "view " << k << ", " << deg;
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
    EXPECT_EQ(c.hypotheses, 1 + int(SpinCheckOptions().angles_deg.size()));
  }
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
}

}  // namespace
}  // namespace hippo
