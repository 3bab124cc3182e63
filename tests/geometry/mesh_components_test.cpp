// Mesh clean-up shared by the hull prior and the mesher: small disconnected
// pieces go, the object stays whole.
#include <gtest/gtest.h>

#include "hippo/geometry/mesher.h"
#include "hippo/util/error.h"

namespace hippo {
namespace {

TEST(MeshComponents, SmallPiecesGoTheObjectStays) {
  Mesh m = *Mesh::CreateSphere(0.05, 20);  // the object
  const size_t object_triangles = m.triangles_.size();
  const double object_area = m.GetSurfaceArea();
  Mesh handle = *Mesh::CreateIcosahedron(0.01);  // a small real part: 20 faces
  handle.Translate(Eigen::Vector3d(0.1, 0, 0));
  Mesh speck = *Mesh::CreateTetrahedron(0.002);  // an island: 4 faces
  speck.Translate(Eigen::Vector3d(0, 0, 0.08));
  ASSERT_GT(handle.GetSurfaceArea(), 0.01 * object_area);  // above the threshold
  ASSERT_LT(speck.GetSurfaceArea(), 0.01 * object_area);   // below it
  m += handle;
  m += speck;
  Mesh only_largest = m;
  RemoveSmallComponents(&m, 0.01);
  EXPECT_EQ(m.triangles_.size(), object_triangles + 20);
  for (const auto& v : m.vertices_)
    EXPECT_LT(v.z(), 0.06) << "the speck above the sphere must be gone";
  for (const auto& t : m.triangles_)
    for (int k = 0; k < 3; ++k) EXPECT_LT(size_t(t[k]), m.vertices_.size());
  RemoveSmallComponents(&only_largest, 1.0);  // 1: the largest piece alone
  EXPECT_EQ(only_largest.triangles_.size(), object_triangles);
  Mesh untouched = *Mesh::CreateSphere(0.05, 20);
  untouched += speck;
  const size_t before = untouched.triangles_.size();
  RemoveSmallComponents(&untouched, 0.0);  // 0: keep everything
  EXPECT_EQ(untouched.triangles_.size(), before);
}

// With a support per vertex (the mesh update's "on measured surface"), a
// piece other than the largest stays only when enough of it is supported,
// whatever its area: a measured handle cut off the body stays, a large
// unsupported piece of the prior goes, and the largest piece always stays.
TEST(MeshComponents, UnsupportedPiecesGoSupportedOnesStay) {
  Mesh m = *Mesh::CreateSphere(0.05, 20);
  const size_t body_triangles = m.triangles_.size(), body_vertices = m.vertices_.size();
  Mesh handle = *Mesh::CreateIcosahedron(0.01);
  handle.Translate(Eigen::Vector3d(0.1, 0, 0));
  Mesh wall = *Mesh::CreateSphere(0.03, 10);  // large: above any area threshold
  wall.Translate(Eigen::Vector3d(-0.2, 0, 0));
  const size_t handle_vertices = handle.vertices_.size();
  m += handle;
  m += wall;
  // The body is unsupported too: the largest piece stays whatever its support.
  std::vector<float> support(m.vertices_.size(), 0.f);
  for (size_t v = body_vertices; v < body_vertices + handle_vertices; ++v) support[v] = 1.f;
  support[body_vertices] = 0.f;  // one unsupported vertex: 11 of 12 supported
  Mesh area_only = m;
  RemoveSmallComponents(&m, 0.0, &support, 0.5);
  EXPECT_EQ(m.triangles_.size(), body_triangles + 20) << "body and handle stay, the wall goes";
  for (const auto& v : m.vertices_) EXPECT_GT(v.x(), -0.1) << "the wall must be gone";
  RemoveSmallComponents(&area_only, 0.01);  // by area alone the wall stays
  EXPECT_EQ(area_only.triangles_.size(), m.triangles_.size() + wall.triangles_.size());
  const std::vector<float> too_few(3, 1.f);
  EXPECT_THROW(RemoveSmallComponents(&area_only, 0.0, &too_few, 0.5), InputError)
      << "the support must have one value per vertex";
}

}  // namespace
}  // namespace hippo
