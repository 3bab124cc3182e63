#include "hippo/track/symmetry_axis.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>

#include "hippo/geometry/surface_sampling.h"
#include "hippo/util/kdtree.h"

namespace hippo {

SymmetryAxis FindSymmetryAxis(const Mesh& mesh, const Eigen::Vector3d& center, double turn_deg) {
  SymmetryAxis out;
  if (!(mesh.GetSurfaceArea() > 0)) return out;  // nothing to sample: z, share 1e9
  const std::vector<Eigen::Vector3d> probe = SampleSurfaceUniform(mesh, 2000, 7);
  const std::vector<Eigen::Vector3d> surface = SampleSurfaceUniform(mesh, 8000, 11);
  // One tree over the surface samples for every residual below.
  PointsAdaptor adaptor{&surface};
  KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  auto residual = [&](const Eigen::Vector3d& axis, double deg) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(deg * M_PI / 180, axis).toRotationMatrix();
    double sum = 0;
    for (const auto& p : probe) {
      const Eigen::Vector3d turned = center + R * (p - center);
      size_t idx = 0;
      double d2 = 0;
      tree.knnSearch(turned.data(), 1, &idx, &d2);
      sum += (turned - surface[idx]).norm();
    }
    return sum / double(probe.size());
  };
  out.floor_m = residual(Eigen::Vector3d::UnitZ(), 0);
  out.z_residual_m = out.residual_m = residual(Eigen::Vector3d::UnitZ(), turn_deg);
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
  for (const auto& p : surface) spread += (p - center) * (p - center).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(spread);
  if (eig.info() != Eigen::Success) return out;
  bool first = true;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d a = eig.eigenvectors().col(k).normalized();
    if (std::abs(a.z()) > std::cos(30 * M_PI / 180)) continue;  // z itself is the default
    const double r = residual(a, turn_deg);
    if (first || r < out.residual_m) out.axis = a, out.residual_m = r, first = false;
  }
  return out;
}

}  // namespace hippo
