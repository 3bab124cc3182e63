#pragma once
// Volumetric mesh update (ReplaceMode::kFuse): the keyframes' depth is fused
// into a truncated signed distance grid (KinectFusion's projective TSDF),
// and the dreamer's prior only decides the voxels no keyframe observed.
// Where the keyframes looked, the surface is what they measured, as in a
// measurement-only fusion; where none looked, it is the prior's (paper
// §III-C: measured points replace the prior).
#include <cstdint>
#include <memory>
#include <vector>

#include "hippo/geometry/sdf_grid.h"
#include "hippo/update/mesh_update.h"

namespace hippo {

// What the keyframes saw of each voxel of a grid.
struct Observations {
  std::vector<float> sum;            // sum of observed tsdf values (1: not the object)
  std::vector<float> weight;         // observations; 0: no keyframe saw the voxel
  std::vector<float> surface;        // observations near the object's measured surface
  std::vector<uint8_t> other;        // some keyframe saw another surface here (the table)
  std::vector<Eigen::Vector3f> rgb;  // sum of the surface observations' colours
  bool Empty(size_t vi) const { return weight[vi] > 0 && sum[vi] > 0.5f * weight[vi]; }
};

// The voxels within `cells` of a point of either cloud: the only ones whose
// value can matter to the surface.
std::vector<uint8_t> VoxelsNear(const SdfGrid& grid, const std::vector<const PointCloud*>& clouds,
                                int cells);

// Per active voxel and keyframe (Keyframe::pixel_class): within trunc of
// its measured depth at an object pixel, the projective signed distance (the
// pixel's colour); farther in front of its depth, empty (+1); within trunc
// of its depth at a pixel well outside its mask, another surface, not the
// object (+1: a gap under a raised blade narrower than trunc is never seen
// as empty). Behind a measured surface, and anywhere along a masked pixel
// whose depth the cleanup rejected (a far lever taken for an outlier: its
// prior must not be carved), a keyframe knows nothing.
Observations ObserveKeyframes(const std::vector<std::shared_ptr<const Keyframe>>& keyframes,
                              const SdfGrid& grid, const std::vector<uint8_t>& active);

// The prior points the keyframes leave standing:
//  - Enclosed points go. Walking out of a prior point along its outward
//    normal, up to `reach_m` in 8 steps, the walk meets a measured point
//    (within half the distance walked, at most `near_m`) before it meets a
//    voxel seen empty. Behind a measured surface no keyframe can carve such
//    a point, and it would leave an inner wall; a prior surface facing seen
//    free space or no measurement (an unseen bottom) stays.
//  - Points in a voxel seen as another surface go: the prior's base reaching
//    beyond the object along the table is seen as table, never as empty.
// Points in voxels seen empty stay: their inside closes the surface where
// the keyframes carved.
PointCloud KeptPrior(const PointCloud& prior, const PointCloud& measured, const SdfGrid& grid,
                     const Observations& seen, double reach_m, double near_m);

// `grid` holds the kept prior's splat (SplatPoints); each observed voxel
// takes the keyframes' mean, the prior's value counting `prior_weight` next
// to them, and the surface observations' colour.
void Fuse(const Observations& seen, double prior_weight, SdfGrid* grid);

// The whole kFuse update: grid around the prior and the measurements,
// observations, kept prior, fusion, marching cubes. Fills r's mesh, cloud
// (the measured points, then the kept prior points), prior_kept and timings.
void FuseUpdate(const PointCloud& prior, const PointCloud& measured,
                const std::vector<std::shared_ptr<const Keyframe>>& keyframes,
                const UpdateOptions& options, UpdateResult* r);

}  // namespace hippo
