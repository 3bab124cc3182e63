// BOP scene format: the real YCB-V frames, writer/reader round trips, scene
// discovery, and malformed input.
#include "hippo/io/scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "../test_data.h"
#include "hippo/io/image_io.h"
#include "hippo/util/error.h"
#include "hippo/util/json_file.h"

namespace hippo {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using test::ExpectInputErrorContaining;

void WriteText(const fs::path& p, const std::string& s) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << s;
}

const char* kCamera =
    R"({"1": {"cam_K": [500, 0, 3.5, 0, 510, 2.5, 0, 0, 1], "depth_scale": 0.1}})";

fs::path RealScene() { return test::SharedData() / "ycbv_real"; }

Eigen::Isometry3d SomePose(double a, double tx) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(tx, -0.123456789012, 0.987654321098);
  return T;
}

// ------------------------------------------------------------------ real scene

TEST(Bop, RealSceneCamerasAndGt) {
  HIPPO_REQUIRE_SHARED("ycbv_real");
  const Scene s = Scene::Open(RealScene());
  EXPECT_EQ(s.ImageIds(), (std::vector<int>{1, 2}));
  EXPECT_EQ(s.scene_id(), 0);  // folder not named by an id
  for (int id : {1, 2}) {
    const BopCamera& c = s.cameras().at(id);
    EXPECT_NEAR(c.K(0, 0), 1066.778, 1e-9);
    EXPECT_NEAR(c.K(1, 1), 1067.487, 1e-9);
    EXPECT_NEAR(c.K(0, 2), 312.9869, 1e-9);
    EXPECT_NEAR(c.K(1, 2), 241.3109, 1e-9);
    EXPECT_EQ(c.K(2, 2), 1.0);
    EXPECT_EQ(c.K(0, 1), 0.0);
    EXPECT_DOUBLE_EQ(c.depth_scale, 0.1);
  }
  ASSERT_EQ(s.gt().at(1).size(), 3u);
  ASSERT_EQ(s.gt().at(2).size(), 4u);
  std::vector<int> ids2;
  for (const auto& g : s.gt().at(2)) ids2.push_back(g.obj_id);
  EXPECT_EQ(ids2, (std::vector<int>{1, 3, 9, 11}));
  EXPECT_TRUE(s.gt_info().empty());  // no scene_gt_info.json shipped
  // Poses: metres, rotations orthonormal.
  const BopGt& sugar = s.gt().at(2)[*s.GtIndex(2, 3)];
  EXPECT_NEAR(sugar.cam_from_model.translation().z(), 0.783, 0.001);
  for (const auto& [im, list] : s.gt())
    for (const auto& g : list) {
      EXPECT_NEAR((g.cam_from_model.linear() * g.cam_from_model.linear().transpose() -
                   Eigen::Matrix3d::Identity()).norm(), 0, 1e-5);  // meta.mat values: ~2e-6
      EXPECT_GT(g.cam_from_model.translation().z(), 0.3);
      EXPECT_LT(g.cam_from_model.translation().z(), 1.0);
    }
  ASSERT_TRUE(s.GtIndex(2, 3).has_value());
  EXPECT_EQ(*s.GtIndex(2, 3), 1);
  EXPECT_EQ(s.GtIndex(2, 99), std::nullopt);
  EXPECT_EQ(s.GtIndex(1, 3), std::nullopt);
  EXPECT_EQ(s.GtIndex(7, 3), std::nullopt);  // no such image
}

