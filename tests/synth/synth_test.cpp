// Tests of `hippo synth` (src/hippo/synth/synth.h): the BOP scene it writes is read back
// with Scene and checked against the model geometry (depth on the surface, table plane,
// masks, scene_gt_info, models/), the loop16 protocol, determinism, the D435-like noise and
// input validation. Suites: SynthOrbitTest, SynthTest.
#include "hippo/synth/synth.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../test_data.h"
#include "hippo/io/scene.h"
#include "hippo/io/image_io.h"
#include "hippo/io/mesh_io.h"
#include "hippo/synth/procedural.h"
#include "hippo/synth/trajectory.h"
#include "hippo/util/error.h"
#include "synth_test_util.h"

namespace hippo {
namespace {

namespace fs = std::filesystem;
using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kDeg = M_PI / 180.0;

std::string ReadBytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

SynthOptions OrbitOptions(int frames) {
  SynthOptions o;
  o.trajectory.kind = TrajectoryKind::kOrbit;
  o.trajectory.num_frames = frames;
  return o;
}

// One clean 8-frame orbit of the demo object, written once for the suite.
class SynthOrbitTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new Mesh(MakeDemoObject());
    dir_ = new fs::path(test::TempDir("synth_orbit") / "scene");
    options_ = new SynthOptions(OrbitOptions(8));
    result_ = SynthesizeScene(*model_, *options_, *dir_);
  }
  static void TearDownTestSuite() {
    fs::remove_all(dir_->parent_path());
    delete model_, delete dir_, delete options_;
  }
  static Mesh* model_;
  static fs::path* dir_;
  static SynthOptions* options_;
  static SynthResult result_;
};
Mesh* SynthOrbitTest::model_ = nullptr;
fs::path* SynthOrbitTest::dir_ = nullptr;
SynthOptions* SynthOrbitTest::options_ = nullptr;
SynthResult SynthOrbitTest::result_;

TEST_F(SynthOrbitTest, WritesEightFramesWithTheTrajectoryPoses) {
  EXPECT_EQ(result_.num_frames, 8);
  const Scene scene = Scene::Open(*dir_);
  ASSERT_EQ(scene.ImageIds().size(), 8u);
  // The demo object is centred in x, y with its base at z = 0: world = model frame, and
  // the trajectory aims at the AABB centre (0, 0, 0.07).
  const Vector3d target(0, 0, 0.07);
  const auto world_from_cam = MakeTrajectory(options_->trajectory, target);
  for (int k = 0; k < 8; ++k) {
    ASSERT_EQ(scene.gt().at(k).size(), 1u);
    const BopGt& g = scene.gt().at(k)[0];
    EXPECT_EQ(g.obj_id, 1);
    const Isometry3d want = world_from_cam[k].inverse();
    EXPECT_LT((g.cam_from_model.matrix() - want.matrix()).cwiseAbs().maxCoeff(), 1e-6) << "frame " << k;
    // Independent of MakeTrajectory: the camera looks at the target without roll, from
    // the orbit distance 0.6 m × (1 + 0.15 sin(2πk/8 + 0.5)).
    const Vector3d t_cam = g.cam_from_model * target;
    EXPECT_NEAR(t_cam.x(), 0, 1e-6) << "frame " << k;
    EXPECT_NEAR(t_cam.y(), 0, 1e-6) << "frame " << k;
    EXPECT_NEAR(t_cam.z(), 0.6 * (1 + 0.15 * std::sin(2 * M_PI * k / 8 + 0.5)), 1e-6) << "frame " << k;
    const Vector3d x_axis_model = g.cam_from_model.linear().row(0).transpose();
    EXPECT_NEAR(x_axis_model.z(), 0, 1e-9) << "camera x axis must be horizontal";
    EXPECT_GT((g.cam_from_model.inverse().translation() - target).z(), 0) << "camera above the target";
    // Camera file: default 640×480, f = 0.96 × width, centred principal point.
    const BopCamera& c = scene.cameras().at(k);
    EXPECT_NEAR(c.K(0, 0), 614.4, 1e-9);
    EXPECT_NEAR(c.K(1, 1), 614.4, 1e-9);
    EXPECT_NEAR(c.K(0, 2), 319.5, 1e-9);
    EXPECT_NEAR(c.K(1, 2), 239.5, 1e-9);
    EXPECT_DOUBLE_EQ(c.depth_scale, 0.1);
  }
}

