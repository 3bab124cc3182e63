#include "hippo/dreamer/hull_prior.h"

#include <open3d/pipelines/integration/UniformTSDFVolume.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "hippo/geometry/cloud_ops.h"
#include "hippo/geometry/distance_transform.h"
#include "hippo/geometry/mesher.h"
#include "hippo/geometry/trusted_planes.h"
#include "hippo/util/enum_names.h"
#include "hippo/util/error.h"
#include "hippo/util/parallel.h"

namespace hippo {

void HullOptions::Check() const {
  Require(resolution >= 8 && resolution <= 512, "hull prior", "resolution must be in [8, 512]");
  Require(silhouette_dilate_px >= 0 && depth_tol_m >= 0 && mirror_tol_m >= 0 &&
              occluder_gap_m > 0 && filled_bound_spread_m >= 0,
          "hull prior", "bad tolerances");
  Require(rim_extrapolate_px >= 0 && rim_extrapolate_px <= 64 && rim_max_step_m >= 0, "hull prior",
          "rim_extrapolate_px must be in [0, 64], rim_max_step_m >= 0");
  Require(min_component_fraction >= 0 && min_component_fraction <= 1, "hull prior",
          "min_component_fraction must be in [0, 1]");
  Require(min_columns_kept >= 0 && min_columns_kept <= 1, "hull prior",
          "min_columns_kept must be in [0, 1]");
  Require(axis_push_step_m > 0 && axis_push_trigger >= 0 && axis_push_trigger <= 1 &&
              axis_push_target >= 0 && axis_push_target <= 1 && axis_push_max_outside >= 0 &&
              axis_push_max_outside <= 1 && mirror_if_better >= 0 && mirror_if_better <= 1 &&
              invert_slack >= 0 && invert_slack <= 1,
          "hull prior",
          "bad axis push options (step > 0; shares, mirror_if_better, invert_slack in [0, 1])");
  Require(axis_push_ratio >= 0 && axis_push_ratio <= 4, "hull prior",
          "axis_push_ratio must be in [0, 4]");
  Require(lying_if_better >= 0 && lying_if_better <= 1 && lying_min_aspect >= 0 &&
              lying_min_height >= 0 && lying_max_axis_cos >= 0 && lying_max_axis_cos <= 1 &&
              lying_tie_aspect >= 0 && lying_round_tol >= 0 && lying_round_rest >= 0 &&
              tube_if_wrong >= 0 && tube_if_wrong <= 1,
          "hull prior",
          "bad lying or tube options (lying_if_better, lying_max_axis_cos, tube_if_wrong in [0, "
          "1], the rest >= 0)");
}

HIPPO_ENUM_NAMES(HullBack, "hull prior: back", {HullBack::kAuto, "auto"},
                 {HullBack::kHalfTurn, "half-turn"}, {HullBack::kMirror, "mirror"},
                 {HullBack::kInversion, "inversion"}, {HullBack::kLying, "lying"},
                 {HullBack::kColumns, "columns"}, {HullBack::kTube, "tube"})
HIPPO_ENUM_NAMES(BuiltBack, "hull prior: built back", {BuiltBack::kNone, ""},
                 {BuiltBack::kHalfTurn, "half_turn"}, {BuiltBack::kMirror, "mirror"},
                 {BuiltBack::kInversion, "inversion"}, {BuiltBack::kRevolution, "revolution"},
                 {BuiltBack::kColumns, "columns"}, {BuiltBack::kLying, "lying"},
                 {BuiltBack::kLyingRevolution, "lying_revolution"}, {BuiltBack::kTube, "tube"})

Eigen::Vector3d HullGeometry::Image(const Eigen::Vector3d& X) const {
  // S written out, no matrix: this runs twice per grid voxel.
  if (lying) {
    const Eigen::Vector3d c = axis_point + 0.5 * height * up;
    return c + 2 * axis_dir.dot(X - c) * axis_dir - (X - c);
  }
  const Eigen::Vector3d q = X - axis_point;
  if (Inverts()) return axis_point + height * up - q;
  if (mirror) return X - 2 * away.dot(q) * away;
  return axis_point + 2 * up.dot(q) * up - q;
}

namespace {

// (c') The observed surface as a height map over the support plane, one
// cell per voxel: a point is under the surface when it is no higher than the
// highest observed point of its cell.
class SeenTop {
 public:
  // `seen`: the trusted measured points (camera frame).
  SeenTop(const std::vector<Eigen::Vector3d>& seen, const HullGeometry& g, double cell)
      : e1_(g.up.unitOrthogonal()), e2_(g.up.cross(e1_)), up_(g.up), d_(g.d), cell_(cell) {
    if (seen.empty()) return;
    Eigen::Vector2d hi = Plane(seen[0]);
    lo_ = hi;
    for (const auto& p : seen) lo_ = lo_.cwiseMin(Plane(p)), hi = hi.cwiseMax(Plane(p));
    w_ = int((hi.x() - lo_.x()) / cell_) + 1, h_ = int((hi.y() - lo_.y()) / cell_) + 1;
    top_.assign(size_t(w_) * h_, kNone);
    for (const auto& p : seen) {
      const long i = Index(p);
      if (i >= 0) top_[i] = std::max(top_[i], up_.dot(p) + d_);
    }
  }
  // Height of X above the seen top of its column [m] (<= 0: under it);
  // `outside` where nothing was seen.
  double Above(const Eigen::Vector3d& X, double outside) const {
    const long i = Index(X);
    return i >= 0 && top_[i] != kNone ? up_.dot(X) + d_ - top_[i] : outside;
  }

