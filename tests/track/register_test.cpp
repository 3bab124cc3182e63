// Global registration on renders at random rotations and on the real frames.
#include "hippo/track/register.h"

#include <gtest/gtest.h>

#include <omp.h>

#include <random>

#include "../test_data.h"
#include "hippo/eval/pose_metrics.h"
#include "hippo/geometry/rasterizer.h"
#include "hippo/geometry/rotation.h"
#include "hippo/io/mesh_io.h"
#include "hippo/io/scene.h"
#include "hippo/synth/procedural.h"

namespace hippo {
namespace {

// Registers `trials` renders of `model` at random rotations 0.6 m away;
// returns how many end with ADD-S < 1 cm.
int RegisterRandomRotations(const Mesh& model, int trials, unsigned seed) {
  Intrinsics K;
  K.width = 640, K.height = 480, K.fx = K.fy = 615, K.cx = 319.5, K.cy = 239.5;
  const Refiner refiner(model, RefineOptions{});
  const PoseErrorModel err(ModelPointsForMetrics(model));
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  int ok = 0;
  for (int t = 0; t < trials; ++t) {
    Eigen::Isometry3d gt = Eigen::Isometry3d::Identity();
    gt.linear() =
        Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
    gt.translation() =
        Eigen::Vector3d(0.05 * g(rng), 0.05 * g(rng), 0.6) - gt.linear() * refiner.center();
    Rasterizer raster(K);
    raster.Add(model, gt);
    const RenderResult rr = raster.Resolve();
    RgbdFrame f;
    f.camera = K, f.color = rr.color, f.depth = rr.depth;
    const RegisterResult r = Register(refiner, f, raster.Coverage(0));
    EXPECT_TRUE(r.ok()) << ToString(r.status);
    const double adds = err.Adds(r.cam_from_obj, gt);
    ok += adds < 0.01;
    std::cout << "[ measured ] trial " << t << ": ADD-S " << adds * 1e3 << " mm, score "
              << r.fit.score << "\n";
  }
  return ok;
}

TEST(TrackRegister, DemoObjectAtRandomRotations) {
  EXPECT_GE(RegisterRandomRotations(MakeDemoObject(), 10, 11), 9);
}

TEST(TrackRegister, YcbObjectsAtRandomRotations) {
  HIPPO_REQUIRE_SHARED("ycb_textured");
  for (const char* m : {"ycb_textured/004_sugar_box/004_sugar_box_textured.obj",
                        "ycb_textured/006_mustard_bottle/006_mustard_bottle_textured.obj",
                        "ycbv_models/obj_000015.ply"}) {
    const int ok = RegisterRandomRotations(ReadMesh(test::SharedData() / m), 10, 7);
    std::cout << "[ measured ] " << m << ": " << ok << "/10 within ADD-S 1 cm\n";
    EXPECT_GE(ok, 9) << m;
  }
}

TEST(TrackRegister, RealYcbvFramesWithGtMasks) {
  HIPPO_REQUIRE_SHARED("ycbv_real");
  const Scene scene = Scene::Open(test::SharedData() / "ycbv_real");
  int ok = 0, n = 0;
  for (int im : scene.ImageIds()) {
    const RgbdFrame f = scene.LoadFrame(im);
    for (size_t k = 0; k < scene.gt().at(im).size(); ++k) {
      const BopGt& g = scene.gt().at(im)[k];
      const Mesh model = ReadMesh(test::SharedData() / "ycbv_models" / BopModelName(g.obj_id));
      const Refiner refiner(model, RefineOptions{});
      const PoseErrorModel err(ModelPointsForMetrics(model));
      const RegisterResult r = Register(refiner, f, scene.LoadMask(im, int(k), true));
      const double adds = err.Adds(r.cam_from_obj, g.cam_from_model);
      std::cout << "[ measured ] image " << im << " object " << g.obj_id << ": ADD-S " << adds * 1e3
                << " mm\n";
      ok += adds < 0.01, ++n;
    }
  }
  EXPECT_EQ(n, 7);
  EXPECT_GE(ok, 5);
}

TEST(TrackRegister, EmptyMaskIsAStatus) {
  const Mesh model = MakeDemoObject();
  const Refiner refiner(model, RefineOptions{});
  RgbdFrame f;
  f.camera.width = 64, f.camera.height = 48, f.camera.fx = f.camera.fy = 60, f.camera.cx = 32,
  f.camera.cy = 24;
  f.depth = DepthImage(64, 48, 1, 0.5f);
  const RegisterResult r = Register(refiner, f, MaskImage(64, 48, 1, 0));
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.status, RegisterStatus::kEmptyMask);
  EXPECT_STREQ(ToString(r.status), "empty_mask");
}

// The hypotheses run on all threads; each lands in its own slot, so the
// result must not depend on the thread count.
TEST(TrackRegister, SameResultOnOneAndTwoThreads) {
  Intrinsics K;
  K.width = 640, K.height = 480, K.fx = K.fy = 615, K.cx = 319.5, K.cy = 239.5;
  const Mesh model = MakeDemoObject();
  const Refiner refiner(model, RefineOptions{});
  Eigen::Isometry3d gt = Eigen::Isometry3d::Identity();
  gt.linear() = Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  gt.translation() = Eigen::Vector3d(0.02, -0.01, 0.6) - gt.linear() * refiner.center();
  Rasterizer raster(K);
  raster.Add(model, gt);
  const RenderResult rr = raster.Resolve();
  RgbdFrame f;
  f.camera = K, f.color = rr.color, f.depth = rr.depth;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const RegisterResult one = Register(refiner, f, raster.Coverage(0));
  omp_set_num_threads(2);
  const RegisterResult two = Register(refiner, f, raster.Coverage(0));
  omp_set_num_threads(threads);
  ASSERT_TRUE(one.ok() && two.ok());
  EXPECT_EQ(one.cam_from_obj.matrix(), two.cam_from_obj.matrix());
  EXPECT_EQ(one.fit.score, two.fit.score);
}

// A box's flips fit depth and outline equally: registration says so, and
// the prior pose (where the object was last seen) picks among the tied
// answers. Colours that break the symmetry leave no tie.
TEST(TrackRegister, TiesAreFlaggedAndThePriorDecides) {
  Mesh box = *Mesh::CreateBox(0.05, 0.08, 0.13);
  box = *box.SubdivideMidpoint(3);  // enough vertices for colours and renders
  box.ComputeVertexNormals();
  Intrinsics K;
  K.width = 640, K.height = 480, K.fx = K.fy = 615, K.cx = 319.5, K.cy = 239.5;
  const Eigen::Vector3d c(0.025, 0.04, 0.065);
  Eigen::Isometry3d gt = Eigen::Isometry3d::Identity();
  gt.linear() = (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()))
                    .toRotationMatrix();
  gt.translation() = Eigen::Vector3d(0.02, 0.01, 0.6) - gt.linear() * c;
  // The same box turned 180 degrees about its long axis (through its centre).
  Eigen::Isometry3d flip = Eigen::Isometry3d::Identity();
  flip.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  flip.translation() = c - flip.linear() * c;
  const Eigen::Isometry3d flipped = gt * flip;
  auto frame_of = [&](const Mesh& m) {
    Rasterizer raster(K);
    raster.Add(m, gt);
    const RenderResult rr = raster.Resolve();
    RgbdFrame f;
    f.camera = K, f.color = rr.color, f.depth = rr.depth;
    return std::make_pair(f, raster.Coverage(0));
  };
  {
    Mesh grey = box;
    grey.vertex_colors_.assign(grey.vertices_.size(), Eigen::Vector3d::Constant(0.6));
    const auto [f, mask] = frame_of(grey);
    const Refiner refiner(grey, RefineOptions{});
    // Near the truth or near the flip (each 15 degrees off): the answer follows.
    const Eigen::Isometry3d near_gt = gt * Eigen::AngleAxisd(0.26, Eigen::Vector3d::UnitY());
    const Eigen::Isometry3d near_flip = flipped * Eigen::AngleAxisd(0.26, Eigen::Vector3d::UnitY());
    const RegisterResult a = Register(refiner, f, mask, RegisterOptions{}, &near_gt);
    const RegisterResult b = Register(refiner, f, mask, RegisterOptions{}, &near_flip);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_TRUE(a.ambiguous);
    EXPECT_TRUE(b.ambiguous);
    EXPECT_GT(a.runner_up_deg, 30);
    EXPECT_LT(RotationErrorDeg(a.cam_from_obj, gt), 5);
    EXPECT_LT(RotationErrorDeg(b.cam_from_obj, flipped), 5);
  }
  {
    // Brightness varies across the long axis, which the flip reverses.
    Mesh painted = box;
    for (const auto& v : painted.vertices_)
      painted.vertex_colors_.push_back(Eigen::Vector3d::Constant(0.15 + 8 * v.x() + 0.3 * (v.y() > 0.04)));
    const auto [f, mask] = frame_of(painted);
    const Refiner refiner(painted, RefineOptions{});
    const Eigen::Isometry3d near_flip = flipped * Eigen::AngleAxisd(0.26, Eigen::Vector3d::UnitY());
    const RegisterResult r = Register(refiner, f, mask, RegisterOptions{}, &near_flip);
    ASSERT_TRUE(r.ok());
    EXPECT_FALSE(r.ambiguous) << "runner-up " << r.runner_up_score << " vs " << r.fit.score;
    EXPECT_LT(RotationErrorDeg(r.cam_from_obj, gt), 5);
  }
}

}  // namespace
}  // namespace hippo
