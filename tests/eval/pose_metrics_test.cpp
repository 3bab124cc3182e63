// Tests for the pose-error protocols of DESIGN.md §4 (ADD, ADD-S, VOCap AUC, first-frame
// alignment). Suite names contain "Metric" / "Auc" so `--gtest_filter='*Metric*:*Auc*'` selects
// them.
#include "hippo/eval/pose_metrics.h"
#include "hippo/geometry/rotation.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hippo/util/error.h"

namespace hippo {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

Isometry3d RandomPose(std::mt19937& rng, double max_translation) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(-max_translation, max_translation);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  Isometry3d T = Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = Vector3d(u(rng), u(rng), u(rng));
  return T;
}

// A typical object pose: ~0.5 m in front of the camera.
Isometry3d CameraPose(std::mt19937& rng) {
  Isometry3d T = RandomPose(rng, 0.1);
  T.translation().z() += 0.5;
  return T;
}

std::vector<Vector3d> BoxModelPoints() {
  auto box = Mesh::CreateBox(0.10, 0.05, 0.20);  // 8 vertices -> surface samples
  return ModelPointsForMetrics(*box);
}

bool Contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

TEST(PoseMetricsTest, IdentityPosesGiveZeroErrorsAndFullAuc) {
  const PoseErrorModel model(BoxModelPoints());
  std::mt19937 rng(1);
  std::vector<double> add, adds;
  for (int k = 0; k < 20; ++k) {
    const Isometry3d gt = CameraPose(rng);
    add.push_back(model.Add(gt, gt));
    adds.push_back(model.Adds(gt, gt));
    EXPECT_EQ(add.back(), 0.0);
    EXPECT_LT(adds.back(), 1e-12);
  }
  EXPECT_NEAR(VocAuc(add, add.size()), 100.0, 1e-9);
  EXPECT_NEAR(VocAuc(adds, adds.size()), 100.0, 1e-9);
}

TEST(PoseMetricsTest, ConstantFiveCentimetreOffsetGivesFiftyMillimetres) {
  const PoseErrorModel model(BoxModelPoints());
  std::mt19937 rng(2);
  Isometry3d offset = Isometry3d::Identity();
  offset.translation() = Vector3d(0.03, 0.0, 0.04);  // |t| = 5 cm, in the camera frame
  const size_t n = 16;
  std::vector<double> add;
  for (size_t k = 0; k < n; ++k) {
    const Isometry3d gt = CameraPose(rng);
    add.push_back(model.Add(offset * gt, gt));
    EXPECT_NEAR(add.back() * 1000.0, 50.0, 1e-9);
  }
  // VOCap quirk (DESIGN.md §4): n equal 5 cm errors give 50 + 50/n, not 50.
  EXPECT_NEAR(VocAuc(add, n), 50.0 + 50.0 / n, 1e-9);
  EXPECT_NEAR(VocAuc(std::vector<double>(1000, 0.05), 1000), 50.0, 0.1);
}

TEST(PoseMetricsTest, HandComputedTwoPoints) {
  // Points p1 = (1,0,0), p2 = (0,2,0); GT = translation by (0,0,1); prediction additionally
  // rotates by 90 degrees about z, mapping p1 -> (0,1,0) and p2 -> (-2,0,0).
  //   ADD   = (|(0,1,0)-(1,0,0)| + |(-2,0,0)-(0,2,0)|) / 2 = (sqrt2 + 2 sqrt2) / 2
  //   ADD-S = (min(sqrt2, 3) + min(1, sqrt8)) / 2 = (sqrt2 + 1) / 2
  const PoseErrorModel model({Vector3d(1, 0, 0), Vector3d(0, 2, 0)});
  Isometry3d gt = Isometry3d::Identity();
  gt.translation() = Vector3d(0, 0, 1);
  const Isometry3d est = gt * Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ());
  EXPECT_NEAR(model.Add(est, gt), 1.5 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(model.Adds(est, gt), 0.5 * (std::sqrt(2.0) + 1.0), 1e-12);
}

TEST(PoseMetricsTest, AddsNeverExceedsAddOnRandomPoses) {
  // ADD-S <= ADD because the corresponding point itself is a candidate for the nearest one.
  auto mesh = Mesh::CreateBox(0.10, 0.05, 0.20);
  mesh->Translate(Vector3d(-0.05, -0.02, -0.1));  // off-centre, so rotations matter
  const PoseErrorModel model(ModelPointsForMetrics(*mesh, 5000, 4000, 7));
  std::mt19937 rng(3);
  int strictly_smaller = 0;
  for (int k = 0; k < 200; ++k) {
    const Isometry3d gt = CameraPose(rng);
    // Mix of small and large perturbations.
    const double scale = (k % 2 == 0) ? 0.01 : 0.2;
    std::normal_distribution<double> g(0.0, scale);
    Isometry3d delta = Isometry3d::Identity();
    delta.linear() = Eigen::AngleAxisd(g(rng) * 10, Vector3d(g(rng), g(rng), g(rng)).normalized())
                         .toRotationMatrix();
    delta.translation() = Vector3d(g(rng), g(rng), g(rng));
    const Isometry3d est = delta * gt;
    const double add = model.Add(est, gt);
    const double adds = model.Adds(est, gt);
    ASSERT_LE(adds, add + 1e-12) << "pose " << k;
    ASSERT_GE(adds, 0.0);
    if (adds < add - 1e-6) ++strictly_smaller;
  }
  EXPECT_GT(strictly_smaller, 100);  // the inequality is not trivially an equality
}

