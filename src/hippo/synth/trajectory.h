#pragma once
// Camera trajectories around an object standing on a table (world frame:
// table plane z = 0, z up, object centred above the origin).
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace hippo {

enum class TrajectoryKind {
  kLoop16,    // the paper's reconstruction protocol: 16 evenly spaced views on a loop
              // at a fixed elevation
  kOrbit,     // a smooth 360° orbit with varying elevation and distance
  kHandheld,  // the orbit plus seeded low-pass jitter
};
const char* ToString(TrajectoryKind k);  // "loop16", "orbit", "handheld"
TrajectoryKind TrajectoryKindFromString(const std::string& s);

struct TrajectoryOptions {
  TrajectoryKind kind = TrajectoryKind::kOrbit;
  int num_frames = 120;          // orbit/handheld; loop16 always has 16
  double distance_m = 0.6;       // mean camera distance to the target [m]
  double elevation_deg = 30;     // loop16 elevation; orbit mean elevation [deg]
  double elevation_amp_deg = 15; // orbit elevation swing [deg]
  double distance_amp = 0.15;    // orbit relative distance swing
  double jitter_m = 0.01;        // handheld position/target jitter (std) [m]
  double jitter_roll_deg = 3;    // handheld roll jitter (std) [deg]
  unsigned seed = 0;
  void Check() const;
};

// world_from_cam for each frame, looking at `target_world` (OpenCV axes).
std::vector<Eigen::Isometry3d> MakeTrajectory(const TrajectoryOptions& options,
                                              const Eigen::Vector3d& target_world);

// world_from_cam of a camera at `eye` looking at `target` with world z up.
Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

}  // namespace hippo
