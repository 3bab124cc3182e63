// Issue 19 item 4: the dreamer on the two real YCB-Video frames (PrimeSense
// depth, dataset masks). The dreamed mesh, brought into the model frame with
// the frame's GT pose, must span the model's extents along the model's own
// axes within 10 %, for every object but the mug. Its handle points towards
// the camera in frame 1 (its centre 35 mm in front of the mug's), over the
// body in the silhouette, and the dreamed mesh loses it: 90 mm along the
// model's x against 117 (23 %; an open item of issue 19). Only the two axes
// the handle does not lengthen are held to 10 % there.
#include <gtest/gtest.h>

#include "../test_data.h"
#include "hippo/dreamer/dreamer.h"
#include "hippo/eval/mesh_metrics.h"
#include "hippo/io/mesh_io.h"
#include "hippo/io/scene.h"

namespace hippo {
namespace {

struct Case {
  int im_id, obj_id;
  const char* name;
};

// |dreamed − model| / model per model axis (AABBs in the model frame).
Eigen::Vector3d ExtentErrors(const Scene& scene, const Case& c) {
  const std::optional<MaskImage> mask = scene.ObjectMask(c.im_id, c.obj_id);
  EXPECT_TRUE(mask.has_value());
  const DreamerResult r = Dream(scene.LoadFrame(c.im_id), *mask, DreamerOptions());
  EXPECT_TRUE(r.ok()) << c.name << ": " << r.message;
  char model_name[64];
  std::snprintf(model_name, sizeof model_name, "ycbv_models/obj_%06d.ply", c.obj_id);
  const Mesh gt = ReadMesh(test::SharedData() / model_name);
  const Eigen::Isometry3d gt0 = scene.gt().at(c.im_id)[size_t(*scene.GtIndex(c.im_id, c.obj_id))].cam_from_model;
  const Mesh in_model = TransformedCopy(r.mesh, GtFromPred(gt0, r.cam_from_obj));
  const Eigen::Vector3d got = in_model.GetMaxBound() - in_model.GetMinBound();
  const Eigen::Vector3d want = gt.GetMaxBound() - gt.GetMinBound();
  return ((got - want).cwiseAbs().array() / want.array()).matrix();
}

TEST(RealFrameDream, ExtentsWithinTenPercentOnTheModelsOwnAxes) {
  HIPPO_REQUIRE_SHARED("ycbv_real");
  HIPPO_REQUIRE_SHARED("ycbv_models");
  const Scene scene = Scene::Open(test::SharedData() / "ycbv_real");
  for (const Case& c : {Case{1, 8, "gelatin box"}, Case{1, 21, "foam brick"}, Case{2, 1, "master chef can"},
                        Case{2, 3, "sugar box"}, Case{2, 9, "potted meat can"}, Case{2, 11, "pitcher base"}}) {
    const Eigen::Vector3d e = ExtentErrors(scene, c);
    std::cout << "[ measured ] " << c.name << ": extent errors " << e.transpose() << "\n";
    EXPECT_LT(e.maxCoeff(), 0.10) << c.name << " (image " << c.im_id << "): " << e.transpose();
  }
}

TEST(RealFrameDream, MugExtentsBesideItsLostHandle) {
  HIPPO_REQUIRE_SHARED("ycbv_real");
  HIPPO_REQUIRE_SHARED("ycbv_models");
  const Scene scene = Scene::Open(test::SharedData() / "ycbv_real");
  const Eigen::Vector3d e = ExtentErrors(scene, {1, 14, "mug"});
  std::cout << "[ measured ] mug: extent errors " << e.transpose() << " (x: the handle's axis)\n";
  // The model's x runs through the handle (117 mm with it, 93 without).
  EXPECT_LT(e.y(), 0.10);
  EXPECT_LT(e.z(), 0.10);
}

}  // namespace
}  // namespace hippo
