#pragma once
// 6-DoF pose-error metrics (DESIGN.md §4): ADD, ADD-S, the YCB-Video VOCap AUC over 0-10 cm, and
// the BundleSDF first-frame alignment for model-free trackers. All distances are in metres; poses
// are cam_from_model (x_cam = T * x_model).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hippo/types/mesh.h"

namespace hippo {

// The model points ADD/ADD-S are averaged over: the mesh vertices, or `n_samples` area-uniform
// surface samples (SampleSurfaceUniform with `seed`) when the mesh has fewer than
// `sample_if_fewer_than` vertices, because a low-poly model (a box has 8 vertices) would otherwise
// measure the error at its corners only (DESIGN.md §4).
// Throws InputError for a mesh without vertices, or without triangles when it must be sampled.
std::vector<Eigen::Vector3d> ModelPointsForMetrics(const Mesh& mesh,
                                                   int sample_if_fewer_than = 5000,
                                                   int n_samples = 20000, uint32_t seed = 0);

// ADD / ADD-S against one object model. Builds the KD-tree over the model points once, so
// evaluating a whole sequence costs one tree build plus one query per point and frame.
// Move-only (the tree refers into the stored points).
class PoseErrorModel {
 public:
  // Throws InputError when `model_points` is empty or holds a non-finite coordinate.
  explicit PoseErrorModel(std::vector<Eigen::Vector3d> model_points);
  ~PoseErrorModel();
  PoseErrorModel(PoseErrorModel&&) noexcept;
  PoseErrorModel& operator=(PoseErrorModel&&) noexcept;
  PoseErrorModel(const PoseErrorModel&) = delete;
  PoseErrorModel& operator=(const PoseErrorModel&) = delete;

  // ADD = mean_x ||T_est x - T_gt x|| over the model points x [m].
  double Add(const Eigen::Isometry3d& est_cam_from_model,
             const Eigen::Isometry3d& gt_cam_from_model) const;

  // ADD-S = mean_x min_y ||T_gt x - T_est y|| [m]: for each GT-transformed point, the distance to
  // the nearest prediction-transformed point. Evaluated as min_y ||T_est^-1 T_gt x - y|| against
  // the tree over the untransformed model points, which is the same number because a rigid
  // transform (T_est^-1) preserves distances, and avoids rebuilding a tree per frame.
  double Adds(const Eigen::Isometry3d& est_cam_from_model,
              const Eigen::Isometry3d& gt_cam_from_model) const;

  const std::vector<Eigen::Vector3d>& points() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Area under the accuracy-threshold curve, YCB-Video VOCap protocol (PoseCNN's
// evaluate_poses_keyframe.m / VOCap.m), in percent [0, 100]. `errors` are per-frame ADD or ADD-S
// values [m]; `n_frames` is the number of frames that should have a result: frames without one
// (n_frames > errors.size()), non-finite errors and errors > max_threshold count as infinite.
// With the m finite errors sorted as e_1..e_m and n = n_frames:
//   mrec = [0, e_1..e_m, max], mpre = [0, 1/n..m/n, m/n], mpre[i] = max(mpre[i], mpre[i-1]),
//   AUC = 100 * sum_{i: mrec[i] != mrec[i-1]} (mrec[i] - mrec[i-1]) * mpre[i] / max.
// Quirk of the formula, kept for comparability with published numbers: each step uses the
// accuracy at its right end, so n equal errors of 5 cm give 50 + 50/n, not 50.
// Throws InputError when n_frames == 0, n_frames < errors.size(), an error is negative, or
// max_threshold is not finite and > 0.
double VocAuc(const std::vector<double>& errors, size_t n_frames, double max_threshold = 0.1);

// BundleSDF protocol for model-free trackers, whose object frame is arbitrary: re-express every
// predicted pose in the GT model frame fixed by the first frame f (the first with a result),
// pred_k := pred_k * pred_f^-1 * gt_f. Afterwards pred_f == gt_f, and a constant object-frame
// offset (pred_k = gt_k * X) vanishes. An empty `pred` is returned unchanged.
std::vector<Eigen::Isometry3d> AlignToFirstFrame(std::vector<Eigen::Isometry3d> pred_cam_from_obj,
                                                 const Eigen::Isometry3d& gt_first_cam_from_model,
                                                 size_t first = 0);

}  // namespace hippo
