#pragma once
// The silhouette hull (default builtin prior): the solid that is (a) behind
// the measured surface and inside the silhouette (the one-view visual hull,
// i.e. not in observed free space), (b) above the support plane, and (c) the
// same after a half turn about the vertical axis through the footprint
// centre (or after the mirror through the vertical plane facing the camera,
// the central inversion of a box, or the half turn about a horizontal axis
// for what lies on its side), or (c') under the observed surface
// (HullBack). Expressed as a
// signed-distance-like field on a grid (max of the constraints' signed
// distances = their intersection) and meshed by marching cubes, so it is
// closed by construction.
#include <Eigen/Geometry>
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
  // from the seen points, instead of the half turn. With `lying`: about the
  // lying axis (below), its radius at each position along it.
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
  // [m], for `invert` and `lying`: the top's height above the plane (the
  // shape prior takes the highest seen point). Nothing above it survives.
  double height = 0;
  // With `lying` (before all of the above): the half turn about the
  // horizontal line along `axis_dir` (unit, horizontal) through the point
  // `height`/2 above axis_point. The symmetry of a bottle, a can or a mug
  // lying on its side: it maps the seen top and front onto the hidden bottom
  // and back, and keeps a cap or a base at its own end.
  bool lying = false;
  Eigen::Vector3d axis_dir = Eigen::Vector3d::UnitX();
  bool Inverts() const { return invert && !mirror && !lying; }
  // The symmetric image of X (camera frame): axis_point + S (X - axis_point)
  // with S the half turn 2 up upᵀ - I, the mirror I - 2 away awayᵀ, or for
  // invert -I, raised by `height`; for `lying`, 2 axis_dir axis_dirᵀ - I
  // about the raised point.
  Eigen::Vector3d Image(const Eigen::Vector3d& X) const;
};

// What the hull takes the unseen back to be.
enum class HullBack {
  // (c) as above: the symmetric image of a point (HullGeometry::Image: the
  // half turn, the mirror, the inversion or the lying half turn) must pass (a)
  // and (b) too (or, with
  // HullGeometry::revolution, the point lies within the seen radius of the
  // axis at its height). Builds the back of what stands upright: boxes,
  // cans, bottles. The shape prior reads it as "the half turn".
  kHalfTurn,
  // The same for the hull; the shape prior reads it as "the mirror".
  kMirror,
  // The same for the hull; the shape prior reads it as "the central
  // inversion" (HullGeometry::invert), for a box.
  kInversion,
  // The same for the hull; the shape prior reads it as "the half turn about
  // the horizontal axis" (HullGeometry::lying), for what lies on its side.
  kLying,
  // (c') the point lies under the observed surface: the solid between what
  // was seen and the support plane. Right for an object seen from above
  // (a banana or scissors lying flat, any box whose top is in view), where
  // a half turn cuts a curved or asymmetric outline down to a wedge.
  kColumns,
  // (c'') the point lies within the local thickness behind the observed
  // surface: every part of the silhouette is taken to have a round section
  // as wide along the line of sight as the widest disc inside the
  // silhouette that covers it (ViewHull::TubeBeyond). A tube of any bend:
  // a banana, a handle, a limb of a toy seen from the side, where a half turn
  // throws the seen outline where it was not and the columns keep only the
  // seen shell.
  kTube,
  // kHalfTurn when its hull keeps at least min_columns_kept of the kColumns
  // hull (the symmetry agrees with what was seen), else kColumns. The shape
  // prior chooses the symmetry from the view (HullOptions::mirror_if_better,
  // HullOptions::invert_boxes, HullOptions::lying_*).
  kAuto,
};
// "half-turn", "mirror", "inversion", "lying", "columns", "tube", "auto" (the CLI's and
// options.json's names).
const char* ToString(HullBack b);
HullBack HullBackFromString(const std::string& s);  // throws InputError

