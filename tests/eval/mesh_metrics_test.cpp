// Tests for the reconstruction metrics and the area-uniform sampler of DESIGN.md §4. Suite names
// contain "Metric" / "Chamfer" / "Sampl" so `--gtest_filter='*Metric*:*Chamfer*:*Sampl*'` selects
// them.
#include "hippo/eval/mesh_metrics.h"

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <open3d/core/Tensor.h>
#include <open3d/t/geometry/RaycastingScene.h>
#include <open3d/t/geometry/TriangleMesh.h>

#include "hippo/geometry/surface_sampling.h"
#include "hippo/util/error.h"

namespace hippo {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

bool Contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// A non-convex, irregularly tessellated closed surface: a sphere with random vertex radii.
Mesh BumpySphere(double radius, int resolution, uint32_t seed, double amplitude) {
  auto m = Mesh::CreateSphere(radius, resolution);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(1.0 - amplitude, 1.0 + amplitude);
  for (auto& v : m->vertices_) v *= u(rng);
  return *m;
}

// Unsigned distance of each point to the mesh surface (Open3D RaycastingScene, float32).
std::vector<float> DistanceToMesh(const Mesh& mesh, const std::vector<Vector3d>& pts) {
  namespace core = open3d::core;
  open3d::t::geometry::RaycastingScene scene;
  scene.AddTriangles(open3d::t::geometry::TriangleMesh::FromLegacy(mesh));
  std::vector<float> flat;
  for (const auto& p : pts) {
    for (int c = 0; c < 3; ++c) flat.push_back(static_cast<float>(p[c]));
  }
  const core::Tensor q(flat, {static_cast<int64_t>(pts.size()), 3}, core::Float32);
  return scene.ComputeDistance(q).ToFlatVector<float>();
}

TEST(SurfaceSamplingTest, PointsLieOnTheSurface) {
  const Mesh bumpy = BumpySphere(0.1, 20, 11, 0.3);
  const auto pts = SampleSurfaceUniform(bumpy, 5000, 1);
  ASSERT_EQ(pts.size(), 5000u);
  const auto d = DistanceToMesh(bumpy, pts);
  for (size_t i = 0; i < d.size(); ++i) ASSERT_LT(d[i], 1e-6f) << "sample " << i;

  // Control: pushing the samples 1 mm outwards is detected, so the check above can fail.
  std::vector<Vector3d> off = pts;
  for (auto& p : off) p *= 1.0 + 0.001 / p.norm();
  const auto d_off = DistanceToMesh(bumpy, off);
  int far = 0;
  for (float x : d_off) far += x > 1e-4f;
  EXPECT_GT(far, 4000);
}

TEST(SurfaceSamplingTest, DeterministicPerSeed) {
  const Mesh bumpy = BumpySphere(0.1, 20, 12, 0.2);
  const auto a = SampleSurfaceUniform(bumpy, 1000, 42);
  EXPECT_EQ(a, SampleSurfaceUniform(bumpy, 1000, 42));
  EXPECT_NE(a, SampleSurfaceUniform(bumpy, 1000, 43));
  EXPECT_TRUE(SampleSurfaceUniform(bumpy, 0, 42).empty());
}

TEST(SurfaceSamplingTest, UniformByArea) {
  // Two disjoint triangles with areas 1/2 and 3/2 (plus a zero-area one that must never be hit):
  // a quarter of the samples should fall on the first. Binomial sd = sqrt(.25*.75/40000) = 0.002.
  Mesh m;
  m.vertices_ = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0},   // area 1/2, z = 0
                 {0, 0, 1}, {3, 0, 1}, {0, 1, 1},   // area 3/2, z = 1
                 {0, 0, 2}, {1, 0, 2}, {2, 0, 2}};  // collinear, z = 2
  m.triangles_ = {{0, 1, 2}, {6, 7, 8}, {3, 4, 5}};
  const auto pts = SampleSurfaceUniform(m, 40000, 3);
  int on_first = 0, on_degenerate = 0;
  double mean_x_first = 0;
  for (const auto& p : pts) {
    if (p.z() == 0.0) {
      ++on_first;
      mean_x_first += p.x();
    }
    on_degenerate += p.z() == 2.0;
  }
  EXPECT_NEAR(on_first / 40000.0, 0.25, 0.01);
  EXPECT_EQ(on_degenerate, 0);
  // Within a triangle the density is uniform: the mean is the centroid (x = 1/3), which the
  // naive (non-sqrt) barycentric draw would miss (it over-weights vertex 0, mean x = 1/4).
  EXPECT_NEAR(mean_x_first / on_first, 1.0 / 3.0, 0.01);
}

