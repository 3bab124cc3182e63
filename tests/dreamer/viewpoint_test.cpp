// Issue 19 item 2: the dreamer from viewpoints the fixed loop16 cases never
// showed, on `synth --trajectory views` frames with D435-like noise. Each
// test pins a failure of the viewpoint sweep (bench/dreamer_sweep.sh) to the
// geometric rule that fixed it, on an object of the sweep's tuning half.
#include <gtest/gtest.h>
#include <open3d/geometry/TriangleMesh.h>

#include <cstdio>
#include <iostream>

#include "dreamer_test_util.h"
#include "hippo/dreamer/dreamer.h"
#include "hippo/io/mesh_io.h"
#include "hippo/synth/procedural.h"

namespace hippo {
namespace {

using test::SceneFrame;

// Frame k of a 4-azimuth `views` scene (azimuths 0°, 90°, 180°, 270° at
// each of `elevations`) of the mesh `model` in `../shared/data` (painted
// unless it has its own texture), resting `pose` ("upright", "side"), with noise.
SceneFrame RenderView(const char* model, const std::vector<double>& elevations, int k,
                      const std::string& name, const char* pose = "upright") {
  Mesh mesh = ReadMesh(test::SharedData() / model);
  if (!HasTexture(mesh)) PaintProcedural(&mesh);
  SynthOptions o;
  o.pose = pose;
  o.trajectory.kind = TrajectoryKind::kViews;
  o.trajectory.view_azimuths = 4;
  o.trajectory.view_elevations_deg = elevations;
  o.depth_noise.enabled = true;
  o.color_noise.enabled = true;
  const auto dir = test::TempDir(name) / "scene";
  if (!std::filesystem::exists(dir / "scene_gt.json")) SynthesizeScene(mesh, o, dir);
  return test::LoadSceneFrame(dir, mesh, k);
}

// Extent error along the model's own axes (max over the axes) and CD x1e3.
void Measure(const DreamerResult& r, const SceneFrame& s, double* cd, double* extent_err) {
  *cd = test::ChamferX1e3(r.mesh, r.cam_from_obj, s);
  const Mesh in_model = TransformedCopy(r.mesh, GtFromPred(s.cam_from_model, r.cam_from_obj));
  const Eigen::Vector3d got = in_model.GetMaxBound() - in_model.GetMinBound();
  const Eigen::Vector3d want = s.model.GetMaxBound() - s.model.GetMinBound();
  *extent_err = ((got - want).cwiseAbs().array() / want.array()).maxCoeff();
}

// The YCB-V tomato soup can (BOP 4) upright, seen from 15° above: the lid
// shows behind the near rim, and the pixels of that occluding edge have no
// depth. Their filled-in bound mixed lid and rim, the half turn's images
// landed "in front" of it, and the axis was pushed 25-28 mm back: CD 150-257,
// the can 2x too deep. Images in front of a bound filled in across an
// occluding edge are no evidence (ViewHull::Measured).
TEST(DreamerViews, CanSeenFromFifteenDegreesStaysRound) {
  HIPPO_REQUIRE_SHARED("ycbv_models/obj_000004.ply");
  for (int k = 0; k < 4; ++k) {
    const SceneFrame s = RenderView("ycbv_models/obj_000004.ply", {15}, k, "views_tomato_can_15");
    const DreamerResult r = Dream(s.frame, s.mask, DreamerOptions());
    ASSERT_EQ(r.status, DreamStatus::kOk) << r.message;
    double cd, err;
    Measure(r, s, &cd, &err);
    std::cout << "[ measured ] can, azimuth " << 90 * k << ": CD x1e3 " << cd << ", extent error "
              << err << ", " << ToString(r.hull_back) << ", axis pushed " << r.axis_push_m * 1e3
              << " mm\n";
    EXPECT_STREQ(ToString(r.hull_back), "revolution") << "azimuth " << 90 * k;
    // Measured 1.1-6.5 and 2-11 % (the axis of the circle fit to the noisy
    // side lies up to 4 mm deep); before: CD 150-257, 94-99 %.
    EXPECT_LT(cd, 8.0) << "azimuth " << 90 * k;
    EXPECT_LT(err, 0.15) << "azimuth " << 90 * k;
  }
}

// The YCB-V potted meat can (BOP 9, a rounded box; held out in the sweep,
// but the same physical object as YCB 010 of the tuning half) upright. Seen on its
// 102 mm face, that face fitted a circle of radius 100 mm whose centre lay
// far behind it, and the solid of revolution about it came out 3.3x too deep
// (CD 1232). A circle is the footprint only when its radius is about half the
// seen width (ShapePriorOptions::circle_width_tol). Seen on its 60 mm face
// from 15°, the top recedes 10 cm, beyond the cleanup's 3 cm depth window,
// and was cut: the box came out 40 % too shallow (CD 103). Far depth joined
// by small steps is kept (MaskCleanupOptions::connect_step_m). Seen on its
// 102 mm face from 15°, its footprint is 1.11 times its height, and the
// lying half turn (lying_min_aspect 0.9) explained the view best: CD 71.
// Its seen top is flat, a lid: an upright object (lying_flat_top_upright).
TEST(DreamerViews, RoundedBoxFromEveryAzimuthKeepsItsDepth) {
  HIPPO_REQUIRE_SHARED("ycbv_models/obj_000009.ply");
  DreamerOptions no_flat_top;
  no_flat_top.prior.hull.lying_flat_top_upright = false;
  int fails_without = 0;
  for (int k = 0; k < 8; ++k) {
    const SceneFrame s =
        RenderView("ycbv_models/obj_000009.ply", {15, 35}, k, "views_meat_can_15_35");
    const DreamerResult r = Dream(s.frame, s.mask, DreamerOptions());
    ASSERT_EQ(r.status, DreamStatus::kOk) << r.message;
    double cd, err;
    Measure(r, s, &cd, &err);
    std::cout << "[ measured ] meat can, view " << k << ": CD x1e3 " << cd << ", extent error "
              << err << ", " << ToString(r.footprint) << " / " << ToString(r.hull_back) << "\n";
    // Measured CD 1.9-7.1, extents 4-15 %; before: CD up to 1232, 236 %.
    EXPECT_LT(cd, 10.0) << "view " << k;
    EXPECT_LT(err, 0.20) << "view " << k;
    const DreamerResult r0 = Dream(s.frame, s.mask, no_flat_top);
    fails_without +=
        r0.hull_back == BuiltBack::kLying && test::ChamferX1e3(r0.mesh, r0.cam_from_obj, s) > 10.0;
  }
  EXPECT_GE(fails_without, 1);  // the flat-top rule is what holds it
}

// Issue 19 item 4: a flat object seen face-on. The YCB mustard bottle (YCB
// 006, 97 x 67 x 191 mm) upright, seen on its 97 mm face from 35° above
// (azimuths 90° and 270°): its 67 mm thickness lies along the line of sight,
// and one view shows neither its back nor (the cap is narrow) its section
// from above. The rims recede only 11 mm (the rounded corners are eroded),
// so the depth is the assumption min_depth_ratio x width, and result.json
// says so (depth_assumed). The model's y is the thickness.
TEST(DreamerViews, MustardSeenFaceOnKeepsItsThickness) {
  HIPPO_REQUIRE_SHARED("ycb_textured/006_mustard_bottle");
  for (const int k : {1, 3}) {
    const SceneFrame s =
        RenderView("ycb_textured/006_mustard_bottle/006_mustard_bottle_textured.obj", {35}, k,
                   "views_mustard_35");
    const DreamerResult r = Dream(s.frame, s.mask, DreamerOptions());
    ASSERT_EQ(r.status, DreamStatus::kOk) << r.message;
    const Mesh in_model = TransformedCopy(r.mesh, GtFromPred(s.cam_from_model, r.cam_from_obj));
    const double got = in_model.GetMaxBound().y() - in_model.GetMinBound().y();
    const double want = s.model.GetMaxBound().y() - s.model.GetMinBound().y();
    std::cout << "[ measured ] mustard face-on, azimuth " << 90 * k << ": thickness " << got * 1e3
              << " mm (true " << want * 1e3 << "), CD x1e3 "
              << test::ChamferX1e3(r.mesh, r.cam_from_obj, s) << ", depth assumed "
              << r.depth_assumed << "\n";
    EXPECT_NEAR(got / want, 1.0, 0.15) << "azimuth " << 90 * k;
    EXPECT_TRUE(r.depth_assumed) << "azimuth " << 90 * k;
  }
}

// Issue 19 items 2 and 4: a flat box seen face-on. The YCB-V gelatin box
// (BOP 8, 30 mm thin, tuning half) standing on its long edge, seen on its
// broad face from 15° and 35° (azimuths 0° and 180°). Its depth along the
// line of sight was the assumption 0.5 x width, 46 mm: CD 52-57, the box
// 90 % too thick. Its flat top, seen across the width, ends where the
// silhouette's rays meet the top's plane (ShapePriorOptions::top_span_share),
// and that far edge caps the assumption. Measured CD 1.2-1.7, F-score at
// 5 mm 0.998; the extents along the model's axes stay 20-27 % off because in
// this pose the box leans 14° (the model's axes are not the box's) and the
// hull's walls are vertical.
TEST(DreamerViews, FlatBoxSeenFaceOnIsNotRound) {
  HIPPO_REQUIRE_SHARED("ycbv_models/obj_000008.ply");
  for (const int k : {0, 2, 4, 6}) {
    const SceneFrame s =
        RenderView("ycbv_models/obj_000008.ply", {15, 35}, k, "views_gelatin_side", "side");
    const DreamerResult r = Dream(s.frame, s.mask, DreamerOptions());
    ASSERT_EQ(r.status, DreamStatus::kOk) << r.message;
    double cd, err;
    Measure(r, s, &cd, &err);
    std::cout << "[ measured ] gelatin box face-on, view " << k << ": CD x1e3 " << cd
              << ", extent error " << err << ", " << ToString(r.footprint) << " / "
              << ToString(r.hull_back) << ", depth from top " << r.depth_from_top << "\n";
    EXPECT_TRUE(r.depth_from_top) << "view " << k;
    EXPECT_LT(cd, 5.0) << "view " << k;
  }
}

// A bottle lying down, seen from 60° above: the YCB mustard bottle (YCB 006,
// tuning half) on its broad side, its 67 mm thickness (the model's y)
// vertical. The view shows nothing below its widest section, so its lowest
// seen point is about 30 mm above the table, and the dreamer took that for
// a raised base (an object resting on another): the bottle came out half as
// thick, CD 38 at azimuth 180°. Only a support seen next to the lowest points
// raises the base (ShapePriorOptions::base_gap_m); here the table is seen
// there.
TEST(DreamerViews, LyingBottleSeenFromAboveKeepsItsThickness) {
  HIPPO_REQUIRE_SHARED("ycb_textured/006_mustard_bottle");
  for (int k = 0; k < 4; ++k) {
    const SceneFrame s =
        RenderView("ycb_textured/006_mustard_bottle/006_mustard_bottle_textured.obj", {60}, k,
                   "views_mustard_side_60", "side");
    const DreamerResult r = Dream(s.frame, s.mask, DreamerOptions());
    ASSERT_EQ(r.status, DreamStatus::kOk) << r.message;
    const Mesh in_model = TransformedCopy(r.mesh, GtFromPred(s.cam_from_model, r.cam_from_obj));
    const double got = in_model.GetMaxBound().y() - in_model.GetMinBound().y();
    const double want = s.model.GetMaxBound().y() - s.model.GetMinBound().y();
    std::cout << "[ measured ] mustard lying, 60 deg, azimuth " << 90 * k << ": thickness "
              << got * 1e3 << " mm (true " << want * 1e3 << "), CD x1e3 "
              << test::ChamferX1e3(r.mesh, r.cam_from_obj, s) << ", raised base " << r.raised_base
              << "\n";
    EXPECT_FALSE(r.raised_base) << "azimuth " << 90 * k;
    EXPECT_NEAR(got / want, 1.0, 0.15) << "azimuth " << 90 * k;
  }
}

// The other side of that rule: an object that does rest on another. The
// demo box (8 x 6 x 14 cm) standing on a 16 x 16 x 5 cm block, one painted
// mesh; the mask is the demo box's part of the silhouette only (the pixels
// seen more than 3 mm above the block). The block's top is seen next to the
// box's lowest points, so the base is raised to them and the dream is the
// box's 14 cm tall, not 19 cm down to the table.
TEST(DreamerViews, BoxOnABlockRaisesItsBase) {
  Mesh block = *open3d::geometry::TriangleMesh::CreateBox(0.16, 0.16, 0.05);
  block.Translate(Eigen::Vector3d(-0.08, -0.08, 0));
  Mesh box = MakeDemoObject();
  box.textures_.clear(), box.triangle_uvs_.clear(), box.triangle_material_ids_.clear();
  box.Translate(Eigen::Vector3d(0, 0, 0.05));
  Mesh model = block;
  model += box;
  PaintProcedural(&model);
  SynthOptions o;
  o.trajectory.kind = TrajectoryKind::kViews;
  o.trajectory.view_azimuths = 4;
  o.trajectory.view_elevations_deg = {35};
  o.depth_noise.enabled = true;
  const auto dir = test::TempDir("views_box_on_block") / "scene";
  if (!std::filesystem::exists(dir / "scene_gt.json")) SynthesizeScene(model, o, dir);
  for (int k = 0; k < 4; ++k) {
    SceneFrame s = test::LoadSceneFrame(dir, model, k);
    // synth puts the model's lowest point on the table: model z is height.
    const Eigen::Isometry3d model_from_cam = s.cam_from_model.inverse();
    const Intrinsics& K = s.frame.camera;
    for (int v = 0; v < K.height; ++v)
      for (int u = 0; u < K.width; ++u) {
        const float z = s.frame.depth.at(u, v);
        if (s.mask.at(u, v) && !(z > 0 && (model_from_cam * K.Backproject(u, v, z)).z() > 0.053))
          s.mask.at(u, v) = 0;
      }
    const DreamerResult r = Dream(s.frame, s.mask, DreamerOptions());
    ASSERT_EQ(r.status, DreamStatus::kOk) << r.message;
    const Mesh in_model = TransformedCopy(r.mesh, s.cam_from_model.inverse() * r.cam_from_obj);
    const double height = in_model.GetMaxBound().z() - in_model.GetMinBound().z();
    std::cout << "[ measured ] box on a block, azimuth " << 90 * k << ": height " << height * 1e3
              << " mm (true 140), raised base " << r.raised_base << "\n";
    EXPECT_TRUE(r.raised_base) << "azimuth " << 90 * k;
    EXPECT_NEAR(height, 0.14, 0.015) << "azimuth " << 90 * k;
  }
}

}  // namespace
}  // namespace hippo
