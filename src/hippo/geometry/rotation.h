#pragma once
// The angle between two orientations, for rotation errors and for telling
// poses apart (register's distinct answers, the tests' error bounds).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hippo {

// The angle [deg] of the rotation between two orientations, in [0, 180]: the
// geodesic distance on SO(3), the same for (a, b) and (b, a) and for either
// side's frame (a bᵀ and aᵀ b turn by the same angle).
double RotationErrorDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);
double RotationErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

}  // namespace hippo
