#include "hippo/eval/mesh_metrics.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <nanoflann.hpp>

#include "hippo/geometry/surface_sampling.h"
#include "hippo/geometry/vertex_confidence.h"
#include "hippo/io/mesh_io.h"
#include "hippo/util/error.h"
#include "hippo/util/kdtree.h"

namespace hippo {
namespace {


// For every query point, the exact (eps = 0) distance to its nearest target point [m].
std::vector<double> NearestDistances(const std::vector<Eigen::Vector3d>& queries,
                                     const std::vector<Eigen::Vector3d>& targets) {
  const PointsAdaptor adaptor{&targets};
  const KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  std::vector<double> out(queries.size());
  for (size_t i = 0; i < queries.size(); ++i) {
    size_t idx = 0;
    double d2 = 0.0;
    tree.knnSearch(queries[i].data(), 1, &idx, &d2);
    out[i] = std::sqrt(d2);
  }
  return out;
}

void CheckThreshold(double t) {
  Require(std::isfinite(t) && t > 0, "mesh metrics",
          "F-score threshold must be finite and > 0 (got " + std::to_string(t) + " m)");
}

}  // namespace

void MeshMetricsOptions::Check() const {
  Require(n_samples > 0, "mesh metrics",
          "n_samples must be > 0 (got " + std::to_string(n_samples) + ")");
  CheckThreshold(fscore_threshold_m);
}

BoundingSphere GtBoundingSphere(const Mesh& gt) {
  Require(!gt.vertices_.empty(), "mesh", "GT mesh is empty (no vertices)");
  Eigen::Vector3d lo = gt.vertices_.front(), hi = lo;
  for (const auto& v : gt.vertices_) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  BoundingSphere s;
  s.centre = 0.5 * (lo + hi);
  for (const auto& v : gt.vertices_) s.radius = std::max(s.radius, (v - s.centre).norm());
  Require(std::isfinite(s.radius) && s.radius > 0, "mesh",
          "GT mesh has a zero or non-finite bounding-sphere radius");
  return s;
}

MeshMetrics ComparePointSamples(const std::vector<Eigen::Vector3d>& pred,
                                const std::vector<Eigen::Vector3d>& gt,
                                const BoundingSphere& sphere, double fscore_threshold_m) {
  Require(!pred.empty() && !gt.empty(), "mesh metrics", "sample sets must not be empty");
  Require(std::isfinite(sphere.radius) && sphere.radius > 0, "mesh metrics",
          "normalisation radius must be finite and > 0");
  CheckThreshold(fscore_threshold_m);

  // The normalisation p -> (p - c) / r is a translation plus a uniform scale, so it keeps every
  // nearest neighbour and divides every distance by r: one pair of searches in metres serves
  // both the normalised CD and the metre-frame metrics (DESIGN.md §4).
  const std::vector<double> d_pred = NearestDistances(pred, gt);  // pred -> GT
  const std::vector<double> d_gt = NearestDistances(gt, pred);    // GT -> pred
  const double inv_r2 = 1.0 / (sphere.radius * sphere.radius);

  auto summarise = [&](const std::vector<double>& d, double* mean, double* mean_sq_norm,
                       double* within) {
    double s = 0, s2 = 0;
    size_t close = 0;
    for (double x : d) {
      s += x;
      s2 += x * x * inv_r2;
      // Strict '<' as in the Tanks and Temples evaluation script.
      if (x < fscore_threshold_m) ++close;
    }
    *mean = s / d.size();
    *mean_sq_norm = s2 / d.size();
    *within = static_cast<double>(close) / d.size();
  };
  double mean_p, sq_p, mean_g, sq_g;
  MeshMetrics r;
  summarise(d_pred, &mean_p, &sq_p, &r.precision);
  summarise(d_gt, &mean_g, &sq_g, &r.recall);
  r.chamfer_x1e3 = (sq_p + sq_g) * 1e3;
  r.mean_sym_dist_m = 0.5 * (mean_p + mean_g);
  const double pr = r.precision + r.recall;
  r.fscore = pr > 0 ? 2.0 * r.precision * r.recall / pr : 0.0;
  return r;
}

MeshMetrics CompareMeshes(const Mesh& pred_in_gt_frame, const Mesh& gt,
                          const MeshMetricsOptions& options) {
  options.Check();
  Require(!pred_in_gt_frame.vertices_.empty(), "mesh", "predicted mesh is empty (no vertices)");
  const BoundingSphere sphere = GtBoundingSphere(gt);
  const auto gt_samples = SampleSurfaceUniform(gt, options.n_samples, options.seed);
  const auto pred_samples = SampleSurfaceUniform(pred_in_gt_frame, options.n_samples,
                                                 options.seed + 1u);
  return ComparePointSamples(pred_samples, gt_samples, sphere, options.fscore_threshold_m);
}

Eigen::Isometry3d GtFromPred(const Eigen::Isometry3d& gt0, const Eigen::Isometry3d& pred0) {
  return gt0.inverse() * pred0;
}

Mesh TransformedCopy(const Mesh& mesh, const Eigen::Isometry3d& gt_from_pred) {
  Mesh out = mesh;
  out.Transform(gt_from_pred.matrix());
  return out;
}

ColorError CompareVertexColors(const Mesh& pred, const Mesh& gt, const std::vector<Eigen::Vector3d>& seen,
                               double seen_radius_m) {
  Require(!pred.vertices_.empty() && pred.HasVertexColors(), "color error", "the predicted mesh has no vertex colours");
  Require(!gt.vertices_.empty() && (gt.HasVertexColors() || HasTexture(gt)), "color error",
          "the GT mesh has neither a texture nor vertex colours");
  const std::vector<Eigen::Vector3d> gt_colors = gt.HasVertexColors() ? gt.vertex_colors_ : BakeVertexColors(gt);
  const std::vector<int> nearest_gt = NearestIndices(gt.vertices_, pred.vertices_);
  const std::vector<double> to_seen =
      seen.empty() ? std::vector<double>(pred.vertices_.size(), INFINITY) : NearestDistances(pred.vertices_, seen);
  double sum[2] = {0, 0};
  int n[2] = {0, 0};
  for (size_t i = 0; i < pred.vertices_.size(); ++i) {
    const int side = to_seen[i] <= seen_radius_m ? 0 : 1;
    sum[side] += 255.0 * (pred.vertex_colors_[i] - gt_colors[nearest_gt[i]]).cwiseAbs().mean();
    ++n[side];
  }
  ColorError e;
  e.seen_vertices = n[0], e.unseen_vertices = n[1];
  if (n[0]) e.seen = sum[0] / n[0];
  if (n[1]) e.unseen = sum[1] / n[1];
  return e;
}

}  // namespace hippo
