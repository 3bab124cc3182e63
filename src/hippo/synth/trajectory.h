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
  kViews,     // single views on a grid (issue 19's viewpoint sweep): for each of
              // `view_elevations_deg`, `view_azimuths` evenly spaced azimuths from 0°,
              // all at `distance_m`; frame k = elevation index × view_azimuths + azimuth index
};
const char* ToString(TrajectoryKind k);  // "loop16", "orbit", "handheld", "views"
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
  int view_azimuths = 12;        // views: azimuths per elevation, 360° / N apart, from 0°
  std::vector<double> view_elevations_deg = {15, 35, 60};  // views: elevations [deg]
  unsigned seed = 0;
  int NumFrames() const;         // frames MakeTrajectory gives: 16, view grid size or num_frames
  void Check() const;
};

// The camera's azimuth and elevation [deg] of frame k of a `views` trajectory (azimuth in
// [0, 360), measured in the world x-y plane from +x towards +y, of the camera centre seen
// from the target; elevation above the table plane).
void ViewAngles(const TrajectoryOptions& options, int k, double* azimuth_deg, double* elevation_deg);

// world_from_cam for each frame, looking at `target_world` (OpenCV axes).
std::vector<Eigen::Isometry3d> MakeTrajectory(const TrajectoryOptions& options,
                                              const Eigen::Vector3d& target_world);

// world_from_cam of a camera at `eye` looking at `target` with world z up.
Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

}  // namespace hippo
