#pragma once
// The axis a spin check turns the pose about (track/spin_check.h). Depth pins
// every turn of a mesh except those about an axis of (near) rotational
// symmetry: for an upright can, the object frame's z (the dreamer's support
// normal); for a can or a bottle lying on its side, a horizontal axis, which
// turning about z never reaches (issue 18: the model-free tomato can lying
// spun 50 degrees about its own axis in 5 frames while every spin check,
// turning about z, found nothing better).
#include <Eigen/Core>
#include <algorithm>

#include "hippo/types/mesh.h"

namespace hippo {

struct SymmetryAxis {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // object frame, unit
  // Mean distance [m] of surface samples turned by the probe angle about
  // `axis` (through the centre) to the unturned surface, and the same about z.
  double residual_m = 0, z_residual_m = 0;
  // The same unturned: the samples' own spacing, the floor of both.
  double floor_m = 0;
  // (residual_m - floor_m) / (z_residual_m - floor_m): how far a turn about
  // `axis` moves the surface, as a share of a turn about z. 1e9 where a turn
  // about z moves nothing measurable (z is the symmetry axis, or no surface).
  double Share() const {
    const double z = z_residual_m - floor_m;
    return z > 0 ? std::max(0.0, residual_m - floor_m) / z : 1e9;
  }
};

// Of the principal axes of the surface's spread about `center` (object
// frame) that lie more than 30 degrees from z, the one about which a turn by
// `turn_deg` moves the surface least: a candidate, a symmetry axis only where
// Share() is small (every mesh has one; a box's Share() is about 1). 2,000 area-uniform samples
// against 8,000 (fixed seeds: the same mesh gives the same axis).
SymmetryAxis FindSymmetryAxis(const Mesh& mesh, const Eigen::Vector3d& center,
                              double turn_deg = 30);

}  // namespace hippo
