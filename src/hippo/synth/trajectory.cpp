#include "hippo/synth/trajectory.h"

#include <cmath>
#include <random>

#include "hippo/util/enum_names.h"
#include "hippo/util/error.h"

namespace hippo {

HIPPO_ENUM_NAMES(TrajectoryKind, "trajectory", {TrajectoryKind::kLoop16, "loop16"},
                 {TrajectoryKind::kOrbit, "orbit"}, {TrajectoryKind::kHandheld, "handheld"},
                 {TrajectoryKind::kViews, "views"})

void TrajectoryOptions::Check() const {
  Require(num_frames > 0 && num_frames <= 100000, "trajectory", "num_frames must be in [1, 100000]");
  Require(std::isfinite(distance_m) && distance_m > 0.05, "trajectory", "distance must be > 0.05 m");
  Require(elevation_deg > -89 && elevation_deg < 89, "trajectory", "elevation must be in (-89, 89) deg");
  Require(std::abs(elevation_deg) + std::abs(elevation_amp_deg) < 89, "trajectory",
          "elevation swing reaches the pole");
  Require(distance_amp >= 0 && distance_amp < 0.9, "trajectory", "distance_amp must be in [0, 0.9)");
  Require(jitter_m >= 0 && jitter_roll_deg >= 0, "trajectory", "jitter must be >= 0");
  if (kind == TrajectoryKind::kViews) {
    Require(view_azimuths >= 1 && view_azimuths <= 3600, "trajectory", "views: azimuths must be in [1, 3600]");
    Require(!view_elevations_deg.empty() && view_elevations_deg.size() <= 1000, "trajectory",
            "views: give 1 to 1000 elevations");
    for (double e : view_elevations_deg)
      Require(std::isfinite(e) && e > -89 && e < 89, "trajectory", "views: elevations must be in (-89, 89) deg");
  }
}

int TrajectoryOptions::NumFrames() const {
  if (kind == TrajectoryKind::kLoop16) return 16;
  if (kind == TrajectoryKind::kViews) return view_azimuths * int(view_elevations_deg.size());
  return num_frames;
}

void ViewAngles(const TrajectoryOptions& o, int k, double* azimuth_deg, double* elevation_deg) {
  Require(o.kind == TrajectoryKind::kViews && k >= 0 && k < o.NumFrames(), "trajectory",
          "ViewAngles needs a views trajectory and a frame in range");
  *azimuth_deg = 360.0 * (k % o.view_azimuths) / o.view_azimuths;
  *elevation_deg = o.view_elevations_deg[k / o.view_azimuths];
}

Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();   // forward
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();  // right
  const Eigen::Vector3d y = z.cross(x);                    // down
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

std::vector<Eigen::Isometry3d> MakeTrajectory(const TrajectoryOptions& o,
                                              const Eigen::Vector3d& target) {
  o.Check();
  const double deg = M_PI / 180.0;
  const bool loop = o.kind == TrajectoryKind::kLoop16;
  const bool views = o.kind == TrajectoryKind::kViews;
  const int n = o.NumFrames();
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  // Low-pass (AR(1)) jitter: a hand shakes smoothly, not independently per frame.
  const double a = 0.85, b = std::sqrt(1 - a * a);
  Eigen::Vector3d jp = Eigen::Vector3d::Zero(), jt = Eigen::Vector3d::Zero();
  double jr = 0;
  std::vector<Eigen::Isometry3d> out;
  for (int k = 0; k < n; ++k) {
    const double phase = double(k) / n;
    double az = 2 * M_PI * phase;
    double el = o.elevation_deg * deg, dist = o.distance_m;
    if (views) {
      double az_deg, el_deg;
      ViewAngles(o, k, &az_deg, &el_deg);
      az = az_deg * deg, el = el_deg * deg;
    } else if (!loop) {
      el += o.elevation_amp_deg * deg * std::sin(4 * M_PI * phase);
      dist *= 1 + o.distance_amp * std::sin(2 * M_PI * phase + 0.5);
    }
    Eigen::Vector3d eye =
        target + dist * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                        std::sin(el));
    Eigen::Vector3d look = target;
    double roll = 0;
    if (o.kind == TrajectoryKind::kHandheld) {
      for (int i = 0; i < 3; ++i) {
        jp[i] = a * jp[i] + b * gauss(rng);
        jt[i] = a * jt[i] + b * gauss(rng);
      }
      jr = a * jr + b * gauss(rng);
      eye += o.jitter_m * jp;
      look += o.jitter_m * jt;
      roll = o.jitter_roll_deg * deg * jr;
    }
    Eigen::Isometry3d T = LookAt(eye, look);
    T.linear() = T.linear() * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    out.push_back(T);
  }
  return out;
}

}  // namespace hippo
