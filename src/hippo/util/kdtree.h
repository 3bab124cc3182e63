#pragma once
// The one nanoflann KD-tree over a std::vector of Eigen points, shared by
// the metrics and the dreamer. Include it from .cpp files only: it pulls in
// nanoflann's templates, which headers should not carry.
#include <Eigen/Core>
#include <nanoflann.hpp>
#include <vector>

namespace hippo {

// nanoflann dataset adaptor; the vector must outlive the tree.
struct PointsAdaptor {
  const std::vector<Eigen::Vector3d>* pts;
  size_t kdtree_get_point_count() const { return pts->size(); }
  double kdtree_get_pt(size_t i, size_t dim) const { return (*pts)[i][dim]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsAdaptor>,
                                        PointsAdaptor, 3, size_t>;

}  // namespace hippo
