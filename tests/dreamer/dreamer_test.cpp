// The dreamer on rendered loop16 frames: the builtin hull prior gives a
// closed metric mesh that beats the raw partial; bad input is a status or an
// InputError; the `hippo dream` CLI writes its outputs or nothing.
#include "hippo/dreamer/dreamer.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "../cli_runner.h"
#include "../test_data.h"
#include "dreamer_test_util.h"
#include "hippo/geometry/surface_sampling.h"
#include "hippo/io/image_io.h"
#include "hippo/util/error.h"
#include "hippo/util/json_file.h"

namespace hippo {
namespace {

namespace fs = std::filesystem;
using test::ChamferX1e3;
using test::SceneFrame;

bool Closed(const Mesh& m) { return !m.triangles_.empty() && m.IsEdgeManifold(false); }

// CD ×10³ of the measured partial points themselves (camera frame) against the GT model.
double PartialCloudChamfer(const PointCloud& partial, const SceneFrame& s) {
  std::vector<Eigen::Vector3d> pred;
  const Eigen::Isometry3d model_from_cam = s.cam_from_model.inverse();
  for (const auto& p : partial.points_) pred.push_back(model_from_cam * p);
  const MeshMetricsOptions mo;
  return ComparePointSamples(pred, SampleSurfaceUniform(s.model, mo.n_samples, mo.seed),
                             GtBoundingSphere(s.model), mo.fscore_threshold_m)
      .chamfer_x1e3;
}

TEST(DreamerBuiltin, DemoBoxHullBeatsRaw) {
  const SceneFrame& s = test::DemoLoop16();
  const DreamerOptions o;
  ASSERT_EQ(o.backend, PriorBackend::kBuiltin);
  ASSERT_EQ(o.prior.variant, PriorVariant::kHull);
  const DreamerResult r = Dream(s.frame, s.mask, o);
  ASSERT_EQ(r.status, DreamStatus::kOk) << r.message;
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  ASSERT_FALSE(r.mesh.triangles_.empty());
  EXPECT_TRUE(Closed(r.mesh)) << "hull mesh is not edge-manifold without boundary";
  const double cd = ChamferX1e3(r.mesh, r.cam_from_obj, s);

  DreamerOptions raw = o;
  raw.prior.variant = PriorVariant::kRaw;
  const DreamerResult rr = Dream(s.frame, s.mask, raw);
  ASSERT_EQ(rr.status, DreamStatus::kOk) << rr.message;
  const double cd_raw = ChamferX1e3(rr.mesh, rr.cam_from_obj, s);
  const double cd_partial = PartialCloudChamfer(r.partial, s);
  std::cout << "[ measured ] demo box frame 0: CD x1e3 hull " << cd << ", raw (meshed) " << cd_raw
            << ", raw partial cloud " << cd_partial << "; " << r.partial.points_.size()
            << " measured points, " << r.mesh.triangles_.size() << " triangles, "
            << r.timings_ms.at("total") << " ms\n";
  EXPECT_LT(cd, 10.0);
  EXPECT_LT(cd, cd_raw);
  EXPECT_LT(cd, cd_partial);

  // The object frame: z up (the table normal), origin on the base.
  const Eigen::Vector3d up_cam = s.cam_from_model.linear() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d z_obj = r.cam_from_obj.linear().col(2);
  EXPECT_LT(std::acos(std::clamp(z_obj.dot(up_cam), -1.0, 1.0)) * 180 / M_PI, 3.0);
  EXPECT_NEAR(r.mesh.GetMinBound().z(), 0.0, 0.01);
  EXPECT_NEAR(r.mesh.GetMaxBound().z(), 0.14, 0.01);  // the demo box is 14 cm tall
  EXPECT_GT(r.timings_ms.count("total"), 0u);
  // An upright box: a symmetric back, the inversion (HullOptions::invert_boxes).
  EXPECT_STREQ(ToString(r.hull_back), "inversion");
}

// An L-shaped slab (14 × 12 cm, 2.5 cm thick) lying on the table, seen from
// above: a half turn about any vertical axis maps the L onto another L, and
// the hull of both is a wedge. The columns under the seen top are the slab.
TEST(DreamerBuiltin, FlatAsymmetricObjectTakesTheColumnsBack) {
  static const SceneFrame s = [] {
    Mesh model = *Mesh::CreateBox(0.14, 0.03, 0.025);
    Mesh arm = *Mesh::CreateBox(0.03, 0.09, 0.025);
    arm.Translate(Eigen::Vector3d(0, 0.03, 0));
    model += arm;
    model.Translate(Eigen::Vector3d(-0.07, -0.06, 0));
    return test::RenderPaintedLoop16(model, {0.3, 0.6, 0.2}, {3, 0, 5}, "dreamer_flat_l");
  }();
  const DreamerResult r = Dream(s.frame, s.mask, DreamerOptions());
  ASSERT_EQ(r.status, DreamStatus::kOk) << r.message;
  DreamerOptions half;
  half.prior.hull.back = HullBack::kHalfTurn;
  const DreamerResult rh = Dream(s.frame, s.mask, half);
  ASSERT_EQ(rh.status, DreamStatus::kOk) << rh.message;
  const double cd = ChamferX1e3(r.mesh, r.cam_from_obj, s),
               cd_half = ChamferX1e3(rh.mesh, rh.cam_from_obj, s);
  std::cout << "[ measured ] flat L slab frame 0: CD x1e3 " << cd << " (" << ToString(r.hull_back) << "), "
            << cd_half << " with the half turn\n";
  EXPECT_STREQ(ToString(r.hull_back), "columns");
  EXPECT_TRUE(Closed(r.mesh));
  EXPECT_LT(cd, 0.5 * cd_half);
}

TEST(DreamerBuiltinYcb, SugarBoxBeatsRawAndBundleSdf) {
  HIPPO_REQUIRE_SHARED("ycb_textured/004_sugar_box");
  const SceneFrame& s = test::SugarLoop16();
  const DreamerResult r = Dream(s.frame, s.mask, DreamerOptions());
  ASSERT_EQ(r.status, DreamStatus::kOk) << r.message;
  const double cd = ChamferX1e3(r.mesh, r.cam_from_obj, s);
  const double cd_partial = PartialCloudChamfer(r.partial, s);
  DreamerOptions raw;
  raw.prior.variant = PriorVariant::kRaw;
  const DreamerResult rr = Dream(s.frame, s.mask, raw);
  ASSERT_EQ(rr.status, DreamStatus::kOk) << rr.message;
  const double cd_raw = ChamferX1e3(rr.mesh, rr.cam_from_obj, s);
  std::cout << "[ measured ] sugar box frame 0: CD x1e3 builtin hull " << cd
            << ", raw partial cloud " << cd_partial << ", raw (meshed) " << cd_raw
            << " (BundleSDF single frame: 4.48)\n";
  EXPECT_TRUE(Closed(r.mesh));
  EXPECT_LT(cd, cd_partial);
  EXPECT_LT(cd, cd_raw);
  EXPECT_LT(cd, 4.48);
}

// The mustard bottle of loop16 frame 0 is seen side-on: its 9.5 cm depth is
// unseen, and the axis placed from the seen front came out 2 cm too near, so
// that the cap's half-turn image landed in front of the cap and the cap was
// carved off (CD 41). Pushing the axis back (PushAxisBack) keeps the cap.
TEST(DreamerBuiltinYcb, SideOnMustardBottleBeatsBundleSdf) {
  HIPPO_REQUIRE_SHARED("ycb_textured/006_mustard_bottle");
  static const SceneFrame s =
      test::RenderLoop16(ReadMesh(test::SharedData() / "ycb_textured" / "006_mustard_bottle" /
                                  "006_mustard_bottle_textured.obj"),
                         "dreamer_mustard_loop16");
  const DreamerResult r = Dream(s.frame, s.mask, DreamerOptions());
  ASSERT_EQ(r.status, DreamStatus::kOk) << r.message;
  DreamerOptions unpushed;
  unpushed.prior.hull.axis_push_ratio = 0;
  const DreamerResult ru = Dream(s.frame, s.mask, unpushed);
  ASSERT_EQ(ru.status, DreamStatus::kOk) << ru.message;
  const double cd = ChamferX1e3(r.mesh, r.cam_from_obj, s),
               cd_unpushed = ChamferX1e3(ru.mesh, ru.cam_from_obj, s);
  const double height = r.mesh.GetMaxBound().z() - r.mesh.GetMinBound().z();
  std::cout << "[ measured ] mustard bottle frame 0: CD x1e3 " << cd << " (axis pushed "
            << r.axis_push_m * 1e3 << " mm), " << cd_unpushed << " unpushed; height "
            << height * 1e3 << " mm (true 191; BundleSDF CD 5.62)\n";
  EXPECT_TRUE(Closed(r.mesh));
  EXPECT_GT(r.axis_push_m, 0.005);
  EXPECT_LT(cd, 5.62);
  EXPECT_LT(cd, 0.5 * cd_unpushed);
  EXPECT_NEAR(height, 0.191, 0.01);  // the cap is kept
}

// A can seen from one side: its prior must be round (a solid of
// revolution), not just symmetric under a half turn. A section a few
// millimetres out of round is what the tracker's depth term then holds fixed
// to the camera, so that a spin of the can goes unseen.
TEST(DreamerBuiltin, CanPriorIsRound) {
  static const SceneFrame s = [] {
    Mesh model = *Mesh::CreateCylinder(0.035, 0.1, 96, 8);
    model.Translate(Eigen::Vector3d(0, 0, 0.05));
    model.vertex_colors_.clear();
    for (const auto& v : model.vertices_) {
      const double a = std::atan2(v.y(), v.x());
      model.vertex_colors_.push_back(
          Eigen::Vector3d(0.5 + 0.4 * std::sin(3 * a), 0.3, 0.5 + 0.4 * std::cos(a)));
    }
    model.ComputeVertexNormals();
    return test::RenderLoop16(model, "dreamer_can");
  }();
  const DreamerResult r = Dream(s.frame, s.mask, DreamerOptions());
  ASSERT_EQ(r.status, DreamStatus::kOk) << r.message;
  // Radii of the mesh's side vertices about their common axis, mid height.
  const Eigen::Vector3d top = r.mesh.GetMaxBound(), bottom = r.mesh.GetMinBound();
  std::vector<Eigen::Vector2d> ring;
  for (const auto& v : r.mesh.vertices_)
    if (std::abs(v.z() - 0.5 * (top.z() + bottom.z())) < 0.01) ring.push_back(v.head<2>());
  ASSERT_GT(ring.size(), 50u);
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& q : ring) c += q / double(ring.size());
  double r_lo = 1e9, r_hi = 0;
  for (const auto& q : ring)
    r_lo = std::min(r_lo, (q - c).norm()), r_hi = std::max(r_hi, (q - c).norm());
  const double cd = ChamferX1e3(r.mesh, r.cam_from_obj, s);
  std::cout << "[ measured ] can frame 0: radius " << r_lo * 1e3 << "-" << r_hi * 1e3
            << " mm (true 35), CD x1e3 " << cd << "\n";
  EXPECT_STREQ(ToString(r.hull_back), "revolution");
  EXPECT_LT(r_hi - r_lo, 0.0025);
  EXPECT_NEAR(0.5 * (r_lo + r_hi), 0.035, 0.003);
  EXPECT_LT(cd, 5.0);
}

// ---- bad input ----

TEST(DreamerInput, EmptyMaskIsStatus) {
  const SceneFrame& s = test::DemoLoop16();
  const DreamerResult r =
      Dream(s.frame, MaskImage(s.mask.width, s.mask.height, 1, 0), DreamerOptions());
  EXPECT_EQ(r.status, DreamStatus::kEmptyMask);
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.message.empty());
  EXPECT_TRUE(r.mesh.triangles_.empty());
  EXPECT_STREQ(ToString(r.status), "empty_mask");
}

