#pragma once
// The weight-free shape prior (the `builtin` backend of the dreamer): it
// completes the unseen side of an object from one RGB-D view with geometry
// alone, standing in for Wonder3D + MASt3R (paper §III-A).
//
// Household objects stand on a support plane and are mostly symmetric under
// a half turn about the vertical axis through their footprint centre (boxes,
// cans, bottles, jars). So: find the plane (its normal is "up"), estimate the
// footprint centre, rotate the observed points by 180° about that axis
// (positions, normals and colours: the back gets the front's texture as a
// plausible guess), delete rotated points that would lie in observed free
// space (in front of the measured depth), close the bottom on the plane.
#include <Eigen/Geometry>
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

// How the symmetry axis is placed (mirror-auto and hull; mirror-rect always
// uses the rectangle).
enum class AxisMethod {
  kContour,  // midpoint of the silhouette-rim points (any convex shape)
  kFit,      // minimum-area rectangle or circle fit, whichever fits the sides better
  kBest,     // hull: kFit, and kContour where the kFit hull comes out empty.
             // Measured (CD x1e3, 7 real YCB-V objects): kFit median 10.9,
             // kContour 25.6, but kFit alone leaves a lying drill with no hull.
};

struct ShapePriorOptions {
  AxisMethod axis = AxisMethod::kBest;
  PriorVariant variant = PriorVariant::kHull;
  int hull_resolution = 64;              // kHull: grid cells along the longest side
  HullBack hull_back = HullBack::kAuto;  // kHull: the unseen back (hull_prior.h)
  // The unseen depth of the footprint is at least this fraction of its width
  // (a face seen head-on says nothing about the depth behind it).
  double min_depth_ratio = 0.5;
  // kHull: the axis may then be pushed further back, by up to this times
  // the footprint width, until the symmetry (half turn, mirror, inversion) no longer
  // throws seen points in front of the view (PushAxisBack in hull_prior.h);
  // 0 turns the push off (the choice between half turn and mirror stays).
  double axis_push_ratio = 1.0;
  double free_space_tol_m = 0.01;   // carve rotated points this far in front of the depth [m]
  double bottom_spacing_m = 0.003;  // grid spacing of the closing bottom [m]
  int normal_neighbours = 20;
  // Lowest observed point higher than this above the plane: the object does
  // not stand on the plane, its base is taken at that point [m].
  double base_gap_m = 0.02;
  void Check() const;
};

struct ShapePriorResult {
  PointCloud cloud;  // complete oriented, coloured cloud, camera frame
  Mesh mesh;         // kHull: the closed mesh itself (camera frame), else empty
  Eigen::Isometry3d cam_from_obj = Eigen::Isometry3d::Identity();  // z up, origin on the base
  Eigen::Vector3d up_cam = Eigen::Vector3d::UnitZ();
  bool used_plane = false;   // false: up = image up, base at the lowest point
  bool raised_base = false;  // the object rests above the plane (see base_gap_m)
  std::string footprint;     // how the axis was placed: "contour", "rect" or "circle"
  std::string hull_back;     // kHull: "half_turn", "mirror", "inversion", "revolution", "columns"
  int carved = 0;            // rotated points removed by the free-space test
  double axis_push_m = 0;    // kHull: how far the axis was pushed back [m]
};

// `partial`: the measured object points (camera frame, SOR-filtered, with
// colours). `silhouette`: the object mask; `depth_mask`: its cleaned part
// (trusted depth). `plane`: n·x + d = 0 with n towards the camera, if known.
ShapePriorResult BuildShapePrior(const PointCloud& partial, const RgbdFrame& frame,
                                 const MaskImage& silhouette, const MaskImage& depth_mask,
                                 const std::optional<Eigen::Vector4d>& plane,
                                 const ShapePriorOptions& options = {});

}  // namespace hippo
