#pragma once
// Watertight coloured mesh from an oriented, coloured point cloud (paper
// §III-A ends with Poisson). Two methods:
//  - kSdf (default): signed distance to the nearest oriented points on a
//    uniform grid (nanoflann), zero level set by Open3D's marching cubes
//    (UniformTSDFVolume::ExtractTriangleMesh). Tens of milliseconds.
//  - kPoisson: Open3D's screened Poisson, the reference (≈ 0.2–2 s here).
#include "hippo/types/mesh.h"

namespace hippo {

enum class MeshMethod { kSdf, kPoisson };

struct MeshingOptions {
  MeshMethod method = MeshMethod::kSdf;
  int resolution = 64;        // kSdf: grid cells along the longest side
  int sdf_neighbours = 4;     // kSdf: oriented points averaged per grid vertex
  int poisson_depth = 7;      // kPoisson: octree depth
  bool largest_component = true;  // drop floating pieces
  void Check() const;
};

// The cloud needs outward normals; colours are optional. Returns an empty
// mesh (never throws) when the cloud has fewer than 10 points.
Mesh MeshFromPoints(const PointCloud& cloud, const MeshingOptions& options = {});

// Normals from k nearest neighbours, each turned to face `viewpoint`
// (a camera position) when `toward_viewpoint`, else away from it (an inside point).
void EstimateNormals(PointCloud* cloud, const Eigen::Vector3d& viewpoint, bool toward_viewpoint,
                     int k = 20);

}  // namespace hippo
