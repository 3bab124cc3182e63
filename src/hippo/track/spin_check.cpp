#include "hippo/track/spin_check.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "hippo/util/error.h"
#include "hippo/util/parallel.h"

namespace hippo {

void SpinCheckOptions::Check() const {
  Require(drop >= 0 && drop < 1, "spin check", "drop must be in [0, 1)");
  Require(tie < margin, "spin check", "tie must be below margin (no turn could be taken)");
  Require(margin >= 0 && ncc_margin >= 0 && tie >= 0, "spin check",
          "margin, ncc_margin and tie must be >= 0");
  Require(ncc_floor_share >= 0 && ncc_floor_share <= 1, "spin check",
          "ncc_floor_share must be in [0, 1]");
  Require(gap_frames >= 1, "spin check", "gap_frames must be >= 1");
  Require(screen_keep >= 0 && screen_crop_px >= 16 && screen_crop_px <= 1024, "spin check",
          "screen_keep must be >= 0 and screen_crop_px in [16, 1024]");
  Require(axis_share >= 0 && axis_share <= 1, "spin check", "axis_share must be in [0, 1]");
  Require(screen_apart_deg >= 0 && screen_apart_deg <= 180, "spin check",
          "screen_apart_deg must be in [0, 180]");
  Require(distinct_deg > 0 && distinct_deg <= 180, "spin check",
          "distinct_deg must be in (0, 180]");
  for (double a : angles_deg)
    Require(std::isfinite(a) && std::abs(a) <= 180 && a != 0, "spin check",
            "angles_deg must be finite, non-zero and within [-180, 180]");
}

Eigen::Isometry3d TurnedAboutZ(const Eigen::Isometry3d& cam_from_obj, const Eigen::Vector3d& center,
                               double deg) {
  return TurnedAbout(cam_from_obj, center, Eigen::Vector3d::UnitZ(), deg);
}

Eigen::Isometry3d TurnedAbout(const Eigen::Isometry3d& cam_from_obj, const Eigen::Vector3d& center,
                              const Eigen::Vector3d& axis, double deg) {
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.linear() = Eigen::AngleAxisd(deg * M_PI / 180, axis.normalized()).toRotationMatrix();
  turn.translation() = center - turn.linear() * center;
  return cam_from_obj * turn;
}

namespace {
// How far apart two turns about one axis are [deg], in [0, 180].
double TurnsApartDeg(double a, double b) { return std::abs(std::remainder(a - b, 360.0)); }
}  // namespace

std::vector<double> KeptTurns(const std::vector<double>& angles_deg,
                              const std::vector<double>& scores, int keep, double apart_deg) {
  Require(angles_deg.size() == scores.size(), "spin check", "one screen score per turn");
  std::vector<int> order(angles_deg.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return scores[a] > scores[b]; });
  // The best, then the best at least apart_deg from every kept one:
  // neighbouring starts tend to refine into one basin, so a slot goes to
  // another basin (non-maximum suppression); then the rest fill up.
  std::vector<double> kept;
  std::vector<bool> taken(order.size(), false);
  auto apart = [&](double a) {
    for (double k : kept)
      if (TurnsApartDeg(a, k) < apart_deg) return false;
    return true;
  };
  for (int pass = 0; pass < 2; ++pass)
    for (int i : order)
      if (int(kept.size()) < keep && !taken[i] && scores[i] >= 0 &&
          (pass == 1 || apart(angles_deg[i])))
        kept.push_back(angles_deg[i]), taken[i] = true;
  return kept;
}

