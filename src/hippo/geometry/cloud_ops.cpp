#include "hippo/geometry/cloud_ops.h"

#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "hippo/util/enum_names.h"
#include "hippo/util/error.h"
#include "hippo/util/kdtree.h"
#include "hippo/util/parallel.h"

namespace hippo {

HIPPO_ENUM_NAMES(SorMode, "sor: mode", {SorMode::kEq2, "eq2"},
                 {SorMode::kMeanDistance, "mean-distance"})
HIPPO_ENUM_NAMES(ObbMethod, "obb", {ObbMethod::kPca, "pca"}, {ObbMethod::kMinVolume, "min-volume"})

void SorOptions::Check() const {
  Require(neighbours >= 2 && neighbours <= 200, "SOR", "neighbours must be in [2, 200]");
  Require(std::isfinite(k) && k > 0, "SOR", "k must be > 0");
}

PointCloud VertexCloud(const Mesh& mesh) {
  PointCloud cloud;
  cloud.points_ = mesh.vertices_;
  if (mesh.HasVertexNormals()) {
    cloud.normals_ = mesh.vertex_normals_;
  } else {
    Mesh m = mesh;
    m.ComputeVertexNormals();
    cloud.normals_ = m.vertex_normals_;
  }
  return cloud;
}

PointCloud BackprojectMasked(const RgbdFrame& f, const MaskImage& mask, int stride) {
  PointCloud c;
  const bool color = !f.color.empty();
  for (int y = 0; y < f.depth.height; y += stride)
    for (int x = 0; x < f.depth.width; x += stride) {
      const float z = f.depth.at(x, y);
      if (!mask.at(x, y) || !(z > 0)) continue;
      c.points_.push_back(f.camera.Backproject(x, y, z));
      if (color)
        c.colors_.emplace_back(f.color.at(x, y, 0) / 255.0, f.color.at(x, y, 1) / 255.0,
                               f.color.at(x, y, 2) / 255.0);
    }
  return c;
}

std::vector<size_t> SorInliers(const PointCloud& cloud, const SorOptions& o) {
  o.Check();
  const size_t n = cloud.points_.size();
  std::vector<size_t> keep;
  if (!o.enabled || n <= size_t(o.neighbours)) {
    keep.resize(n);
    for (size_t i = 0; i < n; ++i) keep[i] = i;
    return keep;
  }
  if (o.mode == SorMode::kMeanDistance) {
    // Open3D's implementation of the classic filter.
    auto [kept, idx] = cloud.RemoveStatisticalOutliers(size_t(o.neighbours), o.k);
    return idx;
  }
  PointsAdaptor adaptor{&cloud.points_};
  KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  const size_t kq = size_t(o.neighbours) + 1;  // the point itself comes first
  std::vector<double> dist(n);
  // The neighbour queries dominate (a 43k-point pitcher: 96 ms on one core);
  // each point writes only its own slot, so the blocks run in parallel.
  ParallelBlocks(int(n), 8, [&](int, int begin, int end) {
    std::vector<size_t> idx(kq);
    std::vector<double> d2(kq);
    for (size_t i = size_t(begin); i < size_t(end); ++i) {
      const size_t found = tree.knnSearch(cloud.points_[i].data(), kq, idx.data(), d2.data());
      Eigen::Vector3d mu = Eigen::Vector3d::Zero();
      int m = 0;
      for (size_t j = 0; j < found; ++j)
        if (idx[j] != i) mu += cloud.points_[idx[j]], ++m;
      dist[i] = m ? (cloud.points_[i] - mu / m).norm() : 0.0;
    }
  });
  double sigma;
  if (o.robust_sigma) {
    // σ from the median absolute deviation, so that the outliers being
    // removed do not inflate the threshold that removes them.
    std::vector<double> tmp = dist;
    std::nth_element(tmp.begin(), tmp.begin() + n / 2, tmp.end());
    const double med = tmp[n / 2];
    for (double& t : tmp) t = std::abs(t - med);
    std::nth_element(tmp.begin(), tmp.begin() + n / 2, tmp.end());
    sigma = 1.4826 * tmp[n / 2] + med;
  } else {
    // σ of Eq. 2, then once more over the points that pass, because the
    // outliers inflate the first σ and so shield the nearer ones.
    auto std_of = [&](double limit) {
      double mean = 0, var = 0;
      size_t m = 0;
      for (double d : dist)
        if (d <= limit) mean += d, ++m;
      mean /= std::max<size_t>(m, 1);
      for (double d : dist)
        if (d <= limit) var += (d - mean) * (d - mean);
      return std::sqrt(var / std::max<size_t>(m, 1));
    };
    sigma = std_of(std::numeric_limits<double>::infinity());
    sigma = std_of(o.k * sigma);
  }
  const double thr = o.k * sigma;
  for (size_t i = 0; i < n; ++i)
    if (dist[i] <= thr) keep.push_back(i);
  return keep;
}

PointCloud SorFilter(const PointCloud& cloud, const SorOptions& o) {
  const auto keep = SorInliers(cloud, o);
  return *cloud.SelectByIndex(keep);
}

std::vector<Eigen::Vector2d> ConvexHull2(std::vector<Eigen::Vector2d> p) {
  // Andrew's monotone chain.
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

Rect2 MinAreaRect(const std::vector<Eigen::Vector2d>& points) {
  const auto hull = ConvexHull2(points);
  Rect2 best;
  if (hull.empty()) return best;
  if (hull.size() < 3) {
    const Eigen::Vector2d a = hull.front(), b = hull.back();
    best.center = 0.5 * (a + b);
    best.dir =
        (b - a).norm() > 0 ? Eigen::Vector2d((b - a).normalized()) : Eigen::Vector2d::UnitX();
    best.size = Eigen::Vector2d((b - a).norm(), 0);
    return best;
  }
  double best_area = 1e300;
  // The minimum rectangle has a side collinear with a hull edge.
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d e = (hull[(i + 1) % hull.size()] - hull[i]);
    if (e.norm() == 0) continue;
    const Eigen::Vector2d u = e.normalized(), v(-u.y(), u.x());
    double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
    for (const auto& q : hull) {
      umin = std::min(umin, q.dot(u)), umax = std::max(umax, q.dot(u));
      vmin = std::min(vmin, q.dot(v)), vmax = std::max(vmax, q.dot(v));
    }
    const double area = (umax - umin) * (vmax - vmin);
    if (area < best_area) {
      best_area = area;
      best.dir = u;
      best.size = Eigen::Vector2d(umax - umin, vmax - vmin);
      best.center = 0.5 * (umin + umax) * u + 0.5 * (vmin + vmax) * v;
    }
  }
  return best;
}

Obb ComputeObb(const std::vector<Eigen::Vector3d>& pts, ObbMethod method) {
  Require(pts.size() >= 4, "OBB", "needs at least 4 points, got " + std::to_string(pts.size()));
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= double(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(0) = -axes.col(0);

  // The box search below needs only the extremes of the cloud along each
  // direction, and those are vertices of its 3-D convex hull: a few hundred
  // of a real frame's 10-40k points. Exact; measured on the real YCB-V
  // pitcher (43k points) the step went 80 -> 14 ms. A flat cloud (no hull)
  // keeps all points.
  std::vector<Eigen::Vector3d> ext;
  if (method != ObbMethod::kPca && pts.size() > 200) {
    try {
      open3d::geometry::PointCloud cloud;
      cloud.points_ = pts;
      const auto hull = std::get<0>(cloud.ComputeConvexHull());
      if (hull && hull->vertices_.size() >= 4) ext = hull->vertices_;
    } catch (...) {
      ext.clear();  // degenerate (planar) input: qhull refuses it
    }
  }
  const std::vector<Eigen::Vector3d>& extremes = ext.empty() ? pts : ext;
  auto box_in = [&](const Eigen::Matrix3d& R) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (const auto& p : extremes) {
      const Eigen::Vector3d q = R.transpose() * p;
      lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
    }
    Obb b;
    b.axes = R;
    b.extent = hi - lo;
    b.center = R * (0.5 * (lo + hi));
    return b;
  };
  Obb best = box_in(axes);
  if (method == ObbMethod::kPca) return best;
  // Each axis of the current best box in turn as "up", with the exact
  // minimum-area rectangle across it, until the volume stops shrinking
  // (starting from PCA axes alone leaves a slightly tilted box tilted).
  for (int round = 0; round < 8; ++round) {
    const double before = best.extent.prod();
    const Eigen::Matrix3d start = best.axes;
    for (int up = 0; up < 3; ++up) {
      const Eigen::Vector3d n = start.col(up);
      const Eigen::Vector3d a = start.col((up + 1) % 3), b = n.cross(a);
      std::vector<Eigen::Vector2d> q(extremes.size());
      for (size_t i = 0; i < extremes.size(); ++i)
        q[i] = Eigen::Vector2d(extremes[i].dot(a), extremes[i].dot(b));
      const Rect2 r = MinAreaRect(q);
      Eigen::Matrix3d R;
      R.col(0) = r.dir.x() * a + r.dir.y() * b;
      R.col(1) = n.cross(R.col(0));
      R.col(2) = n;
      const Obb cand = box_in(R);
      if (cand.extent.prod() < best.extent.prod()) best = cand;
    }
    if (best.extent.prod() > before * (1 - 1e-9)) break;
  }
  return best;
}

}  // namespace hippo
