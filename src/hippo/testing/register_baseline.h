#pragma once
// The baseline that `hippo bench register` runs beside `Register` in the same
// run: Open3D 0.16's global registration recipe (FPFH features, RANSAC on
// feature matches, then point-to-plane ICP) between the model's vertices and
// the masked depth. Not used by the pipeline.
#include <Eigen/Geometry>

#include "hippo/types/frame.h"
#include "hippo/track/register.h"
#include "hippo/types/mesh.h"

namespace hippo {

struct FpfhRegisterResult {
  // kOk, or kTooLittleDepthInMask when the mask or the model holds too few points.
  RegisterStatus status = RegisterStatus::kNotRun;
  std::string message;  // why, when status != kOk
  Eigen::Isometry3d cam_from_obj = Eigen::Isometry3d::Identity();
  double fitness = 0;  // Open3D's inlier fraction of the final ICP
  bool ok() const { return status == RegisterStatus::kOk; }
};

// `voxel_m`: downsampling of both clouds; feature and match radii scale with it.
FpfhRegisterResult RegisterFpfhRansac(const Mesh& mesh, const RgbdFrame& frame,
                                      const MaskImage& mask, double voxel_m = 0.005);

}  // namespace hippo