SpinCheckResult CheckSpin(const Refiner& refiner, const RgbdFrame& frame, const MaskImage* mask,
                          const Eigen::Isometry3d& tracked, const SpinCheckOptions& o,
                          double recent_ncc) {
  SpinCheckResult out;
  out.cam_from_obj = tracked;
  const RefineResult base = refiner.Refine(frame, tracked, mask);
  ++out.hypotheses;
  if (!base.has_pose()) return out;
  out.tracked_score = base.fit.score;
  out.fit = base.fit;
  // About an axis through the object's centre (object frame): the start
  // is off the true axis where the centre is (a handle moves the box
  // centre); the refinement takes that translation out.
  const Eigen::Vector3d c = refiner.center();
  // Lying on its side, a can's turn that depth cannot see is about a
  // horizontal axis (track/symmetry_axis.h).
  const SymmetryAxis& sym = refiner.symmetry();
  const bool other_axis = o.axis_share > 0 && sym.Share() <= o.axis_share;
  const Eigen::Vector3d axis = other_axis ? sym.axis : Eigen::Vector3d::UnitZ();
  out.axis = axis;
  double best = base.fit.score, best_deg = 0;
  Eigen::Isometry3d best_pose = base.cam_from_obj;
  FitScore best_fit = base.fit;
  struct Tried {
    double deg, score;
  };
  std::vector<Tried> tried;
  std::vector<double> angles = o.angles_deg;
  if (o.screen_keep > 0 && size_t(o.screen_keep) < angles.size()) {
    // The screen: the same refinement at registration's coarse settings
    // (but the outline does not turn the pose, as when tracking).
    // Independent turns, each into its own slot: the ranking does not
    // depend on the scheduling.
    RefineOptions cheap = refiner.options();
    cheap.crop.size = o.screen_crop_px;
    cheap.coarse_to_fine = false;
    cheap.color_levels = 1, cheap.level_iterations = 1;
    std::vector<double> screened(angles.size(), -1.0);
    ParallelFor(int(angles.size()), [&](int i) {
      const RefineResult r =
          refiner.Refine(frame, TurnedAbout(tracked, c, axis, angles[i]), mask, cheap);
      if (r.has_pose() && r.cam_from_obj.matrix().allFinite() && std::isfinite(r.fit.score))
        screened[i] = r.fit.score;
    });
    out.hypotheses += int(angles.size());
    angles = KeptTurns(angles, screened, o.screen_keep, o.screen_apart_deg);
  }
  out.refined_deg = angles;
  for (double deg : angles) {
    const RefineResult r = refiner.Refine(frame, TurnedAbout(tracked, c, axis, deg), mask);
    ++out.hypotheses;
    if (!r.has_pose() || !r.cam_from_obj.matrix().allFinite()) continue;
    // Appearance decides (issue 18): a turn must fit the confident colours
    // better too, not only the depth and the outline, where the mesh's
    // invented back (a handle the prior guessed) can fit better at a wrong
    // turn. No floor without a positive recent NCC.
    const bool looks_better =
        r.fit.color_ncc >= base.fit.color_ncc + o.ncc_margin &&
        (recent_ncc <= 0 || r.fit.color_ncc >= o.ncc_floor_share * recent_ncc);
    tried.push_back({deg, r.fit.score});
    if (looks_better && r.fit.score > best)
      best = r.fit.score, best_deg = deg, best_pose = r.cam_from_obj, best_fit = r.fit;
  }
  // A tie between turns started more than distinct_deg apart, or with the
  // tracked pose, any of them (also those appearance did not prefer): the
  // view does not decide, keep the track. Comparing the refined poses
  // instead (two starts refining to one answer are no tie) and only the
  // preferred turns was tried: the painted mug's slip then went on at frame
  // 49, ADD AUC 92.4 -> 67.2.
  for (const Tried& t : tried) {
    if (TurnsApartDeg(t.deg, best_deg) > o.distinct_deg && t.score >= best - o.tie)
      out.ambiguous = true;
  }
  if (best_deg != 0 && std::abs(base.fit.score - best) <= o.tie) out.ambiguous = true;
  if (best_deg != 0 && !out.ambiguous && best >= base.fit.score + o.margin) {
    out.turned = true;
    out.cam_from_obj = best_pose;
    out.fit = best_fit;
    out.turn_deg = best_deg;
  }
  return out;
}

}  // namespace hippo