TEST(SurfaceSamplingTest, DegenerateMeshesThrow) {
  try {
    SampleSurfaceUniform(Mesh(), 10, 0);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(Contains(e.what(), "mesh: ")) << e.what();
    EXPECT_TRUE(Contains(e.what(), "no vertices")) << e.what();
  }
  Mesh no_faces;
  no_faces.vertices_ = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THROW(SampleSurfaceUniform(no_faces, 10, 0), InputError);
  Mesh flat = no_faces;
  flat.vertices_[2] = {2, 0, 0};  // collinear -> zero area
  flat.triangles_ = {{0, 1, 2}};
  EXPECT_THROW(SampleSurfaceUniform(flat, 10, 0), InputError);
  Mesh bad_index = no_faces;
  bad_index.triangles_ = {{0, 1, 3}};
  EXPECT_THROW(SampleSurfaceUniform(bad_index, 10, 0), InputError);
  EXPECT_THROW(SampleSurfaceUniform(*Mesh::CreateBox(), -1, 0), InputError);
}

TEST(ChamferTest, SphereAgainstScaledSphereMatchesAnalyticValue) {
  // GT sphere radius r, prediction radius 1.1 r, same centre. After normalising by the GT
  // bounding sphere (centre 0, radius r) the surfaces are the spheres of radius 1 and 1.1, whose
  // nearest-point distance is 0.1 in both directions: CD = 0.1^2 + 0.1^2 = 0.02, x 10^3 = 20.
  // Sampling adds a small positive bias (the nearest sample is not exactly radial, ~1 %).
  const double r = 0.1;
  auto gt = Mesh::CreateSphere(r, 100);
  auto pred = Mesh::CreateSphere(1.1 * r, 100);
  const MeshMetrics m = CompareMeshes(*pred, *gt);
  EXPECT_NEAR(m.chamfer_x1e3, 20.0, 1.0);  // 5 %
  EXPECT_GT(m.chamfer_x1e3, 19.9);         // bias can only be positive (up to faceting)
  EXPECT_NEAR(m.mean_sym_dist_m, 0.010, 0.0005);  // 0.1 r = 10 mm
  EXPECT_LT(m.fscore, 0.01);                   // nothing within 5 mm of a 10 mm gap

  // The normalisation makes the CD scale-invariant: the same shapes 3x larger give the same CD.
  auto gt3 = Mesh::CreateSphere(3 * r, 100);
  auto pred3 = Mesh::CreateSphere(3.3 * r, 100);
  EXPECT_NEAR(CompareMeshes(*pred3, *gt3).chamfer_x1e3, m.chamfer_x1e3, 0.2);
}

TEST(ChamferTest, IdenticalMeshesGiveNearZeroAndFullFscore) {
  // Independent 30k-sample sets on the same r = 5 cm sphere: the residual is the sampling floor,
  // E[nearest^2] ~ 1 / (pi * density) = 4 / 30000 per direction in normalised units, i.e.
  // CD x 10^3 ~ 0.27; bound it at 5 % of the 10 % scale error above.
  auto gt = Mesh::CreateSphere(0.05, 100);
  const MeshMetrics m = CompareMeshes(*gt, *gt);
  EXPECT_GT(m.chamfer_x1e3, 0.0);  // samples really are independent
  EXPECT_LT(m.chamfer_x1e3, 1.0);
  EXPECT_LT(m.mean_sym_dist_m, 0.001);
  EXPECT_EQ(m.precision, 1.0);
  EXPECT_EQ(m.recall, 1.0);
  EXPECT_EQ(m.fscore, 1.0);
}

