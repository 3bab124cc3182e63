#pragma once
// The weight-free shape prior (the dreamer's `builtin` backend): it
// completes the unseen side of an object from one RGB-D view with geometry
// alone, standing in for Wonder3D + MASt3R (paper §III-A). It finds the
// support plane (its normal is "up"), reads the footprint (rectangle, circle
// or the silhouette rim) to place a vertical symmetry axis, and by default
// (PriorVariant::kHull) builds the silhouette hull of hull_prior.h: the solid
// behind the measured surface, inside the silhouette, above the plane, whose
// unseen back is the seen side's symmetric image (half turn, mirror, central
// inversion, revolution) or the columns under the seen surface. The mirror
// variants (kMirrorRect, kMirrorAuto) instead turn the seen points by 180°
// about the axis and carve what lands in observed free space; kRaw is the
// partial cloud alone (a baseline).
#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>

#include "hippo/dreamer/hull_prior.h"
#include "hippo/types/frame.h"
#include "hippo/types/mesh.h"

namespace hippo {

enum class PriorVariant {
  kRaw,         // the partial cloud only (baseline, not complete)
  kMirrorRect,  // footprint centre = centre of the minimum-area rectangle
  kMirrorAuto,  // rectangle or circle (round objects), whichever fits the sides better
  kHull,        // symmetric silhouette hull about the mirror-auto axis (hull_prior.h)
};
const char* ToString(PriorVariant v);
PriorVariant PriorVariantFromString(const std::string& s);

// How the footprint was read: kRect the minimum-area rectangle, kCircle a
// circle fit, kContour the silhouette rim's midpoints; kNone: no prior built.
enum class Footprint { kNone, kContour, kRect, kCircle };
const char* ToString(Footprint f);  // "", "contour", "rect", "circle"
Footprint FootprintFromString(const std::string& s);

// How the symmetry axis is placed (mirror-auto and hull; mirror-rect always
// uses the rectangle).
enum class AxisMethod {
  kContour,  // midpoint of the silhouette-rim points (any convex shape)
  kFit,      // minimum-area rectangle or circle fit, whichever fits the sides better
  kBest,     // hull: kFit, and kContour where the kFit hull comes out empty
};
const char* ToString(AxisMethod m);  // "contour", "fit", "best"
AxisMethod AxisMethodFromString(const std::string& s);

struct ShapePriorOptions {
  AxisMethod axis = AxisMethod::kBest;
  PriorVariant variant = PriorVariant::kHull;
  // The unseen depth of the footprint is at least this fraction of its width
  // (a face seen head-on says nothing about the depth behind it).
  double min_depth_ratio = 0.5;
  // A circle footprint only when its radius exceeds half the seen width by
  // at most this fraction of it plus circle_rim_slack_m [m] (the rims of a
  // solid of revolution lie on its widest section; the erosion and the
  // grazing rim lose a few mm), and its centre lies within this fraction of
  // the half width of the rims' middle.
  double circle_width_tol = 0.15;
  double circle_rim_slack_m = 0.003;
  // A seen flat top (points whose normal is within acos(top_normal_cos) of
  // up) spanning at least this share of the seen width (0: off) caps the
  // assumed depth (min_depth_ratio) at its far edge, where the silhouette's
  // rays meet its plane: a box standing on its long edge, seen on its broad
  // face, is a third as deep as it is wide.
  double top_span_share = 0.7;
  double top_normal_cos = 0.8;
  // ... and only a flat top: per 2 mm of width its heights span at most this [m].
  double top_flat_tol_m = 0.0025;
  double free_space_tol_m = 0.01;   // carve rotated points this far in front of the depth [m]
  double bottom_spacing_m = 0.003;  // grid spacing of the closing bottom [m]
  int normal_neighbours = 20;
  // Lowest observed point higher than this above the plane, with a support
  // seen beside it (at least half as high): the object does not stand on the
  // plane, its base is taken at that point [m].
  double base_gap_m = 0.02;
  HullOptions hull;  // kHull: the silhouette hull (resolution, the back, the axis push)
  void Check() const;
};

struct ShapePriorResult {
  PointCloud cloud;  // complete oriented, coloured cloud, camera frame
  Mesh mesh;         // kHull: the closed mesh itself (camera frame), else empty
  Eigen::Isometry3d cam_from_obj = Eigen::Isometry3d::Identity();  // z up, origin on the base
  Eigen::Vector3d up_cam = Eigen::Vector3d::UnitZ();
  bool used_plane = false;                 // false: up = image up, base at the lowest point
  bool raised_base = false;                // the object rests above the plane (see base_gap_m)
  Footprint footprint = Footprint::kNone;  // how the axis was placed
  BuiltBack hull_back = BuiltBack::kNone;  // kHull: the back that was built
  int carved = 0;                          // rotated points removed by the free-space test
  double axis_push_m = 0;                  // kHull: how far the axis was pushed back [m]
  // The footprint's depth along the line of sight was not seen (a face seen
  // head-on): it is the assumption min_depth_ratio x width, not a measurement.
  bool depth_assumed = false;
  // The footprint's depth is the far edge of a flat top seen across the
  // width, which capped the assumption (ShapePriorOptions::top_span_share).
  bool depth_from_top = false;
  // The seen top is flat (TopIsFlat, top_flat_tol_m): an upright object's
  // lid or a box's face. It rules out the lying half turn
  // (HullOptions::lying_flat_top_upright) and the tube (tube_if_wrong).
  bool flat_top = false;
  // kHull, back kAuto or forced: each symmetry tried for the back ("half_turn",
  // "mirror", "inversion", "lying") and the share of the seen points whose
  // images under it contradict the view (in front of what was seen, or off the
  // silhouette), at the axis depth it was pushed to. The view decides between
  // backs only through these shares (HullOptions::*_if_better).
  std::map<std::string, double> back_contradicted;
};

// `partial`: the measured object points (camera frame, SOR-filtered, with
// colours). `silhouette`: the object mask; `depth_mask`: its cleaned part
// (trusted depth). `plane`: n·x + d = 0 with n towards the camera, if known.
ShapePriorResult BuildShapePrior(const PointCloud& partial, const RgbdFrame& frame,
                                 const MaskImage& silhouette, const MaskImage& depth_mask,
                                 const std::optional<Eigen::Vector4d>& plane,
                                 const ShapePriorOptions& options = {});

}  // namespace hippo
