#include "hippo/eval/pose_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <nanoflann.hpp>

#include "hippo/geometry/surface_sampling.h"
#include "hippo/util/error.h"
#include "hippo/util/kdtree.h"

namespace hippo {
namespace {


}  // namespace

std::vector<Eigen::Vector3d> ModelPointsForMetrics(const Mesh& mesh, int sample_if_fewer_than,
                                                   int n_samples, uint32_t seed) {
  Require(!mesh.vertices_.empty(), "mesh", "model mesh is empty (no vertices)");
  if (static_cast<long long>(mesh.vertices_.size()) >= sample_if_fewer_than) return mesh.vertices_;
  Require(n_samples > 0, "pose metrics",
          "n_samples must be > 0 (got " + std::to_string(n_samples) + ")");
  return SampleSurfaceUniform(mesh, n_samples, seed);
}

struct PoseErrorModel::Impl {
  explicit Impl(std::vector<Eigen::Vector3d> p)
      : points(std::move(p)),
        adaptor{&points},
        tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {}
  std::vector<Eigen::Vector3d> points;
  PointsAdaptor adaptor;
  KdTree tree;  // built once, in the model frame
};

PoseErrorModel::PoseErrorModel(std::vector<Eigen::Vector3d> model_points) {
  Require(!model_points.empty(), "pose metrics", "model has no points");
  for (const auto& p : model_points) {
    Require(p.allFinite(), "pose metrics", "model point has a non-finite coordinate");
  }
  impl_ = std::make_unique<Impl>(std::move(model_points));
}

PoseErrorModel::~PoseErrorModel() = default;
PoseErrorModel::PoseErrorModel(PoseErrorModel&&) noexcept = default;
PoseErrorModel& PoseErrorModel::operator=(PoseErrorModel&&) noexcept = default;

const std::vector<Eigen::Vector3d>& PoseErrorModel::points() const { return impl_->points; }

double PoseErrorModel::Add(const Eigen::Isometry3d& est, const Eigen::Isometry3d& gt) const {
  double sum = 0.0;
  for (const auto& x : impl_->points) sum += (est * x - gt * x).norm();
  return sum / impl_->points.size();
}

double PoseErrorModel::Adds(const Eigen::Isometry3d& est, const Eigen::Isometry3d& gt) const {
  // min_y ||T_gt x - T_est y|| == min_y ||T_est^-1 T_gt x - y||: T_est^-1 is rigid, so the query
  // can go to the model-frame tree built once in the constructor (DESIGN.md §4).
  const Eigen::Isometry3d est_inv_gt = est.inverse() * gt;
  double sum = 0.0;
  for (const auto& x : impl_->points) {
    const Eigen::Vector3d q = est_inv_gt * x;
    size_t idx = 0;
    double d2 = 0.0;
    impl_->tree.knnSearch(q.data(), 1, &idx, &d2);
    sum += std::sqrt(d2);
  }
  return sum / impl_->points.size();
}

double VocAuc(const std::vector<double>& errors, size_t n_frames, double max_threshold) {
  Require(n_frames > 0, "auc", "n_frames must be > 0");
  Require(n_frames >= errors.size(), "auc",
          "n_frames (" + std::to_string(n_frames) + ") is smaller than the number of errors (" +
              std::to_string(errors.size()) + ")");
  Require(std::isfinite(max_threshold) && max_threshold > 0, "auc",
          "max_threshold must be finite and > 0");

  // Errors above the threshold, non-finite errors and missing frames are all "infinite": they
  // never enter the curve but still count in n (DESIGN.md §4).
  std::vector<double> finite;
  finite.reserve(errors.size());
  for (double e : errors) {
    Require(!(e < 0), "auc", "pose error must be >= 0 (got " + std::to_string(e) + ")");
    if (std::isfinite(e) && e <= max_threshold) finite.push_back(e);
  }
  std::sort(finite.begin(), finite.end());
  const size_t m = finite.size();
  const double n = static_cast<double>(n_frames);

  // VOCap.m: mrec = [0; rec; 0.1], mpre = [0; prec; prec(end)], running max, then sum the steps
  // where the recall changes, each weighted by the accuracy at its right end. With n equal 5 cm
  // errors this is 0.05*(1/n) + 0.05*1 over 0.1, i.e. 50 + 50/n percent (quirk kept on purpose).
  std::vector<double> mrec(m + 2), mpre(m + 2);
  mrec[0] = 0.0;
  mpre[0] = 0.0;
  for (size_t i = 0; i < m; ++i) {
    mrec[i + 1] = finite[i];
    mpre[i + 1] = static_cast<double>(i + 1) / n;
  }
  mrec[m + 1] = max_threshold;
  mpre[m + 1] = static_cast<double>(m) / n;
  for (size_t i = 1; i < mpre.size(); ++i) mpre[i] = std::max(mpre[i], mpre[i - 1]);
  double ap = 0.0;
  for (size_t i = 1; i < mrec.size(); ++i) {
    if (mrec[i] != mrec[i - 1]) ap += (mrec[i] - mrec[i - 1]) * mpre[i];
  }
  return 100.0 * ap / max_threshold;
}

std::vector<Eigen::Isometry3d> AlignToFirstFrame(std::vector<Eigen::Isometry3d> pred,
                                                 const Eigen::Isometry3d& gt_first, size_t first) {
  if (pred.empty()) return pred;
  Require(first < pred.size(), "eval", "the first aligned frame is past the predictions");
  // pred_k * pred_f^-1 * gt_f: the right factor maps GT model coordinates into the tracker's
  // arbitrary object frame, fixed so that frame f agrees with GT (BundleSDF, DESIGN.md §4).
  const Eigen::Isometry3d pred_model_from_gt_model = pred[first].inverse() * gt_first;
  for (auto& p : pred) p = p * pred_model_from_gt_model;
  return pred;
}

}  // namespace hippo
