#pragma once
// The classical render-and-compare refiner standing in for FoundationPose's
// refiner network (paper §III-B): render the mesh at the current pose into
// the object crop, then align the rendered pixels to the observed crop by
// Gauss–Newton on point-to-plane depth residuals, a coarse-to-fine
// appearance term and the silhouette (align.h), with the rotation of each
// step clamped. Updates are
// applied in the camera frame: cam_from_obj ← exp(δ) · cam_from_obj.
#include <Eigen/Geometry>
#include <memory>
#include <string>

#include "hippo/track/crop.h"
#include "hippo/track/crop_render.h"
#include "hippo/track/symmetry_axis.h"
#include "hippo/types/frame.h"
#include "hippo/types/mesh.h"

namespace hippo {

struct RefineOptions {
  int iterations = 2;  // 2 when tracking, 5 when registering
  CropOptions crop;
  bool coarse_to_fine = true;  // the first half of the iterations at half the crop size
  // The rotation of a render's first Gauss–Newton step is clamped to this
  // (it follows the motion since the last frame), of its later steps to
  // fine_rotation_step_deg (a trust region, align.h).
  double max_rotation_step_deg = 20;
  double fine_rotation_step_deg = 2;
  // Damping floor of the rotation block of every Gauss–Newton step, as a
  // share of its mean curvature (align.h): a turn only a smooth paint
  // constrains (a mug's spin once its handle hides) stays still instead of
  // following noise. 0.05 (was 0.01), chosen on the even-id half: the painted
  // mug at 3.4 deg a frame 73.2 -> 99.8 ADD AUC, the other 32 sequences
  // unchanged (docs/tracker-tuning.md).
  double rotation_damping = 0.05;
  double gate_m = 0.03;            // points further apart are not associated [m]
  int search_px = 2;               // association window half size [crop px]
  double normal_cos = 0.7;         // rendered and observed normals must agree (cos ≥ this)
  double huber_m = 0.005;          // Huber threshold of the depth residual [m]
  bool use_color = true;           // appearance term (holds a can's spin, issue 18)
  // Each render is followed by Gauss–Newton steps without rendering again
  // (align.h), coarse to fine over `color_levels` pyramid levels of the crop
  // with `level_iterations` steps on each: each level doubles the
  // appearance basin. The appearance term runs in the last
  // `color_iterations` renders (all of them when tracking).
  int color_iterations = 2;
  int color_levels = 3;
  int level_iterations = 2;
  // Zero-mean normalised patches: window half side [crop px] and the
  // intensity floor of their standard deviation (intensity in [0, 1]).
  int color_window_px = 3;
  double color_sigma0 = 0.03;
  double color_weight = 0.002;     // metres of depth residual per unit of normalised intensity
  // The share of color_weight on the finest level (the crop's own pixels),
  // where a residual carries the most image noise and, in flat paint, the
  // shading an albedo render lacks. 1: on issue 18's model-free orbits the
  // finest level holds the spin (at 0.5 the tomato soup can 99.0 -> 69.8
  // ADD AUC, the painted mug 92.4 -> 56.3). With a known textured mesh 0.5
  // is more precise: hippo >= Open3D's ICP on 120 of 120 object x speed
  // sequences, against 107 at 1 (docs/tracker-tuning.md).
  double color_fine_weight = 1.0;
  // The photometric weight of colours the mesh's confidence marks as
  // invented (0; the dreamer's unseen side), relative to measured ones (1),
  // in the alignment and in the score's NCC: a mirrored label fits the
  // flipped pose as well as the true one (issue 18). 0 since colour fusion
  // (update/color_fusion.h) raises the confidence of what tracked frames
  // see: on the even-id half (model-free, 11 objects x 3 sequences) the
  // worst ADD AUC at 3.4 deg a frame 66.9 -> 90.6, none worse by more than
  // 1 (docs/tracker-tuning.md). Without fusion it changed little.
  double unseen_color_weight = 0.0;
  double inlier_m = 0.01;          // score: a pixel within this depth difference is an inlier [m]
  double silhouette_weight = 1.0;  // contour-to-mask-boundary term, used when a mask is given
  // The silhouette term slides the object only (no rotation) unless this is
  // set: the outline's pull on rotation depends on the mesh's extent where no
  // camera has looked yet (a prior's guessed depth), and when tracking, depth
  // and appearance hold the rotation (docs/tracker-tuning.md). Registration
  // sets it.
  bool silhouette_rotates = false;
  int coarse_crop_max = 96;     // crops up to this size render a decimated mesh [px]
  int coarse_triangles = 2000;  // triangle budget of that mesh
  // Vertex clustering before its quadric decimation (10x faster on an
  // update's mesh; refiner.cpp). Off: the quadric decimation alone, as before.
  bool coarse_clustering = true;
  int texture_max_px = 512;  // textures are box-filtered down to this side (a crop minifies them)
  void Check() const;
};

struct FitScore {
  int rendered_px = 0;      // crop pixels covered by the render
  double depth_inlier = 0;  // fraction of rendered pixels with observed depth within inlier_m
  double color_ncc = 0;     // normalised cross-correlation of intensities on the inliers
  double mask_iou = -1;     // rendered silhouette vs the given mask (-1: no mask)
  double score = 0;         // depth_inlier · (0.5 + 0.5 ncc⁺) · (iou if a mask is given)
};

// kOk, kTooFewCorrespondences and kDegenerateSystem have a pose (the
// iterations may have stopped early: the pose is the last good step's); the
// others none.
enum class RefineStatus {
  kNotRun,  // a result no refinement filled in
  kOk,
  kTooFewCorrespondences,  // an iteration found < 20 associations: stopped there
  kDegenerateSystem,       // an iteration's normal equations had no finite solution
  kPoseNotFinite,          // the start pose has NaN or inf
  kCropOutsideImage,       // the object's crop is behind the camera or off the image
  kObjectNotVisible,       // the render covers < 30 crop pixels
};
const char* ToString(RefineStatus s);
RefineStatus RefineStatusFromString(const std::string& s);

struct RefineResult {
  RefineStatus status = RefineStatus::kNotRun;
  std::string message;  // why, when status != kOk
  Eigen::Isometry3d cam_from_obj = Eigen::Isometry3d::Identity();
  FitScore fit;  // at the pose of the last render
  int iterations = 0;
  bool ok() const { return status == RefineStatus::kOk; }
  bool has_pose() const {
    return status == RefineStatus::kOk || status == RefineStatus::kTooFewCorrespondences ||
           status == RefineStatus::kDegenerateSystem;
  }
};

class Refiner {
 public:
  // Prepares the mesh for rendering (normals computed if missing, a
  // decimated copy for small crops). Throws InputError for a mesh without
  // vertices or faces.
  // `vertex_confidence` (one per vertex in [0, 1], or empty = all measured)
  // scales the photometric term (RefineOptions::unseen_color_weight).
  Refiner(const Mesh& mesh, const RefineOptions& options, const std::vector<float>& vertex_confidence = {});