TEST(DreamerInput, MaskOfOtherSizeThrowsNamingSizes) {
  const SceneFrame& s = test::DemoLoop16();
  try {
    Dream(s.frame, MaskImage(100, 80, 1, 255), DreamerOptions());
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("100x80"), std::string::npos) << msg;
    EXPECT_NE(msg.find("512x512"), std::string::npos) << msg;
  }
}

TEST(DreamerInput, MaskOverZeroDepthIsNoDepth) {
  const SceneFrame& s = test::DemoLoop16();
  RgbdFrame f = s.frame;
  for (size_t i = 0; i < f.depth.data.size(); ++i)
    if (s.mask.data[i]) f.depth.data[i] = 0.f;
  DreamerResult r;
  ASSERT_NO_THROW(r = Dream(f, s.mask, DreamerOptions()));
  EXPECT_EQ(r.status, DreamStatus::kNoDepth) << r.message;
  EXPECT_TRUE(r.mesh.triangles_.empty());
}

TEST(DreamerInput, MaskTouchingBorderWarnsButWorks) {
  const SceneFrame& s = test::DemoLoop16();
  // Crop the frame's left side through the middle of the object (a valid
  // camera: cx shifts with the crop), so the object is cut by the border.
  int x0 = s.mask.width, x1 = -1;
  for (int y = 0; y < s.mask.height; ++y)
    for (int x = 0; x < s.mask.width; ++x)
      if (s.mask.at(x, y)) x0 = std::min(x0, x), x1 = std::max(x1, x);
  const int cut = (x0 + x1) / 2, w = s.frame.camera.width - cut, h = s.frame.camera.height;
  RgbdFrame f = s.frame;
  f.camera.width = w;
  f.camera.cx -= cut;
  f.color = ColorImage(w, h, 3, 0);
  f.depth = DepthImage(w, h, 1, 0.f);
  MaskImage m(w, h, 1, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) f.color.at(x, y, c) = s.frame.color.at(x + cut, y, c);
      f.depth.at(x, y) = s.frame.depth.at(x + cut, y);
      m.at(x, y) = s.mask.at(x + cut, y);
    }
  ASSERT_TRUE(MaskTouchesBorder(m));
  const DreamerResult r = Dream(f, m, DreamerOptions());
  ASSERT_EQ(r.status, DreamStatus::kOk) << r.message;
  bool warned = false;
  for (const auto& wmsg : r.warnings) warned |= wmsg.find("border") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_FALSE(r.mesh.triangles_.empty());
}

