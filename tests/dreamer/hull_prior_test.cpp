// The hull's clean-up: small disconnected pieces go, the object stays whole.
#include "hippo/dreamer/hull_prior.h"

#include <gtest/gtest.h>

namespace hippo {
namespace {

TEST(HullPrior, RemoveSmallComponentsKeepsTheObjectAndDropsSpecks) {
  Mesh m = *Mesh::CreateSphere(0.05, 20);  // the object
  const size_t object_triangles = m.triangles_.size();
  Mesh handle = *Mesh::CreateIcosahedron(0.01);  // a small real part: 20 faces
  handle.Translate(Eigen::Vector3d(0.1, 0, 0));
  Mesh speck = *Mesh::CreateTetrahedron(0.002);  // an island: 4 faces
  speck.Translate(Eigen::Vector3d(0, 0, 0.08));
  m += handle;
  m += speck;
  ASSERT_GT(0.01 * object_triangles, 4.0);
  ASSERT_LT(0.01 * object_triangles, 20.0);
  RemoveSmallComponents(&m, 0.01);
  EXPECT_EQ(m.triangles_.size(), object_triangles + 20);
  for (const auto& v : m.vertices_)
    EXPECT_LT(v.z(), 0.06) << "the speck above the sphere must be gone";
  for (const auto& t : m.triangles_)
    for (int k = 0; k < 3; ++k) EXPECT_LT(size_t(t[k]), m.vertices_.size());
  Mesh untouched = *Mesh::CreateSphere(0.05, 20);
  untouched += speck;
  const size_t before = untouched.triangles_.size();
  RemoveSmallComponents(&untouched, 0.0);  // 0: keep everything
  EXPECT_EQ(untouched.triangles_.size(), before);
}

}  // namespace
}  // namespace hippo
