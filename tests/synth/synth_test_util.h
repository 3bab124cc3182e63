#pragma once
// Helpers shared by the synth / rasterizer / real-frame tests (header only, so the
// tests/**/*.cpp glob does not pick it up as a translation unit).
#include <open3d/core/Tensor.h>
#include <open3d/t/geometry/RaycastingScene.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "hippo/types/image.h"
#include "hippo/types/mesh.h"

namespace hippo::test {

// Unsigned distance of each point to the surface of `mesh` (same frame), computed by
// Open3D's RaycastingScene::ComputeDistance (float32). Only distance queries are used:
// CastRays returns no hits in Debian's Open3D 0.16 build.
inline std::vector<float> DistanceToSurface(const Mesh& mesh, const std::vector<Eigen::Vector3d>& pts) {
  namespace core = open3d::core;
  if (pts.empty()) return {};
  std::vector<float> v;
  v.reserve(mesh.vertices_.size() * 3);
  for (const auto& p : mesh.vertices_)
    for (int c = 0; c < 3; ++c) v.push_back(float(p[c]));
  std::vector<uint32_t> f;
  f.reserve(mesh.triangles_.size() * 3);
  for (const auto& t : mesh.triangles_)
    for (int c = 0; c < 3; ++c) f.push_back(uint32_t(t[c]));
  open3d::t::geometry::RaycastingScene scene;
  scene.AddTriangles(core::Tensor(v, {int64_t(mesh.vertices_.size()), 3}, core::Float32),
                     core::Tensor(f, {int64_t(mesh.triangles_.size()), 3}, core::UInt32));
  std::vector<float> q;
  q.reserve(pts.size() * 3);
  for (const auto& p : pts)
    for (int c = 0; c < 3; ++c) q.push_back(float(p[c]));
  return scene.ComputeDistance(core::Tensor(q, {int64_t(pts.size()), 3}, core::Float32))
      .ToFlatVector<float>();
}

// The p-quantile (0..1, nearest rank) of `v`; 0 for an empty vector.
template <typename T>
double Quantile(std::vector<T> v, double p) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, size_t(p * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return double(v[k]);
}
template <typename T>
double Median(std::vector<T> v) {
  return Quantile(std::move(v), 0.5);
}

// BOP bbox (x, y, w, h) and pixel count of the non-zero pixels; (-1,...) when empty.
inline std::array<int, 4> MaskBox(const MaskImage& m, int* count) {
  int x0 = m.width, y0 = m.height, x1 = -1, y1 = -1, n = 0;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      if (m.at(x, y)) {
        ++n;
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
  if (count) *count = n;
  if (x1 < 0) return {-1, -1, -1, -1};
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

}  // namespace hippo::test
