#include "hippo/geometry/vertex_confidence.h"

#include <algorithm>

#include "hippo/util/error.h"
#include "hippo/util/kdtree.h"

namespace hippo {

double ConfidenceRadius(const Mesh& mesh) {
  if (mesh.vertices_.empty()) return 0.002;
  return std::clamp(0.02 * (mesh.GetMaxBound() - mesh.GetMinBound()).norm(), 0.002, 0.006);
}

std::vector<float> SeenConfidence(const Mesh& mesh, const std::vector<Eigen::Vector3d>& measured,
                                  double radius_m) {
  std::vector<float> conf(mesh.vertices_.size(), 0.f);
  if (measured.empty()) return conf;
  PointsAdaptor adaptor{&measured};
  KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  const double r2 = radius_m * radius_m;
  for (size_t i = 0; i < conf.size(); ++i) {
    size_t idx = 0;
    double d2 = 0;
    tree.knnSearch(mesh.vertices_[i].data(), 1, &idx, &d2);
    conf[i] = d2 <= r2 ? 1.f : 0.f;
  }
  return conf;
}

std::vector<int> NearestIndices(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to) {
  Require(!from.empty(), "confidence", "no points to search");
  PointsAdaptor adaptor{&from};
  KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  std::vector<int> out(to.size());
  for (size_t i = 0; i < to.size(); ++i) {
    size_t idx = 0;
    double d2 = 0;
    tree.knnSearch(to[i].data(), 1, &idx, &d2);
    out[i] = int(idx);
  }
  return out;
}

std::vector<float> NearestValues(const std::vector<Eigen::Vector3d>& from, const std::vector<float>& values,
                                 const std::vector<Eigen::Vector3d>& to) {
  Require(from.size() == values.size() && !from.empty(), "confidence", "one value per point needed");
  std::vector<float> out;
  for (int i : NearestIndices(from, to)) out.push_back(values[i]);
  return out;
}

}  // namespace hippo
