#include "hippo/update/update_gate.h"

#include <cmath>

#include "hippo/geometry/rasterizer.h"
#include "hippo/util/error.h"

namespace hippo {

void GateOptions::Check() const {
  Require(recent_keyframes >= 1, "update gate", "recent_keyframes must be >= 1");
  Require(inlier_m > 0 && tolerance >= 0 && tolerance < 1, "update gate",
          "inlier_m must be > 0, tolerance in [0, 1)");
  Require(max_points_per_keyframe >= 10, "update gate", "max_points_per_keyframe must be >= 10");
}

double DepthExplained(const Mesh& mesh, const std::vector<std::shared_ptr<const Keyframe>>& keyframes,
                      const GateOptions& o) {
  o.Check();
  if (mesh.triangles_.empty()) return 0;
  size_t tested = 0, explained = 0;
  const size_t first = keyframes.size() > size_t(o.recent_keyframes) ? keyframes.size() - o.recent_keyframes : 0;
  for (size_t k = first; k < keyframes.size(); ++k) {
    const Keyframe& kf = *keyframes[k];
    if (kf.points.points_.empty() || kf.camera.width < 2) continue;
    // Half resolution: a quarter of the fill; the points are sparser still.
    Intrinsics half = kf.camera;
    half.width /= 2, half.height /= 2;
    half.fx *= 0.5, half.fy *= 0.5;
    half.cx = 0.5 * (kf.camera.cx + 0.5) - 0.5, half.cy = 0.5 * (kf.camera.cy + 0.5) - 0.5;
    Rasterizer raster(half);
    raster.Add(mesh, kf.cam_from_obj);
    const DepthImage& depth = raster.depth();
    const size_t n = kf.points.points_.size();
    const size_t step = std::max<size_t>(1, n / size_t(o.max_points_per_keyframe));
    for (size_t i = 0; i < n; i += step) {
      const Eigen::Vector3d p = kf.cam_from_obj * kf.points.points_[i];
      if (p.z() <= 0) continue;
      const Eigen::Vector2d uv = half.Project(p);
      const int u = int(std::lround(uv.x())), v = int(std::lround(uv.y()));
      if (u < 0 || v < 0 || u >= half.width || v >= half.height) continue;
      ++tested;
      const float z = depth.at(u, v);
      explained += z > 0 && std::abs(z - p.z()) <= o.inlier_m;
    }
  }
  return tested ? double(explained) / double(tested) : 0;
}

GateResult GateUpdate(const Mesh& current, const Mesh& candidate,
                      const std::vector<std::shared_ptr<const Keyframe>>& keyframes, const GateOptions& o) {
  GateResult r;
  if (!o.enabled) return r;
  r.current = DepthExplained(current, keyframes, o);
  r.candidate = DepthExplained(candidate, keyframes, o);
  r.accepted = r.candidate >= r.current - o.tolerance;
  return r;
}

}  // namespace hippo
