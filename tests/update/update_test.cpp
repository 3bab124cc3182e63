// Viewpoint sphere, farthest point sampling and the mesh update (paper §III-C).
#include <gtest/gtest.h>

#include <open3d/geometry/PointCloud.h>

#include <random>

#include "../dreamer/dreamer_test_util.h"
#include "hippo/dreamer/dreamer.h"
#include "hippo/update/fps.h"
#include "hippo/update/mesh_update.h"
#include "hippo/update/update_gate.h"
#include "hippo/update/viewpoint_sphere.h"
#include "update_test_util.h"

namespace hippo {
namespace {

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180 / M_PI;
}

TEST(ViewpointSphere, FibonacciIsExactAndNearUniform) {
  for (int n : {1, 25, 36, 64, 500}) {
    const auto p = FibonacciSphere(n);
    ASSERT_EQ(int(p.size()), n);
    for (const auto& v : p) EXPECT_NEAR(v.norm(), 1.0, 1e-12);
    if (n == 1) continue;
    // Spacing of an ideal uniform spread: sqrt(4π / n) rad.
    const double ideal = std::sqrt(4 * M_PI / n) * 180 / M_PI;
    double min_pair = 180;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) min_pair = std::min(min_pair, AngleDeg(p[i], p[j]));
    EXPECT_GT(min_pair, 0.6 * ideal) << n;
    // Every direction has a viewpoint within the covering radius.
    std::mt19937 rng(n);
    std::normal_distribution<double> g;
    double worst = 0;
    for (int k = 0; k < 2000; ++k) {
      const Eigen::Vector3d d = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      double best = 180;
      for (const auto& v : p) best = std::min(best, AngleDeg(v, d));
      worst = std::max(worst, best);
    }
    EXPECT_LT(worst, 0.75 * ideal) << n;
  }
}

Eigen::Isometry3d Pose(double yaw_deg, double pitch_deg = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(pitch_deg * M_PI / 180, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.02, -0.01, 0.6);
  return T;
}

TEST(ViewpointSphere, KeyframesAtNewViewpointsOnly) {
  ViewpointSphere s({36, 20.0});
  s.Start(Pose(0));
  EXPECT_EQ(s.occupied_count(), 1);
  EXPECT_EQ(s.Keyframe(Pose(0)), -1);      // the first view is occupied
  EXPECT_EQ(s.Keyframe(Pose(5, 3)), -1);   // still its viewpoint
  const int v = s.Keyframe(Pose(90));
  ASSERT_GE(v, 0);
  s.Occupy(v);
  EXPECT_EQ(s.Keyframe(Pose(90)), -1);
  EXPECT_EQ(s.occupied_count(), 2);
  // A full turn about one axis visits several viewpoints, but never more than N.
  int keyframes = 0;
  for (int a = 0; a < 360; a += 5) {
    const int k = s.Keyframe(Pose(a));
    if (k >= 0) s.Occupy(k), ++keyframes;
  }
  EXPECT_GE(keyframes, 3);
  EXPECT_LE(s.occupied_count(), 36);
  // N = 1: no keyframes ever.
  ViewpointSphere one({1, 20.0});
  one.Start(Pose(0));
  for (int a = 0; a < 360; a += 10) EXPECT_EQ(one.Keyframe(Pose(a, a / 3.0)), -1);
}

TEST(ViewpointSphere, BadOptionsNamed) {
  test::ExpectInputErrorContaining([] { ViewpointOptions{0, 20}.Check(); }, {"viewpoints", "count"});
  test::ExpectInputErrorContaining([] { ViewpointOptions{36, 0}.Check(); }, {"tolerance_deg"});
}

std::vector<Eigen::Vector3d> RandomPoints(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  std::vector<Eigen::Vector3d> p(n);
  for (auto& x : p) x = Eigen::Vector3d(u(rng), u(rng), 0.3 * u(rng));
  return p;
}

// Differential: the same samples as Open3D 0.16's plain O(N·k) FPS (its
// SelectByIndex returns them in index order, so the sets are compared).
TEST(FarthestPointSample, EqualsOpen3d) {
  for (unsigned seed : {1u, 2u}) {
    const auto pts = RandomPoints(6000, seed);
    open3d::geometry::PointCloud pc;
    pc.points_ = pts;
    const auto ref = pc.FarthestPointDownSample(700);
    auto idx = FarthestPointSample(pts, 700);
    EXPECT_EQ(idx[0], 0u);  // Open3D's start
    std::sort(idx.begin(), idx.end());
    ASSERT_EQ(idx.size(), ref->points_.size());
    for (size_t i = 0; i < idx.size(); ++i) ASSERT_EQ(pts[idx[i]], ref->points_[i]) << "sample " << i;
  }
}