  RefineResult Refine(const RgbdFrame& frame, const Eigen::Isometry3d& cam_from_obj,
                      const MaskImage* mask = nullptr) const;
  RefineResult Refine(const RgbdFrame& frame, const Eigen::Isometry3d& cam_from_obj,
                      const MaskImage* mask, const RefineOptions& options) const;

  // The same refiner with new vertex colours and confidence (colours fused
  // while tracking, update/color_fusion.h): O(vertices), no decimation.
  // Throws InputError for a textured mesh or wrong sizes.
  std::shared_ptr<const Refiner> WithColors(const std::vector<Eigen::Vector3d>& colors,
                                            const std::vector<float>& vertex_confidence) const;

  const RefineOptions& options() const { return options_; }
  int vertices() const { return vertices_; }  // of the mesh given
  const Eigen::Vector3d& center() const { return center_; }  // object frame
  double radius() const { return radius_; }
  // The candidate for the mesh's axis of (near) rotational symmetry through
  // center(), away from z; one where its Share() is small
  // (track/symmetry_axis.h; the spin check's turns).
  const SymmetryAxis& symmetry() const { return symmetry_; }

 private:
  int vertices_ = 0;
  bool textured_ = false;
  // coarse_render_ draws a decimated copy for small crops (renders cost per triangle).
  std::shared_ptr<const CropRenderer> render_, coarse_render_;
  std::vector<int> coarse_source_;  // nearest mesh vertex of each coarse mesh vertex
  std::vector<float> ColorWeights(const std::vector<float>& vertex_confidence) const;
  std::vector<float> ToCoarse(const std::vector<float>& values) const;  // per coarse vertex
  RefineOptions options_;
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
  double radius_ = 0;
  SymmetryAxis symmetry_;
};

}  // namespace hippo
