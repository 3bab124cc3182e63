#pragma once
// The mesh update of paper §III-C (Fig. 4): measured points of the keyframes,
// registered into the object frame with the estimated poses, replace the
// dreamer's prior points; the result is re-meshed.
#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hippo/geometry/cloud_ops.h"
#include "hippo/geometry/masks.h"
#include "hippo/geometry/mesher.h"
#include "hippo/types/frame.h"
#include "hippo/types/mesh.h"

namespace hippo {

enum class ReplaceMode {
  // Paper: for each measured point, the nearest prior point (KD-tree) takes
  // its position and colour. The point count stays that of the prior.
  kNearest,
  // Ours: keep every measured point; drop the prior points that lie within
  // `replace_radius_m` of a measurement or in space a keyframe saw to be
  // empty (in front of its measured depth); keep the rest of the prior.
  kCarve,
  // Ours: fuse the keyframes' depth into a signed distance grid (projective
  // TSDF, update/volume_fusion.h); the prior decides only the voxels no
  // keyframe observed. Converges to a measurement-only fusion wherever the
  // keyframes looked.
  kFuse,
};
const char* ToString(ReplaceMode m);
ReplaceMode ReplaceModeFromString(const std::string& s);

struct UpdateOptions {
  // kFuse: at 16 loop16 frames with GT poses (`bench/recon_table.sh`, 30
  // `../shared` models) the Chamfer distance's median is 0.70 / 0.48 on the
  // even / odd ids against kCarve's 1.19 / 1.14, and 29 of 30 are within
  // 1.2x a measurement-only TSDF (kCarve: 25; docs/recon-table.md). kCarve
  // had lower CD than the paper's kNearest on every YCB loop16 object.
  ReplaceMode mode = ReplaceMode::kFuse;
  // FPS the measured cloud down to this (paper: 30,000); kFuse takes every
  // k-th point instead (it fuses the depth images, the points only judge
  // the prior).
  size_t max_points = 30000;
  int stride = 2;  // back-project every stride-th pixel of a keyframe
  // Keyframe mask erosion and depth outliers. No growth into far depth
  // (connect_step_m 0, as before it existed): it is for the dreamer's one
  // view of a grazing top; the keyframes see such a top from elsewhere too.
  // Not measured to matter here (GT-pose LINEMOD 10 at 16 frames 11.05 with
  // it, 10.89 without).
  MaskCleanupOptions cleanup = [] {
    MaskCleanupOptions c;
    c.connect_step_m = 0;
    return c;
  }();
  SorOptions sor;  // per keyframe, in its camera frame (Eq. 2)
  int normal_neighbours = 20;
  // kCarve: prior points this close to a measurement go. kFuse: a prior
  // point is enclosed when a measurement lies within twice this of the walk
  // along its normal (update/volume_fusion.h).
  double replace_radius_m = 0.003;
  // kCarve only (kFuse carves in its grid, trunc = 3 cells): a prior point
  // this far in front of a keyframe's depth is in seen free space and goes, but only when a
  // measurement within `carve_support_m` can close the surface in its place (otherwise the unseen
  // side would open up).
  bool free_space = true;
  double free_space_tol_m = 0.01;
  double carve_support_m = 0.02;
  // kCarve: farther than carve_support_m from every measurement, a prior point goes
  // when at least this many keyframes saw it in free space (0: never). A
  // fin of the prior sticking out into seen space (a mirrored spout or
  // handle) is then carved, while one pose error alone carves nothing.
  // 2: chosen on the even-id half of `bench recon` (GT poses, 16 frames: the
  // YCB-V mug 6.73 → 6.50, the others within 1 %); held out, LINEMOD 5
  // (watering can) 36.0 → 6.9, the others unchanged.
  int far_carve_views = 2;
  // kFuse: the prior's signed distance counts this much next to one
  // keyframe's observation of a voxel.
  double fuse_prior_weight = 0.2;
  // kFuse: a pixel this far outside a keyframe's mask [px] sees another
  // surface than the object's (the erosion of a mask, a silhouette's pose
  // error and a mask's own error stay inside it).
  double outside_margin_px = 6;
  // kFuse: a mesh piece with less than this share of the largest piece's
  // area is dropped; 1 keeps the largest piece only, 0 keeps all.
  double fuse_min_piece = 0;
  // kFuse: a piece other than the largest is dropped when less than this
  // share of its vertices lies on measured surface (ConfidenceRadius): a
  // piece the grid cut off the measured body (the hole puncher's handle on
  // its thin posts, LINEMOD 12) stays, a piece of the prior left alone
  // inside or beside it (the drill's inner walls, LINEMOD 8: 0 % measured,
  // 13-21 mm off the true surface) goes. 0: area decides alone.
  double fuse_piece_support = 0.5;
  MeshingOptions meshing;  // re-meshing of the updated cloud
  UpdateOptions() { meshing.resolution = 96; }
  void Check() const;
};

// kFuse: what a keyframe's pixel saw (Keyframe::pixel_class).
enum PixelClass : uint8_t {
  kPixelEdge = 0,      // near the mask's edge: only the space in front is known
  kPixelObject = 1,    // in the cleaned mask: the object's surface
  kPixelOther = 2,     // well outside the mask: another surface (the table)
  kPixelRejected = 3,  // in the mask, but its depth was rejected (an outlier): nothing is known
};

// One keyframe's contribution, kept for every later update.
struct Keyframe {
  int frame_index = 0;  // position in the sequence
  Eigen::Isometry3d cam_from_obj = Eigen::Isometry3d::Identity();
  PointCloud points;  // measured, SOR-filtered, oriented, coloured; object frame
  DepthImage depth;   // kCarve, kFuse: the measured depth, for free space
  ColorImage color;   // kFuse: the surface's colour
  // kFuse: what each pixel's depth is (PixelClass values).
  MaskImage pixel_class;
  Intrinsics camera;
};

// The keyframe's measured cloud (mask → back-projection → SOR → normals
// towards the camera → object frame). Returns a keyframe with no points when
// the mask holds too little depth.
Keyframe MakeKeyframe(const RgbdFrame& frame, const MaskImage& mask,
                      const Eigen::Isometry3d& cam_from_obj, int frame_index,
                      const UpdateOptions& options);

enum class UpdateStatus {
  kNotRun,  // a result no update filled in
  kOk,
  kNoMeasuredPoints,
  kMeshingFailed,
};
const char* ToString(UpdateStatus s);
UpdateStatus UpdateStatusFromString(const std::string& s);

struct UpdateResult {
  UpdateStatus status = UpdateStatus::kNotRun;
  std::string message;                   // why, when status != kOk
  Mesh mesh;                             // object frame, metres, vertex colours
  std::vector<float> vertex_confidence;  // 1: near a measured point, 0: the prior's
  PointCloud cloud;                      // the updated cloud that was meshed
  size_t measured_points = 0;            // before FPS
  size_t sampled_points = 0;             // after FPS
  size_t prior_kept = 0;                 // prior points in the updated cloud
  std::map<std::string, double> timings_ms;
  bool ok() const { return status == UpdateStatus::kOk; }
};

// prior: the dreamer's complete oriented cloud in the object frame.
UpdateResult UpdateMesh(const PointCloud& prior,
                        const std::vector<std::shared_ptr<const Keyframe>>& keyframes,
                        const UpdateOptions& options);

}  // namespace hippo

namespace hippo {
// A keyframe mask when no segmenter's mask is given: the pixels the mesh
// covers at the tracked pose whose measured depth is within `gate_m` of the
// rendered depth.
MaskImage MaskFromRender(const RgbdFrame& frame, const Mesh& mesh,
                         const Eigen::Isometry3d& cam_from_obj, double gate_m = 0.02);
}  // namespace hippo