TEST(FarthestPointSample, EdgeCases) {
  EXPECT_TRUE(FarthestPointSample({}, 10).empty());
  const auto pts = RandomPoints(50, 3);
  auto all = FarthestPointSample(pts, 80);
  ASSERT_EQ(all.size(), 50u);
  std::sort(all.begin(), all.end());
  for (size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i], i);  // each point once
  // The covering radius shrinks as samples are added (FPS's defining property).
  double last = 1e9;
  for (size_t k : {5, 10, 20, 40}) {
    const auto s = FarthestPointSample(pts, k);
    double cover = 0;
    for (const auto& p : pts) {
      double best = 1e9;
      for (size_t i : s) best = std::min(best, (p - pts[i]).norm());
      cover = std::max(cover, best);
    }
    EXPECT_LE(cover, last);
    last = cover;
  }
}

using test::GtKeyframe;
using test::PriorInObjectFrame;

// Paper Table II protocol on one object: the Chamfer distance must not grow as
// frames are added, and 16 frames must beat the single-frame prior clearly.
TEST(MeshUpdate, ChamferDoesNotGrowWithFrames) {
  const test::SceneFrame& s = test::DemoLoop16();
  const Scene scene = Scene::Open(s.dir);
  const DreamerResult d = Dream(s.frame, s.mask, DreamerOptions());
  ASSERT_TRUE(d.ok()) << d.message;
  PointCloud prior = PriorInObjectFrame(d);
  for (ReplaceMode mode : {ReplaceMode::kFuse, ReplaceMode::kCarve, ReplaceMode::kNearest}) {
    UpdateOptions o;
    o.mode = mode;
    std::vector<std::shared_ptr<const Keyframe>> kfs;
    double last = test::ChamferX1e3(d.mesh, d.cam_from_obj, s);
    const double first = last;
    for (int count : {4, 8, 12, 16}) {
      while (int(kfs.size()) < count) {
        const int id = int(kfs.size());
        kfs.push_back(GtKeyframe(scene, id, d, o, id));
      }
      const UpdateResult u = UpdateMesh(prior, kfs, o);
      ASSERT_TRUE(u.ok()) << ToString(u.status);
      EXPECT_GT(u.measured_points, 1000u);
      const double cd = test::ChamferX1e3(u.mesh, d.cam_from_obj, s);
      // 5 %: the sampling noise of a 30k-sample Chamfer distance is ≈ 2–3 %.
      EXPECT_LE(cd, last * 1.05) << ToString(mode) << " after " << count << " frames";
      last = cd;
    }
    EXPECT_LT(last, 0.5 * first) << ToString(mode);
  }
}

TEST(MeshUpdate, FpsCapsTheMeasuredPoints) {
  const test::SceneFrame& s = test::DemoLoop16();
  const Scene scene = Scene::Open(s.dir);
  const DreamerResult d = Dream(s.frame, s.mask, DreamerOptions());
  ASSERT_TRUE(d.ok()) << d.message;
  PointCloud prior = PriorInObjectFrame(d);
  UpdateOptions o;
  o.stride = 1;
  o.max_points = 2000;
  std::vector<std::shared_ptr<const Keyframe>> kfs;
  for (int id : {0, 4}) kfs.push_back(GtKeyframe(scene, id, d, o, id));
  const UpdateResult u = UpdateMesh(prior, kfs, o);
  ASSERT_TRUE(u.ok());
  EXPECT_GT(u.measured_points, 2000u);
  EXPECT_EQ(u.sampled_points, 2000u);
  // Measured points registered into the object frame lie on the GT surface
  // (the poses are exact): the carve cloud holds them first.
  PointCloud measured;
  measured.points_.assign(u.cloud.points_.begin(), u.cloud.points_.begin() + u.sampled_points);
  measured.Transform(GtFromPred(s.cam_from_model, d.cam_from_obj).matrix());
  Mesh model = s.model;
  const auto surface = model.SamplePointsUniformly(50000);
  std::vector<double> dist = measured.ComputePointCloudDistance(*surface);
  std::nth_element(dist.begin(), dist.begin() + dist.size() / 2, dist.end());
  EXPECT_LT(dist[dist.size() / 2], 0.0015);
}