 private:
  static constexpr double kNone = -1e300;
  Eigen::Vector2d Plane(const Eigen::Vector3d& p) const { return {p.dot(e1_), p.dot(e2_)}; }
  long Index(const Eigen::Vector3d& X) const {  // -1 outside the map
    const Eigen::Vector2d q = (Plane(X) - lo_) / cell_;
    const int a = int(std::floor(q.x())), b = int(std::floor(q.y()));
    return a < 0 || b < 0 || a >= w_ || b >= h_ ? -1 : long(b) * w_ + a;
  }
  Eigen::Vector3d e1_, e2_, up_;
  double d_, cell_;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero();
  int w_ = 0, h_ = 0;
  std::vector<double> top_;
};

// (c) for a round footprint: the seen radius about the axis per height
// slice (95th percentile of the seen points' distances: the rim points of
// the slice, robust to a stray pixel). A half-turn hull of a can is only
// symmetric under 180°, its section a few millimetres out of round, and the
// tracker's depth term then holds that section fixed to the camera: a spin
// of the can goes unseen (measured: the tracked orbit can turned with the
// camera, 1.2° per frame).
class SeenRadius {
 public:
  // `seen`: the trusted measured points (camera frame).
  SeenRadius(const std::vector<Eigen::Vector3d>& seen, const HullGeometry& g, double slice)
      : g_(g), slice_(slice) {
    // Lying: the axis through the raised centre (HullGeometry::Image), the
    // slices along it from two slices before the first seen point.
    if (g.lying) {
      dir_ = g.axis_dir, centre_ = g.axis_point + 0.5 * g.height * g.up;
      start_ = 1e300;
      for (const Eigen::Vector3d& p : seen) start_ = std::min(start_, dir_.dot(p - centre_));
      start_ -= 2 * slice;
    } else {
      dir_ = g.up, centre_ = g.axis_point;
    }
    std::vector<std::vector<double>> dist;
    for (const Eigen::Vector3d& p : seen) {
      const int i = Slice(p);
      if (i < 0) continue;
      if (i >= int(dist.size())) dist.resize(i + 1);
      dist[i].push_back(Radius(p));
    }
    std::vector<double> r(dist.size(), -1), spread;
    auto quantile = [](std::vector<double>& v, int percent) {
      auto k = v.begin() + (v.size() * percent) / 100;
      std::nth_element(v.begin(), k, v.end());
      return *k;
    };
    for (size_t i = 0; i < dist.size(); ++i) {
      if (dist[i].empty()) continue;
      r[i] = quantile(dist[i], 95);
      if (dist[i].size() >= 10 && r[i] > 0) spread.push_back(1 - quantile(dist[i], 10) / r[i]);
    }
    if (!spread.empty()) out_of_round_ = quantile(spread, 50);
    // A slice nothing was seen in takes the largest radius within two
    // slices (a stripe of missing depth must not cut the solid in two).
    radius_.assign(r.size(), -1);
    for (int i = 0; i < int(r.size()); ++i) {
      if (r[i] >= 0) {
        radius_[i] = r[i];
        continue;
      }
      for (int j = std::max(0, i - 2); j <= std::min(int(r.size()) - 1, i + 2); ++j)
        radius_[i] = std::max(radius_[i], r[j]);
    }
  }
  // Median over slices of 1 - p10 / p95 of the seen points' distances to
  // the axis: near 0 when every seen point of a slice is on one circle.
  double OutOfRound() const { return out_of_round_; }
  // Distance of X beyond the seen radius at its height [m] (<= 0: within);
  // `outside` above the highest slice.
  double Beyond(const Eigen::Vector3d& X, double outside) const {
    const int i = Slice(X);
    if (i < 0 || i >= int(radius_.size()) || radius_[i] < 0) return outside;
    return Radius(X) - radius_[i];
  }

