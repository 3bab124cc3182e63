#include "hippo/track/tracker.h"

#include <algorithm>
#include <chrono>

#include "hippo/geometry/masks.h"
#include "hippo/util/enum_names.h"
#include "hippo/util/error.h"
#include "hippo/util/parallel.h"
#include "hippo/util/timer.h"

namespace hippo {

namespace {

// Rounding leaves a composed rotation slightly off orthonormal, and
// Isometry3d::inverse() transposes; composing velocity · pose every frame
// then doubled that error per frame (1e-16 to 1e-2 in 35 frames, and the
// sheared render turned the track away). Project back onto SO(3).
Eigen::Isometry3d Orthonormalized(const Eigen::Isometry3d& T) {
  Eigen::Isometry3d out = T;
  out.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  return out;
}

// `g` times the motion of the object whose centre is at `c` (camera frame):
// the same axis turned g times the angle about c, and c moved g times its
// displacement (scaling the camera-frame translation instead would move the
// centre off the path when the object turns).
Eigen::Isometry3d Scaled(const Eigen::Isometry3d& motion, double g, const Eigen::Vector3d& c) {
  const Eigen::AngleAxisd aa(motion.linear());
  const Eigen::Matrix3d R = Eigen::AngleAxisd(g * aa.angle(), aa.axis()).toRotationMatrix();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = R;
  out.translation() = c + g * (motion * c - c) - R * c;
  return out;
}

}  // namespace

double Tracker::PoseDistance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) const {
  // Displacement of the object's bounding sphere: centre shift plus the
  // arc its rim travels under the relative rotation [m].
  const Eigen::Vector3d c = refiner_->center();
  const double angle = Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle();
  return (a * c - b * c).norm() + refiner_->radius() * angle;
}

HIPPO_ENUM_NAMES(TrackStatus, "track status", {TrackStatus::kTracking, "tracking"},
                 {TrackStatus::kUncertain, "uncertain"}, {TrackStatus::kLost, "lost"})

void TrackerOptions::Check() const {
  refine.Check();
  reg.Check();
  spin.Check();
  Require(lost_score >= 0 && recover_score >= lost_score && recover_score <= 1, "tracker",
          "need 0 <= lost_score <= recover_score <= 1");
  Require(bad_frames_to_lose >= 1, "tracker", "bad_frames_to_lose must be >= 1");
  Require(velocity_gain >= 0 && velocity_gain <= 1, "tracker", "velocity_gain must be in [0, 1]");
  Require(threads >= 0 && threads <= 1024, "tracker", "threads must be in [0, 1024] (0: choose)");
}

Tracker::Tracker(const Mesh& mesh, const TrackerOptions& options, const std::vector<float>& vertex_confidence)
    : options_(options),
      team_(options.threads),
      refiner_(std::make_shared<Refiner>(mesh, options.refine, vertex_confidence)) {
  options_.Check();
}

void Tracker::Reset(const Eigen::Isometry3d& cam_from_obj) {
  Require(cam_from_obj.matrix().allFinite(), "tracker", "initial pose is not finite");
  pose_ = last_good_ = cam_from_obj;
  ForgetMotion();
  ForgetPredictionErrors();
  status_ = TrackStatus::kTracking;
  bad_ = 0;
  first_score_ = -1;
  recent_score_ = recent_ncc_ = -1;
  since_spin_check_ = options_.spin.gap_frames;
}

RegisterResult Tracker::Start(const RgbdFrame& frame, const MaskImage& mask) {
  const RegisterResult r = Register(*refiner_, frame, mask, options_.reg);
  if (r.ok()) {
    pose_ = last_good_ = r.cam_from_obj;
    ForgetMotion();
    ForgetPredictionErrors();
    status_ =
        r.fit.score >= options_.recover_score ? TrackStatus::kTracking : TrackStatus::kUncertain;
    bad_ = 0;
    first_score_ = 1.0;  // a registered pose is not known to be right: absolute scores
    recent_score_ = recent_ncc_ = -1;
    since_spin_check_ = options_.spin.gap_frames;
  }
  return r;
}