TEST_F(SynthOrbitTest, DepthLiesOnTheModelAndTheTable) {
  const Scene scene = Scene::Open(*dir_);
  std::vector<Vector3d> on_object;
  std::vector<double> table_z;
  int visib_without_depth = 0, off_table = 0;
  for (int k : scene.ImageIds()) {
    const RgbdFrame f = scene.LoadFrame(k);
    ASSERT_EQ(f.depth.width, 640);
    ASSERT_EQ(f.depth.height, 480);
    const MaskImage visib = scene.LoadMask(k, 0, true);
    const Isometry3d model_from_cam = scene.gt().at(k)[0].cam_from_model.inverse();
    for (int v = 0; v < f.depth.height; ++v)
      for (int u = 0; u < f.depth.width; ++u) {
        const float d = f.depth.at(u, v);
        if (visib.at(u, v)) {
          if (d <= 0) {
            ++visib_without_depth;
            continue;
          }
          on_object.push_back(model_from_cam * f.camera.Backproject(u, v, d));
        } else if (d > 0) {
          const Vector3d p = model_from_cam * f.camera.Backproject(u, v, d);
          table_z.push_back(std::abs(p.z()));
          if (std::abs(p.x()) > 0.6 + 1e-3 || std::abs(p.y()) > 0.6 + 1e-3) ++off_table;
        }
      }
  }
  EXPECT_EQ(visib_without_depth, 0) << "every mask_visib pixel must have valid depth";
  ASSERT_GT(on_object.size(), 8u * 3000);
  ASSERT_GT(table_z.size(), 8u * 10000);
  const auto dist = test::DistanceToSurface(*model_, on_object);
  const double med = test::Median(dist), p99 = test::Quantile(dist, 0.99), mx = test::Quantile(dist, 1.0);
  std::printf("[ synth orbit ] object: %zu px, distance to model median %.4f mm p99 %.4f mm max %.4f mm\n",
              dist.size(), med * 1e3, p99 * 1e3, mx * 1e3);
  std::printf("[ synth orbit ] table: %zu px, |z| median %.4f mm max %.4f mm\n", table_z.size(),
              test::Median(table_z) * 1e3, test::Quantile(table_z, 1.0) * 1e3);
  EXPECT_LT(med, 1e-4);  // depth PNG quantum is 0.1 mm
  EXPECT_LT(p99, 1e-3);
  EXPECT_LT(test::Quantile(table_z, 1.0), 1e-3) << "off-object depth must lie on the table z = 0";
  EXPECT_EQ(off_table, 0) << "off-object depth outside the 1.2 m table";
}