 private:
  int Slice(const Eigen::Vector3d& p) const {
    const double h = g_.lying ? dir_.dot(p - centre_) - start_ : g_.up.dot(p) + g_.d;
    return h < 0 ? -1 : int(h / slice_);
  }
  double Radius(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d q = p - centre_;
    return (q - dir_.dot(q) * dir_).norm();
  }
  const HullGeometry& g_;
  double slice_;
  Eigen::Vector3d dir_, centre_;  // the axis
  double start_ = 0;              // lying: the first slice's position along it
  std::vector<double> radius_;
  double out_of_round_ = 1;
};

}  // namespace

// The largest inscribed disc covering a pixel is one centred on a ridge of
// the distance to the boundary (a local maximum): each ridge pixel paints
// its disc with its radius, the largest wins (the "local thickness" of a
// shape). Only ridge pixels paint, so the cost is their number times their
// discs' area, a few ms for a silhouette of 100 x 300 px.
DepthImage ViewHull::TubeBack() const {
  const Image<float>& sd = sd_;
  const DepthImage& front = front_;
  const float dilate = float(o_.silhouette_dilate_px);
  const double fx = frame_.camera.fx;
  const int w = sd.width, h = sd.height;
  Image<float> R(w, h, 1, 0.f);
  for (int v = 1; v < h - 1; ++v)
    for (int u = 1; u < w - 1; ++u) {
      const float r = dilate - sd.at(u, v);
      if (r < 1) continue;
      bool ridge = true;
      for (int dv = -1; dv <= 1 && ridge; ++dv)
        for (int du = -1; du <= 1; ++du)
          if (dilate - sd.at(u + du, v + dv) > r) {
            ridge = false;
            break;
          }
      if (!ridge) continue;
      const int ri = int(std::ceil(r));
      for (int dv = -ri; dv <= ri; ++dv)
        for (int du = -ri; du <= ri; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || vv < 0 || uu >= w || vv >= h || du * du + dv * dv > r * r) continue;
          R.at(uu, vv) = std::max(R.at(uu, vv), r);
        }
    }
  DepthImage back(w, h, 1, 0.f);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float z = front.at(u, v), r = dilate - sd.at(u, v), big = std::max(R.at(u, v), r);
      if (z <= 0 || r <= 0) continue;
      back.at(u, v) = z + float(2 * std::sqrt(r * (2 * big - r)) * z / fx);
    }
  return back;
}