void Tracker::ForgetMotion() {
  velocity_.setIdentity();
  has_velocity_ = false;
}

void Tracker::ForgetPredictionErrors() { moving_error_ = still_error_ = 0; }

void Tracker::SwapMesh(const Mesh& mesh) {
  SwapRefiner(std::make_shared<Refiner>(mesh, options_.refine));
}

void Tracker::SwapRefiner(std::shared_ptr<const Refiner> refiner) {
  std::lock_guard<std::mutex> lock(swap_mutex_);
  pending_ = std::move(refiner);
  pending_new_geometry_ = true;
}

void Tracker::SwapColors(const std::vector<Eigen::Vector3d>& colors, const std::vector<float>& confidence) {
  std::lock_guard<std::mutex> lock(swap_mutex_);
  pending_ = (pending_ ? pending_ : refiner_)->WithColors(colors, confidence);
}

double Tracker::ScoreScale() const {
  if (!options_.relative_scores || first_score_ < 0) return 1.0;
  // Floored at lost_score: a first frame the mesh barely explains must not
  // leave thresholds that no frame can fall below.
  return std::clamp(first_score_, options_.lost_score, 1.0);
}

TrackResult Tracker::Track(const RgbdFrame& frame, const MaskImage* mask) {
  last_threads_ = team_.Next();
  const TeamScope scope(last_threads_);
  const auto t0 = std::chrono::steady_clock::now();
  last_check_ms_ = 0;
  TrackResult out = TrackFrame(frame, mask);
  // A spin check costs 11 refinements: left out of what the team choice
  // learns a frame costs, or one check would make its setting look slow.
  team_.Report(last_threads_, std::max(0.0, MsSince(t0) - last_check_ms_));
  return out;
}