TEST(PoseMetricsTest, RotationErrorIsTheTurnBetweenTwoPosesOnEitherSide) {
  std::mt19937 rng(11);
  for (int k = 0; k < 50; ++k) {
    const Isometry3d gt = CameraPose(rng);
    const double deg = 3.6 * k;  // 0 .. 176.4
    std::normal_distribution<double> g(0.0, 1.0);
    const Eigen::AngleAxisd turn(deg * M_PI / 180, Vector3d(g(rng), g(rng), g(rng)).normalized());
    Isometry3d in_cam = gt, in_model = gt;
    in_cam.linear() = turn.toRotationMatrix() * gt.linear();    // turned in the camera frame
    in_model.linear() = gt.linear() * turn.toRotationMatrix();  // turned in the model frame
    in_cam.translation() += Vector3d(0.1, 0, 0);                // translation plays no part
    EXPECT_NEAR(RotationErrorDeg(in_cam, gt), deg, 1e-6) << k;
    EXPECT_NEAR(RotationErrorDeg(gt, in_cam), deg, 1e-6) << k;
    EXPECT_NEAR(RotationErrorDeg(in_model, gt), deg, 1e-6) << k;
    EXPECT_NEAR(RotationErrorDeg(gt.linear(), in_model.linear()), deg, 1e-6) << k;
  }
}

TEST(PoseMetricsTest, AddsIsZeroForSphereRotatedAboutItsCentre) {
  // CreateSphere puts 2*resolution vertices on each latitude ring at azimuth steps of
  // pi/resolution, so a rotation about z by a multiple of that step maps the vertex set onto
  // itself: ADD-S is exactly ~0 while ADD is large.
  const int resolution = 20;
  auto sphere = Mesh::CreateSphere(0.05, resolution);
  const PoseErrorModel model(sphere->vertices_);
  Isometry3d gt = Isometry3d::Identity();
  gt.translation() = Vector3d(0.1, -0.05, 0.6);
  const Isometry3d est = gt * Eigen::AngleAxisd(7 * M_PI / resolution, Vector3d::UnitZ());
  EXPECT_LT(model.Adds(est, gt), 1e-9);
  EXPECT_GT(model.Add(est, gt), 0.03);

  // With area-uniform samples and an arbitrary rotation about the centre, ADD-S is bounded by the
  // sample spacing (~1 mm for 20k samples on a 5 cm sphere) while ADD stays large.
  const PoseErrorModel sampled(ModelPointsForMetrics(*sphere));
  ASSERT_EQ(sampled.points().size(), 20000u);
  const Isometry3d est2 = gt * Eigen::AngleAxisd(1.0, Vector3d(1, 2, 3).normalized());
  EXPECT_LT(sampled.Adds(est2, gt), 0.002);
  EXPECT_GT(sampled.Add(est2, gt), 0.02);
}

TEST(PoseMetricsTest, ModelPointsAreVerticesOrSurfaceSamples) {
  auto dense = Mesh::CreateSphere(0.05, 60);  // 2 + 59 * 120 = 7082 vertices >= 5000
  const auto pts = ModelPointsForMetrics(*dense);
  ASSERT_EQ(pts.size(), dense->vertices_.size());
  EXPECT_EQ(pts[123], dense->vertices_[123]);

  auto box = Mesh::CreateBox(1, 1, 1);  // 8 vertices -> samples
  const auto samples = ModelPointsForMetrics(*box, 5000, 20000, 4);
  EXPECT_EQ(samples.size(), 20000u);
  EXPECT_EQ(samples, ModelPointsForMetrics(*box, 5000, 20000, 4));  // deterministic per seed
}

TEST(PoseMetricsTest, EmptyInputThrows) {
  const Mesh empty;
  try {
    ModelPointsForMetrics(empty);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(Contains(e.what(), "empty")) << e.what();
  }
  EXPECT_THROW(PoseErrorModel(std::vector<Vector3d>{}), InputError);
  EXPECT_THROW(PoseErrorModel({Vector3d(0, std::nan(""), 0)}), InputError);
  Mesh points_only;  // too few vertices to use directly, and no triangles to sample
  points_only.vertices_ = {Vector3d(0, 0, 0), Vector3d(1, 0, 0)};
  EXPECT_THROW(ModelPointsForMetrics(points_only), InputError);
}

TEST(VocAucTest, MissingFramesCountAsInfinite) {
  // Perfect poses for half the frames, no result for the rest: half the AUC.
  EXPECT_NEAR(VocAuc(std::vector<double>(50, 0.0), 100), 50.0, 1e-9);
  EXPECT_NEAR(VocAuc(std::vector<double>(50, 0.0), 50), 100.0, 1e-9);
  EXPECT_NEAR(VocAuc({}, 10), 0.0, 1e-12);
}

