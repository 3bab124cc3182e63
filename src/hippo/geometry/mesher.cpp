#include "hippo/geometry/mesher.h"

#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/pipelines/integration/UniformTSDFVolume.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>
#include <vector>

#include "hippo/util/enum_names.h"
#include "hippo/util/error.h"
#include "hippo/util/kdtree.h"

namespace hippo {

HIPPO_ENUM_NAMES(MeshMethod, "meshing: method", {MeshMethod::kSdf, "sdf"},
                 {MeshMethod::kPoisson, "poisson"})

void MeshingOptions::Check() const {
  Require(resolution >= 8 && resolution <= 512, "meshing", "resolution must be in [8, 512]");
  Require(weak_band >= 1 && weak_band <= 8, "meshing", "weak_band must be in [1, 8]");
  Require(weak_weight > 0 && weak_weight <= 1, "meshing", "weak_weight must be in (0, 1]");
  Require(poisson_depth >= 4 && poisson_depth <= 12, "meshing", "poisson_depth must be in [4, 12]");
}

void EstimateNormals(PointCloud* cloud, const Eigen::Vector3d& viewpoint, bool toward, int k) {
  cloud->EstimateNormals(open3d::geometry::KDTreeSearchParamKNN(k),
                         /*fast_normal_computation=*/true);
  for (size_t i = 0; i < cloud->points_.size(); ++i) {
    Eigen::Vector3d& n = cloud->normals_[i];
    const double s = n.dot(viewpoint - cloud->points_[i]);
    if ((s < 0) == toward) n = -n;
  }
}

namespace {

// Open3D's UniformTSDFVolume takes ≈ 130 ms to construct at 96³ here, more
// than filling and meshing it; volumes are kept and reused (all voxels are
// overwritten on every use).
class VolumeLease {
 public:
  using Volume = open3d::pipelines::integration::UniformTSDFVolume;
  explicit VolumeLease(int res) : res_(res) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& list = pool_[res];
    if (!list.empty()) {
      vol_ = std::move(list.back());
      list.pop_back();
    }
    if (!vol_)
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

Mesh SdfMesh(const PointCloud& cloud, const MeshingOptions& o, size_t weak_from) {
  const Eigen::Vector3d lo = cloud.GetMinBound(), hi = cloud.GetMaxBound();
  const double side = (hi - lo).maxCoeff();
  const int res = o.resolution;
  // Two cells of margin on each side so that the surface closes inside the grid.
  const double voxel = side / (res - 4);
  const Eigen::Vector3d origin = 0.5 * (lo + hi) - Eigen::Vector3d::Constant(0.5 * res * voxel);
  const double trunc = 3 * voxel;
  VolumeLease lease(res);
  auto& vol = lease.volume();
  vol.origin_ = origin;
  vol.length_ = res * voxel;
  vol.voxel_length_ = voxel;
  vol.sdf_trunc_ = trunc;
  // Splatting: every point adds its point-to-plane distance to the voxels
  // within `band` cells, weighted by inverse squared distance (the nearest
  // points dominate, as with a k-NN average, at a fraction of the cost of a
  // k-NN query per voxel: ≈ 10× faster at 96³). Voxels no point reaches keep
  // weight 0, which marching cubes skips.
  const int kBand = 2;
  const size_t n = size_t(res) * res * res;
  std::vector<float> sum(n, 0.f), wsum(n, 0.f), best(n, std::numeric_limits<float>::infinity());
  std::vector<int32_t> nearest(n, -1);
  const double eps = 0.25 * voxel * voxel;
  std::vector<uint8_t> reached(n, 0);
  for (size_t i = 0; i < cloud.points_.size(); ++i) {
    // Weak points (a prior behind measurements) reach further with less
    // weight: they bridge the gap to the measured surface without pulling it.
    const bool weak = i >= weak_from;
    const int band = weak ? o.weak_band : kBand;
    const double scale = weak ? o.weak_weight : 1.0;
    const double reach2 = (band + 0.5) * (band + 0.5) * voxel * voxel;
    const Eigen::Vector3d& p = cloud.points_[i];
    const Eigen::Vector3d& nrm = cloud.normals_[i];
    const Eigen::Vector3d c = (p - origin) / voxel - Eigen::Vector3d::Constant(0.5);
    const int cx = int(std::lround(c.x())), cy = int(std::lround(c.y())),
              cz = int(std::lround(c.z()));
    const int z0 = std::max(0, cz - band), z1 = std::min(res - 1, cz + band);
    for (int x = std::max(0, cx - band); x <= std::min(res - 1, cx + band); ++x)
      for (int y = std::max(0, cy - band); y <= std::min(res - 1, cy + band); ++y) {
        // Open3D's layout: index x·res² + y·res + z, voxel centres at +0.5.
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
    auto& v = vol.voxels_[vi];
    // Far from every point the sign of a point-to-plane distance is a
    // guess (it extends open edges sideways): leave such voxels out.
    if (!reached[vi]) {
      v.weight_ = 0.f;
      continue;
    }
    v.tsdf_ = float(std::clamp(sum[vi] / wsum[vi] / trunc, -1.0, 1.0));
    v.weight_ = 1.f;
    if (colors) v.color_ = cloud.colors_[nearest[vi]] * 255.0;
  }
  return *vol.ExtractTriangleMesh();
}

Mesh PoissonMesh(const PointCloud& cloud, const MeshingOptions& o) {
  auto [mesh, density] =
      Mesh::CreateFromPointCloudPoisson(cloud, size_t(o.poisson_depth), 0, 1.1, false, 1);
  return *mesh;
}

}  // namespace

Mesh MeshFromPoints(const PointCloud& cloud, const MeshingOptions& o, size_t weak_from) {
  o.Check();
  if (cloud.points_.size() < 10 || !cloud.HasNormals()) return Mesh();
  Mesh mesh = o.method == MeshMethod::kSdf ? SdfMesh(cloud, o, weak_from) : PoissonMesh(cloud, o);
  if (o.largest_component) RemoveSmallComponents(&mesh, 1.0);
  mesh.ComputeVertexNormals();
  return mesh;
}

// Union-find over vertices: ≈ 25× faster than Open3D 0.16's
// ClusterConnectedTriangles on a 45k-triangle marching-cubes mesh here.
void RemoveSmallComponents(Mesh* mesh, double min_fraction) {
  if (min_fraction <= 0 || mesh->triangles_.empty()) return;
  std::vector<int> parent(mesh->vertices_.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& t : mesh->triangles_) {
    const int a = find(t[0]), b = find(t[1]), c = find(t[2]);
    parent[b] = a;
    parent[find(c)] = a;
  }
  std::vector<double> area(parent.size(), 0.0);
  for (const auto& t : mesh->triangles_) {
    const auto& v = mesh->vertices_;
    area[find(t[0])] += 0.5 * (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).norm();
  }
  const double keep_from = min_fraction * *std::max_element(area.begin(), area.end());
  std::vector<bool> drop(mesh->triangles_.size());
  for (size_t i = 0; i < drop.size(); ++i) drop[i] = area[find(mesh->triangles_[i][0])] < keep_from;
  mesh->RemoveTrianglesByMask(drop);
  mesh->RemoveUnreferencedVertices();
}

}  // namespace hippo
