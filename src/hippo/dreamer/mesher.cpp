#include "hippo/dreamer/mesher.h"

#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/pipelines/integration/UniformTSDFVolume.h>

#include <algorithm>
#include <cmath>

#include "hippo/util/error.h"
#include "hippo/util/kdtree.h"

namespace hippo {

void MeshingOptions::Check() const {
  Require(resolution >= 8 && resolution <= 512, "meshing", "resolution must be in [8, 512]");
  Require(sdf_neighbours >= 1 && sdf_neighbours <= 32, "meshing", "sdf_neighbours must be in [1, 32]");
  Require(poisson_depth >= 4 && poisson_depth <= 12, "meshing", "poisson_depth must be in [4, 12]");
}

void EstimateNormals(PointCloud* cloud, const Eigen::Vector3d& viewpoint, bool toward, int k) {
  cloud->EstimateNormals(open3d::geometry::KDTreeSearchParamKNN(k), /*fast_normal_computation=*/true);
  for (size_t i = 0; i < cloud->points_.size(); ++i) {
    Eigen::Vector3d& n = cloud->normals_[i];
    const double s = n.dot(viewpoint - cloud->points_[i]);
    if ((s < 0) == toward) n = -n;
  }
}

namespace {


Mesh SdfMesh(const PointCloud& cloud, const MeshingOptions& o) {
  const Eigen::Vector3d lo = cloud.GetMinBound(), hi = cloud.GetMaxBound();
  const double side = (hi - lo).maxCoeff();
  const int res = o.resolution;
  // Two cells of margin on each side so that the surface closes inside the grid.
  const double voxel = side / (res - 4);
  const Eigen::Vector3d origin = 0.5 * (lo + hi) - Eigen::Vector3d::Constant(0.5 * res * voxel);
  const double trunc = 3 * voxel;
  open3d::pipelines::integration::UniformTSDFVolume vol(
      res * voxel, res, trunc, open3d::pipelines::integration::TSDFVolumeColorType::RGB8, origin);
  PointsAdaptor adaptor{&cloud.points_};
  KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  const size_t k = std::min<size_t>(o.sdf_neighbours, cloud.points_.size());
  const bool colors = cloud.HasColors();
  std::vector<size_t> idx(k);
  std::vector<double> d2(k);
  for (int x = 0; x < res; ++x)
    for (int y = 0; y < res; ++y)
      for (int z = 0; z < res; ++z) {
        // Open3D's layout: index x·res² + y·res + z, voxel centres at +0.5.
        const Eigen::Vector3d g = origin + voxel * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5);
        const size_t found = tree.knnSearch(g.data(), k, idx.data(), d2.data());
        double sdf = 0, wsum = 0;
        for (size_t j = 0; j < found; ++j) {
          const double w = 1.0 / (d2[j] + 1e-12 * side * side);
          sdf += w * (g - cloud.points_[idx[j]]).dot(cloud.normals_[idx[j]]);
          wsum += w;
        }
        auto& v = vol.voxels_[(size_t(x) * res + y) * res + z];
        v.tsdf_ = float(std::clamp(sdf / wsum / trunc, -1.0, 1.0));
        // Far from every point the sign of a point-to-plane distance is a
        // guess (it extends open edges sideways): leave such voxels out.
        v.weight_ = found && d2[0] < 9 * voxel * voxel ? 1.f : 0.f;
        if (colors) v.color_ = cloud.colors_[idx[0]] * 255.0;
      }
  return *vol.ExtractTriangleMesh();
}

Mesh PoissonMesh(const PointCloud& cloud, const MeshingOptions& o) {
  auto [mesh, density] = Mesh::CreateFromPointCloudPoisson(cloud, size_t(o.poisson_depth), 0, 1.1, false, 1);
  return *mesh;
}

void KeepLargestComponent(Mesh* mesh) {
  if (mesh->triangles_.empty()) return;
  auto [cluster, count, area] = mesh->ClusterConnectedTriangles();
  const int best = int(std::max_element(area.begin(), area.end()) - area.begin());
  std::vector<bool> drop(cluster.size());
  for (size_t i = 0; i < cluster.size(); ++i) drop[i] = cluster[i] != best;
  mesh->RemoveTrianglesByMask(drop);
  mesh->RemoveUnreferencedVertices();
}

}  // namespace

Mesh MeshFromPoints(const PointCloud& cloud, const MeshingOptions& o) {
  o.Check();
  if (cloud.points_.size() < 10 || !cloud.HasNormals()) return Mesh();
  Mesh mesh = o.method == MeshMethod::kSdf ? SdfMesh(cloud, o) : PoissonMesh(cloud, o);
  if (o.largest_component) KeepLargestComponent(&mesh);
  mesh.ComputeVertexNormals();
  return mesh;
}

}  // namespace hippo
