#pragma once
// Global registration (paper §III-B uses FoundationPose's hypotheses +
// refiner + scorer): rotation hypotheses from an icosphere of viewpoints
// times in-plane rotations, translation from the mask's box centre at the
// median masked depth, a cheap coarse pass that scores every hypothesis
// after one small refinement, then full refinement of the best few.
#include <Eigen/Geometry>
#include <vector>

#include "hippo/track/refiner.h"

namespace hippo {

struct RegisterOptions {
  int icosphere_subdivisions = 1;  // 0: 12 viewpoints, 1: 42, 2: 162
  // In-plane rotations per viewpoint. 12 (was 6): from scratch on every 10th
  // frame of issue 18's noisy handheld sequences (GT mesh and mask, a pose
  // within 15 deg and 2 cm), chosen on the even-id half: 137 -> 140 of 144
  // (the mug 10 -> 12); held out 199 -> 205 of 216 (the two scissors 11 ->
  // 17 of 24); 0.33 -> 0.46 s a call (docs/tracker-tuning.md).
  int inplane = 12;
  int coarse_crop = 48;            // crop side of the coarse pass [px]
  int coarse_iterations = 2;
  int keep = 12;  // hypotheses refined at full resolution
  int fine_iterations = 5;
  // The silhouette also turns the pose (see RefineOptions::silhouette_rotates):
  // a hypothesis starts up to 30° off, where the outline is the strongest cue
  // to rotation (docs/tracker-tuning.md).
  bool silhouette_rotates = true;
  // Refined hypotheses more than distinct_deg apart in rotation are
  // different answers; when the runner-up scores within tie_share of the
  // best, depth, outline and confident appearance cannot tell them apart (a
  // can's turn, a box's flip): the result is flagged ambiguous and, given a
  // prior pose (the last good one), the tied answer nearest to it wins.
  double distinct_deg = 30;
  double tie_share = 0.05;
  void Check() const;
};

enum class RegisterStatus {
  kNotRun,  // a result no registration filled in
  kOk,
  kEmptyMask,
  kTooLittleDepthInMask,  // < 30 masked pixels with depth
  kNoHypothesisInView,    // no hypothesis rendered into the crop
  kRefinementFailed,      // no refined hypothesis could be scored
};
const char* ToString(RegisterStatus s);
RegisterStatus RegisterStatusFromString(const std::string& s);

struct RegisterResult {
  RegisterStatus status = RegisterStatus::kNotRun;
  std::string message;  // why, when status != kOk
  Eigen::Isometry3d cam_from_obj = Eigen::Isometry3d::Identity();
  FitScore fit;
  int hypotheses = 0;
  double coarse_ms = 0;  // every hypothesis, small crop
  double fine_ms = 0;    // the kept ones, full crop, and their scores
  // The best distinct answer other than the one returned (its score; 0 and
  // 0 deg when there is none) and whether it tied (RegisterOptions).
  double runner_up_score = 0, runner_up_deg = 0;
  bool ambiguous = false;
  bool ok() const { return status == RegisterStatus::kOk; }
};

// `mask` is required (it gives the translation and the silhouette term).
// `prior` (optional): the last good pose, e.g. before an occlusion. Its
// rotation joins the refined hypotheses and decides ties.
RegisterResult Register(const Refiner& refiner, const RgbdFrame& frame, const MaskImage& mask,
                        const RegisterOptions& options = {}, const Eigen::Isometry3d* prior = nullptr);

// The hypothesis rotations (cam_from_obj linear parts) for a viewing ray.
std::vector<Eigen::Matrix3d> RotationHypotheses(const RegisterOptions& options);

}  // namespace hippo
