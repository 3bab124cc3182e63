#pragma once
// The silhouette hull (default builtin prior): the solid that is (a) behind
// the measured surface and inside the silhouette (the one-view visual hull,
// i.e. not in observed free space), (b) above the support plane, and (c) the
// same after a half turn about the vertical axis through the footprint
// centre (or after the mirror through the vertical plane facing the camera,
// or the central inversion of a box), or (c') under the observed surface
// (HullBack). Expressed as a
// signed-distance-like field on a grid (max of the constraints' signed
// distances = their intersection) and meshed by marching cubes, so it is
// closed by construction.
#include <Eigen/Geometry>
#include <array>
#include <string>

#include "hippo/types/frame.h"
#include "hippo/types/mesh.h"

namespace hippo {

struct HullGeometry {
  Eigen::Vector3d up;          // support-plane normal (camera frame)
  double d = 0;                // plane: up·x + d = 0
  Eigen::Vector3d axis_point;  // a point on the symmetry axis (on the plane)
  Eigen::Vector3d lo, hi;      // grid bounds in the camera frame [m]
  // The footprint is a circle (a can, a jar): the symmetric back is the
  // solid of revolution about the axis, its radius at each height taken
  // from the seen points, instead of the half turn.
  bool revolution = false;
  // The symmetry of (c): false, the half turn about the axis; true, the
  // mirror through the vertical plane through the axis whose normal is
  // `away`. The mirror holds for what has one plane of symmetry seen
  // edge-on, across the view: a jug or a mug with the handle at one side.
  // The half turn would throw the handle to the other side.
  bool mirror = false;
  Eigen::Vector3d away = Eigen::Vector3d::UnitZ();  // horizontal, from the camera (unit)
  // With `invert` (and neither of the above): the central inversion through
  // the point `height`/2 above axis_point, which maps every face of a box
  // onto the opposite one, parallel, also where the seen faces are not
  // quite square to the plane (the half turn tilts the back the other way).
  bool invert = false;
  // [m], for `invert`: the top's height above the plane (the shape prior
  // takes the highest seen point). Nothing above it survives the inversion.
  double height = 0;
  bool Inverts() const { return invert && !mirror; }
  // The symmetric image of X (camera frame): axis_point + S (X - axis_point)
  // with S the half turn 2 up upᵀ - I, the mirror I - 2 away awayᵀ, or for
  // invert -I, raised by `height`.
  Eigen::Vector3d Image(const Eigen::Vector3d& X) const;
};

// What the hull takes the unseen back to be.
enum class HullBack {
  // (c) as above: the symmetric image of a point (HullGeometry::Image: the
  // half turn, the mirror or the inversion) must pass (a) and (b) too (or, with
  // HullGeometry::revolution, the point lies within the seen radius of the
  // axis at its height). Builds the back of what stands upright: boxes,
  // cans, bottles. The shape prior reads it as "the half turn".
  kHalfTurn,
  // The same for the hull; the shape prior reads it as "the mirror".
  kMirror,
  // The same for the hull; the shape prior reads it as "the central
  // inversion" (HullGeometry::invert), for a box.
  kInversion,
  // (c') the point lies under the observed surface: the solid between what
  // was seen and the support plane. Right for an object seen from above
  // (a banana or scissors lying flat, any box whose top is in view), where
  // a half turn cuts a curved or asymmetric outline down to a wedge.
  kColumns,
  // kHalfTurn when its hull keeps at least min_columns_kept of the kColumns
  // hull (the symmetry agrees with what was seen), else kColumns. The shape
  // prior chooses the symmetry from the view (HullOptions::mirror_if_better,
  // HullOptions::invert_boxes).
  kAuto,
};
// "half-turn", "mirror", "inversion", "columns", "auto" (the CLI's and
// options.json's names).
const char* ToString(HullBack b);
HullBack HullBackFromString(const std::string& s);  // throws InputError

struct HullOptions {
  int resolution = 64;           // grid cells along the longest side
  int silhouette_dilate_px = 1;  // tolerance of the silhouette test [px]
  // How far in front of the measured depth a point may lie and still be
  // inside: for the point itself, and for its mirror image (the test that
  // builds the unseen back). The mirror test is the fragile one: a back point
  // is kept only if its image lands behind the observed front, so any error
  // of the axis or the depth eats the back. Measured (CD x1e3, direct/mirror
  // 4/4 mm -> 1/8 mm): synthetic loop16 frame 0 sugar 3.84 -> 1.38, mustard
  // 50.1 -> 40.2, drill 102 -> 92, demo box 4.07 -> 1.70; real YCB-V gelatin
  // 9.9 -> 4.7, foam brick 4.0 -> 2.9, chef can 4.9 -> 3.1, occluded meat can
  // 257 -> 274 (the one worse). Larger mirror tolerances grow the boxes.
  double depth_tol_m = 0.001;
  // Depth bound at a silhouette pixel without trusted depth (the eroded rim,
  // holes): the plane fitted to the trusted depths within this many px,
  // extrapolated to the pixel, at most rim_max_step_m from the nearest
  // trusted depth (0 px: that depth itself, which lets the hull grow a lip
  // in front of a face that recedes towards the rim). Measured on the real
  // YCB-V frames, extent in the model's axes against models_info (worst
  // axis), 0 -> 10 px: gelatin 13 -> 6 %, foam brick 17 -> 10 %, pitcher
  // 9 -> 8 %, the rest unchanged; 22 single-frame cases' CD within 0.1.
  // From 16 px the side-on mustard bottle's axis push stops short (CD 3.5
  // -> 5.8): the window reaches across its shoulders.
  int rim_extrapolate_px = 10;
  double rim_max_step_m = 0.02;
  double mirror_tol_m = 0.008;
  // Occlusion-aware silhouette: outside the mask, a voxel hidden behind
  // another object (a nearer measurement above the plane) is not carved.
  // Off by default: on the real YCB-V frames it helped the occluded sugar
  // box (CD 22 -> 10) but grew flaps on free-standing objects (can 5 -> 60).
  bool occlusion_aware = false;
  double occluder_gap_m = 0.02;  // a measurement this much nearer than X occludes it [m]
  // Pieces of the hull mesh with less area than this fraction of the largest
  // piece's are dropped (0: keep all). An object is one piece; a voxel island
  // that passed every one-view test is an artefact of the single view (seen
  // on the real chef can: a 2 cm blob above the lid made the height 14 % too
  // large).
  double min_component_fraction = 0.01;
  // HullGeometry::revolution is taken only when the seen points of a
  // height slice lie on one circle about the axis: the median over slices
  // of 1 - p10/p95 of their distances to it is at most this.
  double max_out_of_round = 0.11;
  HullBack back = HullBack::kAuto;
  // Measured share of the columns inside the symmetric hull (frame 0 of the
  // synthetic orbits; real YCB-V frames): where the half turn gave the lower
  // CD 0.96-1.00 (sugar, cracker, can, gelatin; real gelatin, brick, chef
  // can, pitcher 0.91, occluded sugar box 0.74), where the columns did
  // 0.38-0.67 (banana, scissors, drill, meat can; real mug, meat can).
  double min_columns_kept = 0.7;
  // Depth of the symmetry axis (PushAxisBack), for either symmetry. The
  // seen front bounds the footprint's depth from below only, so an axis
  // placed from it can be too near the camera. Then the symmetric images of
  // some seen points land in front of the measured surface, in observed free
  // space. When more than axis_push_trigger of them do, the axis is pushed
  // back in steps of axis_push_step_m to the first depth where at most
  // axis_push_target do, provided that at most axis_push_max_outside of the
  // images fall off the silhouette there. Failing that (no push clears the
  // images, or the first that does throws many off the silhouette), the push
  // on the way with the fewest contradicting images (in front plus off) is
  // taken if under axis_push_trigger are in front and axis_push_max_outside
  // off; else the axis stays. Measured (CD x1e3, frame 0): the mustard
  // bottle seen side-on, loop16 41.4 -> 3.5 and orbit 34.1 -> 2.6 (pushed
  // 15 mm: the cap's image had landed in front of the cap, and the cap was
  // carved off); the orbit meat can 9.8 -> 3.4 (17.5 mm); the YCB-V pitcher
  // rendered side-on, mirror pushed 35 mm by the fallback (its lid's and
  // handle's images keep 2 % in front until the axis is far too deep): CD
  // 8.6, against 74.7 for the half turn. The boxes, cans, the drill
  // and the real YCB-V frames have under 2 % in front, or (the mug, the real
  // pitcher's half turn) too many images off the silhouette, and stay.
  double axis_push_step_m = 0.0025;
  double axis_push_trigger = 0.02;
  double axis_push_target = 0.005;
  double axis_push_max_outside = 0.1;
  // Where the half turn fails (no push clears its images from in front of
  // the view, or more than axis_push_max_outside of them fall off the
  // silhouette), the shape prior takes the mirror (HullGeometry::mirror)
  // instead when the share of its images that contradict the view (in front
  // plus off the silhouette, after its own push) is at most this times the
  // half turn's. Measured (CD x1e3, frame 0; no other case of the 22 in
  // the notes changes): the real YCB-V pitcher 10.8 -> 2.9 (sorted sides
  // 145x217x246 -> 142x165x237 mm, true 142x147x246), the orbit banana
  // 3.2 -> 1.6.
  double mirror_if_better = 0.5;
  // A rectangular footprint (not a mirror) takes the central inversion
  // (HullGeometry::invert) instead of the half turn when the inversion
  // explains the view as the half turn must: after its own push at most
  // axis_push_trigger of its images in front of the view and at most
  // axis_push_max_outside off the silhouette, and at most invert_slack more
  // of them contradicting the view (in front plus off) than the half turn's
  // (a box with a narrow cap: 7.5 % against 0; the bottom's images land
  // beside the cap). On a true box both symmetries hold. Where the seen faces stand
  // off square to the plane (the real YCB-V gelatin box's large face, by 4
  // degrees) the half turn mirrors the tilt into a wedge, and its images
  // mostly land behind the object, where no check sees them. Measured (CD
  // x1e3, frame 0): a 40x90x120 mm box skewed 0/3/6/9 degrees at three
  // turns, 12 loop16 views: the inversion never worse, at 6 degrees
  // 7.5/6.9/6.1 -> 3.0/2.4/1.7; of the 22 cases the 8 boxes: loop16 sugar
  // 1.37 -> 0.80 (with noise 2.10 -> 1.52), orbit sugar 2.25 -> 1.74, orbit
  // gelatin 3.21 -> 3.01, real gelatin 4.70 -> 3.78, real foam brick 2.75
  // -> 2.43, orbit cracker 1.34 -> 1.39; the occluded real sugar box (37 %
  // of its images off the silhouette) and the box skewed 9 degrees along
  // the view (4.5 % off) keep the half turn.
  bool invert_boxes = true;
  double invert_slack = 0.03;
  void Check() const;
};

// The one-view visual hull, constraints (a) and (b) above: a point is
// inside when it is behind the measured depth, inside the silhouette and
// above the support plane. Built once per frame, then asked per point.
class ViewHull {
 public:
  // `silhouette`: the object mask; `depth_mask`: pixels whose depth is
  // trusted (cleaned mask); the plane up·x + d = 0 of `geometry`. Keeps a
  // reference to `frame`, which must outlive it.
  ViewHull(const RgbdFrame& frame, const MaskImage& silhouette, const MaskImage& depth_mask,
           const HullGeometry& geometry, const HullOptions& options);
  // Signed distance [m] at X (camera frame), negative inside: the max of
  // the constraints' distances. X may lie up to `depth_tol` [m] in front of
  // the measured depth. `color` receives the colour of X's pixel (unchanged
  // off the image), `front_gap` |measured depth - X.z| (1e9 where none).
  double Distance(const Eigen::Vector3d& X, double depth_tol, Eigen::Vector3d* color,
                  double* front_gap) const;
  // The trusted measured points (camera frame).
  const std::vector<Eigen::Vector3d>& seen() const { return seen_; }