// The back that was built (result.json's hull_back): the symmetry, or the
// solid of revolution, or the columns; kNone when no hull was built.
enum class BuiltBack {
  kNone,
  kHalfTurn,
  kMirror,
  kInversion,
  kRevolution,
  kColumns,
  kLying,
  kLyingRevolution,
  kTube
};
// "", "half_turn", "mirror", "inversion", "revolution", "columns", "lying",
// "lying_revolution", "tube".
const char* ToString(BuiltBack b);
BuiltBack BuiltBackFromString(const std::string& s);

// Defaults and the measurements behind them: docs/dreamer-tuning.md.
struct HullOptions {
  int resolution = 64;           // grid cells along the longest side
  int silhouette_dilate_px = 1;  // tolerance of the silhouette test [px]
  // How far in front of the measured depth a point may lie and still be
  // inside [m]: the point itself, and its symmetric image (the test that
  // builds the unseen back; any axis or depth error eats the back, hence wider).
  double depth_tol_m = 0.001;
  double mirror_tol_m = 0.008;
  // CheckSymmetry counts an image in front of a filled-in depth bound (no
  // trusted depth at its pixel) only where the trusted depths within 6 px
  // span at most this [m]: a larger spread is an occluding edge.
  double filled_bound_spread_m = 0.02;
  // Depth bound of a silhouette pixel without trusted depth (the eroded rim,
  // holes): the plane of the trusted depths within this many px, extrapolated
  // (0: the nearest trusted depth, which grows a lip in front of a receding
  // face), at most rim_max_step_m [m] from the nearest trusted depth.
  int rim_extrapolate_px = 10;
  double rim_max_step_m = 0.02;
  // Outside the mask, a voxel hidden behind a nearer measurement above the
  // plane (by occluder_gap_m [m]) is not carved. Off: it grows flaps on
  // free-standing objects.
  bool occlusion_aware = false;
  double occluder_gap_m = 0.02;
  // Hull pieces with less area than this fraction of the largest are dropped
  // (0: keep all): an object is one piece; islands are one-view artefacts.
  double min_component_fraction = 0.01;
  // HullGeometry::revolution only when a slice's seen points lie on one
  // circle: median over slices of 1 - p10/p95 of their axis distances ≤ this.
  double max_out_of_round = 0.11;
  HullBack back = HullBack::kAuto;
  // kAuto: the symmetric back when its hull keeps at least this share of the
  // columns hull (the symmetry agrees with what was seen), else the columns.
  double min_columns_kept = 0.7;
  // PushAxisBack: one view bounds the footprint's depth from below only.
  // When more than axis_push_trigger of the symmetric images land in front
  // of the measured surface, the axis moves back in steps of
  // axis_push_step_m [m] to the first depth where at most axis_push_target
  // do, if at most axis_push_max_outside fall off the silhouette there; else
  // to the least contradicted depth on the way (or stays), by up to
  // axis_push_ratio times the footprint width (0: no push).
  double axis_push_step_m = 0.0025;
  double axis_push_trigger = 0.02;
  double axis_push_target = 0.005;
  double axis_push_max_outside = 0.1;
  double axis_push_ratio = 1.0;
  // Where the half turn fails, the mirror (HullGeometry::mirror) is taken
  // when its share of contradicting images (in front plus off) is at most
  // this times the half turn's.
  double mirror_if_better = 0.5;
  // A rectangular footprint takes the central inversion (HullGeometry::invert)
  // when it explains the view by the half turn's standard (trigger, max
  // outside) with at most invert_slack more contradicting images: it keeps a
  // box's faces parallel where the seen faces stand off square to the plane.
  bool invert_boxes = true;
  double invert_slack = 0.03;
  // The half turn about a horizontal axis (HullGeometry::lying, for a
  // bottle, a can or a mug on its side) is tried along the seen footprint's
  // long side where that side is at least lying_min_aspect times the top's
  // height, the top at least lying_min_height times the short side (not a
  // flat object), and the axis at least acos(lying_max_axis_cos) off the line
  // of sight (seen end-on it bounds nothing behind the near end). It is taken
  // when it explains the view (axis_push_trigger, axis_push_max_outside) and
  // its share of contradicting images is at most lying_if_better times that
  // of the choice so far (which must have some), or (lying_tie_aspect > 0,
  // where the long side is at least that times the height, not over a box's
  // inversion) at most one percentage point more. Forced (HullBack::kLying),
  // it is built whatever the view (as the solid of revolution where the
  // section is round, below). With lying_flat_top_upright, a seen top that is
  // flat (ShapePriorOptions::top_flat_tol_m) rules the lying half turn out:
  // it is an upright object's lid (a box seen across its top, whose footprint
  // may be as long as it is high); a lying can, bottle or hole puncher shows
  // a curved or stepped top, and a lying box keeps the inversion.
  double lying_if_better = 0.5;
  double lying_min_aspect = 0.9;
  double lying_min_height = 0.4;
  double lying_max_axis_cos = 0.9;
  double lying_tie_aspect = 1.4;
  bool lying_flat_top_upright = true;
  // A plausible lying axis whose seen section is round takes the solid of
  // revolution about it (HullGeometry::lying + revolution), over any other
  // back: the seen side (normals at most 17° off square to the axis), seen
  // along the axis, fits a circle with a mean residual of at most
  // lying_round_tol times its radius, and the circle rests on the plane (its
  // centre's height within lying_round_rest times the radius of it). A can or
  // a jar on its side; a box's corner, a bottle's shoulder and a flat face do
  // not fit. The half turn it replaces leaves the section out of round, and
  // the tracker's depth term then turns the can with the camera (issue 18).
  double lying_round_tol = 0.03;
  double lying_round_rest = 0.15;
  // Where the symmetry chosen above still has more than this share of
  // contradicting images (in front plus off), no symmetry explains the view
  // and the tube (HullBack::kTube) is built instead: it makes no image, so
  // the view contradicts nothing of it (issue 19 item 2: the hypothesis the
  // view contradicts least). A banana, a toy, scissors seen from the side.
  // 1: never.
  double tube_if_wrong = 0.15;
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
  // X projects onto a pixel whose depth bound is evidence: trusted measured
  // depth, or filled in where the trusted depths around it (within 6 px)
  // span at most HullOptions::filled_bound_spread_m.
  bool Measured(const Eigen::Vector3d& X) const;
  // HullBack::kTube: the back of the local round section per silhouette
  // pixel [m] (0: none). The section at a pixel q at distance r from the
  // boundary, inside the largest inscribed disc of radius R that covers q,
  // is a circle of radius R: its chord along the ray is 2 sqrt(r (2R - r))
  // pixels, scaled to metres at the front depth. Computed on each call (a
  // few ms), for the hulls that build the tube.
  DepthImage TubeBack() const;
  // How far [m] X lies beyond `tube_back` (TubeBack()) along its ray
  // (negative: in front of it), 1 m off the silhouette or where the pixel
  // has no depth bound.
  double TubeBeyond(const DepthImage& tube_back, const Eigen::Vector3d& X) const;
  // The trusted measured points (camera frame).
  const std::vector<Eigen::Vector3d>& seen() const { return seen_; }

 private:
  const RgbdFrame& frame_;
  Eigen::Vector3d up_;
  double d_;
  HullOptions o_;
  Image<float> sd_;              // signed distance to the silhouette [px]
  DepthImage front_;             // depth bound per silhouette pixel
  MaskImage measured_;           // per pixel: the depth bound is evidence (Measured)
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

// Returns a coloured mesh in the camera frame (empty when the hull is
// empty). `built`, if given, receives the back that was built. With
// `tube_for_symmetry` (HullOptions::tube_if_wrong), the tube takes the
// symmetric back's place, and is weighed against the columns as it would be.
Mesh SymmetricHullMesh(const ViewHull& view, const HullGeometry& geometry,
                       const HullOptions& options, BuiltBack* built = nullptr,
                       bool tube_for_symmetry = false);

}  // namespace hippo
