#include "hippo/track/register.h"

#include <algorithm>
#include <cmath>

#include "hippo/geometry/rotation.h"
#include "hippo/util/enum_names.h"
#include "hippo/util/error.h"
#include "hippo/util/parallel.h"
#include "hippo/util/timer.h"

namespace hippo {

HIPPO_ENUM_NAMES(RegisterStatus, "register status", {RegisterStatus::kNotRun, "not_run"},
                 {RegisterStatus::kOk, "ok"},
                 {RegisterStatus::kEmptyMask, "empty_mask"},
                 {RegisterStatus::kTooLittleDepthInMask, "too_little_depth_in_mask"},
                 {RegisterStatus::kNoHypothesisInView, "no_hypothesis_in_view"},
                 {RegisterStatus::kRefinementFailed, "refinement_failed"}, )

void RegisterOptions::Check() const {
  Require(icosphere_subdivisions >= 0 && icosphere_subdivisions <= 3, "register",
          "icosphere_subdivisions must be in [0, 3]");
  Require(inplane >= 1 && inplane <= 72 && keep >= 1, "register", "bad hypothesis counts");
  Require(coarse_crop >= 16 && coarse_iterations >= 0 && fine_iterations >= 0, "register",
          "bad refinement settings");
  Require(distinct_deg > 0 && distinct_deg <= 180, "register", "distinct_deg must be in (0, 180]");
  Require(tie_share >= 0 && tie_share < 1, "register", "tie_share must be in [0, 1)");
}

std::vector<Eigen::Matrix3d> RotationHypotheses(const RegisterOptions& o) {
  o.Check();
  // Icosphere viewpoints: the icosahedron, subdivided (Open3D's own builder).
  auto ico = Mesh::CreateIcosahedron(1.0);
  if (o.icosphere_subdivisions > 0) ico = ico->SubdivideMidpoint(o.icosphere_subdivisions);
  ico->RemoveDuplicatedVertices();
  std::vector<Eigen::Matrix3d> out;
  for (const auto& v : ico->vertices_) {
    // The camera looks at the object along -view: the object's direction
    // towards the camera is `view` (object frame).
    const Eigen::Vector3d view = v.normalized();
    const Eigen::Vector3d z = -view;  // camera z axis in the object frame
    Eigen::Vector3d helper =
        std::abs(z.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d x = helper.cross(z).normalized(), y = z.cross(x);
    Eigen::Matrix3d obj_from_cam;
    obj_from_cam << x, y, z;
    for (int k = 0; k < o.inplane; ++k) {
      const Eigen::Matrix3d roll =
          Eigen::AngleAxisd(2 * M_PI * k / o.inplane, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      out.push_back(roll * obj_from_cam.transpose());  // cam_from_obj
    }
  }
  return out;
}

RegisterResult Register(const Refiner& refiner, const RgbdFrame& frame, const MaskImage& mask,
                        const RegisterOptions& o, const Eigen::Isometry3d* prior) {
  o.Check();
  frame.Check();
  Require(mask.SameSize(frame.camera.width, frame.camera.height), "register",
          "mask and frame sizes differ");
  RegisterResult res;
  // Translation: the mask's box centre at the median masked depth, pushed
  // back by half the radius (the visible surface is in front of the centre).
  int x0 = mask.width, y0 = mask.height, x1 = -1, y1 = -1;
  std::vector<float> z;
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) {
      if (!mask.at(x, y)) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      if (frame.depth.at(x, y) > 0) z.push_back(frame.depth.at(x, y));
    }
  if (z.size() < 30) {
    res.status = z.empty() && x1 < 0 ? RegisterStatus::kEmptyMask
                                     : RegisterStatus::kTooLittleDepthInMask;
    res.message = std::to_string(z.size()) + " masked pixels with depth";
    return res;
  }
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  const double depth = z[z.size() / 2] + 0.5 * refiner.radius();
  const Eigen::Vector3d center_cam =
      frame.camera.Backproject(0.5 * (x0 + x1), 0.5 * (y0 + y1), depth);

  const auto rotations = RotationHypotheses(o);
  res.hypotheses = int(rotations.size());
  RefineOptions coarse = refiner.options();
  coarse.crop.size = o.coarse_crop;
  coarse.iterations = o.coarse_iterations;
  coarse.coarse_to_fine = false;
  coarse.silhouette_rotates = o.silhouette_rotates;
  // One Gauss–Newton step per render: the coarse pass only screens the
  // hypotheses, and its cost is per hypothesis (the tracker's 3 levels × 2
  // steps made registration 2.4× slower).
  coarse.color_levels = 1, coarse.level_iterations = 1;
  struct Candidate {
    Eigen::Isometry3d pose;
    double score;
  };
  std::vector<Candidate> cands;
  const auto t_coarse = SteadyClock::now();
  // Hypotheses are independent: refine them on all threads, each into its
  // own slot, so that the ranking does not depend on the scheduling.
  std::vector<RefineResult> coarse_res(rotations.size());
  ParallelFor(int(rotations.size()), [&](int i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = rotations[i];
    T.translation() = center_cam - rotations[i] * refiner.center();
    coarse_res[i] = refiner.Refine(frame, T, &mask, coarse);
  });
  for (const RefineResult& r : coarse_res)
    if (r.has_pose()) cands.push_back({r.cam_from_obj, r.fit.score});
  res.coarse_ms = MsSince(t_coarse);
  if (cands.empty()) {
    res.status = RegisterStatus::kNoHypothesisInView;
    res.message = std::to_string(rotations.size()) + " hypotheses, none rendered into the crop";
    return res;
  }
  std::stable_sort(cands.begin(), cands.end(),
                   [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  cands.resize(std::min<size_t>(cands.size(), size_t(o.keep)));
  if (prior && prior->matrix().allFinite()) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = prior->linear();
    T.translation() = center_cam - T.linear() * refiner.center();
    cands.push_back({T, 0});
  }
  RefineOptions fine = refiner.options();
  fine.iterations = o.fine_iterations;
  fine.silhouette_rotates = o.silhouette_rotates;
  fine.level_iterations = 1;  // several renders already: one step on each pyramid level
  RefineOptions score_only = fine;
  score_only.iterations = 0;
  const auto t_fine = SteadyClock::now();
  std::vector<RefineResult> fine_res(cands.size()), scored(cands.size());
  ParallelFor(int(cands.size()), [&](int i) {
    fine_res[i] = refiner.Refine(frame, cands[i].pose, &mask, fine);
    // Score the refined pose itself (a 0-iteration pass renders it once).
    if (fine_res[i].has_pose())
      scored[i] = refiner.Refine(frame, fine_res[i].cam_from_obj, &mask, score_only);
  });
  int top = -1;
  for (size_t i = 0; i < cands.size(); ++i)
    if (scored[i].has_pose() && (top < 0 || scored[i].fit.score > scored[top].fit.score)) top = int(i);
  const bool found = top >= 0;
  if (found) {
    const double best = scored[top].fit.score;
    const Eigen::Matrix3d& top_rot = fine_res[top].cam_from_obj.linear();
    for (size_t i = 0; i < cands.size(); ++i) {
      if (!scored[i].has_pose() ||
          RotationErrorDeg(fine_res[i].cam_from_obj.linear(), top_rot) <= o.distinct_deg)
        continue;
      if (scored[i].fit.score > res.runner_up_score) {
        res.runner_up_score = scored[i].fit.score;
        res.runner_up_deg = RotationErrorDeg(fine_res[i].cam_from_obj.linear(), top_rot);
      }
    }
    res.ambiguous = res.runner_up_score >= (1 - o.tie_share) * best;
    int pick = top;
    if (res.ambiguous && prior) {
      // A tie: the answer nearest to where the object was last seen.
      double nearest = 1e9;
      for (size_t i = 0; i < cands.size(); ++i) {
        if (!scored[i].has_pose() || scored[i].fit.score < (1 - o.tie_share) * best) continue;
        const double a = RotationErrorDeg(fine_res[i].cam_from_obj.linear(), prior->linear());
        if (a < nearest) nearest = a, pick = int(i);
      }
    }
    res.cam_from_obj = fine_res[pick].cam_from_obj;
    res.fit = scored[pick].fit;
  }
  res.fine_ms = MsSince(t_fine);
  res.status = found ? RegisterStatus::kOk : RegisterStatus::kRefinementFailed;
  if (!found) res.message = std::to_string(cands.size()) + " refined hypotheses, none scored";
  return res;
}

}  // namespace hippo
