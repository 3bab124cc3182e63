#include "hippo/geometry/sdf_grid.h"

#include <open3d/pipelines/integration/UniformTSDFVolume.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>

namespace hippo {

namespace {

// Open3D's UniformTSDFVolume takes ≈ 130 ms to construct at 96³ here, more
// than filling and meshing it; volumes are kept and reused (all voxels are
// overwritten on every use).
class VolumeLease {
 public:
  using Volume = open3d::pipelines::integration::UniformTSDFVolume;
  explicit VolumeLease(int res) : res_(res) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto& list = pool_[res];
      if (!list.empty()) {
        vol_ = std::move(list.back());
        list.pop_back();
      }
    }
    if (!vol_)  // outside the lock: another lease need not wait for this one
      vol_ = std::make_unique<Volume>(1.0, res, 0.1,
                                      open3d::pipelines::integration::TSDFVolumeColorType::RGB8);
  }
  ~VolumeLease() {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& list = pool_[res_];
    if (list.size() < 2) list.push_back(std::move(vol_));
  }
  Volume& volume() { return *vol_; }

 private:
  int res_;
  std::unique_ptr<Volume> vol_;
  static inline std::mutex mutex_;
  static inline std::map<int, std::vector<std::unique_ptr<Volume>>> pool_;
};

}  // namespace

SdfGrid GridAround(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int res) {
  SdfGrid g;
  g.res = res;
  g.voxel = (hi - lo).maxCoeff() / (res - 4);
  g.origin = 0.5 * (lo + hi) - Eigen::Vector3d::Constant(0.5 * res * g.voxel);
  g.trunc = 3 * g.voxel;
  g.tsdf.assign(g.size(), 1.f);
  g.weight.assign(g.size(), 0.f);
  g.color.assign(g.size(), Eigen::Vector3f::Constant(0.5f));
  return g;
}

void SplatPoints(const PointCloud& cloud, size_t weak_from, int weak_band, double weak_weight,
                 SdfGrid* grid) {
  SdfGrid& g = *grid;
  const int res = g.res;
  const double voxel = g.voxel;
  const Eigen::Vector3d& origin = g.origin;
  // Every point adds its point-to-plane distance to the voxels within `band`
  // cells, weighted by inverse squared distance (the nearest points
  // dominate, as with a k-NN average, at a fraction of the cost of a k-NN
  // query per voxel: ≈ 10× faster at 96³). Voxels no point reaches keep
  // weight 0, which marching cubes skips.
  const int kBand = 2;
  const size_t n = g.size();
  std::vector<float> sum(n, 0.f), wsum(n, 0.f), best(n, std::numeric_limits<float>::infinity());
  std::vector<int32_t> nearest(n, -1);
  const double eps = 0.25 * voxel * voxel;
  std::vector<uint8_t> reached(n, 0);
  for (size_t i = 0; i < cloud.points_.size(); ++i) {
    const bool weak = i >= weak_from;
    const int band = weak ? weak_band : kBand;
    const double scale = weak ? weak_weight : 1.0;
    const double reach2 = (band + 0.5) * (band + 0.5) * voxel * voxel;
    const Eigen::Vector3d& p = cloud.points_[i];
    const Eigen::Vector3d& nrm = cloud.normals_[i];
    const Eigen::Vector3d c = (p - origin) / voxel - Eigen::Vector3d::Constant(0.5);
    const int cx = int(std::lround(c.x())), cy = int(std::lround(c.y())),
              cz = int(std::lround(c.z()));
    const int z0 = std::max(0, cz - band), z1 = std::min(res - 1, cz + band);
    for (int x = std::max(0, cx - band); x <= std::min(res - 1, cx + band); ++x)
      for (int y = std::max(0, cy - band); y <= std::min(res - 1, cy + band); ++y) {
        const double dx = origin.x() + voxel * (x + 0.5) - p.x(),
                     dy = origin.y() + voxel * (y + 0.5) - p.y();
        const double dxy2 = dx * dx + dy * dy, nxy = dx * nrm.x() + dy * nrm.y();
        const size_t row = (size_t(x) * res + y) * res;
        for (int z = z0; z <= z1; ++z) {
          const double dz = origin.z() + voxel * (z + 0.5) - p.z();
          const double d2 = dxy2 + dz * dz;
          const double w = scale / (d2 + eps);
          const size_t vi = row + z;
          if (d2 <= reach2) reached[vi] = 1;
          sum[vi] += float(w * (nxy + dz * nrm.z()));
          wsum[vi] += float(w);
          const double rank = weak ? 4 * d2 : d2;  // colour: measured points first
          if (rank < best[vi]) best[vi] = float(rank), nearest[vi] = int32_t(i);
        }
      }
  }
  const bool colors = cloud.HasColors();
  for (size_t vi = 0; vi < n; ++vi) {
    // Far from every point the sign of a point-to-plane distance is a guess
    // (it extends open edges sideways): leave such voxels out.
    if (!reached[vi]) {
      g.weight[vi] = 0.f;
      continue;
    }
    g.tsdf[vi] = float(std::clamp(sum[vi] / wsum[vi] / g.trunc, -1.0, 1.0));
    g.weight[vi] = 1.f;
    if (colors) g.color[vi] = cloud.colors_[nearest[vi]].cast<float>();
  }
}

Mesh MeshFromGrid(const SdfGrid& g) {
  VolumeLease lease(g.res);
  auto& vol = lease.volume();
  vol.origin_ = g.origin;
  vol.length_ = g.res * g.voxel;
  vol.voxel_length_ = g.voxel;
  vol.sdf_trunc_ = g.trunc;
  for (size_t vi = 0; vi < g.size(); ++vi) {
    auto& v = vol.voxels_[vi];
    v.weight_ = g.weight[vi];
    if (v.weight_ == 0.f) continue;
    v.tsdf_ = g.tsdf[vi];
    v.color_ = g.color[vi].cast<double>() * 255.0;
  }
  return *vol.ExtractTriangleMesh();
}

void PrepareMeshFromGrid(int res) { VolumeLease lease(res); }

}  // namespace hippo
