#pragma once
// A cubic grid of truncated signed distances, the volume both surface
// builders share: the mesher splats oriented points into it (mesher.h), the
// mesh update fuses keyframe depth into it (update/volume_fusion.h), and
// Open3D's marching cubes meshes it.
#include <vector>

#include <Eigen/Core>

#include "hippo/types/mesh.h"

namespace hippo {

struct SdfGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // corner of voxel (0, 0, 0) [m]
  double voxel = 0;                                  // edge [m]
  int res = 0;                                       // cells along each axis
  double trunc = 0;                                  // distance that tsdf 1 stands for [m]
  std::vector<float> tsdf;             // signed distance / trunc in [-1, 1], > 0 outside
  std::vector<float> weight;           // 0: unknown, marching cubes skips the voxel
  std::vector<Eigen::Vector3f> color;  // RGB in [0, 1]
  // Open3D's layout: index x·res² + y·res + z.
  size_t Index(int x, int y, int z) const { return (size_t(x) * res + y) * res + z; }
  Eigen::Vector3d Centre(int x, int y, int z) const {
    return origin + voxel * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5);
  }
  size_t size() const { return size_t(res) * res * res; }
};

// A grid of `res` cells a side around the box [lo, hi], two cells of margin
// on each side so that a surface closes inside it; trunc = 3 cells. All
// voxels unknown.
SdfGrid GridAround(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int res);

// Splats point-to-plane distances of the oriented points into the grid
// (inverse-square weights): strong points reach 2 cells, points from
// `weak_from` on reach `weak_band` cells with `weak_weight` (a prior behind
// measurements bridges the gap without pulling the measured surface). Every
// voxel is overwritten: weight 1 where a point reached, else 0. Colour: the
// nearest point's, measured points first.
void SplatPoints(const PointCloud& cloud, size_t weak_from, int weak_band, double weak_weight,
                 SdfGrid* grid);

// The zero level set (Open3D's UniformTSDFVolume::ExtractTriangleMesh), vertex colours.
Mesh MeshFromGrid(const SdfGrid& grid);
// Builds and keeps the volume MeshFromGrid(res) uses, so that its first call
// does not pay for it (Open3D 0.16's UniformTSDFVolume: 70-130 ms at 96³,
// the first mesh update's largest extra; pipeline/pipeline.cpp).
void PrepareMeshFromGrid(int res);

}  // namespace hippo