ViewHull::ViewHull(const RgbdFrame& f, const MaskImage& silhouette, const MaskImage& depth_mask,
                   const HullGeometry& g, const HullOptions& o)
    : frame_(f), up_(g.up), d_(g.d), o_(o), sd_(SignedDistancePx(silhouette)) {
  o.Check();
  const Intrinsics& K = f.camera;
  // Depth bound per silhouette pixel: the trusted depth, or at the eroded rim
  // and in holes the nearest trusted depth within a few pixels. Without it
  // the rim's cone would be unbounded towards the camera.
  front_ = DepthImage(K.width, K.height, 1, 0.f);
  measured_ = MaskImage(K.width, K.height, 1, 0);
  color_from_.assign(size_t(K.width) * K.height, -1);
  const int reach = 6;
  auto trusted = [&](int u, int v) { return depth_mask.at(u, v) && f.depth.at(u, v) > 0; };
  // A silhouette pixel without trusted depth (the eroded rim, holes): the
  // plane z = a + b du + c dv fitted to the trusted depths within r px,
  // evaluated at the pixel. Copying the nearest trusted depth puts the bound
  // in front of a face that recedes towards the rim (the rule at an outer
  // contour), by its slope times the erosion: the hull then grew a lip
  // there, 2-3 mm beyond the seen faces of the real YCB-V boxes. Across the
  // rim a convex front stays behind the plane extrapolated past the fitted
  // points, so the bound stays a free-space bound. Where the depth also
  // curves along the rim, or inside a hole (interpolated), a convex front
  // lies in front of the plane by its sag over the window: about 1 mm for a
  // can of 3 cm radius at 0.5 m and r = 10, the depth tolerance. The
  // turned-box test checks the seen faces are not carved. (Keeping the
  // nearer of plane and nearest depth in holes grew the real foam brick
  // 7 -> 10 % along one axis.)
  const int r = o.rim_extrapolate_px;
  std::optional<TrustedPlanes> planes;
  if (r > 0) {
    int lo_u = K.width, lo_v = K.height, hi_u = 0, hi_v = 0;  // the silhouette's box
    for (int v = 0; v < K.height; ++v)
      for (int u = 0; u < K.width; ++u)
        if (sd_.at(u, v) <= o.silhouette_dilate_px)
          lo_u = std::min(lo_u, u), hi_u = std::max(hi_u, u + 1), lo_v = std::min(lo_v, v),
          hi_v = std::max(hi_v, v + 1);
    planes.emplace(f.depth, depth_mask, lo_u - r, lo_v - r, hi_u + r, hi_v + r);
  }
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      if (sd_.at(u, v) > o.silhouette_dilate_px) continue;
      int from = -1;
      if (trusted(u, v)) {
        from = v * K.width + u;
      } else {
        int best_r2 = 1 << 30;
        float lo = 1e9f, hi = 0;  // the trusted depths of the window
        for (int dv = -reach; dv <= reach; ++dv)
          for (int du = -reach; du <= reach; ++du) {
            const int uu = u + du, vv = v + dv, r2 = du * du + dv * dv;
            if (uu < 0 || vv < 0 || uu >= K.width || vv >= K.height || !trusted(uu, vv)) continue;
            lo = std::min(lo, f.depth.at(uu, vv)), hi = std::max(hi, f.depth.at(uu, vv));
            if (r2 < best_r2) from = vv * K.width + uu, best_r2 = r2;
          }
        // A filled-in bound is evidence where the depths around it agree (a
        // rim, a small hole); across an occluding edge inside the silhouette
        // (a can's near rim before its lid) it mixes two surfaces.
        if (from >= 0 && hi - lo <= o.filled_bound_spread_m) measured_.at(u, v) = 255;
      }
      color_from_[size_t(v) * K.width + u] = from;
      if (from < 0) continue;
      front_.at(u, v) = f.depth.data[size_t(from)];
      if (planes && !trusted(u, v)) {
        front_.at(u, v) = float(planes->DepthAt(u, v, r, front_.at(u, v), o.rim_max_step_m));
      }
    }
  // The colour of a pixel near the silhouette is that of a trusted pixel
  // nearby: the rim's own pixels mix in the background (seen: table-coloured
  // streaks down the hull's sides, where marching cubes blends in the voxels
  // just outside). Sources grow outwards a pixel per pass over the band.
  const float band = float(o.silhouette_dilate_px + 12);  // [px] beyond the silhouette
  std::vector<int> todo;
  for (int v = 1; v < K.height - 1; ++v)
    for (int u = 1; u < K.width - 1; ++u)
      if (sd_.at(u, v) <= band && color_from_[size_t(v) * K.width + u] < 0)
        todo.push_back(v * K.width + u);
  for (int pass = 0; pass < 20 && !todo.empty(); ++pass) {
    std::vector<std::pair<int, int>> found;  // applied after the pass: one pixel per pass
    std::vector<int> left;
    for (const int i : todo) {
      int from = -1;
      for (const int j : {i - 1, i + 1, i - K.width, i + K.width, i - K.width - 1, i - K.width + 1,
                          i + K.width - 1, i + K.width + 1})
        if (color_from_[size_t(j)] >= 0) {
          from = color_from_[size_t(j)];
          break;
        }
      if (from >= 0)
        found.emplace_back(i, from);
      else
        left.push_back(i);
    }
    if (found.empty()) break;
    for (const auto& [i, from] : found) color_from_[size_t(i)] = from;
    todo.swap(left);
  }
  // A silhouette pixel farther than `reach` from any trusted depth (a dark
  // or grazing rim the sensor missed) would leave its whole ray inside the
  // hull, and a symmetric image of it too: on the real meat can such rays
  // at both rims made thin fins 50 % beyond the box. The nearest trusted
  // depth found above bounds it instead (not evidence: Measured stays false).
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const int from = color_from_[size_t(v) * K.width + u];
      if (sd_.at(u, v) <= o.silhouette_dilate_px && front_.at(u, v) <= 0 && from >= 0)
        front_.at(u, v) = f.depth.data[size_t(from)];
    }
  seen_ = BackprojectMasked(f, depth_mask).points_;
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u)
      if (trusted(u, v)) measured_.at(u, v) = 255;
}

