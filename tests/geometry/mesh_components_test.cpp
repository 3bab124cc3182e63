// Mesh clean-up shared by the hull prior and the mesher: small disconnected
// pieces go, the object stays whole.
#include <gtest/gtest.h>

#include "hippo/geometry/mesher.h"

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

}  // namespace
}  // namespace hippo
