// The spin check's axis (track/symmetry_axis.h): a solid of revolution's
// axis is found wherever it points; a box has none.
#include "hippo/track/symmetry_axis.h"

#include "hippo/track/spin_check.h"

#include <gtest/gtest.h>
#include <open3d/geometry/TriangleMesh.h>

#include <Eigen/Geometry>

namespace hippo {
namespace {

Mesh Cylinder(const Eigen::Vector3d& axis) {
  Mesh m = *open3d::geometry::TriangleMesh::CreateCylinder(0.033, 0.1, 64, 8);  // along z
  const Eigen::Matrix3d R =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  m.Rotate(R, Eigen::Vector3d::Zero());
  return m;
}

// A can lying on its side (axis along x, or 20 degrees off it in the
// horizontal plane): the axis is found, and a turn about it moves the
// surface a small share of what a turn about z does (SpinCheckOptions::axis_share).
TEST(SymmetryAxis, FindsALyingCansAxis) {
  for (const double yaw : {0.0, 20.0}) {
    const Eigen::Vector3d a(std::cos(yaw * M_PI / 180), std::sin(yaw * M_PI / 180), 0);
    const SymmetryAxis s = FindSymmetryAxis(Cylinder(a), Eigen::Vector3d::Zero());
    std::cout << "[ measured ] lying can, yaw " << yaw << ": axis " << s.axis.transpose()
              << ", residual " << s.residual_m * 1e3 << " mm, about z " << s.z_residual_m * 1e3
              << " mm, share " << s.Share() << "\n";
    EXPECT_GT(std::abs(s.axis.dot(a)), 0.99) << "yaw " << yaw;
    EXPECT_LT(s.Share(), SpinCheckOptions().axis_share) << "yaw " << yaw;
  }
}

// Upright, z is the axis: no other axis comes near it, so the check keeps z.
// A box (the sugar box's 92 x 45 x 175 mm) has no axis a turn leaves alone.
TEST(SymmetryAxis, KeepsZForAnUprightCanAndFindsNoneInABox) {
  const SymmetryAxis up =
      FindSymmetryAxis(Cylinder(Eigen::Vector3d::UnitZ()), Eigen::Vector3d::Zero());
  // About z the can moves no more than its samples' spacing; about the
  // other axes by far more.
  EXPECT_LT(up.z_residual_m - up.floor_m, 0.1 * (up.residual_m - up.floor_m));
  Mesh box = *open3d::geometry::TriangleMesh::CreateBox(0.092, 0.045, 0.175);
  box = *box.SubdivideMidpoint(3);
  const SymmetryAxis b = FindSymmetryAxis(box, 0.5 * (box.GetMinBound() + box.GetMaxBound()));
  std::cout << "[ measured ] box: share " << b.Share() << ", upright can " << up.Share() << "\n";
  EXPECT_GT(b.Share(), SpinCheckOptions().axis_share);
}

}  // namespace
}  // namespace hippo