TEST(MeshMetricsTest, MatchesOpen3dPointCloudDistance) {
  // Differential test: the same samples (seeds as documented in MeshMetricsOptions) through
  // Open3D's PointCloud::ComputePointCloudDistance give the same nearest distances.
  const Mesh gt = BumpySphere(0.05, 30, 21, 0.1);
  const Mesh pred = BumpySphere(0.05, 25, 22, 0.15);
  MeshMetricsOptions opt;
  opt.n_samples = 8000;
  opt.seed = 9;
  const MeshMetrics m = CompareMeshes(pred, gt, opt);

  PointCloud pc_gt(SampleSurfaceUniform(gt, opt.n_samples, opt.seed));
  PointCloud pc_pred(SampleSurfaceUniform(pred, opt.n_samples, opt.seed + 1));
  const std::vector<double> d_pred = pc_pred.ComputePointCloudDistance(pc_gt);
  const std::vector<double> d_gt = pc_gt.ComputePointCloudDistance(pc_pred);
  const BoundingSphere s = GtBoundingSphere(gt);
  auto mean = [](const std::vector<double>& d, double scale, int power) {
    double sum = 0;
    for (double x : d) sum += std::pow(x * scale, power);
    return sum / d.size();
  };
  auto within = [&](const std::vector<double>& d) {
    double c = 0;
    for (double x : d) c += x < opt.fscore_threshold_m;
    return c / d.size();
  };
  const double mean_pred_m = mean(d_pred, 1.0, 1), mean_gt_m = mean(d_gt, 1.0, 1);
  EXPECT_NEAR(m.mean_sym_dist_m, 0.5 * (mean_pred_m + mean_gt_m), 1e-9);
  EXPECT_NEAR(m.chamfer_x1e3,
              1e3 * (mean(d_pred, 1.0 / s.radius, 2) + mean(d_gt, 1.0 / s.radius, 2)), 1e-9);
  EXPECT_DOUBLE_EQ(m.precision, within(d_pred));
  EXPECT_DOUBLE_EQ(m.recall, within(d_gt));
  EXPECT_GT(m.precision, 0.05);  // the threshold cuts inside the distribution, not at its ends
  EXPECT_LT(m.precision, 0.95);
  EXPECT_NEAR(m.fscore, 2 * m.precision * m.recall / (m.precision + m.recall), 1e-15);

  // The two directions differ, so swapping them in the implementation would fail the above.
  EXPECT_NE(within(d_pred), within(d_gt));
}

TEST(MeshMetricsTest, BoundingSphereIsAabbCentreAndMaxVertexDistance) {
  Mesh m;
  m.vertices_ = {{0, 0, 0}, {2, 0, 0}, {0, 4, 0}, {0, 0, 6}};
  m.triangles_ = {{0, 1, 2}, {0, 2, 3}};
  const BoundingSphere s = GtBoundingSphere(m);
  EXPECT_TRUE(s.centre.isApprox(Vector3d(1, 2, 3)));
  EXPECT_NEAR(s.radius, std::sqrt(1.0 + 4.0 + 9.0), 1e-12);  // every vertex is a box corner
}

TEST(MeshMetricsTest, PredictionIsBroughtToGtFrameByFrameZeroPoses) {
  // The tracker's model frame differs from GT's by X (p_pred = X p_gt); both see the object at
  // the same place in camera 0, so pred_0 = gt_0 X^-1 and gt_from_pred = gt_0^-1 pred_0 = X^-1.
  const Mesh gt = BumpySphere(0.05, 30, 31, 0.1);
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Vector3d(1, -1, 2).normalized()).toRotationMatrix();
  X.translation() = Vector3d(0.2, -0.1, 0.05);
  const Mesh pred = TransformedCopy(gt, X);
  Isometry3d gt0 = Isometry3d::Identity();
  gt0.linear() = Eigen::AngleAxisd(-1.2, Vector3d::UnitY()).toRotationMatrix();
  gt0.translation() = Vector3d(0.0, 0.05, 0.6);
  const Isometry3d pred0 = gt0 * X.inverse();

  const Isometry3d gt_from_pred = GtFromPred(gt0, pred0);
  EXPECT_TRUE(gt_from_pred.isApprox(X.inverse(), 1e-12));
  const Mesh back = TransformedCopy(pred, gt_from_pred);
  ASSERT_EQ(back.vertices_.size(), gt.vertices_.size());
  for (size_t i = 0; i < gt.vertices_.size(); ++i) {
    ASSERT_LT((back.vertices_[i] - gt.vertices_[i]).norm(), 1e-12) << "vertex " << i;
  }
  EXPECT_LT(CompareMeshes(back, gt).chamfer_x1e3, 1.0);
  EXPECT_GT(CompareMeshes(pred, gt).chamfer_x1e3, 100.0);  // untransformed: far off
}

TEST(MeshMetricsTest, BadInputThrows) {
  auto sphere = Mesh::CreateSphere(0.05, 20);
  try {
    CompareMeshes(*sphere, Mesh());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(Contains(e.what(), "GT mesh is empty")) << e.what();
  }
  try {
    CompareMeshes(Mesh(), *sphere);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(Contains(e.what(), "predicted mesh is empty")) << e.what();
  }
  MeshMetricsOptions opt;
  opt.n_samples = 0;
  EXPECT_THROW(CompareMeshes(*sphere, *sphere, opt), InputError);
  opt = MeshMetricsOptions();
  opt.fscore_threshold_m = -1;
  EXPECT_THROW(opt.Check(), InputError);
  Mesh point;  // all vertices coincide: no bounding sphere to normalise by
  point.vertices_ = {{1, 1, 1}, {1, 1, 1}};
  EXPECT_THROW(GtBoundingSphere(point), InputError);
}

}  // namespace
}  // namespace hippo