TEST(DreamerInput, BadIntrinsicsThrow) {
  const SceneFrame& s = test::DemoLoop16();
  for (double fx : {0.0, std::numeric_limits<double>::quiet_NaN()}) {
    RgbdFrame f = s.frame;
    f.camera.fx = fx;
    EXPECT_THROW(Dream(f, s.mask, DreamerOptions()), InputError) << "fx = " << fx;
  }
}

TEST(DreamerInput, BadOptionsThrow) {
  const SceneFrame& s = test::DemoLoop16();
  test::ExpectInputErrorContaining([] { PriorBackendFromString("wonder3d"); },
                                   {"backend", "'wonder3d'", "builtin, external, callback"});
  DreamerOptions o;
  o.backend = PriorBackend::kCallback;  // no callback
  EXPECT_THROW(Dream(s.frame, s.mask, o), InputError);
  o = DreamerOptions();
  o.backend = PriorBackend::kExternal;  // no command
  EXPECT_THROW(Dream(s.frame, s.mask, o), InputError);
}

// options.json's "dreamer" block reaches every hull option, and a patch of it
// (--dreamer-config) sets them; bad keys, types and values name the file.
TEST(DreamerOptionsJson, PatchReachesHullOptionsAndRoundTrips) {
  const DreamerOptions d;
  const nlohmann::json j = d.ToJson();
  EXPECT_EQ(d.Patched(j, "same.json").ToJson(), j);
  EXPECT_EQ(j["prior"]["hull"]["back"], "auto");
  EXPECT_EQ(j["backend"], "builtin");
  ASSERT_TRUE(j["prior"]["hull"].contains("occlusion_aware"));
  const DreamerOptions p = d.Patched(
      {{"prior", {{"hull", {{"occlusion_aware", true}, {"back", "columns"}, {"mirror_tol_m", 0.004}}}}},
       {"meshing", {{"method", "poisson"}}}},
      "cfg.json");
  EXPECT_TRUE(p.prior.hull.occlusion_aware);
  EXPECT_EQ(p.prior.hull.back, HullBack::kColumns);
  EXPECT_DOUBLE_EQ(p.prior.hull.mirror_tol_m, 0.004);
  EXPECT_EQ(p.meshing.method, MeshMethod::kPoisson);
  EXPECT_EQ(p.prior.hull.resolution, d.prior.hull.resolution);  // untouched keys keep their values
  test::ExpectInputErrorContaining(
      [&] { d.Patched({{"prior", {{"hull", {{"occlusion_awar", true}}}}}}, "cfg.json"); },
      {"cfg.json", "unknown option 'prior.hull.occlusion_awar'"});
  test::ExpectInputErrorContaining([&] { d.Patched({{"min_points", "many"}}, "cfg.json"); },
                                   {"cfg.json"});
  test::ExpectInputErrorContaining(
      [&] { d.Patched({{"prior", {{"hull", {{"back", "sideways"}}}}}}, "cfg.json"); },
      {"cfg.json", "'sideways'"});
  test::ExpectInputErrorContaining([&] { d.Patched({{"min_points", 3}}, "cfg.json"); },
                                   {"cfg.json", "min_points"});
  test::ExpectInputErrorContaining([&] { d.Patched(nlohmann::json::array(), "cfg.json"); },
                                   {"cfg.json", "object"});
}