TEST(Bop, RealSceneLoadFrameAndMask) {
  HIPPO_REQUIRE_SHARED("ycbv_real");
  const Scene s = Scene::Open(RealScene());
  const RgbdFrame f = s.LoadFrame(2);
  EXPECT_EQ(f.im_id, 2);
  ASSERT_EQ(f.color.width, 640);
  ASSERT_EQ(f.color.height, 480);
  EXPECT_EQ(f.color.channels, 3);
  ASSERT_EQ(f.depth.width, 640);
  ASSERT_EQ(f.depth.height, 480);
  EXPECT_EQ(f.camera.width, 640);
  EXPECT_EQ(f.camera.height, 480);
  EXPECT_NEAR(f.camera.fx, 1066.778, 1e-9);
  EXPECT_NEAR(f.camera.cy, 241.3109, 1e-9);
  // Depth in metres = png * 0.1 mm.
  const Image<uint16_t> raw = ReadPng16(RealScene() / "depth" / "000002.png");
  size_t checked = 0;
  for (size_t i = 0; i < raw.data.size(); i += 997) {
    ASSERT_NEAR(f.depth.data[i], raw.data[i] * 1e-4, 1e-6);
    ++checked;
  }
  EXPECT_GT(checked, 300u);
  const auto idx = s.GtIndex(2, 3);
  ASSERT_TRUE(idx.has_value());
  const MaskImage mask = s.LoadMask(2, *idx);
  ASSERT_EQ(mask.width, 640);
  ASSERT_EQ(mask.height, 480);
  std::vector<float> z;
  for (size_t i = 0; i < mask.data.size(); ++i)
    if (mask.data[i] && f.depth.data[i] > 0) z.push_back(f.depth.data[i]);
  ASSERT_GT(z.size(), 2000u) << "sugar box mask nearly empty";
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  const float median = z[z.size() / 2];
  EXPECT_GT(median, 0.5f);
  EXPECT_LT(median, 1.2f);
  EXPECT_NEAR(median, 0.783, 0.06);  // close to the GT centre depth
  // Every GT instance of frame 2 has a visible mask of the right size.
  for (int k = 0; k < 4; ++k) {
    const MaskImage mk = s.LoadMask(2, k);
    EXPECT_TRUE(mk.SameSize(640, 480));
    EXPECT_GT(std::count_if(mk.data.begin(), mk.data.end(), [](uint8_t v) { return v != 0; }), 100);
  }
  EXPECT_THROW(s.LoadMask(2, 9), InputError);
  EXPECT_THROW(s.LoadMask(2, 0, /*visible=*/false), InputError);  // no mask/ folder
  ExpectInputErrorContaining([&] { s.LoadFrame(3); }, {"scene_camera.json"});
}

// ------------------------------------------------------------------ round trips

TEST(Bop, SceneCameraAndGtRoundTrip) {
  HIPPO_REQUIRE_SHARED("ycbv_real");
  const auto dir = test::TempDir("bop_roundtrip");
  const Scene s = Scene::Open(RealScene());
  FrameMap cams = s.cameras();
  cams[17].K << 600.5, 0, 320.25, 0, 601.125, 240.0625, 0, 0, 1;
  cams[17].depth_scale = 1.0;
  WriteSceneCamera(dir / "scene_camera.json", cams);
  const FrameMap cams2 = ReadSceneCamera(dir / "scene_camera.json");
  ASSERT_EQ(cams2.size(), cams.size());
  for (const auto& [id, c] : cams) {
    ASSERT_TRUE(cams2.count(id)) << id;
    EXPECT_EQ(cams2.at(id).K, c.K) << id;
    EXPECT_EQ(cams2.at(id).depth_scale, c.depth_scale) << id;
  }

  GtMap gt = s.gt();
  gt[17] = {{5, SomePose(0.3, 0.25)}, {5, SomePose(-2.9, -0.5)}};
  WriteSceneGt(dir / "scene_gt.json", gt);
  const GtMap gt2 = ReadSceneGt(dir / "scene_gt.json");
  ASSERT_EQ(gt2.size(), gt.size());
  for (const auto& [id, list] : gt) {
    ASSERT_EQ(gt2.at(id).size(), list.size());
    for (size_t k = 0; k < list.size(); ++k) {
      const auto& a = list[k];
      const auto& b = gt2.at(id)[k];
      EXPECT_EQ(b.obj_id, a.obj_id);
      EXPECT_NEAR((b.cam_from_model.translation() - a.cam_from_model.translation()).norm(), 0, 1e-12);
      EXPECT_NEAR((b.cam_from_model.linear() - a.cam_from_model.linear()).norm(), 0, 1e-15);
    }
  }
  // The file itself holds millimetres and row-major R.
  const json j = ReadJsonFile(dir / "scene_gt.json");
  const auto t = j.at("17").at(0).at("cam_t_m2c").get<std::vector<double>>();
  EXPECT_NEAR(t[0], 250.0, 1e-9);
  EXPECT_NEAR(t[2], 987.654321098, 1e-9);
  const auto R = j.at("17").at(0).at("cam_R_m2c").get<std::vector<double>>();
  EXPECT_DOUBLE_EQ(R[1], gt[17][0].cam_from_model.linear()(0, 1));
  EXPECT_EQ(j.at("17").at(0).at("obj_id").get<int>(), 5);

  // Re-opening the written scene gives the same data.
  WriteSceneCamera(dir / "scene_camera.json", s.cameras());
  const Scene s2 = Scene::Open(dir);
  EXPECT_EQ(s2.ImageIds(), s.ImageIds());
}

