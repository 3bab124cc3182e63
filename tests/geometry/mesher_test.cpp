// Meshing an oriented sphere cloud: both methods reproduce the sphere; the
// SDF mesh is closed and manifold.
#include "hippo/geometry/mesher.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hippo/eval/mesh_metrics.h"

namespace hippo {
namespace {

constexpr double kRadius = 0.05;

// Fibonacci sphere with outward normals and a colour gradient.
PointCloud SphereCloud(int n, const Eigen::Vector3d& c) {
  PointCloud cloud;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1 - z * z), phi = golden * i;
    const Eigen::Vector3d d(r * std::cos(phi), r * std::sin(phi), z);
    cloud.points_.push_back(c + kRadius * d);
    cloud.normals_.push_back(d);
    cloud.colors_.emplace_back(0.5 + 0.5 * d.x(), 0.5, 0.5 - 0.5 * d.z());
  }
  return cloud;
}

Mesh Reference(const Eigen::Vector3d& c) {
  auto s = Mesh::CreateSphere(kRadius, 60);
  s->Translate(c);
  return *s;
}

const Eigen::Vector3d kCentre(0.1, -0.05, 0.6);

TEST(MesherSphere, SdfIsAccurateAndClosed) {
  MeshingOptions o;
  ASSERT_EQ(o.method, MeshMethod::kSdf);
  const Mesh m = MeshFromPoints(SphereCloud(6000, kCentre), o);
  ASSERT_GT(m.triangles_.size(), 100u);
  const MeshMetrics mm = CompareMeshes(m, Reference(kCentre));
  std::cout << "[ measured ] sdf: CD x1e3 " << mm.chamfer_x1e3 << ", mean dist " << mm.mean_sym_dist_m * 1e3
            << " mm, " << m.triangles_.size() << " triangles\n";
  EXPECT_LT(mm.chamfer_x1e3, 1.0);
  EXPECT_TRUE(m.IsEdgeManifold(/*allow_boundary_edges=*/false));
  EXPECT_TRUE(m.IsVertexManifold());
  EXPECT_TRUE(m.HasVertexNormals());
  EXPECT_TRUE(m.HasVertexColors());
  // Outward normals: the vertex normals point away from the centre.
  int outward = 0;
  for (size_t i = 0; i < m.vertices_.size(); ++i) outward += m.vertex_normals_[i].dot(m.vertices_[i] - kCentre) > 0;
  EXPECT_GT(outward, 0.99 * m.vertices_.size());
}

TEST(MesherSphere, PoissonIsAccurate) {
  MeshingOptions o;
  o.method = MeshMethod::kPoisson;
  const Mesh m = MeshFromPoints(SphereCloud(6000, kCentre), o);
  ASSERT_GT(m.triangles_.size(), 100u);
  const MeshMetrics mm = CompareMeshes(m, Reference(kCentre));
  std::cout << "[ measured ] poisson: CD x1e3 " << mm.chamfer_x1e3 << ", mean dist " << mm.mean_sym_dist_m * 1e3
            << " mm, " << m.triangles_.size() << " triangles, edge-manifold(no boundary) "
            << m.IsEdgeManifold(false) << "\n";
  EXPECT_LT(mm.chamfer_x1e3, 1.0);
}

TEST(MesherSphere, TooFewPointsOrNoNormalsGivesEmptyMesh) {
  EXPECT_TRUE(MeshFromPoints(SphereCloud(9, kCentre)).triangles_.empty());
  PointCloud no_normals = SphereCloud(1000, kCentre);
  no_normals.normals_.clear();
  EXPECT_TRUE(MeshFromPoints(no_normals).triangles_.empty());
}

TEST(MesherSphere, EstimateNormalsAwayFromInsidePoint) {
  PointCloud c = SphereCloud(3000, kCentre);
  c.normals_.clear();
  EstimateNormals(&c, kCentre, /*toward_viewpoint=*/false);
  ASSERT_EQ(c.normals_.size(), c.points_.size());
  int good = 0;
  for (size_t i = 0; i < c.points_.size(); ++i)
    good += c.normals_[i].dot((c.points_[i] - kCentre).normalized()) > 0.95;
  EXPECT_GT(good, 0.99 * c.points_.size());
}

}  // namespace
}  // namespace hippo
