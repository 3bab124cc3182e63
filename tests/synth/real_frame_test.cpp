// The rasteriser against real sensor data: BOP YCB-V models rendered at the ground-truth
// poses of two real YCB-Video frames (PrimeSense) must reproduce the measured depth on the
// visible-mask pixels. The data README reports a median error of 2.5–9.4 mm for these
// objects. Suite: RealFrameTest (skips without ../shared/data).
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "../test_data.h"
#include "hippo/io/scene.h"
#include "hippo/io/mesh_io.h"
#include "hippo/geometry/rasterizer.h"
#include "synth_test_util.h"

namespace hippo {
namespace {

namespace fs = std::filesystem;

struct DepthAgreement {
  double median_mm = 0;
  int pixels = 0;       // mask_visib pixels where rendered and real depth are valid
  int mask_pixels = 0;  // mask_visib pixels
  int rendered_in_mask = 0;
};

DepthAgreement Compare(const Scene& scene, const RgbdFrame& frame, int im_id, int gt_index,
                       const Mesh& mesh, const Eigen::Isometry3d& cam_from_model) {
  Rasterizer r(frame.camera);
  r.Add(mesh, cam_from_model);
  const MaskImage visib = scene.LoadMask(im_id, gt_index, true);
  EXPECT_TRUE(visib.SameSize(frame.depth.width, frame.depth.height));
  std::vector<double> err;
  DepthAgreement a;
  for (size_t i = 0; i < visib.data.size(); ++i) {
    if (!visib.data[i]) continue;
    ++a.mask_pixels;
    const float zr = r.depth().data[i], zs = frame.depth.data[i];
    a.rendered_in_mask += zr > 0;
    if (zr > 0 && zs > 0) err.push_back(std::abs(double(zr) - zs) * 1e3);
  }
  a.pixels = int(err.size());
  a.median_mm = test::Median(err);
  return a;
}

fs::path Real() { return test::SharedData() / "ycbv_real"; }
fs::path Model(int obj_id) { return test::SharedData() / "ycbv_models" / BopModelName(obj_id); }

TEST(RealFrameTest, SugarBoxRenderedAtGtMatchesRealDepth) {
  HIPPO_REQUIRE_SHARED("ycbv_real");
  HIPPO_REQUIRE_SHARED("ycbv_models/obj_000003.ply");
  const Scene scene = Scene::Open(Real());
  const RgbdFrame frame = scene.LoadFrame(2);
  ASSERT_EQ(frame.camera.width, 640);
  ASSERT_EQ(frame.camera.height, 480);
  EXPECT_NEAR(frame.camera.fx, 1066.778, 1e-6);
  const auto idx = scene.GtIndex(2, 3);
  ASSERT_TRUE(idx.has_value()) << "obj 3 missing from frame 2";
  const Mesh mesh = ReadMesh(Model(3));  // PLY in mm → metres
  const Eigen::Vector3d extent = mesh.GetMaxBound() - mesh.GetMinBound();
  EXPECT_LT(extent.maxCoeff(), 0.3) << "model not converted to metres";
  EXPECT_GT(extent.maxCoeff(), 0.1);
  const auto& pose = scene.gt().at(2)[*idx].cam_from_model;
  const DepthAgreement a = Compare(scene, frame, 2, *idx, mesh, pose);
  std::printf("[ real frame 2, obj 3 sugar box ] median |rendered - real| = %.2f mm over %d px "
              "(mask_visib %d px, rendered inside mask %d px)\n",
              a.median_mm, a.pixels, a.mask_pixels, a.rendered_in_mask);
  ::testing::Test::RecordProperty("median_mm", std::to_string(a.median_mm));
  ::testing::Test::RecordProperty("pixels", a.pixels);
  ASSERT_GT(a.pixels, 1000);
  EXPECT_GT(a.rendered_in_mask, 0.9 * a.mask_pixels) << "silhouette does not cover the mask";
  EXPECT_LT(a.median_mm, 10.0);

  // Control: the check can fail. A 3 cm shift along the optical axis is seen.
  Eigen::Isometry3d off = pose;
  off.translation().z() += 0.03;
  const DepthAgreement b = Compare(scene, frame, 2, *idx, mesh, off);
  std::printf("[ real frame 2, obj 3 ] control with the pose 30 mm farther: median %.2f mm\n", b.median_mm);
  EXPECT_GT(b.median_mm, 20.0);
}

TEST(RealFrameTest, EveryObjectInBothFramesMatchesRealDepth) {
  HIPPO_REQUIRE_SHARED("ycbv_real");
  HIPPO_REQUIRE_SHARED("ycbv_models");
  const Scene scene = Scene::Open(Real());
  ASSERT_EQ(scene.ImageIds(), (std::vector<int>{1, 2}));
  int objects = 0;
  for (int im : scene.ImageIds()) {
    const RgbdFrame frame = scene.LoadFrame(im);
    const auto& gts = scene.gt().at(im);
    for (size_t k = 0; k < gts.size(); ++k) {
      const int obj = gts[k].obj_id;
      ASSERT_TRUE(fs::exists(Model(obj))) << Model(obj);
      const Mesh mesh = ReadMesh(Model(obj));
      const DepthAgreement a = Compare(scene, frame, im, int(k), mesh, gts[k].cam_from_model);
      std::printf("[ real frame %d, obj %2d ] median |rendered - real| = %5.2f mm over %5d px "
                  "(mask_visib %5d px, rendered inside mask %5d px)\n",
                  im, obj, a.median_mm, a.pixels, a.mask_pixels, a.rendered_in_mask);
      ::testing::Test::RecordProperty("frame" + std::to_string(im) + "_obj" + std::to_string(obj) + "_median_mm",
                                      std::to_string(a.median_mm));
      EXPECT_GT(a.pixels, 300) << "frame " << im << " obj " << obj;
      EXPECT_LT(a.median_mm, 15.0) << "frame " << im << " obj " << obj;
      ++objects;
    }
  }
  EXPECT_EQ(objects, 7);  // frame 1: 8, 14, 21; frame 2: 1, 3, 9, 11
}

}  // namespace
}  // namespace hippo
