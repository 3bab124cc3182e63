#pragma once
// Watertight coloured mesh from an oriented, coloured point cloud (paper
// §III-A ends with Poisson). Two methods:
//  - kSdf (default): signed point-to-plane distances of the oriented points
//    splatted onto a uniform grid (inverse-square weights, 2 cells reach),
//    zero level set by Open3D's marching cubes
//    (UniformTSDFVolume::ExtractTriangleMesh). Tens of milliseconds.
//  - kPoisson: Open3D's screened Poisson, the reference (≈ 0.2–2 s here).
#include <limits>
#include <string>

#include "hippo/types/mesh.h"

namespace hippo {

enum class MeshMethod { kSdf, kPoisson };
const char* ToString(MeshMethod m);  // "sdf", "poisson"
MeshMethod MeshMethodFromString(const std::string& s);

struct MeshingOptions {
  MeshMethod method = MeshMethod::kSdf;
  int resolution = 64;            // kSdf: grid cells along the longest side
  int poisson_depth = 7;          // kPoisson: octree depth
  bool largest_component = true;  // drop floating pieces
  int weak_band = 4;              // kSdf: reach of weak points [cells] (strong points: 2)
  double weak_weight = 0.2;       // kSdf: their weight relative to strong points
  void Check() const;
};

// The cloud needs outward normals; colours are optional. Returns an empty
// mesh (never throws) when the cloud has fewer than 10 points.
// kSdf: the points from index `weak_from` on are weak (see MeshingOptions).
Mesh MeshFromPoints(const PointCloud& cloud, const MeshingOptions& options = {},
                    size_t weak_from = std::numeric_limits<size_t>::max());

// Normals from k nearest neighbours, each turned to face `viewpoint`
// (a camera position) when `toward_viewpoint`, else away from it (an inside point).
void EstimateNormals(PointCloud* cloud, const Eigen::Vector3d& viewpoint, bool toward_viewpoint,
                     int k = 20);

// Drops the connected pieces (triangles sharing vertices) whose area is
// below min_fraction of the largest piece's: 1 keeps only the largest, 0
// keeps all. With `support` (one value in [0, 1] per vertex), a piece other
// than the largest also goes when its vertices' mean support is below
// min_support.
void RemoveSmallComponents(Mesh* mesh, double min_fraction,
                           const std::vector<float>* support = nullptr, double min_support = 0);

}  // namespace hippo
