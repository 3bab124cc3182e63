#pragma once
// Support planes (camera frame, n·x + d = 0 with n towards the camera): the
// tabletop segmenter removes the plane, the dreamer stands the object on it.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "hippo/types/frame.h"

namespace hippo {

// Open3D's RANSAC plane (seeded: the same plane on every run), oriented so
// that the camera (origin) is on the positive side. nullopt for fewer than 50
// points or 30 inliers.
std::optional<Eigen::Vector4d> FitPlaneRansac(const std::vector<Eigen::Vector3d>& points,
                                              double threshold_m, int iterations,
                                              std::vector<size_t>* inliers);

// Robust support-plane estimate from the depth in a ring around the mask
// (RANSAC). nullopt when too few table points exist.
std::optional<Eigen::Vector4d> EstimateSupportPlane(const RgbdFrame& frame, const MaskImage& mask,
                                                    int ring_px = 40, double threshold_m = 0.006);

}  // namespace hippo
