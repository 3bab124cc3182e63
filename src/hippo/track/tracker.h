#pragma once
// The stateful tracker (paper §III-B): refine from the previous pose every
// frame, declare the track lost by the fit score with hysteresis (one bad
// frame does not flip the state), and take a new mesh between frames.
#include <Eigen/Geometry>
#include <memory>
#include <mutex>
#include <string>

#include "hippo/track/refiner.h"
#include "hippo/track/register.h"
#include "hippo/track/spin_check.h"
#include "hippo/util/adaptive_team.h"

namespace hippo {

enum class TrackStatus { kTracking, kUncertain, kLost };
const char* ToString(TrackStatus s);
TrackStatus TrackStatusFromString(const std::string& s);

struct TrackerOptions {
  RefineOptions refine;              // iterations = 2 when tracking
  double lost_score = 0.25;          // below: a bad frame
  double recover_score = 0.45;       // at or above: tracking again
  int bad_frames_to_lose = 3;        // consecutive bad frames before kLost
  // Both scores are shares of the score of the first frame after Reset()
  // (assumed at a right pose: the dreamer's, or a GT pose), floored at
  // lost_score: a prior that explains its own first frame poorly (a
  // watering can scores 0.59 there, a drill lying on its side 0.43) is not
  // judged lost at a right pose, so its keyframes and updates come. The
  // share stays when the mesh is swapped; a re-registration is accepted at
  // the relative recover score too. Start() (a registered pose) uses the
  // absolute scores. On since issue 18's sweep, chosen on the even-id half
  // between off, shares of min(1, s0 / 0.8) and of s0
  // (docs/tracker-tuning.md): model-free at 3.4 deg a frame, upright and
  // lying, even mean ADD AUC 93.7 -> 94.9 and 80.4 -> 83.1; held out
  // 91.5 -> 95.8 and 85.6 -> 92.5.
  bool relative_scores = true;
  bool reregister_when_lost = true;  // lost + a mask given: global registration
  // Start each refinement from the previous pose moved on by this share of
  // the last frame-to-frame motion (KISS-ICP's constant-velocity model),
  // while that guess has been the better one (decaying means of both
  // guesses' distance to the refined pose). Lost, uncertain and re-registered
  // frames forget the motion; 0 turns it off. 1 (the full velocity) since
  // issue 18's sweep (bench/track_sweep.sh), chosen on the even-id half: a
  // painted can at 6.8 deg a frame 63.4 -> 99.3 ADD AUC, no sequence of 36
  // worse; the odd half: the tomato can at 3.4 deg 62.5 -> 99.7, none of 12
  // worse. On a shaking hand the previous pose wins and the gain is unused.
  double velocity_gain = 1.0;
  // Threads per frame: 0 chooses each frame between one and all by their
  // recent cost (util/adaptive_team.h: under CPU load one thread is faster);
  // n > 0 always uses n. The poses are the same either way.
  int threads = 0;
  RegisterOptions reg;
  // The turn about the object's up axis tried when a frame's fit drops
  // (track/spin_check.h); spin.drop = 0 turns it off.
  SpinCheckOptions spin;
  void Check() const;
};

struct TrackResult {
  Eigen::Isometry3d cam_from_obj = Eigen::Isometry3d::Identity();
  double score = 0;
  TrackStatus status = TrackStatus::kLost;
  std::string message;  // the refiner's status when it stopped early or gave no pose
  FitScore fit;
  // Re-registration found several answers that fit equally well (a can's
  // turn, a box's flip; RegisterOptions::tie_share) and kept the one nearest
  // to the last good pose.
  bool ambiguous = false;
  // The spin check ran on this frame (TrackerOptions::spin), and the turn it
  // took [deg] (0: the tracked pose stayed).
  bool spin_checked = false;
  double spin_turn_deg = 0;
};

class Tracker {
 public:
  // vertex_confidence: the mesh's colour confidence (Refiner), or empty.
  Tracker(const Mesh& mesh, const TrackerOptions& options, const std::vector<float>& vertex_confidence = {});
  // Starts (or restarts) the track at a known pose.
  void Reset(const Eigen::Isometry3d& cam_from_obj);
  // Starts the track by global registration (needs the object's mask).
  RegisterResult Start(const RgbdFrame& frame, const MaskImage& mask);
  // Refines from the previous pose. When the track is lost and `mask` is
  // given (the segmenter's), it re-registers instead.
  TrackResult Track(const RgbdFrame& frame, const MaskImage* mask = nullptr);
  // Thread-safe: the next Track() call uses the new mesh (the update stage).
  void SwapMesh(const Mesh& mesh);
  // The same with a refiner built elsewhere (e.g. on the update thread,
  // which then also pays for the refiner's mesh preparation).
  void SwapRefiner(std::shared_ptr<const Refiner> refiner);
  // The next Track() renders the mesh with these vertex colours and colour
  // confidence (update/color_fusion.h; one per vertex of the newest mesh
  // given). Unlike a new mesh, new colours keep the motion model. Throws
  // InputError for a textured mesh.
  void SwapColors(const std::vector<Eigen::Vector3d>& colors, const std::vector<float>& confidence);
  const TrackerOptions& options() const { return options_; }
  int last_threads() const { return last_threads_; }  // the team of the last Track()
  const Eigen::Isometry3d& cam_from_obj() const { return pose_; }  // the last tracked pose
  TrackStatus status() const { return status_; }

 private:
  TrackResult TrackFrame(const RgbdFrame& frame, const MaskImage* mask);
  double ScoreScale() const;
  double Recover() const { return options_.recover_score * ScoreScale(); }
  double Lost() const { return options_.lost_score * ScoreScale(); }
  double first_score_ = -1;  // the first tracked frame's score after Reset() (1: Start())
  TrackerOptions options_;
  AdaptiveTeam team_;
  int last_threads_ = 0;
  std::shared_ptr<const Refiner> refiner_;
  std::shared_ptr<const Refiner> pending_;
  bool pending_new_geometry_ = false;  // pending_ came with a new mesh (not only colours)
  std::mutex swap_mutex_;
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d last_good_ = Eigen::Isometry3d::Identity();  // the last kTracking pose
  // Weight of the past in the mean prediction errors (about 5 frames).
  static constexpr double kPredictionErrorDecay = 0.8;
  double PoseDistance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) const;
  void ForgetMotion();
  void ForgetPredictionErrors();  // a new track (Reset, Start), not a re-registration
  Eigen::Isometry3d velocity_ = Eigen::Isometry3d::Identity();  // pose_t · pose_{t-1}⁻¹
  bool has_velocity_ = false;
  double moving_error_ = 0, still_error_ = 0;  // decaying means [m]
  TrackStatus status_ = TrackStatus::kLost;
  int bad_ = 0;
  // Decaying mean of the recent tracking frames' scores (-1: none yet;
  // restarted at a mesh swap) and the frames since the last spin check.
  double recent_score_ = -1;
  double recent_ncc_ = -1;  // the colour NCC's decaying maximum, kept across mesh swaps
  static constexpr double kNccDecay = 0.95;  // a share a frame
  int since_spin_check_ = 0;
  double last_check_ms_ = 0;  // the spin check's share of this frame's time
};

}  // namespace hippo