TEST_F(SynthOrbitTest, MasksAndSceneGtInfoAgree) {
  const Scene scene = Scene::Open(*dir_);
  ASSERT_EQ(scene.gt_info().size(), 8u);
  for (int k : scene.ImageIds()) {
    const RgbdFrame f = scene.LoadFrame(k);
    const MaskImage visib = scene.LoadMask(k, 0, true), full = scene.LoadMask(k, 0, false);
    ASSERT_TRUE(visib.SameSize(640, 480));
    ASSERT_TRUE(full.SameSize(640, 480));
    int not_subset = 0, valid = 0;
    for (size_t i = 0; i < full.data.size(); ++i) {
      not_subset += visib.data[i] && !full.data[i];
      valid += full.data[i] && f.depth.data[i] > 0;
    }
    EXPECT_EQ(not_subset, 0) << "mask_visib must be inside mask, frame " << k;
    int n_all = 0, n_visib = 0;
    const auto box_all = test::MaskBox(full, &n_all), box_visib = test::MaskBox(visib, &n_visib);
    // Nothing occludes the object from above the table: visible ≈ full silhouette.
    EXPECT_GE(n_visib, 0.99 * n_all) << "frame " << k;
    const BopGtInfo& info = scene.gt_info().at(k).at(0);
    EXPECT_EQ(info.px_count_all, n_all) << "frame " << k;
    EXPECT_EQ(info.px_count_visib, n_visib) << "frame " << k;
    EXPECT_EQ(info.px_count_valid, valid) << "frame " << k;
    EXPECT_EQ(info.bbox_obj, box_all) << "frame " << k;
    EXPECT_EQ(info.bbox_visib, box_visib) << "frame " << k;
    EXPECT_NEAR(info.visib_fract, double(n_visib) / n_all, 1e-6) << "frame " << k;
    // The full mask is the model's silhouette at the GT pose with the file's intrinsics.
    Rasterizer r(f.camera);
    r.Add(*model_, scene.gt().at(k)[0].cam_from_model);
    const MaskImage sil = r.Coverage(0);
    int differ = 0;
    for (size_t i = 0; i < sil.data.size(); ++i) differ += (sil.data[i] != 0) != (full.data[i] != 0);
    EXPECT_EQ(differ, 0) << "frame " << k;
  }
}

TEST_F(SynthOrbitTest, ModelFileReloadsAndMatchesTheMesh) {
  const Scene scene = Scene::Open(*dir_);
  const auto path = scene.FindModel(1);
  ASSERT_TRUE(path.has_value());
  EXPECT_EQ(*path, *dir_ / "models" / "obj_000001.ply");
  const Mesh back = ReadMesh(*path);  // PLY: millimetres → metres
  EXPECT_EQ(back.triangles_.size(), model_->triangles_.size());
  EXPECT_LT((back.GetMinBound() - model_->GetMinBound()).norm(), 1e-6);
  EXPECT_LT((back.GetMaxBound() - model_->GetMaxBound()).norm(), 1e-6);
  EXPECT_NEAR(back.GetSurfaceArea(), model_->GetSurfaceArea(), 1e-6 * model_->GetSurfaceArea());
  // Every written vertex lies on the original surface and vice versa.
  const auto d_back = test::DistanceToSurface(*model_, back.vertices_);
  const auto d_orig = test::DistanceToSurface(back, model_->vertices_);
  EXPECT_LT(test::Quantile(d_back, 1.0), 1e-6);
  EXPECT_LT(test::Quantile(d_orig, 1.0), 1e-6);
  EXPECT_TRUE(HasTexture(back) || back.HasVertexColors()) << "the model lost its appearance";
  const auto info = ReadModelsInfo(*dir_ / "models" / "models_info.json");
  ASSERT_EQ(info.count(1), 1u);
  EXPECT_NEAR(info.at(1).diameter, std::sqrt(0.08 * 0.08 + 0.06 * 0.06 + 0.14 * 0.14), 1e-6);
  EXPECT_LT((info.at(1).min - Vector3d(-0.04, -0.03, 0)).norm(), 1e-6);
  EXPECT_LT((info.at(1).size - Vector3d(0.08, 0.06, 0.14)).norm(), 1e-6);
}

