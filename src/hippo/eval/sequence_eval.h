#pragma once
// Sequence-level pose evaluation: per-frame ADD / ADD-S of a results file
// against a scene's ground truth and their VOCap AUCs (DESIGN.md §4).
#include <nlohmann/json.hpp>
#include <vector>

#include "hippo/io/bop.h"
#include "hippo/io/results_csv.h"
#include "hippo/types/mesh.h"

namespace hippo {

struct PoseEvalOptions {
  int obj_id = 1;
  // BundleSDF protocol for model-free results: pred_k := pred_k · pred_0⁻¹ · gt_0,
  // with frame 0 the first GT frame that has a result.
  bool align_first_frame = false;
  double auc_max_m = 0.1;  // AUC threshold range [m]
  void Check() const;
};

struct FramePoseError {
  int im_id = 0;
  bool has_result = false;
  double add_m = 0, adds_m = 0;  // infinity without a result
};

struct PoseEvalResult {
  int obj_id = 0;
  size_t n_frames = 0;   // GT frames showing the object
  size_t n_results = 0;  // of those, frames with a result
  double add_auc = 0, adds_auc = 0;          // percent
  double add_mean_m = 0, adds_mean_m = 0;    // over frames with a result
  double add_median_m = 0, adds_median_m = 0;
  std::vector<FramePoseError> frames;
  nlohmann::json ToJson(bool per_frame = false) const;
};

// Results are matched to GT by (im_id, obj_id); with several, the highest
// score wins. Missing results count as infinite error (VOCap).
PoseEvalResult EvaluatePoses(const GtMap& gt, const std::vector<PoseResult>& results,
                             const Mesh& model, const PoseEvalOptions& options);

}  // namespace hippo