TrackResult Tracker::TrackFrame(const RgbdFrame& frame, const MaskImage* mask) {
  bool swapped = false;
  {
    std::lock_guard<std::mutex> lock(swap_mutex_);
    if (pending_) refiner_ = std::move(pending_), swapped = pending_new_geometry_;
    pending_new_geometry_ = false;
  }
  TrackResult out;
  // A new mesh fits at its own level (its colours, its back): the spin
  // check's reference starts again with it (SpinCheckOptions::gap_frames).
  if (swapped) recent_score_ = -1, since_spin_check_ = 0;
  if (status_ == TrackStatus::kLost && options_.reregister_when_lost && mask &&
      CountMask(*mask) > 30) {
    // Lost: start again from the segmenter's mask, the last good pose
    // deciding between answers that fit equally well (a symmetric shape).
    const RegisterResult g = Register(*refiner_, frame, *mask, options_.reg, &last_good_);
    out.ambiguous = g.ambiguous;
    if (g.ambiguous)
      out.message = "re-registered among tied answers (runner-up " + std::to_string(g.runner_up_deg) +
                    " deg away): kept the one nearest to the last good pose";
    // Accepted at the relative score too: the absolute one (a registered
    // pose is not known to be right) lost more on the even half lying (the
    // hole puncher 74.7 -> 71.8 ADD AUC; the cup 81.8 -> 64.4 held out).
    if (g.ok() && g.fit.score >= Recover()) {
      pose_ = last_good_ = g.cam_from_obj;
      ForgetMotion();
      recent_score_ = -1;  // the spin check's reference starts again here
      status_ = TrackStatus::kTracking;
      bad_ = 0;
      out.cam_from_obj = pose_;
      out.fit = g.fit;
      out.score = g.fit.score;
      out.status = status_;
      return out;
    }
  }
  const Eigen::Isometry3d previous = pose_;
  // The model is judged by the whole motion; the start takes a share of it.
  const Eigen::Isometry3d moved = velocity_ * pose_;
  const bool predict = options_.velocity_gain > 0 && moving_error_ < 0.5 * still_error_;
  const Eigen::Isometry3d start =
      predict ? Scaled(velocity_, options_.velocity_gain, pose_ * refiner_->center()) * pose_
              : previous;
  const RefineResult r = refiner_->Refine(frame, start, mask);
  out.fit = r.fit;
  if (!r.ok())
    out.message = std::string("refiner: ") + ToString(r.status) +
                  (r.message.empty() ? "" : " (" + r.message + ")");
  out.score = r.has_pose() ? r.fit.score : 0.0;
  // Keep the old pose when the refinement had nothing to work with.
  const bool updated = r.has_pose() && r.cam_from_obj.matrix().allFinite();
  if (updated) pose_ = Orthonormalized(r.cam_from_obj);
  // The spin check (track/spin_check.h): a fit that drops below the recent
  // ones while the shape still fits is how a slipped turn about the up axis
  // shows; the refined turns decide.
  bool turned = false;
  ++since_spin_check_;
  const SpinCheckOptions& sc = options_.spin;
  if (updated && !swapped && sc.drop > 0 && recent_score_ > 0 &&
      since_spin_check_ >= sc.gap_frames && out.score < (1 - sc.drop) * recent_score_) {
    since_spin_check_ = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const SpinCheckResult c = CheckSpin(*refiner_, frame, mask, pose_, sc, recent_ncc_);
    last_check_ms_ = MsSince(t0);
    out.spin_checked = true;
    out.ambiguous = out.ambiguous || c.ambiguous;
    if (c.turned) {
      turned = true;
      pose_ = Orthonormalized(c.cam_from_obj);
      out.fit = c.fit;
      out.score = c.fit.score;
      out.spin_turn_deg = c.turn_deg;
    }
  }
  out.cam_from_obj = pose_;
  // The motion is trusted only between two well-fitting frames on the same
  // mesh (a new mesh moves the refined pose by its own difference).
  // TrackerOptions::relative_scores: the first frame after Reset() is at a
  // known pose, so its score is what this mesh reaches when the pose is right
  // (no pose on that frame: the absolute scores).
  if (first_score_ < 0) first_score_ = updated ? out.score : 1.0;
  // A turn the spin check took is a correction, not a motion.
  const bool good = updated && out.score >= Recover() && !swapped && !turned;
  if (good && status_ == TrackStatus::kTracking && has_velocity_) {
    // How far each guess was from where the object turned out to be.
    const double a = kPredictionErrorDecay;
    moving_error_ = a * moving_error_ + (1 - a) * PoseDistance(pose_, moved);
    still_error_ = a * still_error_ + (1 - a) * PoseDistance(pose_, previous);
  }
  has_velocity_ = good && status_ == TrackStatus::kTracking;
  // No projection needed: the motion is recomputed every frame from two
  // projected poses, so its rounding never compounds.
  velocity_ = has_velocity_ ? pose_ * previous.inverse() : Eigen::Isometry3d::Identity();
  if (out.score >= Recover()) {
    bad_ = 0;
    status_ = TrackStatus::kTracking;
    last_good_ = pose_;
    // About 3 frames of memory: a slipped turn lowers the score over a few.
    recent_score_ = recent_score_ < 0 ? out.score : 0.7 * recent_score_ + 0.3 * out.score;
    // What a right pose has looked like lately: a decaying maximum, which a
    // few poorly fitting frames (a swap's stale colours) do not pull down.
    recent_ncc_ = std::max(out.fit.color_ncc, kNccDecay * recent_ncc_);
  } else if (out.score < Lost()) {
    if (++bad_ >= options_.bad_frames_to_lose)
      status_ = TrackStatus::kLost, recent_score_ = -1;
    else if (status_ == TrackStatus::kTracking)
      status_ = TrackStatus::kUncertain;
  } else if (status_ == TrackStatus::kTracking) {
    status_ = TrackStatus::kUncertain;  // between the thresholds: hold, flag
  }
  out.status = status_;
  return out;
}

}  // namespace hippo