TEST(SynthTest, Loop16IsSixteenViewsEvenlySpacedInAzimuth) {
  const fs::path dir = test::TempDir("synth_loop16") / "scene";
  SynthOptions o;
  o.trajectory.kind = TrajectoryKind::kLoop16;
  o.trajectory.num_frames = 5;  // ignored by loop16
  const SynthResult res = SynthesizeScene(MakeDemoObject(), o, dir);
  EXPECT_EQ(res.num_frames, 16);
  const Scene scene = Scene::Open(dir);
  ASSERT_EQ(scene.ImageIds().size(), 16u);
  const Vector3d target(0, 0, 0.07);
  double az_prev = 0;
  for (int k = 0; k < 16; ++k) {
    const Image<uint16_t> depth = ReadPng16(dir / "depth" / BopImageName(k));
    EXPECT_TRUE(depth.SameSize(512, 512)) << "frame " << k;
    EXPECT_TRUE(ReadColorImage(dir / "rgb" / BopImageName(k)).SameSize(512, 512)) << "frame " << k;
    const Isometry3d& T = scene.gt().at(k).at(0).cam_from_model;
    const Vector3d c = -(T.linear().transpose() * T.translation()) - target;  // camera centre
    const double az = std::atan2(c.y(), c.x());
    const double el = std::asin(c.z() / c.norm()) / kDeg;
    EXPECT_NEAR(el, 30.0, 1e-6) << "frame " << k;
    EXPECT_NEAR(c.norm(), 0.6, 1e-6) << "frame " << k;
    if (k > 0) {
      const double step = std::remainder(az - az_prev, 2 * M_PI) / kDeg;
      EXPECT_NEAR(std::abs(step), 22.5, 1e-6) << "frame " << k;
    }
    az_prev = az;
  }
  fs::remove_all(dir.parent_path());
}

TEST(SynthTest, SameSeedIsByteIdenticalOtherSeedDiffers) {
  const fs::path root = test::TempDir("synth_determinism");
  SynthOptions o = OrbitOptions(3);
  o.width = 160, o.height = 120;
  o.depth_noise.enabled = true;
  o.color_noise.enabled = true;
  o.seed = 5;
  o.threads = 1;
  SynthesizeScene(MakeDemoObject(), o, root / "a");
  o.threads = 3;  // frame-to-thread assignment must not matter
  SynthesizeScene(MakeDemoObject(), o, root / "b");
  o.seed = 6;
  SynthesizeScene(MakeDemoObject(), o, root / "c");
  for (int k = 0; k < 3; ++k) {
    for (const char* sub : {"depth", "rgb"}) {
      const fs::path name = fs::path(sub) / BopImageName(k);
      const std::string a = ReadBytes(root / "a" / name), b = ReadBytes(root / "b" / name),
                        c = ReadBytes(root / "c" / name);
      ASSERT_FALSE(a.empty()) << name;
      EXPECT_EQ(a, b) << name << " differs between two runs with the same seed";
      EXPECT_NE(a, c) << name << " is the same with a different seed";
    }
  }
  fs::remove_all(root);
}

