// Tests of synth's single-view grid (trajectory `views`) and the lying pose (`pose = side`)
// used by bench/dreamer_sweep.sh (issue 19): one frame per (elevation, azimuth) in the
// documented order with the camera exactly there, and the GT poses right for an object
// lying on its broadest side (the table, read back from the depth, is then parallel to
// the model's up axis and touches the model's lowest side). Suite: SynthViewsTest.
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "../test_data.h"
#include "hippo/io/scene.h"
#include "hippo/synth/procedural.h"
#include "hippo/synth/synth.h"
#include "hippo/synth/trajectory.h"
#include "hippo/util/error.h"
#include "synth_test_util.h"

namespace hippo {
namespace {

namespace fs = std::filesystem;
using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kDeg = M_PI / 180.0;

SynthOptions ViewsOptions(int azimuths, std::vector<double> elevations, const std::string& pose) {
  SynthOptions o;
  o.trajectory.kind = TrajectoryKind::kViews;
  o.trajectory.view_azimuths = azimuths;
  o.trajectory.view_elevations_deg = std::move(elevations);
  o.pose = pose;
  o.width = 160, o.height = 120;
  return o;
}

// The camera's azimuth [0, 360) and elevation of a GT pose, seen from the target in the
// world frame (table z = 0).
void CameraAngles(const Isometry3d& cam_from_model, const Isometry3d& world_from_model,
                  const Vector3d& target_world, double* az, double* el, double* dist) {
  const Vector3d c = world_from_model * cam_from_model.inverse().translation() - target_world;
  *az = std::atan2(c.y(), c.x()) / kDeg;
  if (*az < -1e-9) *az += 360;
  *el = std::asin(c.z() / c.norm()) / kDeg;
  *dist = c.norm();
}

TEST(SynthViewsTest, OneFramePerElevationAndAzimuthInOrder) {
  const Mesh model = MakeDemoObject(4);
  for (const std::string pose : {"upright", "side"}) {
    const SynthOptions o = ViewsOptions(12, {15, 35, 60}, pose);
    const fs::path dir = test::TempDir("synth_views") / "scene";
    const SynthResult res = SynthesizeScene(model, o, dir);
    EXPECT_EQ(res.num_frames, 36) << pose;
    EXPECT_EQ(o.trajectory.NumFrames(), 36);
    const Scene scene = Scene::Open(dir);
    ASSERT_EQ(scene.ImageIds().size(), 36u) << pose;
    const Isometry3d world_from_model = WorldFromModel(model, o);
    const Vector3d target = world_from_model * (0.5 * (model.GetMinBound() + model.GetMaxBound()));
    double dist0 = -1;
    for (int k = 0; k < 36; ++k) {
      double az, el, dist, want_az, want_el;
      CameraAngles(scene.gt().at(k).at(0).cam_from_model, world_from_model, target, &az, &el, &dist);
      ViewAngles(o.trajectory, k, &want_az, &want_el);
      EXPECT_NEAR(want_az, 30.0 * (k % 12), 1e-9) << "frame " << k;
      EXPECT_NEAR(want_el, (k < 12 ? 15.0 : k < 24 ? 35.0 : 60.0), 1e-9) << "frame " << k;
      EXPECT_NEAR(std::remainder(az - want_az, 360.0), 0, 1e-6) << pose << " frame " << k;
      EXPECT_NEAR(el, want_el, 1e-6) << pose << " frame " << k;
      if (dist0 < 0) dist0 = dist;
      EXPECT_NEAR(dist, dist0, 1e-9) << "every view at the same distance, frame " << k;
      // The object is in view and whole (the camera looks at its centre).
      const auto& info = scene.gt_info().at(k).at(0);
      EXPECT_GT(info.px_count_visib, 200) << pose << " frame " << k;
      EXPECT_GT(info.bbox_obj[0], 0) << pose << " frame " << k;
      EXPECT_GT(info.bbox_obj[1], 0) << pose << " frame " << k;
      EXPECT_LT(info.bbox_obj[0] + info.bbox_obj[2], 160) << pose << " frame " << k;
      EXPECT_LT(info.bbox_obj[1] + info.bbox_obj[3], 120) << pose << " frame " << k;
    }
    fs::remove_all(dir.parent_path());
  }
}

// The demo object is 80 (x) × 60 (y) × 140 (z) mm, z up. Lying on its broadest side it
// turns about x (the longer horizontal axis): model +y points up, the table touches
// y = min. Swapped (60 × 80 in x, y), it turns about y: model +x points down, the table
// touches x = max. Read back from the rendered depth through the GT poses.
TEST(SynthViewsTest, SidePoseLaysTheUpAxisHorizontalOnTheBroadestSide) {
  const Mesh base = MakeDemoObject(4);
  for (const bool swapped : {false, true}) {
    Mesh m = base;
    const Eigen::Matrix3d Q = Eigen::AngleAxisd(swapped ? M_PI / 2 : 0, Vector3d::UnitZ()).toRotationMatrix();
    for (auto& p : m.vertices_) p = Q * p;
    for (auto& n : m.vertex_normals_) n = Q * n;
    // The model axis pointing down onto the table and the table's offset along it.
    const Vector3d down = swapped ? Vector3d(Vector3d::UnitX()) : Vector3d(-Vector3d::UnitY());
    double lowest = -1e9;
    for (const auto& p : m.vertices_) lowest = std::max(lowest, down.dot(p));
    const SynthOptions o = ViewsOptions(4, {30, 60}, "side");
    const fs::path dir = test::TempDir("synth_side") / "scene";
    SynthesizeScene(m, o, dir);
    const Scene scene = Scene::Open(dir);
    std::vector<Vector3d> obj, plane;
    for (int k : scene.ImageIds()) {
      const RgbdFrame f = scene.LoadFrame(k);
      const MaskImage visib = scene.LoadMask(k, 0);
      const Isometry3d model_from_cam = scene.gt().at(k)[0].cam_from_model.inverse();
      EXPECT_LT(down.dot(model_from_cam.translation()), lowest - 0.1) << "camera above the table";
      for (int v = 0; v < f.depth.height; ++v)
        for (int u = 0; u < f.depth.width; ++u)
          if (const float d = f.depth.at(u, v); d > 0)
            (visib.at(u, v) ? obj : plane).push_back(model_from_cam * f.camera.Backproject(u, v, d));
    }
    ASSERT_GT(obj.size(), 500u);
    ASSERT_GT(plane.size(), 1000u);
    EXPECT_LT(test::Median(test::DistanceToSurface(m, obj)), 2e-4) << "GT pose puts the depth on the model";
    // The table's normal from its points: perpendicular to the model's up axis (z), along `down`.
    Vector3d c = Vector3d::Zero();
    for (const auto& p : plane) c += p / double(plane.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : plane) cov += (p - c) * (p - c).transpose();
    const Vector3d normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
    EXPECT_LT(std::abs(normal.z()), 1e-3) << "swapped " << swapped << ": the up axis is not horizontal";
    EXPECT_GT(std::abs(normal.dot(down)), 1 - 1e-6) << "swapped " << swapped << ": not on its broadest side";
    std::vector<double> off;
    for (const auto& p : plane) off.push_back(std::abs(down.dot(p) - lowest));
    EXPECT_LT(test::Quantile(off, 1.0), 1e-3) << "swapped " << swapped << ": table not touching the model";
    fs::remove_all(dir.parent_path());
  }
}

TEST(SynthViewsTest, BadViewOptionsThrow) {
  auto expect_bad = [](auto mutate, const char* what) {
    SynthOptions o = ViewsOptions(12, {15, 35, 60}, "upright");
    EXPECT_NO_THROW(o.Check());
    mutate(o);
    EXPECT_THROW(o.Check(), InputError) << what;
  };
  expect_bad([](SynthOptions& o) { o.trajectory.view_azimuths = 0; }, "zero azimuths");
  expect_bad([](SynthOptions& o) { o.trajectory.view_elevations_deg.clear(); }, "no elevations");
  expect_bad([](SynthOptions& o) { o.trajectory.view_elevations_deg = {15, 90}; }, "elevation at the pole");
  expect_bad([](SynthOptions& o) { o.trajectory.view_elevations_deg = {NAN}; }, "NaN elevation");
  expect_bad([](SynthOptions& o) { o.pose = "lying"; }, "unknown pose");
  EXPECT_EQ(TrajectoryKindFromString("views"), TrajectoryKind::kViews);
  TrajectoryOptions t;
  t.kind = TrajectoryKind::kViews;
  double az, el;
  EXPECT_THROW(ViewAngles(t, 36, &az, &el), InputError);
  t.kind = TrajectoryKind::kOrbit;
  EXPECT_THROW(ViewAngles(t, 0, &az, &el), InputError);
}

}  // namespace
}  // namespace hippo