 private:
  const RgbdFrame& frame_;
  Eigen::Vector3d up_;
  double d_;
  HullOptions o_;
  Image<float> sd_;              // signed distance to the silhouette [px]
  DepthImage front_;             // depth bound per silhouette pixel
  std::vector<int> color_from_;  // per pixel: the trusted pixel its colour comes from (-1: itself)
  std::vector<Eigen::Vector3d> seen_;
};

// How the symmetry of `geometry` (HullGeometry::Image) meets the view:
// the shares of the seen points whose images land in front of the measured
// depth (more than mirror_tol_m) but inside the silhouette, and off the
// silhouette or under the plane. Both 0: the symmetry explains all that was
// seen.
struct SymmetryCheck {
  double in_front = 0;
  double outside = 0;
};
SymmetryCheck CheckSymmetry(const ViewHull& view, const HullGeometry& geometry,
                            const HullOptions& options);

struct AxisPush {
  Eigen::Vector3d axis_point;  // the axis point to use
  double push_m = 0;           // how far it moved [m]
  SymmetryCheck start, check;  // before and after
};

// Moves the axis point of `geometry` along geometry.away (unit,
// horizontal) by up to `max_push_m`, by the rule of HullOptions::axis_push_*.
AxisPush PushAxisBack(const ViewHull& view, const HullGeometry& geometry, double max_push_m,
                      const HullOptions& options);

struct HullStats {
  bool columns = false;     // the columns back was chosen
  bool revolution = false;  // the symmetric back was the solid of revolution
};

// Returns a coloured mesh in the camera frame (empty when the hull is
// empty). `stats`, if given, receives the choice of back.
Mesh SymmetricHullMesh(const ViewHull& view, const HullGeometry& geometry,
                       const HullOptions& options, HullStats* stats = nullptr);

// Exact Euclidean distance transform (Felzenszwalb & Huttenlocher) of a mask:
// signed distance in pixels to the mask boundary, negative inside.
Image<float> SignedDistancePx(const MaskImage& mask);

// Least-squares planes z = a + b u + c v through the trusted depths (mask on,
// depth > 0) of any square window, in O(1) per window from summed-area
// tables of the nine moments. ViewHull extrapolates the depth bound of the
// eroded rim with it.
class TrustedPlanes {
 public:
  // Only the pixels of the box [u0, u1) x [v0, v1) count (default: all).
  TrustedPlanes(const DepthImage& depth, const MaskImage& trusted, int u0 = 0, int v0 = 0,
                int u1 = 1 << 30, int v1 = 1 << 30);
  // The plane of the trusted pixels within r px of (u, v) (a square window),
  // evaluated at (u, v); `fallback` when they are fewer than 6 or on a line.
  // The result is at most max_step from `fallback`.
  double DepthAt(int u, int v, int r, double fallback, double max_step) const;

 private:
  using Moments = std::array<double, 9>;
  const Moments& At(int x, int y) const { return sums_[size_t(y) * w_ + x]; }  // table coords
  int u0_, v0_, w_, h_;  // the box's corner; the tables' size (box + 1)
  std::vector<Moments> sums_;
};

}  // namespace hippo