TEST(SynthTest, D435NoiseMagnitudeAndEdgeDropouts) {
  const fs::path root = test::TempDir("synth_noise");
  SynthOptions o = OrbitOptions(4);
  o.trajectory.distance_amp = 0;       // every view at 0.6 m from the object centre
  o.trajectory.elevation_amp_deg = 0;
  o.seed = 3;
  const Mesh model = MakeDemoObject();
  SynthesizeScene(model, o, root / "clean");
  o.depth_noise.enabled = true;
  SynthesizeScene(model, o, root / "noisy");
  const Scene clean = Scene::Open(root / "clean"), noisy = Scene::Open(root / "noisy");
  std::vector<double> diff, expected_sigma;
  long edge_px = 0, edge_drop = 0, inner_px = 0, inner_drop = 0;
  for (int k = 0; k < 4; ++k) {
    const RgbdFrame fc = clean.LoadFrame(k), fn = noisy.LoadFrame(k);
    const MaskImage visib = clean.LoadMask(k, 0, true);
    const DepthImage& zc = fc.depth;
    for (int v = 0; v < zc.height; ++v)
      for (int u = 0; u < zc.width; ++u) {
        if (!visib.at(u, v)) continue;
        const double z = zc.at(u, v), zn = fn.depth.at(u, v);
        ASSERT_GT(z, 0);
        // Depth discontinuity: a 4-neighbour with no depth or >= 2 cm farther.
        bool edge = false;
        for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          const int x = u + dx, y = v + dy;
          if (x < 0 || y < 0 || x >= zc.width || y >= zc.height) continue;
          edge |= zc.at(x, y) <= 0 || zc.at(x, y) - z > 0.02;
        }
        (edge ? edge_px : inner_px)++;
        if (zn <= 0) {
          (edge ? edge_drop : inner_drop)++;
          continue;
        }
        diff.push_back(std::abs(zn - z));
        expected_sigma.push_back(0.08 * z * z / (390 * 0.05));  // σ_z = subpixel z² / (f B)
      }
  }
  ASSERT_GT(diff.size(), 10000u);
  ASSERT_GT(edge_px, 200);
  const double med = test::Median(diff), p95 = test::Quantile(diff, 0.95);
  const double sigma = test::Median(expected_sigma);
  const long drops = edge_drop + inner_drop;
  std::printf("[ D435 noise ] object %zu px: median |noisy - clean| %.3f mm, p95 %.3f mm "
              "(model sigma_z %.3f mm, 0.674 sigma %.3f mm)\n",
              diff.size(), med * 1e3, p95 * 1e3, sigma * 1e3, 0.674 * sigma * 1e3);
  std::printf("[ D435 noise ] dropouts: %ld, at edges %ld / %ld edge px (%.1f %%), interior %ld / %ld (%.2f %%)\n",
              drops, edge_drop, edge_px, 100.0 * edge_drop / edge_px, inner_drop, inner_px,
              100.0 * inner_drop / inner_px);
  EXPECT_GT(med, 0.7e-3);
  EXPECT_LT(med, 3e-3);
  EXPECT_NEAR(med, 0.674 * sigma, 0.35 * sigma) << "median of |N(0, σ)| is 0.674 σ";
  EXPECT_GT(drops, 0);
  EXPECT_GT(double(edge_drop) / drops, 0.5) << "dropouts should be mostly at edges";
  EXPECT_GT(double(edge_drop) / edge_px, 0.3);
  EXPECT_LT(double(inner_drop) / inner_px, 0.01);
  // Clean depth needs no noise to be valid on the object.
  fs::remove_all(root);
}

TEST(SynthTest, UpAxisStandsTheModelOnTheTable) {
  // The demo object re-expressed with its up direction along `axis`; synth told so must
  // stand it on its base: off-object depth lies on the plane axis·p = min over the model.
  const Mesh base = MakeDemoObject(4);
  for (const std::string axis : {"x", "-x", "y", "-y", "-z"}) {
    Vector3d up = Vector3d::Zero();
    up[axis.back() - 'x'] = axis[0] == '-' ? -1 : 1;
    const Eigen::Matrix3d Q = Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), up).toRotationMatrix();
    Mesh m = base;
    for (auto& p : m.vertices_) p = Q * p;
    for (auto& n : m.vertex_normals_) n = Q * n;
    double lowest = 1e9;
    for (const auto& p : m.vertices_) lowest = std::min(lowest, up.dot(p));
    SynthOptions o = OrbitOptions(2);
    o.width = 160, o.height = 120;
    o.up_axis = axis;
    const fs::path dir = test::TempDir("synth_up") / "scene";
    SynthesizeScene(m, o, dir);
    const Scene scene = Scene::Open(dir);
    std::vector<Vector3d> obj;
    std::vector<double> plane;
    for (int k : scene.ImageIds()) {
      const RgbdFrame f = scene.LoadFrame(k);
      const MaskImage visib = scene.LoadMask(k, 0);
      const Isometry3d model_from_cam = scene.gt().at(k)[0].cam_from_model.inverse();
      EXPECT_GT(up.dot(model_from_cam.translation()), lowest + 0.1) << "camera above the table, up " << axis;
      for (int v = 0; v < f.depth.height; ++v)
        for (int u = 0; u < f.depth.width; ++u)
          if (const float d = f.depth.at(u, v); d > 0) {
            const Vector3d p = model_from_cam * f.camera.Backproject(u, v, d);
            if (visib.at(u, v))
              obj.push_back(p);
            else
              plane.push_back(std::abs(up.dot(p) - lowest));
          }
    }
    ASSERT_GT(obj.size(), 500u) << "up " << axis;
    ASSERT_GT(plane.size(), 1000u) << "up " << axis;
    EXPECT_LT(test::Median(test::DistanceToSurface(m, obj)), 2e-4) << "up " << axis;
    EXPECT_LT(test::Quantile(plane, 1.0), 1e-3) << "up " << axis << ": table not at the model's base";
    fs::remove_all(dir.parent_path());
  }
}