// ---- CLI ----

using test::CliRun;
// JSON results: stdout only.
CliRun Hippo(const std::string& args) { return test::Hippo(args, /*with_stderr=*/false); }

nlohmann::json ParseJson(const std::string& out) {
  const size_t a = out.find('{'), b = out.rfind('}');
  if (a == std::string::npos || b == std::string::npos) return {};
  return nlohmann::json::parse(out.substr(a, b - a + 1), nullptr, false);
}

TEST(DreamerCli, EmptyMaskExits3WithStatusAndNoOutput) {
  const SceneFrame& s = test::DemoLoop16();
  const fs::path dir = test::TempDir("dreamer_cli_empty");
  WritePng(dir / "empty.png", MaskImage(s.mask.width, s.mask.height, 1, 0));
  const CliRun r = Hippo("dream --scene " + s.dir.string() + " --im-id 0 --mask " +
                         (dir / "empty.png").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 3) << r.out;
  const auto j = ParseJson(r.out);
  ASSERT_TRUE(j.is_object()) << r.out;
  EXPECT_EQ(j.value("status", ""), "empty_mask") << r.out;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(DreamerCli, DreamWithEvalWritesOutputs) {
  const SceneFrame& s = test::DemoLoop16();
  const fs::path out = test::TempDir("dreamer_cli_ok") / "out";
  const CliRun r = Hippo("dream --scene " + s.dir.string() + " --im-id 0 --obj-id 1 --out " +
                         out.string() + " --eval");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = ParseJson(r.out);
  ASSERT_TRUE(j.is_object()) << r.out;
  EXPECT_EQ(j.value("status", ""), "ok");
  ASSERT_TRUE(j.contains("eval")) << r.out;
  const double cd = j["eval"]["chamfer_x1e3"].get<double>();
  std::cout << "[ measured ] CLI dream --eval: CD x1e3 " << cd << "\n";
  EXPECT_LT(cd, 10.0);
  for (const char* f : {"mesh.ply", "pose.csv", "options.json", "timings.json", "result.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const Mesh m = ReadMesh(out / "mesh.ply");
  EXPECT_GT(m.triangles_.size(), 100u);
  // mesh.ply is in mm on disk, metres after reading: the demo box is 14 cm tall.
  EXPECT_NEAR(m.GetMaxBound().z() - m.GetMinBound().z(), 0.14, 0.015);
}

// --dreamer-config reaches a hull option no flag sets; a misspelt key is
// exit 2 naming the file and the key, and writes nothing.
TEST(DreamerCli, DreamerConfigSetsHullOptionsAndRejectsUnknownKeys) {
  const SceneFrame& s = test::DemoLoop16();
  const fs::path dir = test::TempDir("dreamer_cli_config");
  WriteJsonFile(dir / "cfg.json", {{"prior", {{"hull", {{"back", "columns"}, {"occlusion_aware", true}}}}}});
  const CliRun r = Hippo("dream --scene " + s.dir.string() + " --im-id 0 --dreamer-config " +
                         (dir / "cfg.json").string() + " --out " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(ParseJson(r.out).value("hull_back", ""), "columns") << r.out;
  const nlohmann::json o = ReadJsonFile(dir / "out" / "options.json");
  EXPECT_EQ(o["prior"]["hull"]["occlusion_aware"], true) << o.dump();
  WriteJsonFile(dir / "bad.json", {{"prior", {{"hull", {{"occlusion", true}}}}}});
  const CliRun bad = test::Hippo("dream --scene " + s.dir.string() + " --im-id 0 --dreamer-config " +
                                 (dir / "bad.json").string() + " --out " + (dir / "bad").string());
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("bad.json"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("prior.hull.occlusion"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(dir / "bad"));
}

}  // namespace
}  // namespace hippo
