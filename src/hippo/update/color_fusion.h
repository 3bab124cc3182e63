#pragma once
// Colour fusion from tracked frames (issue 18): the dreamer's unseen side
// carries the seen side's colours, mirrored, and mesh updates come only with
// keyframes. Every tracked frame (or every few) paints what the camera
// measures onto the mesh vertices it sees, as a running weighted mean per
// vertex, so the invented colours are replaced as soon as the object turns
// (the refiner then renders what the camera saw; paper §III-B compares
// renders with the crop). Visibility is the observed depth itself: a vertex
// is painted only where the measured surface lies within `depth_tol_m` of
// it, facing the camera (this also rejects self-occluded vertices and
// occluders without a z-buffer).
#include <Eigen/Geometry>
#include <vector>

#include "hippo/types/frame.h"
#include "hippo/types/mesh.h"

namespace hippo {

struct ColorFusionOptions {
  bool enabled = true;
  // Fuse every n-th tracked frame and hand the colours to the refiner every
  // `refresh_fused` fused frames. 1 and 3: chosen on the even-id half
  // (docs/tracker-tuning.md); 2 and 2 lost the mug at 3.4 deg a frame
  // (ADD AUC 95 -> 85).
  int every_frames = 1;
  double depth_tol_m = 0.006;  // |vertex z − measured z| below this: the vertex is seen [m]
  double min_cos = 0.3;        // cos of the viewing angle below this: too grazing to paint
  // An observation weighs cos(viewing angle) · (1 − (dz / depth_tol)²); the
  // accumulated weight is capped here so that the colour keeps following
  // the newest frames (lighting changes) instead of freezing.
  double max_weight = 8;
  int refresh_fused = 3;
  void Check() const;
};

struct ColorFusionResult {
  int visible = 0;     // vertices seen in this frame
  int newly_seen = 0;  // of those, vertices no keyframe measured (geometry still the prior's)
  double newly_seen_share = 0;  // newly_seen / visible (0 when none visible)
  // Mean |observed − fused| intensity over visible vertices already
  // confident (weight ≥ 0.5) before this frame; −1 when there are none.
  double residual = -1;
};

class ColorFusion {
 public:
  ColorFusion() = default;
  // colours: the mesh's (grey when it has none). measured: one per vertex
  // in [0, 1], whether a keyframe measured the geometry there
  // (geometry/vertex_confidence.h); color_confidence: the starting weight of
  // each vertex's colour (empty: `measured`).
  ColorFusion(const Mesh& mesh, const std::vector<float>& measured,
              const ColorFusionOptions& options, const std::vector<float>& color_confidence = {});

  // Paints the frame's colours at cam_from_obj. `mask` (optional): only
  // pixels inside it paint.
  ColorFusionResult Fuse(const RgbdFrame& frame, const Eigen::Isometry3d& cam_from_obj,
                         const MaskImage* mask = nullptr);

  // Marks the vertices the last Fuse() saw as measured (a keyframe was taken
  // there, its update will measure them).
  void MarkLastVisibleMeasured();

  bool empty() const { return v_.empty(); }
  const std::vector<Eigen::Vector3d>& colors() const { return color_; }
  std::vector<float> confidence() const;  // min(1, accumulated weight)
  const std::vector<Eigen::Vector3d>& vertices() const { return v_; }
  const ColorFusionOptions& options() const { return options_; }

 private:
  ColorFusionOptions options_;
  std::vector<Eigen::Vector3d> v_, n_, color_;
  std::vector<float> weight_;
  std::vector<uint8_t> measured_;  // a keyframe measured the geometry here
  std::vector<int> last_visible_;  // the vertices the last Fuse() saw
};

// Carries fused colours over to a new mesh (a mesh update): each vertex of
// `mesh` whose own confidence is below that of the nearest fused vertex
// within radius_m takes that vertex's colour and confidence. Returns the
// colour confidence; `mesh.vertex_colors_` is changed in place.
std::vector<float> TransferColors(const ColorFusion& fused, double radius_m, Mesh* mesh,
                                  const std::vector<float>& confidence);

}  // namespace hippo