TEST(SynthTest, EmptyMeshThrowsAndLeavesNoFolder) {
  const fs::path root = test::TempDir("synth_empty");
  const fs::path dir = root / "scene";
  EXPECT_THROW(SynthesizeScene(Mesh(), OrbitOptions(2), dir), InputError);
  Mesh points_only;
  points_only.vertices_ = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THROW(SynthesizeScene(points_only, OrbitOptions(2), dir), InputError);
  SynthOptions bad = OrbitOptions(2);
  bad.depth_scale = -1;
  EXPECT_THROW(SynthesizeScene(MakeDemoObject(2), bad, dir), InputError);
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_TRUE(fs::is_empty(root)) << "no staging folder may be left behind";
  fs::remove_all(root);
}

// A flat mesh (one triangle) has no 3-D convex hull; its diameter comes from
// the 2-D hull in its plane (qhull's refusal was an internal error, exit 1).
TEST(SynthTest, FlatMeshGetsItsDiameter) {
  Mesh card;
  card.vertices_ = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.05, 0}};
  card.triangles_ = {{0, 1, 2}};
  card.ComputeVertexNormals();
  SynthOptions o;
  o.trajectory.num_frames = 2;
  o.width = 64, o.height = 48;
  const fs::path dir = test::TempDir("synth_flat") / "scene";
  SynthesizeScene(card, o, dir);
  const auto info = ReadModelsInfo(dir / "models" / "models_info.json");
  EXPECT_NEAR(info.at(1).diameter, std::hypot(0.1, 0.05), 1e-6);
}

TEST(SynthTest, BadOptionsThrowFromCheck) {
  EXPECT_NO_THROW(SynthOptions().Check());
  auto expect_bad = [](auto mutate, const char* what) {
    SynthOptions o;
    mutate(o);
    EXPECT_THROW(o.Check(), InputError) << what;
  };
  expect_bad([](SynthOptions& o) { o.depth_scale = -0.1; }, "negative depth_scale");
  expect_bad([](SynthOptions& o) { o.depth_scale = 0; }, "zero depth_scale");
  test::ExpectInputErrorContaining([] { TrajectoryKindFromString("spiral"); },
                                   {"trajectory", "'spiral'", "loop16, orbit, handheld"});
  expect_bad([](SynthOptions& o) { o.up_axis = "w"; }, "up_axis w");
  expect_bad([](SynthOptions& o) { o.width = -5; }, "negative width");
  expect_bad([](SynthOptions& o) { o.obj_id = 0; }, "obj_id 0");
  expect_bad([](SynthOptions& o) { o.threads = 0; }, "zero threads");
  expect_bad([](SynthOptions& o) { o.focal_px = -1; }, "negative focal");
  expect_bad([](SynthOptions& o) { o.depth_noise.edge_dropout = 1.5; }, "dropout > 1");
  expect_bad([](SynthOptions& o) { o.color_noise.sigma = -1; }, "negative colour sigma");
  expect_bad([](SynthOptions& o) { o.trajectory.num_frames = 0; }, "zero frames");
}

