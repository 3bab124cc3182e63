#pragma once
// The spin check (issue 18 item 4): when a tracked frame's fit drops, try the
// pose turned about the object's up axis (or a lying can's own axis, see
// axis_share) by a fixed set of angles, screen them cheaply, refine the best
// few and keep the best when it fits and looks clearly better. Depth pins a mug's
// or a can's shape but not its turn about that axis; a wrong pull there (a
// handle the prior guessed, a smooth paint) grows by the refiner's first-step
// clamp every frame, and no local step comes back from 30 degrees. The refined
// hypotheses' scores (depth inliers x confident appearance x outline) rank
// the turn well where the tracked pose has slipped: on the model-free painted
// mug (YCB-V 14) 10-90 degrees off, the best of 13 turns landed 2-11 degrees
// from the truth. Defaults and their measurements: docs/tracker-tuning.md.
#include <Eigen/Geometry>
#include <vector>

#include "hippo/track/refiner.h"

namespace hippo {

struct SpinCheckOptions {
  // Run when the frame's score falls below (1 - drop) x the recent scores'
  // decaying mean; 0: never.
  double drop = 0.07;
  // A turned hypothesis replaces the tracked pose when its refined score
  // exceeds the tracked pose's (refined the same way) by this much.
  double margin = 0.03;
  // ... and its colour NCC (confident colours only) that of the tracked pose
  // by this much.
  double ncc_margin = 0.05;
  // ... and at least this share of the NCC the track has been seeing (a
  // turn that is only less wrong is no evidence: right after a mesh swap the
  // right pose of the mustard bottle showed 0.42 where it had shown 0.75,
  // and its half turn 0.43).
  double ncc_floor_share = 0.7;
  // At most one check in this many frames (each costs screen_keep + 1 full
  // refinements and one small one per angle, about 5 x the frame's own);
  // after a mesh swap the first
  // may come gap_frames - 1 frames later, against the swap frame's score.
  // 2, not 5: a slip runs away at up to 40 degrees a frame.
  int gap_frames = 2;
  // Turns tried about the object frame's z axis (or the axis axis_share
  // picks) through its centre [deg].
  // The dreamer's object frame has z along the support normal; a GT mesh's
  // is the model's (the BOP / YCB convention puts a can's axis there). Up to
  // 90 degrees: a slip is caught while it grows; a half turn is where a box
  // or a bottle looks alike both ways, and with a swap's stale colours the
  // sugar box and the mustard bottle took it wrongly.
  std::vector<double> angles_deg = {-90, -60, -45, -30, -15, 15, 30, 45, 60, 90};
  // Turns started more than distinct_deg apart (or a turn and the tracked
  // pose) scoring within tie of the best: the turn is ambiguous, reported,
  // and the tracked pose stays. Only the turns refined in full are compared:
  // one the screen dropped cannot block a turn any more.
  double distinct_deg = 30;
  double tie = 0.01;
  // The turns go about the mesh's symmetry axis (Refiner::symmetry(), a
  // principal axis more than 30 degrees from z) instead of z when turning
  // the mesh about it moves its surface at most this share of what a turn
  // about z does, above the samples' spacing (SymmetryAxis::Share; 0:
  // always z): a can lying on its side. 0.2, chosen on the even half of
  // issue 18's lying orbits: the painted tomato can's meshes 0.13-0.17, the
  // banana's 0.27-0.46 (held out: the tomato soup can 0.13-0.18, the chef can
  // 0.02-0.05; the YCB banana 0.22-0.35, the mustard bottle, scissors,
  // pitcher and drill 0.25 and more). At 0.5 the banana took it and lost.
  double axis_share = 0.2;
  // Screening: every turn is first refined cheaply (a screen_crop_px crop,
  // one pyramid level, one step per render: registration's coarse pass
  // except that the outline does not turn the pose), and only screen_keep
  // of them are refined in full (0: all, no screen): the screen's best,
  // then the best at least screen_apart_deg from every kept one
  // (neighbouring starts tend to refine into one basin; a slot goes to
  // another). A check then costs 2.4x less (11 full refinements -> 4 and 10
  // small ones). Chosen on the even half of issue 18's model-free orbits
  // (docs/tracker-tuning.md): without the spacing the painted mug's check at
  // frame 60 kept -60, -45, -30 and refined -60 into a worse basin than -90.
  int screen_keep = 3;
  int screen_crop_px = 32;  // [px]
  double screen_apart_deg = 30;
  void Check() const;
};

struct SpinCheckResult {
  bool turned = false;  // the pose below replaces the tracked one
  Eigen::Isometry3d cam_from_obj = Eigen::Isometry3d::Identity();
  FitScore fit;
  double turn_deg = 0;       // the kept turn (0: the tracked pose)
  double tracked_score = 0;  // the tracked pose refined once more
  bool ambiguous = false;    // a distinct turn tied with the best
  int hypotheses = 0;        // refinements run, the screen's included
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // the turns' axis (object frame)
  std::vector<double> refined_deg;  // the turns refined in full (after the screen) [deg]
};

// `cam_from_obj` turned by `deg` about `axis` (object frame) through
// `center` (object frame): the hypotheses CheckSpin refines.
Eigen::Isometry3d TurnedAbout(const Eigen::Isometry3d& cam_from_obj, const Eigen::Vector3d& center,
                              const Eigen::Vector3d& axis, double deg);
// The same about the object frame's z axis.
Eigen::Isometry3d TurnedAboutZ(const Eigen::Isometry3d& cam_from_obj, const Eigen::Vector3d& center,
                               double deg);

// The screen's choice: of `angles_deg` (their screen `scores`, higher is
// better; < 0: the screen failed, never kept), the best, then the best at
// least `apart_deg` from every one kept, up to `keep`; short of such turns,
// the next best fill up. Ties keep the list's order.
std::vector<double> KeptTurns(const std::vector<double>& angles_deg,
                              const std::vector<double>& scores, int keep, double apart_deg);

// `tracked`: the frame's refined pose. Refines it once more (the fair
// baseline), screens every turned hypothesis and refines the kept ones with
// `refiner`'s options.
// `recent_ncc`: the colour NCC of the recent tracked frames (<= 0: none, no
// floor).
SpinCheckResult CheckSpin(const Refiner& refiner, const RgbdFrame& frame, const MaskImage* mask,
                          const Eigen::Isometry3d& tracked, const SpinCheckOptions& options,
                          double recent_ncc = -1);

}  // namespace hippo