TEST(Bop, SceneGtInfoRoundTrip) {
  const auto dir = test::TempDir("bop_gtinfo");
  GtInfoMap info;
  BopGtInfo a;
  a.bbox_obj = {10, 20, 30, 40};
  a.bbox_visib = {12, 22, 25, 35};
  a.px_count_all = 1200, a.px_count_valid = 1100, a.px_count_visib = 875;
  a.visib_fract = 875.0 / 1200.0;
  BopGtInfo b;  // defaults: -1 boxes, zero counts
  info[1] = {a, b};
  info[42] = {a};
  WriteSceneGtInfo(dir / "scene_gt_info.json", info);
  const GtInfoMap out = ReadSceneGtInfo(dir / "scene_gt_info.json");
  ASSERT_EQ(out.size(), 2u);
  ASSERT_EQ(out.at(1).size(), 2u);
  ASSERT_EQ(out.at(42).size(), 1u);
  for (const auto& [g, h] : {std::pair{out.at(1)[0], a}, {out.at(1)[1], b}, {out.at(42)[0], a}}) {
    EXPECT_EQ(g.bbox_obj, h.bbox_obj);
    EXPECT_EQ(g.bbox_visib, h.bbox_visib);
    EXPECT_EQ(g.px_count_all, h.px_count_all);
    EXPECT_EQ(g.px_count_valid, h.px_count_valid);
    EXPECT_EQ(g.px_count_visib, h.px_count_visib);
    EXPECT_DOUBLE_EQ(g.visib_fract, h.visib_fract);
  }
}

