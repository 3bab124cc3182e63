#pragma once
// Meshes and clouds are Open3D's types (metres inside the library). A
// textured mesh keeps per-corner UVs in triangle_uvs_ (3 per triangle, OBJ
// convention: v = 0 at the bottom row of the texture) and its texture in
// textures_[0]; vertex colours are in [0, 1].
#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>

namespace hippo {
using Mesh = open3d::geometry::TriangleMesh;
using PointCloud = open3d::geometry::PointCloud;

inline bool HasTexture(const Mesh& m) {
  return !m.textures_.empty() && !m.textures_[0].IsEmpty() &&
         m.triangle_uvs_.size() == 3 * m.triangles_.size();
}
}  // namespace hippo