// The occluder (issue 18): a board crossing the line of sight over 30 frames
// hides the object partly, then fully for at least (3 - 1) / (3 + 1) = half
// the crossing, then partly; the depth inside the full silhouette is then the
// board's, at half the object's distance. Before and after, nothing hides it.
TEST(SynthTest, OccluderHidesThenFreesTheObject) {
  const fs::path dir = test::TempDir("synth_occluder") / "scene";
  SynthOptions o;
  o.trajectory.kind = TrajectoryKind::kOrbit;
  o.trajectory.num_frames = 44;
  o.width = 320, o.height = 240;
  o.occluder.start_frame = 7;
  o.occluder.frames = 30;
  SynthesizeScene(MakeDemoObject(), o, dir);
  const Scene scene = Scene::Open(dir);
  int full = 0, partial_before = 0, partial_after = 0, first_full = -1, last_full = -1;
  for (int k = 0; k < 44; ++k) {
    const double f = scene.gt_info().at(k).at(0).visib_fract;
    const bool crossing = k >= 7 && k < 37;
    if (!crossing) EXPECT_GT(f, 0.97) << "frame " << k << " is hidden without a board";
    if (crossing && f == 0) {
      ++full, last_full = k;
      if (first_full < 0) first_full = k;
    }
    if (crossing && f > 0 && f < 0.97) (first_full < 0 ? partial_before : partial_after)++;
  }
  // At least half (the bound is for the bounding sphere; the box's outline is narrower).
  EXPECT_GE(full, 14);
  EXPECT_LE(full, 24);
  EXPECT_GE(partial_before, 3);
  EXPECT_GE(partial_after, 3);
  EXPECT_EQ(last_full - first_full + 1, full) << "the full occlusion is one span";
  // Depth on a fully hidden frame: the board, at half the distance.
  const int k = (first_full + last_full) / 2;
  const Image<uint16_t> depth = ReadPng16(dir / "depth" / BopImageName(k));
  const MaskImage mask = ReadMaskImage(dir / "mask" / BopMaskName(k, 0));
  const Isometry3d& T = scene.gt().at(k).at(0).cam_from_model;
  const double object_z = (T * Vector3d(0, 0, 0.07)).z();
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < mask.data.size(); ++i)
    if (mask.data[i] && depth.data[i]) sum += depth.data[i] * 1e-4, ++n;  // 0.1 mm counts
  ASSERT_GT(n, 100);
  EXPECT_NEAR(sum / n, 0.5 * object_z, 0.05 * object_z);
  fs::remove_all(dir.parent_path());
}


// PaintProcedural: the same seed paints the same, and no turn of a cylinder
// about its axis looks like another (the property a symmetric object's spin
// needs from its texture): the mean brightness difference between each
// vertex and the vertex a turn takes it to stays well above the noise.
TEST(SynthTest, ProceduralPaintRepeatsNowhere) {
  Mesh can = *open3d::geometry::TriangleMesh::CreateCylinder(0.04, 0.1, 64, 8);
  Mesh again = can;
  PaintProcedural(&can, 3);
  PaintProcedural(&again, 3);
  ASSERT_EQ(can.vertex_colors_.size(), can.vertices_.size());
  EXPECT_EQ(can.vertex_colors_, again.vertex_colors_);
  for (const auto& c : can.vertex_colors_) EXPECT_TRUE((c.array() > 0).all() && (c.array() < 1).all());
  for (const double deg : {5.625, 22.5, 90.0, 180.0}) {  // multiples of the 64-segment step
    const Eigen::Matrix3d R = Eigen::AngleAxisd(deg * kDeg, Vector3d::UnitZ()).toRotationMatrix();
    double diff = 0;
    int n = 0;
    for (size_t i = 0; i < can.vertices_.size(); ++i) {
      const Vector3d q = R * can.vertices_[i];
      size_t best = 0;
      for (size_t j = 1; j < can.vertices_.size(); ++j)
        if ((can.vertices_[j] - q).squaredNorm() < (can.vertices_[best] - q).squaredNorm()) best = j;
      if ((can.vertices_[best] - q).norm() > 1e-6) continue;  // the cap centres have no partner
      diff += std::abs(can.vertex_colors_[i].mean() - can.vertex_colors_[best].mean()), ++n;
    }
    ASSERT_GT(n, 400) << deg;
    std::printf("[ measured ] painted cylinder, turn %.1f deg: mean brightness change %.3f\n", deg, diff / n);
    EXPECT_GT(diff / n, deg < 10 ? 0.01 : 0.05) << "a turn of " << deg << " deg looks the same";
  }
}

}  // namespace
}  // namespace hippo