bool ViewHull::Measured(const Eigen::Vector3d& X) const {
  if (X.z() <= 1e-3) return false;
  const Eigen::Vector2d uv = frame_.camera.Project(X);
  const int u = int(std::lround(uv.x())), v = int(std::lround(uv.y()));
  return u >= 0 && v >= 0 && u < measured_.width && v < measured_.height && measured_.at(u, v);
}

double ViewHull::TubeBeyond(const DepthImage& tube_back, const Eigen::Vector3d& X) const {
  if (X.z() <= 1e-3) return 1.0;
  const Eigen::Vector2d uv = frame_.camera.Project(X);
  const int u = int(std::lround(uv.x())), v = int(std::lround(uv.y()));
  if (u < 0 || v < 0 || u >= tube_back.width || v >= tube_back.height) return 1.0;
  const float back = tube_back.at(u, v);
  return back > 0 ? X.z() - back : 1.0;
}

double ViewHull::Distance(const Eigen::Vector3d& X, double depth_tol, Eigen::Vector3d* color,
                          double* front_gap) const {
  const Intrinsics& K = frame_.camera;
  const double outside = 1.0;  // [m]: beyond any truncation
  *front_gap = 1e9;
  if (X.z() <= 1e-3) return outside;
  const Eigen::Vector2d uv = K.Project(X);
  const int u = int(std::lround(uv.x())), v = int(std::lround(uv.y()));
  if (u < 0 || v < 0 || u >= K.width || v >= K.height) return outside;
  double s = (sd_.at(u, v) - o_.silhouette_dilate_px) * X.z() / K.fx;
  if (o_.occlusion_aware && s > 0) {
    // Outside the silhouette, X is only known to be empty when the ray
    // shows something at or behind it; a nearer measurement (another
    // object in front) occludes X, which then stays possible.
    const double z_obs = frame_.depth.at(u, v);
    // Only objects occlude: the support plane itself never hides the object.
    if (z_obs > 0 && z_obs < X.z() - o_.occluder_gap_m &&
        up_.dot(K.Backproject(u, v, z_obs)) + d_ > o_.occluder_gap_m)
      s = -1e-4;  // inside, just: the other constraints place the surface
  }
  const double z = front_.at(u, v);
  if (z > 0) {
    s = std::max(s, z - depth_tol - X.z());
    *front_gap = std::abs(z - X.z());
  }
  if (!frame_.color.empty()) {
    const int from = color_from_[size_t(v) * K.width + u];
    const int cu = from >= 0 ? from % K.width : u, cv = from >= 0 ? from / K.width : v;
    *color = Eigen::Vector3d(frame_.color.at(cu, cv, 0), frame_.color.at(cu, cv, 1),
                             frame_.color.at(cu, cv, 2));
  }
  return std::max(s, -(up_.dot(X) + d_));
}

namespace {
// The symmetries that need the top's height (the inversion, the lying half
// turn) have one, and the lying one a horizontal unit axis.
void RequireHeights(const HullGeometry& g) {
  Require(!g.Inverts() || g.height > 0, "hull prior", "the inversion needs the top's height > 0");
  Require(!g.lying || (g.height > 0 && std::abs(g.axis_dir.norm() - 1) < 1e-6 &&
                       std::abs(g.axis_dir.dot(g.up)) < 1e-6),
          "hull prior",
          "the lying half turn needs the top's height > 0 and a horizontal unit axis");
}
}  // namespace