// kCarve: a fin of prior points 6 cm off the box's side, in space every
// loop16 view sees to be empty (beyond carve_support_m of any measurement):
// two views that saw it free carve it; with far carving off, or one view
// only, it stays. (kFuse: fusion_test.cpp.)
TEST(MeshUpdate, FarPriorFinInSeenFreeSpaceIsCarved) {
  const test::SceneFrame& s = test::DemoLoop16();
  const Scene scene = Scene::Open(s.dir);
  const DreamerResult d = Dream(s.frame, s.mask, DreamerOptions());
  ASSERT_TRUE(d.ok()) << d.message;
  PointCloud prior = PriorInObjectFrame(d);
  // The fin: a 2 x 4 cm square of points beside the box, along the object
  // frame's x beyond the box's extent.
  const Eigen::Vector3d lo = prior.GetMinBound(), hi = prior.GetMaxBound();
  const size_t n_box = prior.points_.size();
  for (int a = 0; a < 20; ++a)
    for (int b = 0; b < 40; ++b) {
      prior.points_.push_back({hi.x() + 0.06, 0.5 * (lo.y() + hi.y()) - 0.01 + 0.001 * a,
                               0.5 * (lo.z() + hi.z()) - 0.02 + 0.001 * b});
      prior.normals_.push_back(Eigen::Vector3d::UnitX());
      prior.colors_.push_back(Eigen::Vector3d::Constant(0.5));
    }
  const auto fin_kept = [&](int far_views, int keyframes) {
    UpdateOptions o;
    o.mode = ReplaceMode::kCarve;
    o.far_carve_views = far_views;
    std::vector<std::shared_ptr<const Keyframe>> kfs;
    for (int id = 0; id < keyframes; ++id) kfs.push_back(GtKeyframe(scene, id * 4, d, o, id));
    const UpdateResult u = UpdateMesh(prior, kfs, o);
    EXPECT_TRUE(u.ok());
    int kept = 0;
    for (const auto& p : u.cloud.points_) kept += p.x() > hi.x() + 0.05;
    return kept;
  };
  ASSERT_GT(n_box, 1000u);
  EXPECT_EQ(fin_kept(0, 4), 800) << "far carving off keeps the whole fin";
  EXPECT_EQ(fin_kept(2, 4), 0) << "four views around the box all see the fin's space empty";
  EXPECT_EQ(fin_kept(2, 1), 800) << "one view is not enough";
}

// The gate: the same mesh always passes; the same mesh without its top (a
// lid lost, as the tomato soup can's was) explains the views from above
// worse and is kept out.
TEST(UpdateGate, KeepsOutAnUpdateThatLosesSeenSurface) {
  const test::SceneFrame& s = test::DemoLoop16();
  const Scene scene = Scene::Open(s.dir);
  const DreamerResult d = Dream(s.frame, s.mask, DreamerOptions());
  ASSERT_TRUE(d.ok());
  UpdateOptions o;
  std::vector<std::shared_ptr<const Keyframe>> kfs;
  for (int id = 0; id < 16; id += 2) kfs.push_back(GtKeyframe(scene, id, d, o, id));
  const UpdateResult u = UpdateMesh(PriorInObjectFrame(d), kfs, o);
  ASSERT_TRUE(u.ok());
  const GateOptions go;
  const GateResult same = GateUpdate(u.mesh, u.mesh, kfs, go);
  EXPECT_TRUE(same.accepted);
  EXPECT_GT(same.current, 0.9) << "the update explains its own keyframes";
  EXPECT_EQ(same.current, same.candidate);
  // Cut the top: drop triangles whose vertices lie in the highest 15 % along
  // the camera's up direction (object frame).
  const Eigen::Vector3d up = -(d.cam_from_obj.linear().transpose() * Eigen::Vector3d::UnitY());
  double lo = 1e9, hi = -1e9;
  for (const auto& v : u.mesh.vertices_) lo = std::min(lo, v.dot(up)), hi = std::max(hi, v.dot(up));
  Mesh open = u.mesh;
  open.triangles_.clear();
  for (const auto& t : u.mesh.triangles_) {
    bool top = false;
    for (int k = 0; k < 3; ++k) top |= u.mesh.vertices_[t[k]].dot(up) > hi - 0.15 * (hi - lo);
    if (!top) open.triangles_.push_back(t);
  }
  ASSERT_LT(open.triangles_.size(), u.mesh.triangles_.size());
  const GateResult cut = GateUpdate(u.mesh, open, kfs, go);
  std::cout << "[ measured ] explained: update " << cut.current << ", without its top " << cut.candidate << "\n";
  EXPECT_FALSE(cut.accepted);
  GateOptions off;
  off.enabled = false;
  EXPECT_TRUE(GateUpdate(u.mesh, open, kfs, off).accepted);
}

TEST(MeshUpdate, NoPointsIsAStatus) {
  PointCloud prior;
  prior.points_ = {Eigen::Vector3d::Zero()};
  prior.normals_ = {Eigen::Vector3d::UnitZ()};
  const UpdateResult u = UpdateMesh(prior, {}, UpdateOptions());
  EXPECT_FALSE(u.ok());
  EXPECT_EQ(u.status, UpdateStatus::kNoMeasuredPoints);
  EXPECT_STREQ(ToString(u.status), "no_measured_points");
  UpdateOptions bad;
  bad.max_points = 5;
  test::ExpectInputErrorContaining([&] { bad.Check(); }, {"update", "max_points"});
}

}  // namespace
}  // namespace hippo