TEST(VocAucTest, ErrorsAboveThresholdAndNonFiniteContributeNothing) {
  const double inf = std::numeric_limits<double>::infinity();
  // mrec = [0, 0, .02, .1], mpre = [0, .25, .5, .5] -> (.02 * .5 + .08 * .5) / .1 = 50 %.
  const double expected = VocAuc({0.0, 0.02}, 4);
  EXPECT_NEAR(expected, 50.0, 1e-9);
  EXPECT_NEAR(VocAuc({0.0, 0.02, 0.1000001, 5.0}, 4), expected, 1e-12);
  EXPECT_NEAR(VocAuc({0.0, inf, 0.02, std::nan("")}, 4), expected, 1e-12);
  EXPECT_NEAR(VocAuc({0.2, 0.3}, 2), 0.0, 1e-12);
  // Only "> max" becomes infinite. An error exactly at the threshold is kept and, by the
  // right-end-accuracy quirk, a single frame at exactly 10 cm scores 100 % while 10 cm + 1e-7
  // scores 0 (faithful to VOCap.m).
  EXPECT_NEAR(VocAuc({0.1}, 1), 100.0, 1e-9);
  EXPECT_NEAR(VocAuc({0.1 + 1e-7}, 1), 0.0, 1e-12);
}

TEST(VocAucTest, HandComputedTwoErrors) {
  // errors 2 cm and 6 cm, n = 2: mrec = [0, .02, .06, .1], mpre = [0, .5, 1, 1]
  // AUC = (.02 * .5 + .04 * 1 + .04 * 1) / .1 = 90 %.
  EXPECT_NEAR(VocAuc({0.06, 0.02}, 2), 90.0, 1e-9);
  // Other threshold: errors 1 and 3 cm, max 4 cm, n = 4:
  // mrec = [0, .01, .03, .04], mpre = [0, .25, .5, .5] -> (.0025 + .01 + .005) / .04 = 43.75 %.
  EXPECT_NEAR(VocAuc({0.01, 0.03}, 4, 0.04), 43.75, 1e-9);
}

TEST(VocAucTest, ApproachesAreaUnderEmpiricalCurveForManyErrors) {
  // Errors uniform on [0, 10 cm]: the accuracy curve is the diagonal, area 50 %.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 0.1);
  std::vector<double> e(20000);
  for (auto& x : e) x = u(rng);
  EXPECT_NEAR(VocAuc(e, e.size()), 50.0, 1.0);
}

TEST(VocAucTest, RejectsBadInput) {
  try {
    VocAuc({0.0, 0.0, 0.0}, 2);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(Contains(e.what(), "n_frames")) << e.what();
  }
  EXPECT_THROW(VocAuc({}, 0), InputError);
  EXPECT_THROW(VocAuc({-0.01}, 1), InputError);
  EXPECT_THROW(VocAuc({0.01}, 1, 0.0), InputError);
}

TEST(PoseMetricsAlignTest, FirstFrameMatchesGtAfterAlignment) {
  std::mt19937 rng(6);
  std::vector<Isometry3d> pred;
  for (int k = 0; k < 5; ++k) pred.push_back(RandomPose(rng, 1.0));
  const Isometry3d gt0 = CameraPose(rng);
  const auto aligned = AlignToFirstFrame(pred, gt0);
  ASSERT_EQ(aligned.size(), pred.size());
  EXPECT_TRUE(aligned[0].isApprox(gt0, 1e-12));
  // Alignment right-multiplies every pose by the same transform, so camera-frame relative
  // motion is unchanged: aligned_k * aligned_0^-1 == pred_k * pred_0^-1.
  EXPECT_TRUE((aligned[3] * aligned[0].inverse()).isApprox(pred[3] * pred[0].inverse(), 1e-12));
  EXPECT_TRUE(AlignToFirstFrame({}, gt0).empty());
}

TEST(PoseMetricsAlignTest, ConstantObjectFrameOffsetIsRemoved) {
  std::mt19937 rng(7);
  const Isometry3d X = RandomPose(rng, 0.3);  // tracker's arbitrary model frame
  std::vector<Isometry3d> gt, pred;
  for (int k = 0; k < 30; ++k) {
    gt.push_back(CameraPose(rng));
    pred.push_back(gt.back() * X);
  }
  const auto aligned = AlignToFirstFrame(pred, gt[0]);
  const PoseErrorModel model(BoxModelPoints());
  for (size_t k = 0; k < gt.size(); ++k) {
    EXPECT_TRUE(aligned[k].isApprox(gt[k], 1e-12)) << "frame " << k;
    EXPECT_LT(model.Add(aligned[k], gt[k]), 1e-12);
    EXPECT_GT(model.Add(pred[k], gt[k]), 1e-3);  // without alignment the offset shows
  }
}

}  // namespace
}  // namespace hippo
