#include "hippo/geometry/plane.h"

#include <open3d/utility/Random.h>

#include <algorithm>
#include <mutex>

#include "hippo/types/mesh.h"
#include "hippo/util/parallel.h"

namespace hippo {

// Plane through Open3D's RANSAC, oriented so that the camera (origin) is on
// the positive side.
std::optional<Eigen::Vector4d> FitPlaneRansac(const std::vector<Eigen::Vector3d>& pts, double thr,
                                              int iters, std::vector<size_t>* inliers) {
  if (pts.size() < 50) return std::nullopt;
  PointCloud cloud;
  cloud.points_ = pts;
  // Open3D's RANSAC draws from one global generator: seed it for every fit
  // so that a run gives the same plane (and poses) every time.
  static std::mutex mutex;
  std::unique_lock<std::mutex> lock(mutex);
  open3d::utility::random::Seed(0);
  const SerialOpenMpScope serial;  // a seed alone does not fix the plane under OpenMP
  auto [plane, in] = cloud.SegmentPlane(thr, 3, iters);
  lock.unlock();
  if (in.size() < 30 || plane.head<3>().norm() < 1e-9) return std::nullopt;
  plane /= plane.head<3>().norm();
  if (plane[3] < 0) plane = -plane;  // n·0 + d > 0: camera on the positive side
  if (inliers) *inliers = std::move(in);
  return plane;
}

std::optional<Eigen::Vector4d> EstimateSupportPlane(const RgbdFrame& f, const MaskImage& mask,
                                                    int ring_px, double threshold_m) {
  // Box around the mask grown by ring_px; table points are the non-mask pixels in it.
  int x0 = f.camera.width, y0 = f.camera.height, x1 = -1, y1 = -1;
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x)
      if (mask.at(x, y)) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  if (x1 < 0) return std::nullopt;
  x0 = std::max(0, x0 - ring_px), y0 = std::max(0, y0 - ring_px);
  x1 = std::min(f.camera.width - 1, x1 + ring_px), y1 = std::min(f.camera.height - 1, y1 + ring_px);
  std::vector<Eigen::Vector3d> pts;
  for (int y = y0; y <= y1; y += 2)
    for (int x = x0; x <= x1; x += 2) {
      const float z = f.depth.at(x, y);
      if (z > 0 && !mask.at(x, y)) pts.push_back(f.camera.Backproject(x, y, z));
    }
  return FitPlaneRansac(pts, threshold_m, 200, nullptr);
}

}  // namespace hippo
