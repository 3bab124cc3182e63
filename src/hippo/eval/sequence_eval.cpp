#include "hippo/eval/sequence_eval.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "hippo/eval/pose_metrics.h"
#include "hippo/util/error.h"
#include "hippo/util/stats.h"

namespace hippo {

void PoseEvalOptions::Check() const {
  Require(obj_id > 0, "eval", "obj_id must be > 0");
  Require(std::isfinite(auc_max_m) && auc_max_m > 0, "eval", "auc_max_m must be > 0");
}

namespace {
nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
}  // namespace

PoseEvalResult EvaluatePoses(const GtMap& gt, const std::vector<PoseResult>& results,
                             const Mesh& model, const PoseEvalOptions& o) {
  o.Check();
  const PoseErrorModel errors(ModelPointsForMetrics(model));
  std::map<int, const PoseResult*> best;  // im_id -> result
  for (const PoseResult& r : results) {
    if (r.obj_id != o.obj_id) continue;
    auto [it, inserted] = best.try_emplace(r.im_id, &r);
    if (!inserted && r.score > it->second->score) it->second = &r;
  }
  std::vector<int> ids;
  std::vector<Eigen::Isometry3d> gt_poses, pred;
  std::vector<bool> has;
  for (const auto& [im_id, list] : gt) {
    for (const BopGt& g : list) {
      if (g.obj_id != o.obj_id) continue;
      ids.push_back(im_id);
      gt_poses.push_back(g.cam_from_model);
      auto it = best.find(im_id);
      has.push_back(it != best.end());
      pred.push_back(it != best.end() ? it->second->cam_from_obj : Eigen::Isometry3d::Identity());
      break;  // one instance per image (the first), as in the pipeline
    }
  }
  Require(!ids.empty(), "eval", "object " + std::to_string(o.obj_id) + " is in no GT frame");
  if (o.align_first_frame) {
    const auto first = std::find(has.begin(), has.end(), true);
    if (first != has.end()) {
      const size_t k0 = size_t(first - has.begin());
      pred = AlignToFirstFrame(std::move(pred), gt_poses[k0], k0);
    }
  }
  PoseEvalResult res;
  res.obj_id = o.obj_id;
  res.n_frames = ids.size();
  std::vector<double> add, adds;
  const double inf = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < ids.size(); ++k) {
    FramePoseError f;
    f.im_id = ids[k];
    f.has_result = has[k];
    f.add_m = has[k] ? errors.Add(pred[k], gt_poses[k]) : inf;
    f.adds_m = has[k] ? errors.Adds(pred[k], gt_poses[k]) : inf;
    if (has[k]) add.push_back(f.add_m), adds.push_back(f.adds_m);
    res.frames.push_back(f);
  }
  res.n_results = add.size();
  res.add_auc = VocAuc(add, res.n_frames, o.auc_max_m);
  res.adds_auc = VocAuc(adds, res.n_frames, o.auc_max_m);
  res.add_mean_m = Mean(add), res.adds_mean_m = Mean(adds);
  res.add_median_m = Median(add), res.adds_median_m = Median(adds);
  return res;
}

nlohmann::json PoseEvalResult::ToJson(bool per_frame) const {
  nlohmann::json j = {{"obj_id", obj_id},
                      {"n_frames", n_frames},
                      {"n_results", n_results},
                      {"add_auc", add_auc},
                      {"adds_auc", adds_auc},
                      {"add_mean_mm", Num(add_mean_m * 1e3)},
                      {"adds_mean_mm", Num(adds_mean_m * 1e3)},
                      {"add_median_mm", Num(add_median_m * 1e3)},
                      {"adds_median_mm", Num(adds_median_m * 1e3)}};
  if (per_frame) {
    for (const FramePoseError& f : frames)
      j["frames"].push_back({{"im_id", f.im_id}, {"add_mm", Num(f.add_m * 1e3)}, {"adds_mm", Num(f.adds_m * 1e3)}});
  }
  return j;
}

}  // namespace hippo
