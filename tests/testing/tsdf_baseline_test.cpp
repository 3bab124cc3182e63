// The measurement-only baseline of `bench recon` (issue 19 item 3): Open3D's
// TSDF fusion of masked views must rebuild what the views saw, and nothing
// from views whose mask is empty.
#include <gtest/gtest.h>

#include "../test_data.h"
#include "hippo/eval/mesh_metrics.h"
#include "hippo/io/scene.h"
#include "hippo/synth/procedural.h"
#include "hippo/synth/synth.h"
#include "hippo/testing/tsdf_baseline.h"

namespace hippo {
namespace {

TEST(TsdfBaseline, FusesLoop16OfTheDemoBoxWithGtPoses) {
  const auto dir = test::TempDir("tsdf_baseline") / "scene";
  SynthOptions so;
  so.trajectory.kind = TrajectoryKind::kLoop16;
  const Mesh model = MakeDemoObject();
  SynthesizeScene(model, so, dir);
  const Scene scene = Scene::Open(dir);
  std::vector<RgbdFrame> frames;
  std::vector<MaskImage> masks, empty;
  std::vector<Eigen::Isometry3d> poses;
  for (int im : scene.ImageIds()) {
    frames.push_back(scene.LoadFrame(im));
    masks.push_back(*scene.ObjectMask(im, so.obj_id));
    empty.push_back(MaskImage(frames.back().camera.width, frames.back().camera.height, 1, 0));
    poses.push_back(scene.gt().at(im)[0].cam_from_model);
  }
  ASSERT_EQ(frames.size(), 16u);
  const Mesh fused = FuseViewsTsdf(frames, masks, poses, 0.002);
  ASSERT_FALSE(fused.triangles_.empty());
  const MeshMetrics m = CompareMeshes(fused, model);
  std::cout << "[ measured ] demo box, 16 loop16 views fused by TSDF: CD x1e3 " << m.chamfer_x1e3 << "\n";
  // The views never see the bottom: a few mm of Chamfer, not a perfect box.
  EXPECT_LT(m.chamfer_x1e3, 5.0);
  EXPECT_GT(m.fscore, 0.8);
  EXPECT_TRUE(FuseViewsTsdf(frames, empty, poses, 0.002).triangles_.empty());
}

}  // namespace
}  // namespace hippo
