#pragma once
// The refiner's solver on one render (issue 18): the rendered pixels are a
// fixed template of camera-frame points with normals and intensities, and
// Gauss–Newton aligns them to the observed crop over several iterations
// without rendering again, coarse to fine over an image pyramid. The depth
// term re-associates projectively at every iteration (the repeated
// projective ICP of KinectFusion, which uses the fine geometry a single step
// cannot), and the appearance term compares locally normalised intensities,
// whose basin widens by 2× per pyramid level.
#include <Eigen/Geometry>
#include <vector>

#include "hippo/track/crop.h"
#include "hippo/track/crop_render.h"
#include "hippo/types/camera.h"
#include "hippo/types/image.h"

namespace hippo {

// Gauss–Newton normal equations H δ = -g in δ = (ω, v), accumulated as
// weighted rank-one updates on the upper triangle (Eigen's 6×6 outer
// products with their temporaries were a tenth of a tracked frame).
struct NormalEquations {
  double h[6][6] = {};
  double g[6] = {};
  void Add(const double* J, double w, double e) {
    for (int i = 0; i < 6; ++i) {
      const double wj = w * J[i];
      g[i] += wj * e;
      for (int k = i; k < 6; ++k) h[i][k] += wj * J[k];
    }
  }
  void Add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double w, double e) {
    const double J[6] = {a.x(), a.y(), a.z(), b.x(), b.y(), b.z()};
    Add(J, w, e);
  }
  void Add(const NormalEquations& o) {
    for (int i = 0; i < 6; ++i) {
      g[i] += o.g[i];
      for (int k = i; k < 6; ++k) h[i][k] += o.h[i][k];
    }
  }
  Eigen::Matrix<double, 6, 6> H() const;
  Eigen::Matrix<double, 6, 1> G() const { return Eigen::Map<const Eigen::Matrix<double, 6, 1>>(g); }
};

// Observed camera-frame points and normals of the crop, computed once per
// crop rather than once per association candidate.
struct ObservedSurface {
  std::vector<Eigen::Vector3d> xyz;     // zero where there is no depth
  std::vector<Eigen::Vector3d> normal;  // facing the camera; zero where not computable
};
void ComputeObservedSurface(const CropObservation& obs, const Intrinsics& K, ObservedSurface* out);

// An image pyramid of locally normalised intensity with its gradients,
// interleaved (value, d/dx, d/dy) so that one bilinear lookup reads all
// three. Level 0 is the crop; each level halves it by 2×2 averaging.
struct AppearancePyramid {
  std::vector<Image<float>> level;  // 3 channels each
  int levels() const { return int(level.size()); }
};

// Locally normalised intensity, (I − μ) / sqrt(σ² + σ0²) over the
// (2·half+1)² window restricted to `valid` pixels (all if empty): the
// residual of zero-mean normalised patches. It cancels a gain and an offset
// that vary smoothly over the surface (shading, exposure, white balance), so
// an albedo render can be compared with a shaded image; σ0 keeps flat,
// noisy regions from being amplified.
Image<float> LocalNormalize(const Image<float>& gray, const std::vector<uint8_t>& valid, int half, double sigma0);
void BuildPyramid(const Image<float>& level0, int levels, AppearancePyramid* out);

struct AlignSettings {
  // Pyramid levels, run from levels − 1 down to 0, and the Gauss–Newton
  // steps on each.
  int levels = 1;
  int level_iterations = 1;
  bool color = false;       // the appearance term is on
  int search_px = 0;        // association window of the first iteration
  bool silhouette_rotates = true;
  double gate_m = 0.03, normal_cos = 0.7, huber_m = 0.005;
  double color_weight = 0.0005;  // metres of depth residual per unit of normalised intensity
  double color_fine_weight = 1.0;  // share of color_weight on level 0
  double silhouette_weight = 1.0;
  double max_rotation_step = 0.35;  // rotation clamp of the first step [rad]
  double fine_rotation_step = 0.035;  // of the later steps [rad]
  double max_translation_step = 0.05;  // [m]
  // Damping floors, shares of the mean rotation / translation curvature.
  double rotation_damping = 0.01, translation_damping = 0.01;
  int min_level_points = 50;  // coarse levels with fewer template points are skipped
  int color_margin_px = 4;  // template points this close to the render's outline skip the appearance term [px, level 0]
};

struct AlignInput {
  const Intrinsics* K = nullptr;           // crop intrinsics
  const CropRender* render = nullptr;      // at the start pose
  const ObservedSurface* surface = nullptr;
  const MaskImage* mask = nullptr;         // observed crop mask (may be empty)
  const Image<float>* silhouette = nullptr;  // signed distance to the mask boundary, or nullptr
  const AppearancePyramid* observed = nullptr;  // observed appearance (when color)
  const AppearancePyramid* rendered = nullptr;  // the render's appearance (when color)
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // rotation centre, camera frame
};

struct AlignResult {
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();  // cam ← cam, applied on the left
  int correspondences = 0;  // depth associations of the last iteration
  bool degenerate = false;  // a system had no finite solution (delta is the last good one)
  int iterations = 0;  // Gauss–Newton steps taken
};

AlignResult AlignRender(const AlignInput& in, const AlignSettings& s);

}  // namespace hippo