SymmetryCheck CheckSymmetry(const ViewHull& view, const HullGeometry& g, const HullOptions& o) {
  Require(std::abs(g.away.norm() - 1) < 1e-6 && std::abs(g.away.dot(g.up)) < 1e-6, "hull prior",
          "HullGeometry::away must be a horizontal unit vector");
  RequireHeights(g);
  const auto& seen = view.seen();
  const size_t stride = std::max<size_t>(1, seen.size() / 4000);  // enough for a share
  int n = 0, in_front = 0, outside = 0;
  for (size_t i = 0; i < seen.size(); i += stride) {
    const Eigen::Vector3d m = g.Image(seen[i]);
    Eigen::Vector3d c;
    double gap;
    ++n;
    if (view.Distance(m, o.mirror_tol_m, &c, &gap) <= 0) continue;
    // Without the depth test: fails the silhouette or the plane as well?
    if (view.Distance(m, std::numeric_limits<double>::infinity(), &c, &gap) > 0) {
      ++outside;
    } else if (view.Measured(m)) {
      ++in_front;
    } else {
      // In front of a depth bound filled in across an occluding edge inside
      // the silhouette (ViewHull::Measured): no evidence either way. Counted,
      // such images (a can's lid behind its near rim, seen from 15°) pushed
      // the axis 27 mm back.
      --n;
    }
  }
  if (n == 0) return {};
  return {double(in_front) / n, double(outside) / n};
}

AxisPush PushAxisBack(const ViewHull& view, const HullGeometry& g, double max_push_m,
                      const HullOptions& o) {
  o.Check();
  AxisPush r;
  r.axis_point = g.axis_point;
  r.start = r.check = CheckSymmetry(view, g, o);
  if (r.start.in_front <= o.axis_push_trigger) return r;
  // Every image moves back twice the push, so the share in front mostly
  // falls as the push grows; the first push that clears it is the tightest
  // axis. Where none does, or only where many images fall off the
  // silhouette (a handle's or a lid rim's images stay in front of something
  // until the axis is far too deep), the push on the way with the fewest
  // images that contradict the view, if few enough.
  HullGeometry moved = g;
  double best_push = 0, best_wrong = 1e9;
  SymmetryCheck best;
  for (double push = o.axis_push_step_m; push <= max_push_m + 1e-9; push += o.axis_push_step_m) {
    moved.axis_point = g.axis_point + push * g.away;
    const SymmetryCheck c = CheckSymmetry(view, moved, o);
    // Images off the silhouette are not the depth's fault: many of them
    // mean the symmetry does not hold for this object at all.
    const bool fits = c.outside <= o.axis_push_max_outside;
    if (fits && c.in_front <= o.axis_push_trigger && c.in_front + c.outside < best_wrong)
      best_push = push, best_wrong = c.in_front + c.outside, best = c;
    if (c.in_front > o.axis_push_target) continue;
    if (fits) {
      r.axis_point = moved.axis_point, r.push_m = push, r.check = c;
      return r;
    }
    break;  // cleared only where the images leave the silhouette: too far
  }
  if (best_push > 0)
    r.axis_point = g.axis_point + best_push * g.away, r.push_m = best_push, r.check = best;
  return r;
}