TEST(Bop, RealModelsInfoRoundTripWithSymmetries) {
  HIPPO_REQUIRE_SHARED("ycbv_models/models_info.json");
  const fs::path src = test::SharedData() / "ycbv_models" / "models_info.json";
  const auto info = ReadModelsInfo(src);
  ASSERT_EQ(info.size(), 21u);
  // Spot values (file: mm; structs: metres).
  const ModelInfo& m1 = info.at(1);
  EXPECT_NEAR(m1.diameter, 0.172063, 1e-12);
  EXPECT_NEAR(m1.min.x(), -0.0511445, 1e-12);
  EXPECT_NEAR(m1.size.z(), 0.140144, 1e-12);
  ASSERT_EQ(m1.symmetries_discrete.size(), 1u);
  EXPECT_NEAR(m1.symmetries_discrete[0].linear()(0, 0), -1, 1e-12);
  EXPECT_NEAR(m1.symmetries_discrete[0].linear()(1, 1), -1, 1e-12);
  EXPECT_NEAR(m1.symmetries_discrete[0].linear()(2, 2), 1, 1e-12);
  EXPECT_TRUE(m1.symmetries_continuous.empty());
  ASSERT_EQ(info.at(13).symmetries_continuous.size(), 1u);
  EXPECT_EQ(info.at(13).symmetries_continuous[0].first, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(info.at(13).symmetries_continuous[0].second, Eigen::Vector3d(0, 0, 0));
  ASSERT_EQ(info.at(16).symmetries_discrete.size(), 7u);
  EXPECT_NEAR(info.at(16).symmetries_discrete[0].translation().x(), -0.451143e-3, 1e-15);
  EXPECT_TRUE(info.at(2).symmetries_discrete.empty());

  const auto dir = test::TempDir("bop_models_info");
  WriteModelsInfo(dir / "models_info.json", info);
  const auto back = ReadModelsInfo(dir / "models_info.json");
  ASSERT_EQ(back.size(), info.size());
  for (const auto& [id, m] : info) {
    SCOPED_TRACE("obj " + std::to_string(id));
    const ModelInfo& n = back.at(id);
    EXPECT_NEAR(n.diameter, m.diameter, 1e-12);
    EXPECT_NEAR((n.min - m.min).norm(), 0, 1e-12);
    EXPECT_NEAR((n.size - m.size).norm(), 0, 1e-12);
    ASSERT_EQ(n.symmetries_discrete.size(), m.symmetries_discrete.size());
    for (size_t k = 0; k < m.symmetries_discrete.size(); ++k)
      EXPECT_NEAR((n.symmetries_discrete[k].matrix() - m.symmetries_discrete[k].matrix()).norm(), 0,
                  1e-12);
    ASSERT_EQ(n.symmetries_continuous.size(), m.symmetries_continuous.size());
    for (size_t k = 0; k < m.symmetries_continuous.size(); ++k) {
      EXPECT_NEAR((n.symmetries_continuous[k].first - m.symmetries_continuous[k].first).norm(), 0, 1e-12);
      EXPECT_NEAR((n.symmetries_continuous[k].second - m.symmetries_continuous[k].second).norm(), 0,
                  1e-12);
    }
  }
  // The written file matches the original numerically, key by key (BOP layout).
  const json orig = ReadJsonFile(src);
  const json mine = ReadJsonFile(dir / "models_info.json");
  ASSERT_EQ(mine.size(), orig.size());
  for (const auto& [key, e] : orig.items()) {
    SCOPED_TRACE("key " + key);
    ASSERT_TRUE(mine.contains(key));
    for (const char* f : {"diameter", "min_x", "min_y", "min_z", "size_x", "size_y", "size_z"})
      EXPECT_NEAR(mine.at(key).at(f).get<double>(), e.at(f).get<double>(), 1e-9) << f;
    for (const char* f : {"symmetries_discrete", "symmetries_continuous"}) {
      ASSERT_EQ(mine.at(key).contains(f), e.contains(f)) << f;
    }
    if (e.contains("symmetries_discrete")) {
      const auto a = e.at("symmetries_discrete").get<std::vector<std::vector<double>>>();
      const auto b = mine.at(key).at("symmetries_discrete").get<std::vector<std::vector<double>>>();
      ASSERT_EQ(a.size(), b.size());
      for (size_t k = 0; k < a.size(); ++k) {
        ASSERT_EQ(b[k].size(), 16u);
        for (int i = 0; i < 16; ++i) EXPECT_NEAR(b[k][i], a[k][i], 1e-9) << k << "," << i;
      }
    }
    if (e.contains("symmetries_continuous")) {
      const auto& a = e.at("symmetries_continuous");
      const auto& b = mine.at(key).at("symmetries_continuous");
      ASSERT_EQ(a.size(), b.size());
      for (size_t k = 0; k < a.size(); ++k)
        for (const char* f : {"axis", "offset"}) {
          const auto va = a[k].at(f).get<std::vector<double>>();
          const auto vb = b[k].at(f).get<std::vector<double>>();
          ASSERT_EQ(va.size(), vb.size());
          for (size_t i = 0; i < va.size(); ++i) EXPECT_NEAR(vb[i], va[i], 1e-9);
        }
    }
  }
}

TEST(Bop, PoseConversionsAreInverse) {
  const Eigen::Isometry3d T = SomePose(1.1, 0.05);
  std::vector<double> R, t;
  PoseToBop(T, &R, &t);
  ASSERT_EQ(R.size(), 9u);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_DOUBLE_EQ(R[5], T.linear()(1, 2));  // row-major
  EXPECT_DOUBLE_EQ(t[2], T.translation().z() * 1e3);
  EXPECT_NEAR((PoseFromBop(R, t).matrix() - T.matrix()).norm(), 0, 1e-15);
  EXPECT_EQ(BopImageName(12), "000012.png");
  EXPECT_EQ(BopImageName(12, ".jpg"), "000012.jpg");
  EXPECT_EQ(BopMaskName(12, 3), "000012_000003.png");
  EXPECT_EQ(BopModelName(5), "obj_000005.ply");
}

// -------------------------------------------------------------- scene discovery

TEST(Bop, FindScenesOnSceneFolderAndDatasetRoot) {
  const auto root = test::TempDir("bop_find");
  WriteText(root / "test" / "000002" / "scene_camera.json", kCamera);
  WriteText(root / "test" / "000001" / "scene_camera.json", kCamera);
  fs::create_directories(root / "test" / "notes");  // not a scene
  WriteText(root / "models" / "obj_000005.ply", "ply\n");

  const auto one = FindScenes(root / "test" / "000001");
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0], root / "test" / "000001");

  const auto all = FindScenes(root);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].filename(), "000001");
  EXPECT_EQ(all[1].filename(), "000002");

  const Scene s = Scene::Open(all[1]);
  EXPECT_EQ(s.scene_id(), 2);
  EXPECT_EQ(s.ImageIds(), std::vector<int>{1});
  EXPECT_TRUE(s.gt().empty());
  EXPECT_TRUE(s.gt_info().empty());
  ASSERT_TRUE(s.FindModel(5).has_value());
  EXPECT_EQ(fs::weakly_canonical(*s.FindModel(5)), fs::weakly_canonical(root / "models" / "obj_000005.ply"));
  EXPECT_FALSE(s.FindModel(6).has_value());

  // A split folder itself (test/) also works.
  EXPECT_EQ(FindScenes(root / "test").size(), 2u);
}

