#include "hippo/geometry/mesher.h"

#include <open3d/geometry/KDTreeSearchParam.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "hippo/geometry/sdf_grid.h"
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

Mesh SdfMesh(const PointCloud& cloud, const MeshingOptions& o, size_t weak_from) {
  SdfGrid grid = GridAround(cloud.GetMinBound(), cloud.GetMaxBound(), o.resolution);
  SplatPoints(cloud, weak_from, o.weak_band, o.weak_weight, &grid);
  return MeshFromGrid(grid);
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
void RemoveSmallComponents(Mesh* mesh, double min_fraction, const std::vector<float>* support,
                           double min_support) {
  if (mesh->triangles_.empty()) return;
  const bool by_support = support && min_support > 0;
  if (min_fraction <= 0 && !by_support) return;
  Require(!support || support->size() == mesh->vertices_.size(), "meshing",
          "one support value per vertex needed");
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
  const int largest = int(std::max_element(area.begin(), area.end()) - area.begin());
  const double keep_from = min_fraction * area[largest];
  std::vector<double> support_sum, count;
  if (by_support) {
    support_sum.assign(parent.size(), 0.0), count.assign(parent.size(), 0.0);
    for (size_t v = 0; v < parent.size(); ++v) {
      const int root = find(int(v));
      support_sum[root] += (*support)[v], count[root] += 1;
    }
  }
  auto drop_piece = [&](int root) {
    if (root == largest) return false;
    if (area[root] < keep_from) return true;
    return by_support && support_sum[root] < min_support * count[root];
  };
  std::vector<bool> drop(mesh->triangles_.size());
  for (size_t i = 0; i < drop.size(); ++i) drop[i] = drop_piece(find(mesh->triangles_[i][0]));
  mesh->RemoveTrianglesByMask(drop);
  mesh->RemoveUnreferencedVertices();
}

}  // namespace hippo
