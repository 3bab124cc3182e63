#pragma once
// The measurement-only baseline of `hippo bench recon` (issue 19 item 3;
// DESIGN.md §5 baseline (c)): the same masked views fused alone with Open3D
// 0.16's TSDF integration, no prior. What a user with posed views and Open3D
// would get; a mesh update must come within 1.2× of it. Not used by the
// pipeline.
#include <Eigen/Geometry>
#include <vector>

#include "hippo/types/frame.h"
#include "hippo/types/mesh.h"

namespace hippo {

// Integrates each frame's depth inside its mask (colour too) into a
// ScalableTSDFVolume whose world is the object frame (extrinsic =
// cam_from_obj), truncation 4 voxels, and extracts the mesh (object frame,
// metres). Empty when nothing was integrated.
Mesh FuseViewsTsdf(const std::vector<RgbdFrame>& frames, const std::vector<MaskImage>& masks,
                   const std::vector<Eigen::Isometry3d>& cam_from_obj, double voxel_m);

}  // namespace hippo