Mesh SymmetricHullMesh(const ViewHull& view, const HullGeometry& g, const HullOptions& o,
                       BuiltBack* built, bool tube_for_symmetry) {
  o.Check();
  RequireHeights(g);
  const double side = (g.hi - g.lo).maxCoeff();
  const int res = o.resolution;
  const double voxel = side / (res - 4);
  const Eigen::Vector3d origin = 0.5 * (g.lo + g.hi) - Eigen::Vector3d::Constant(0.5 * res * voxel);
  const double trunc = 2 * voxel;
  const double big = 10 * voxel;
  const std::vector<Eigen::Vector3d>& seen = view.seen();
  const SeenTop seen_top(seen, g, voxel);
  auto columns = [&](const Eigen::Vector3d& X) { return seen_top.Above(X, big); };
  std::optional<SeenRadius> seen_radius;
  if (g.revolution) {
    seen_radius.emplace(seen, g, voxel);
    if (seen_radius->OutOfRound() > o.max_out_of_round) seen_radius.reset();
  }

  HullGeometry upright = g;
  upright.invert = false;
  // Both backs on the grid; the TSDF gets the chosen one.
  const size_t n = size_t(res) * res * res;
  // Forced, the tube takes the columns' place; in the symmetry's place, it
  // is weighed against the columns as the symmetric hull would be.
  const bool tube = o.back == HullBack::kTube;
  const bool tube_half = tube_for_symmetry && !tube;
  const DepthImage tube_back = tube || tube_half ? view.TubeBack() : DepthImage();
  std::vector<float> s_half(n), s_cols(n);
  std::vector<Eigen::Vector3d> c_half(n), c_cols(n);
  // One x slab per block, every voxel writes its own slot: the same grid
  // on any number of threads (the grid is most of the dreamer's time).
  std::vector<std::array<int, 3>> counts(res, {0, 0, 0});  // in half, in columns, in both
  ParallelFor(res, [&](int x) {
    for (int y = 0; y < res; ++y)
      for (int z = 0; z < res; ++z) {
        const size_t i = (size_t(x) * res + y) * res + z;
        const Eigen::Vector3d X = origin + voxel * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5);
        Eigen::Vector3d c1(128, 128, 128), c2 = c1;
        double gap1, gap2 = 1e9;
        const double seen_hull = view.Distance(X, o.depth_tol_m, &c1, &gap1);
        // The tube in the symmetry's place makes no image; it is weighed
        // against the columns below as the symmetric hull would be.
        double sh;
        if (tube_half) {
          sh = std::max(seen_hull, view.TubeBeyond(tube_back, X));
        } else {
          const double mirror =
              view.Distance(g.Image(X), o.mirror_tol_m, &c2, &gap2);  // also its colour
          // The inversion turns the back's texture upside down; a box is
          // also symmetric under the half turn, whose image keeps it upright.
          double gap_upright;  // the choice of colour below stays with the inversion's gap
          if (g.Inverts()) view.Distance(upright.Image(X), o.mirror_tol_m, &c2, &gap_upright);
          sh = std::max(seen_hull, seen_radius ? seen_radius->Beyond(X, big) : mirror);
        }
        double sc = std::max(seen_hull, tube ? view.TubeBeyond(tube_back, X) : columns(X));
        // The outermost layer is outside, so the surface always closes.
        if (x == 0 || y == 0 || z == 0 || x == res - 1 || y == res - 1 || z == res - 1)
          sh = std::max(sh, trunc), sc = std::max(sc, trunc);
        s_half[i] = float(sh), s_cols[i] = float(sc);
        // Texture from the view where the point is nearest the measured
        // surface: the front itself, or its mirror image for the back (the
        // tube's back, like the columns', takes the front's: no image, gap2
        // stays 1e9).
        c_half[i] = gap1 <= gap2 ? c1 : c2;
        c_cols[i] = c1;
        counts[x][0] += sh < 0, counts[x][1] += sc < 0, counts[x][2] += sh < 0 && sc < 0;
      }
  });
  int in_half = 0, in_cols = 0, in_both = 0;
  for (const auto& c : counts) in_half += c[0], in_cols += c[1], in_both += c[2];
  // The columns lie under what was seen, so an object without overhangs
  // holds them; a symmetric hull that leaves many of them out contradicts
  // the view, and its symmetry is the wrong guess.
  // The tube, a guess, also yields to the columns where they hold most of
  // it (the same share): they are what was seen.
  const bool use_columns = o.back == HullBack::kColumns || tube ||
                           (o.back == HullBack::kAuto && in_cols > 0 &&
                            (in_both < o.min_columns_kept * in_cols ||
                             (tube_half && in_both >= o.min_columns_kept * in_half)));
  const int inside = use_columns ? in_cols : in_half;
  if (built)
    *built = tube || (tube_half && !use_columns) ? BuiltBack::kTube
             : use_columns                       ? BuiltBack::kColumns
             : seen_radius.has_value()
                 ? (g.lying ? BuiltBack::kLyingRevolution : BuiltBack::kRevolution)
             : g.lying  ? BuiltBack::kLying
             : g.mirror ? BuiltBack::kMirror
             : g.invert ? BuiltBack::kInversion
                        : BuiltBack::kHalfTurn;
  open3d::pipelines::integration::UniformTSDFVolume vol(
      res * voxel, res, trunc, open3d::pipelines::integration::TSDFVolumeColorType::RGB8, origin);
  const std::vector<float>& sdf = use_columns ? s_cols : s_half;
  const std::vector<Eigen::Vector3d>& color = use_columns ? c_cols : c_half;
  if (inside == 0) return Mesh();
  ParallelBlocks(int(n), 8, [&](int, int begin, int end) {
    for (int i = begin; i < end; ++i) {
      auto& vx = vol.voxels_[i];
      vx.tsdf_ = float(std::clamp(sdf[i] / trunc, -1.0, 1.0));
      vx.weight_ = 1.f;
      vx.color_ = color[i];
    }
  });
  Mesh mesh = *vol.ExtractTriangleMesh();
  RemoveSmallComponents(&mesh, o.min_component_fraction);
  return mesh;
}

}  // namespace hippo