TEST(Bop, FindScenesThrowsOnFolderWithoutScenes) {
  const auto root = test::TempDir("bop_find_none");
  fs::create_directories(root / "test" / "000001");  // no scene_camera.json
  fs::create_directories(root / "other");
  ExpectInputErrorContaining([&] { FindScenes(root); }, {root.string()});
  ExpectInputErrorContaining([&] { FindScenes(root / "absent"); }, {"absent"});
}

// -------------------------------------------------------------------- bad input

TEST(Bop, MissingSceneCameraThrowsNamingIt) {
  const auto dir = test::TempDir("bop_nocam");
  WriteText(dir / "scene_gt.json", "{}");
  ExpectInputErrorContaining([&] { Scene::Open(dir); }, {"scene_camera.json"});
  ExpectInputErrorContaining([&] { Scene::Open(dir / "absent"); }, {"absent"});
}

TEST(Bop, MalformedJsonThrowsNamingTheFile) {
  const auto dir = test::TempDir("bop_badjson");
  const std::string full = R"({"1": {"cam_K": [500, 0, 3.5, 0, 510, 2.5, 0, 0, 1], "depth_scale": 0.1}})";
  WriteText(dir / "scene_camera.json", full.substr(0, full.size() / 2));  // truncated
  ExpectInputErrorContaining([&] { Scene::Open(dir); }, {"scene_camera.json", "malformed JSON"});
  WriteText(dir / "scene_camera.json", kCamera);
  WriteText(dir / "scene_gt.json", R"({"1": [{"obj_id": 1, "cam_R_m2c": [1, 0, 0,)");
  ExpectInputErrorContaining([&] { Scene::Open(dir); }, {"scene_gt.json", "malformed JSON"});
  WriteText(dir / "models_info.json", "");
  ExpectInputErrorContaining([&] { ReadModelsInfo(dir / "models_info.json"); },
                             {"models_info.json", "malformed JSON"});
}

TEST(Bop, WrongNumberOfValuesThrows) {
  const auto dir = test::TempDir("bop_count");
  WriteText(dir / "scene_camera.json", R"({"1": {"cam_K": [500, 0, 3.5, 0, 510, 2.5, 0, 0]}})");
  ExpectInputErrorContaining([&] { ReadSceneCamera(dir / "scene_camera.json"); },
                             {"scene_camera.json", "cam_K"});
  WriteText(dir / "scene_camera.json", R"({"1": {"cam_K": "oops"}})");
  ExpectInputErrorContaining([&] { ReadSceneCamera(dir / "scene_camera.json"); }, {"scene_camera.json"});
  WriteText(dir / "scene_camera.json", R"({"1": {"depth_scale": 1.0}})");  // no cam_K
  ExpectInputErrorContaining([&] { ReadSceneCamera(dir / "scene_camera.json"); }, {"scene_camera.json"});
  WriteText(dir / "scene_camera.json",
            R"({"1": {"cam_K": [500, 0, 3.5, 0, 510, 2.5, 0, 0, 1], "depth_scale": -1}})");
  ExpectInputErrorContaining([&] { ReadSceneCamera(dir / "scene_camera.json"); }, {"depth_scale"});
  WriteText(dir / "scene_gt.json",
            R"({"1": [{"obj_id": 1, "cam_R_m2c": [1,0,0,0,1,0,0,0,1], "cam_t_m2c": [1, 2]}]})");
  ExpectInputErrorContaining([&] { ReadSceneGt(dir / "scene_gt.json"); }, {"scene_gt.json", "cam_t_m2c"});
  WriteText(dir / "scene_gt.json", R"({"1": [{"cam_R_m2c": [1,0,0,0,1,0,0,0,1], "cam_t_m2c": [1, 2, 3]}]})");
  ExpectInputErrorContaining([&] { ReadSceneGt(dir / "scene_gt.json"); }, {"scene_gt.json"});
  WriteText(dir / "models_info.json",
            R"({"1": {"diameter": 1, "min_x": 0, "min_y": 0, "min_z": 0, "size_x": 1, "size_y": 1,
                      "size_z": 1, "symmetries_discrete": [[1, 0, 0, 0, 1, 0]]}})");
  ExpectInputErrorContaining([&] { ReadModelsInfo(dir / "models_info.json"); }, {"models_info.json"});
}

TEST(Bop, NonNumericImageIdThrows) {
  const auto dir = test::TempDir("bop_key");
  WriteText(dir / "scene_camera.json",
            R"({"abc": {"cam_K": [500, 0, 3.5, 0, 510, 2.5, 0, 0, 1]}})");
  ExpectInputErrorContaining([&] { ReadSceneCamera(dir / "scene_camera.json"); },
                             {"scene_camera.json", "abc"});
  WriteText(dir / "scene_camera.json", R"({"1x": {"cam_K": [500, 0, 3.5, 0, 510, 2.5, 0, 0, 1]}})");
  ExpectInputErrorContaining([&] { ReadSceneCamera(dir / "scene_camera.json"); }, {"1x"});
  WriteText(dir / "scene_gt.json", R"({"one": []})");
  ExpectInputErrorContaining([&] { ReadSceneGt(dir / "scene_gt.json"); }, {"scene_gt.json", "one"});
  WriteText(dir / "scene_gt_info.json", R"({"x1": []})");
  ExpectInputErrorContaining([&] { ReadSceneGtInfo(dir / "scene_gt_info.json"); },
                             {"scene_gt_info.json", "x1"});
}

// A tiny synthetic scene: 8x6 rgb, depth of the given height.
fs::path MakeScene(const std::string& name, int depth_h) {
  const auto dir = test::TempDir(name);
  WriteText(dir / "scene_camera.json", kCamera);
  fs::create_directories(dir / "rgb");
  fs::create_directories(dir / "depth");
  WritePng(dir / "rgb" / "000001.png", ColorImage(8, 6, 3, 77));
  Image<uint16_t> d(8, depth_h, 1, 0);
  d.at(3, 2) = 12345;  // 1234.5 mm
  d.at(7, depth_h - 1) = 65535;
  WritePng16(dir / "depth" / "000001.png", d);
  return dir;
}

TEST(Bop, LoadFrameConvertsDepthToMetres) {
  const auto dir = MakeScene("bop_frame_ok", 6);
  const RgbdFrame f = Scene::Open(dir).LoadFrame(1);
  ASSERT_TRUE(f.depth.SameSize(8, 6));
  EXPECT_NEAR(f.depth.at(3, 2), 1.2345f, 1e-6);
  EXPECT_NEAR(f.depth.at(7, 5), 6.5535f, 1e-6);
  EXPECT_EQ(f.depth.at(0, 0), 0.0f);
  EXPECT_EQ(f.color.at(4, 4, 1), 77);
  EXPECT_DOUBLE_EQ(f.camera.fx, 500);
  EXPECT_DOUBLE_EQ(f.camera.fy, 510);
  EXPECT_DOUBLE_EQ(f.camera.cx, 3.5);
  EXPECT_DOUBLE_EQ(f.camera.cy, 2.5);
  EXPECT_EQ(f.camera.width, 8);
  EXPECT_EQ(f.camera.height, 6);
}

TEST(Bop, DepthSizeMismatchThrowsNamingTheDepthFile) {
  const auto dir = MakeScene("bop_frame_mismatch", 5);
  const Scene s = Scene::Open(dir);
  ExpectInputErrorContaining([&] { s.LoadFrame(1); }, {(dir / "depth" / "000001.png").string()});
}

TEST(Bop, MissingOrWrongDepthThrowsNamingIt) {
  const auto dir = MakeScene("bop_frame_nodepth", 6);
  fs::remove(dir / "depth" / "000001.png");
  const Scene s = Scene::Open(dir);
  ExpectInputErrorContaining([&] { s.LoadFrame(1); }, {"000001.png", "depth"});
  WritePng(dir / "depth" / "000001.png", MaskImage(8, 6, 1, 3));  // 8-bit depth
  ExpectInputErrorContaining([&] { s.LoadFrame(1); }, {(dir / "depth" / "000001.png").string()});
  fs::remove(dir / "rgb" / "000001.png");
  ExpectInputErrorContaining([&] { s.LoadFrame(1); }, {"rgb"});
}

}  // namespace
}  // namespace hippo
