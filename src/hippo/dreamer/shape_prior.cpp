#include "hippo/dreamer/shape_prior.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "hippo/dreamer/hull_prior.h"
#include "hippo/geometry/cloud_ops.h"
#include "hippo/geometry/mesher.h"
#include "hippo/util/enum_names.h"
#include "hippo/util/error.h"

namespace hippo {

HIPPO_ENUM_NAMES(PriorVariant, "shape prior: variant", {PriorVariant::kHull, "hull"},
                 {PriorVariant::kMirrorAuto, "mirror-auto"},
                 {PriorVariant::kMirrorRect, "mirror-rect"}, {PriorVariant::kRaw, "raw"})
HIPPO_ENUM_NAMES(Footprint, "shape prior: footprint", {Footprint::kNone, ""},
                 {Footprint::kContour, "contour"}, {Footprint::kRect, "rect"},
                 {Footprint::kCircle, "circle"})
HIPPO_ENUM_NAMES(AxisMethod, "shape prior: axis", {AxisMethod::kContour, "contour"},
                 {AxisMethod::kFit, "fit"}, {AxisMethod::kBest, "best"})

void ShapePriorOptions::Check() const {
  Require(min_depth_ratio >= 0 && min_depth_ratio <= 2, "shape prior",
          "min_depth_ratio must be in [0, 2]");
  Require(circle_width_tol >= 0 && circle_rim_slack_m >= 0, "shape prior",
          "circle_width_tol and circle_rim_slack_m must be >= 0");
  Require(top_span_share >= 0 && top_span_share <= 1 && top_normal_cos >= 0 && top_normal_cos < 1 &&
              top_flat_tol_m >= 0,
          "shape prior",
          "top_span_share must be in [0, 1], top_normal_cos in [0, 1), top_flat_tol_m >= 0");
  Require(free_space_tol_m >= 0 && bottom_spacing_m > 0, "shape prior", "bad tolerances");
  Require(normal_neighbours >= 3, "shape prior", "normal_neighbours must be >= 3");
  hull.Check();
}

namespace {

// Algebraic (Kåsa) circle fit; returns centre and radius and the mean
// absolute radial residual.
bool FitCircle(const std::vector<Eigen::Vector2d>& q, Eigen::Vector2d* c, double* r, double* res) {
  if (q.size() < 10) return false;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& p : q) {
    const Eigen::Vector3d row(p.x(), p.y(), 1.0);
    const double rhs = -(p.squaredNorm());
    A += row * row.transpose();
    b += row * rhs;
  }
  const Eigen::Vector3d s = A.ldlt().solve(b);
  *c = Eigen::Vector2d(-0.5 * s[0], -0.5 * s[1]);
  const double r2 = c->squaredNorm() - s[2];
  if (!(r2 > 0)) return false;
  *r = std::sqrt(r2);
  double sum = 0;
  for (const auto& p : q) sum += std::abs((p - *c).norm() - *r);
  *res = sum / q.size();
  return true;
}

double RectResidual(const std::vector<Eigen::Vector2d>& q, const Rect2& rect) {
  const Eigen::Vector2d u = rect.dir, v(-u.y(), u.x());
  double sum = 0;
  for (const auto& p : q) {
    const Eigen::Vector2d d = p - rect.center;
    const double du = 0.5 * rect.size.x() - std::abs(d.dot(u)),
                 dv = 0.5 * rect.size.y() - std::abs(d.dot(v));
    sum += std::abs(std::min(du, dv));  // distance to the nearest side
  }
  return q.empty() ? 1e9 : sum / q.size();
}

// The seen top is flat along the line of sight: per 2 mm of width, the
// heights of its points span (p10 to p90) at most `tol` [m], in the median
// over the bins. A curved top (a bottle lying down) is not: its silhouette
// ends at its limb, below the top, where TopFarEdge's rays miss the edge.
// Measured (sweep scenes, even half): flat box tops 0.8-2.2 mm, a lying
// mustard bottle 3.3-4.3, a banana 2.7.
bool TopIsFlat(const std::vector<Eigen::Vector3d>& top_pts, double tol) {
  double lo = 1e300;
  for (const auto& q : top_pts) lo = std::min(lo, q.y());
  std::map<int, std::vector<double>> bins;
  for (const auto& q : top_pts) bins[int((q.y() - lo) / 0.002)].push_back(q.z());
  std::vector<double> spread;
  for (auto& [b, h] : bins) {
    if (h.size() < 5) continue;
    std::sort(h.begin(), h.end());
    spread.push_back(h[(h.size() * 9) / 10] - h[h.size() / 10]);
  }
  if (spread.empty()) return false;
  std::nth_element(spread.begin(), spread.begin() + spread.size() / 2, spread.end());
  return spread[spread.size() / 2] <= tol;
}

// The far edge of a flat top seen from above, along `e1` [m]: a convex
// object's silhouette is bounded there by the top's far edge, so the rays of
// the silhouette's boundary pixels meet the plane of the top at that edge,
// however much of the top's depth the erosion, the grazing angle or the
// noise lost. `pts`: the seen points (e1, e2, height above the support
// plane up·x + d = 0); [lo, hi]: the seen top's span along e2. Per 2 mm bin
// of e2 in it, the top's height is taken at the far edge, from the points
// near the bin's farthest one (a box standing askew has a sloping top: at
// 15° a height off by 1 cm moves the meeting point 37 mm), and the far edge
// is the farthest meeting point of a boundary ray with it (the ray grazing
// the far edge; the side rims' rays meet it nearer). Returns the median
// over the bins; NaN when under half are hit.
double TopFarEdge(const Intrinsics& K, const MaskImage& silhouette, const Eigen::Vector3d& up,
                  double d, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, double lo,
                  double hi, const std::vector<Eigen::Vector3d>& pts) {
  const double bin = 0.002;
  // The top's height where it meets the far edge: the 90th percentile of
  // the heights of the points within this of the bin's farthest point [m]
  // (a lid recessed below its rim, a rounded far edge: the median of the
  // whole top was 4 mm off on a meat can, 15 mm of depth at 15°).
  const double kFarBand = 0.005;
  const int nb = std::max(1, int((hi - lo) / bin));
  auto bin_of = [&](double e2v) {
    return e2v < lo || e2v >= hi ? -1 : std::min(nb - 1, int((e2v - lo) / bin));
  };
  std::vector<double> deepest(nb, -1e300);  // per bin: the farthest seen point
  for (const auto& q : pts)
    if (const int b = bin_of(q.y()); b >= 0) deepest[b] = std::max(deepest[b], q.x());
  std::vector<std::vector<double>> heights(nb);
  for (const auto& q : pts)
    if (const int b = bin_of(q.y()); b >= 0 && q.x() >= deepest[b] - kFarBand)
      heights[b].push_back(q.z());
  std::vector<double> height(nb, std::nan(""));
  for (int b = 0; b < nb; ++b) {
    std::vector<double>& h = heights[b];
    if (h.size() < 3) continue;
    const auto k = h.begin() + (h.size() * 9) / 10;
    std::nth_element(h.begin(), k, h.end());
    height[b] = *k;
  }
  double mean_height = 0;
  int n_height = 0;
  for (const double h : height)
    if (std::isfinite(h)) mean_height += h, ++n_height;
  if (n_height == 0) return std::nan("");
  mean_height /= n_height;
  auto meet = [&](const Eigen::Vector3d& ray, double h, Eigen::Vector3d* X) {
    const double along = up.dot(ray);
    if (std::abs(along) < 1e-9) return false;
    const double t = (h - d) / along;  // up·(t ray) + d = h
    *X = t * ray;
    return t > 0;
  };
  std::vector<double> far(nb, -1e300);
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      if (!silhouette.at(u, v)) continue;
      const bool boundary = u == 0 || v == 0 || u == K.width - 1 || v == K.height - 1 ||
                            !silhouette.at(u - 1, v) || !silhouette.at(u + 1, v) ||
                            !silhouette.at(u, v - 1) || !silhouette.at(u, v + 1);
      if (!boundary) continue;
      const Eigen::Vector3d ray = K.Backproject(u, v, 1.0);
      Eigen::Vector3d X;
      if (!meet(ray, mean_height, &X)) continue;  // which bin, then its own height
      const int b = bin_of(X.dot(e2));
      if (b < 0 || !std::isfinite(height[b]) || !meet(ray, height[b], &X)) continue;
      far[b] = std::max(far[b], X.dot(e1));
    }
  std::vector<double> hit;
  for (const double f : far)
    if (f > -1e299) hit.push_back(f);
  if (hit.size() < std::max<size_t>(3, size_t(nb) / 2)) return std::nan("");
  std::nth_element(hit.begin(), hit.begin() + hit.size() / 2, hit.end());
  return hit[hit.size() / 2];
}

// The height above the plane up·x + d = 0 of what is seen just outside the
// silhouette next to the object's lowest seen points (within 5 mm of
// `lowest`): the median over the pixels outside the silhouette within 12 px
// of those points' pixels [m] (the points come from the eroded mask, a few
// px inside the silhouette). A support under the object (another object)
// is seen there at about `lowest`; the plane itself (an object bulging over
// its base) at about 0. Returns +inf where nothing was measured there: no
// evidence against the lowest point.
double SupportNextToLowest(const RgbdFrame& frame, const MaskImage& silhouette,
                           const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& up,
                           double d, double lowest) {
  const Intrinsics& K = frame.camera;
  const int reach = 12;
  MaskImage near(K.width, K.height, 1, 0);
  // The marked pixels' box: only it is read back (not the whole image).
  int box_u0 = K.width, box_u1 = -1, box_v0 = K.height, box_v1 = -1;
  for (const auto& p : pts) {
    if (up.dot(p) + d > lowest + 0.005 || p.z() <= 0) continue;
    const Eigen::Vector2d uv = K.Project(p);
    const int u0 = int(std::lround(uv.x())), v0 = int(std::lround(uv.y()));
    const int ua = std::max(0, u0 - reach), ub = std::min(K.width - 1, u0 + reach);
    const int va = std::max(0, v0 - reach), vb = std::min(K.height - 1, v0 + reach);
    if (ua > ub || va > vb) continue;
    box_u0 = std::min(box_u0, ua), box_u1 = std::max(box_u1, ub);
    box_v0 = std::min(box_v0, va), box_v1 = std::max(box_v1, vb);
    for (int v = va; v <= vb; ++v)
      for (int u = ua; u <= ub; ++u)
        if (!silhouette.at(u, v)) near.at(u, v) = 255;
  }
  std::vector<double> h;
  for (int v = box_v0; v <= box_v1; ++v)
    for (int u = box_u0; u <= box_u1; ++u)
      if (near.at(u, v) && frame.depth.at(u, v) > 0)
        h.push_back(up.dot(K.Backproject(u, v, frame.depth.at(u, v))) + d);
  if (h.empty()) return std::numeric_limits<double>::infinity();
  std::nth_element(h.begin(), h.begin() + h.size() / 2, h.end());
  return h[h.size() / 2];
}

// The share of the seen points whose symmetric images contradict the view.
double Wrong(const SymmetryCheck& c) { return c.in_front + c.outside; }

// A symmetry explains the view when few of its images land in front of what
// was seen and not many off the silhouette (HullOptions::axis_push_trigger,
// axis_push_max_outside).
bool Explains(const SymmetryCheck& c, const HullOptions& o) {
  return c.in_front <= o.axis_push_trigger && c.outside <= o.axis_push_max_outside;
}

// The half turn about the horizontal axis along the seen footprint's long
// side (HullGeometry::lying), at half the top's height, its axis pushed back
// as the other symmetries' are, from two starts: the footprint centre the
// others use, and the seen footprint's own centre put at least half the
// height behind the nearest seen point (a round section; the first start may
// be a fitted circle's centre, which a lying bottle's footprint is not). The
// one the view contradicts less is returned.
struct LyingTry {
  HullGeometry g;
  AxisPush push;
  double aspect = 0;       // the footprint's long side / the top's height
  bool ok = false;         // an axis was found (a horizontal one, top > 0)
  bool plausible = false;  // long, not flat, across the view (HullOptions::lying_*)
  // The seen section is round and rests on the plane (lying_round_*): the
  // solid of revolution about the circle's centre, and its check there.
  bool round = false;
  HullGeometry round_g;
  SymmetryCheck round_check;
};

// The seen side of a lying object, seen along its axis `a` (coordinates
// along `away` and `up`): the points whose normals are at most 17° off
// square to the axis, so an end face does not pull the fit inwards. Fits a
// circle; `round` when it fits within lying_round_tol of its radius and
// rests on the plane (HullOptions::lying_round_*).
bool RoundSection(const std::vector<Eigen::Vector3d>& pts,
                  const std::vector<Eigen::Vector3d>& normals, const Eigen::Vector3d& a,
                  const Eigen::Vector3d& away, const Eigen::Vector3d& up, double d,
                  const HullOptions& o, Eigen::Vector2d* centre, double* radius) {
  std::vector<Eigen::Vector2d> q;
  for (size_t i = 0; i < pts.size() && i < normals.size(); ++i)
    if (std::abs(normals[i].dot(a)) < 0.3) q.emplace_back(pts[i].dot(away), pts[i].dot(up));
  double res = 0;
  if (q.size() < 50 || !FitCircle(q, centre, radius, &res)) return false;
  return res <= o.lying_round_tol * *radius &&
         std::abs(centre->y() + d - *radius) <= o.lying_round_rest * *radius;
}
LyingTry TryLying(const ViewHull& view, const HullGeometry& current, const Eigen::Vector3d& centre,
                  const Rect2& rect, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, double d,
                  double top, bool flat_top, const std::vector<Eigen::Vector3d>& pts,
                  const std::vector<Eigen::Vector3d>& normals, double max_push,
                  const HullOptions& o) {
  LyingTry t;
  if (!(top > 0) || rect.size.minCoeff() <= 0) return t;
  const Eigen::Vector3d& up = current.up;
  const Eigen::Vector2d l =
      rect.size.x() >= rect.size.y() ? rect.dir : Eigen::Vector2d(-rect.dir.y(), rect.dir.x());
  const Eigen::Vector3d a = (l.x() * e1 + l.y() * e2).normalized();
  Eigen::Vector3d away = up.cross(a).normalized();
  if (away.dot(e1) < 0) away = -away;
  t.g = current;
  t.g.mirror = t.g.invert = t.g.revolution = false;
  t.g.lying = true;
  t.g.axis_dir = a;
  t.g.away = away;
  t.g.height = top;
  t.g.axis_point = centre;
  t.push = PushAxisBack(view, t.g, max_push, o);
  Eigen::Vector3d c0 = rect.center.x() * e1 + rect.center.y() * e2 - d * up;
  double front = 1e300;
  for (const auto& p : pts) front = std::min(front, p.dot(away));
  c0 += std::max(0.0, front + 0.5 * top - c0.dot(away)) * away;
  t.g.axis_point = c0;
  const AxisPush p0 = PushAxisBack(view, t.g, max_push, o);
  if (Wrong(p0.check) < Wrong(t.push.check)) t.push = p0;
  t.ok = true;
  t.aspect = rect.size.maxCoeff() / top;
  t.plausible = t.aspect >= o.lying_min_aspect && !(flat_top && o.lying_flat_top_upright) &&
                top >= o.lying_min_height * rect.size.minCoeff() &&
                std::abs(a.dot(e1)) <= o.lying_max_axis_cos;
  Eigen::Vector2d cc;
  double r;
  if (t.plausible && RoundSection(pts, normals, a, away, up, d, o, &cc, &r)) {
    // The circle's centre, raised cc.y() + d above the plane (HullGeometry::
    // Image turns about the point height / 2 above axis_point).
    t.round = true;
    t.round_g = t.g;
    t.round_g.revolution = true;
    t.round_g.height = 2 * (cc.y() + d);
    t.round_g.axis_point = cc.x() * away - d * up + a.dot(centre) * a;
    t.round_check = CheckSymmetry(view, t.round_g, o);
  }
  return t;
}

}  // namespace

namespace {
ShapePriorResult BuildOne(const PointCloud& partial, const RgbdFrame& frame,
                          const MaskImage& silhouette, const MaskImage& depth_mask,
                          const std::optional<Eigen::Vector4d>& plane, const ShapePriorOptions& o) {
  Require(partial.points_.size() >= 20, "shape prior", "needs at least 20 points");
  ShapePriorResult res;
  PointCloud obs = partial;
  EstimateNormals(&obs, Eigen::Vector3d::Zero(), /*toward_viewpoint=*/true, o.normal_neighbours);

  // Up direction and base height.
  Eigen::Vector3d up;
  double d;
  if (plane) {
    up = plane->head<3>().normalized();
    d = (*plane)[3] / plane->head<3>().norm();
    res.used_plane = true;
  } else {
    up = Eigen::Vector3d(0, -1, 0);  // image up
    double lowest = 1e300;
    for (const auto& p : obs.points_) lowest = std::min(lowest, up.dot(p));
    d = -lowest;
  }
  res.up_cam = up;
  // An object resting on something else (another object) starts well above
  // the plane: its base is then its lowest observed point. An object on the
  // plane also starts above it in the view when it bulges over its own base
  // (a bottle lying down, seen from above, shows nothing below its widest
  // section): only a support seen next to its lowest points raises the base.
  double lowest = 1e300;
  for (const auto& p : obs.points_) lowest = std::min(lowest, up.dot(p) + d);
  if (plane && lowest > o.base_gap_m &&
      SupportNextToLowest(frame, silhouette, obs.points_, up, d, lowest) >= 0.5 * lowest) {
    d -= lowest;
    res.raised_base = true;
  }
  // Horizontal frame: e1 along the viewing direction projected on the plane.
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitZ() - up * up.z();
  if (e1.norm() < 1e-6) e1 = Eigen::Vector3d::UnitX() - up * up.x();
  e1.normalize();
  const Eigen::Vector3d e2 = up.cross(e1);
  std::vector<Eigen::Vector2d> foot, sides;
  double top = 0;
  for (size_t i = 0; i < obs.points_.size(); ++i) {
    const Eigen::Vector3d& p = obs.points_[i];
    foot.emplace_back(p.dot(e1), p.dot(e2));
    top = std::max(top, up.dot(p) + d);
    if (std::abs(obs.normals_[i].dot(up)) < 0.5) sides.push_back(foot.back());
  }

  // The seen top (e1, e2, height above the plane): the points whose normals
  // are within acos(top_normal_cos) of up.
  std::vector<Eigen::Vector3d> pts, top_pts;
  for (size_t i = 0; i < obs.points_.size(); ++i) {
    pts.emplace_back(foot[i].x(), foot[i].y(), up.dot(obs.points_[i]) + d);
    if (std::abs(obs.normals_[i].dot(up)) > o.top_normal_cos) top_pts.push_back(pts.back());
  }
  const bool flat_top = top_pts.size() >= 20 && TopIsFlat(top_pts, o.top_flat_tol_m);
  res.flat_top = flat_top;

  // Footprint centre (2-D, plane coordinates).
  Rect2 rect = MinAreaRect(foot);
  Eigen::Vector2d centre = rect.center;
  res.footprint = Footprint::kRect;
  double front = 1e300, e2_lo = 1e300, e2_hi = -1e300;
  for (const auto& q : foot)
    front = std::min(front, q.x()), e2_lo = std::min(e2_lo, q.y()), e2_hi = std::max(e2_hi, q.y());
  if (o.axis == AxisMethod::kContour && o.variant != PriorVariant::kMirrorRect) {
    // The silhouette's left and right rims graze a convex object where it is
    // widest: for a solid of revolution on its axis plane, for a box at two
    // diagonally opposite vertical edges. The midpoint of the rim points is
    // therefore the footprint centre, for both shapes, with no shape fit.
    const double band = std::max(0.003, 0.05 * (e2_hi - e2_lo));
    std::vector<double> left, right;
    for (const auto& q : foot) {
      if (q.y() < e2_lo + band) left.push_back(q.x());
      if (q.y() > e2_hi - band) right.push_back(q.x());
    }
    auto median = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      return v[v.size() / 2];
    };
    centre = Eigen::Vector2d(0.5 * (median(left) + median(right)), 0.5 * (e2_lo + e2_hi));
    res.footprint = Footprint::kContour;
  } else if (o.variant == PriorVariant::kMirrorAuto || o.variant == PriorVariant::kHull) {
    Eigen::Vector2d cc;
    double r, circ_res;
    const double rect_res = RectResidual(sides, rect);
    // A solid of revolution seen from the side shows its widest section at
    // the silhouette's rims, so its radius is at most half the seen width
    // (the erosion and the grazing rim lose a few mm of it: the slack) and its
    // axis lies midway between the rims, from any viewpoint. A flat face seen
    // head-on also fits a circle well: a wide, shallow arc whose centre lies
    // far behind it. That circle is not the footprint (measured: a meat can
    // seen on its narrow face came out 3.3x too deep as a solid of
    // revolution). A circle smaller than the width, fitted to a curved part
    // of the side (a pitcher), still places the axis.
    const double half_width = 0.5 * (e2_hi - e2_lo);
    auto explains_width = [&] {
      return r - half_width <= o.circle_width_tol * half_width + o.circle_rim_slack_m &&
             std::abs(cc.y() - 0.5 * (e2_lo + e2_hi)) <= o.circle_width_tol * half_width;
    };
    if (FitCircle(sides, &cc, &r, &circ_res) && circ_res < rect_res &&
        r < 1.5 * std::max(rect.size.x(), rect.size.y()) && explains_width()) {
      centre = cc;
      res.footprint = Footprint::kCircle;
    }
  }
  if (res.footprint != Footprint::kCircle && o.variant != PriorVariant::kRaw) {
    // The depth behind a face seen head-on is unobserved: assume at least
    // min_depth_ratio × width, pushing the centre away from the camera; but
    // never beyond the far edge of a flat top seen across (nearly) the whole
    // width (TopFarEdge), which bounds the silhouette.
    double far = std::nan("");
    if (o.top_span_share > 0 && top_pts.size() >= 20) {
      std::vector<double> top_e2;
      for (const auto& q : top_pts) top_e2.push_back(q.y());
      std::sort(top_e2.begin(), top_e2.end());
      const size_t trim = top_e2.size() / 50;
      const double lo = top_e2[trim], hi = top_e2[top_e2.size() - 1 - trim];
      if (hi - lo >= o.top_span_share * (e2_hi - e2_lo) && flat_top)
        far = TopFarEdge(frame.camera, silhouette, up, d, e1, e2, lo, hi, pts);
    }
    const double width =
        res.footprint == Footprint::kRect ? std::max(rect.size.x(), rect.size.y()) : e2_hi - e2_lo;
    double want = o.min_depth_ratio * width;
    // The far edge caps the assumption only. As a depth of its own it is
    // too fragile at grazing views: a height error dh at the far edge moves
    // it by dh / tan(elevation), 3.7 dh at 15° (a meat can's rim, 3 mm above
    // its lid, made it 10 mm too deep).
    const bool capped = std::isfinite(far) && far > front && far - front < want;
    if (capped) want = far - front;
    if (front + 0.5 * want > centre.x()) {
      centre.x() = front + 0.5 * want;
      (capped ? res.depth_from_top : res.depth_assumed) = true;
    }
  }
  const Eigen::Vector3d base_centre = centre.x() * e1 + centre.y() * e2 - d * up;

  res.cam_from_obj.linear().col(0) = e1;
  res.cam_from_obj.linear().col(1) = up.cross(e1);
  res.cam_from_obj.linear().col(2) = up;
  res.cam_from_obj.translation() = base_centre;

  res.cloud = obs;
  if (o.variant == PriorVariant::kRaw) return res;

  // Half turn about the vertical axis through base_centre.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI, up).toRotationMatrix();
  if (o.variant == PriorVariant::kHull) {
    HullGeometry g;
    g.up = up;
    g.d = d;
    g.axis_point = base_centre;
    g.revolution = res.footprint == Footprint::kCircle;
    const HullOptions& ho = o.hull;
    g.away = e1;
    const ViewHull view(frame, silhouette, depth_mask, g, ho);
    const double width = std::max({rect.size.x(), rect.size.y(), e2_hi - e2_lo});
    const double max_push = ho.axis_push_ratio * width;
    if (ho.back == HullBack::kMirror) g.mirror = true;
    AxisPush push = PushAxisBack(view, g, max_push, ho);
    auto& tried = res.back_contradicted;
    tried[ho.back == HullBack::kMirror ? "mirror" : "half_turn"] = Wrong(push.check);
    // The half turn fails when no depth of its axis explains the view: its
    // images stay in front of what was seen, or many fall off the
    // silhouette (a jug seen side-on: the handle's image lands beyond the
    // spout). Then the mirror is tried, and kept if it explains the view
    // clearly better (HullOptions::mirror_if_better).
    const bool half_turn_fails = !Explains(push.check, ho);
    if (ho.back == HullBack::kAuto && half_turn_fails) {
      HullGeometry m = g;
      m.mirror = true;
      const AxisPush pm = PushAxisBack(view, m, max_push, ho);
      tried["mirror"] = Wrong(pm.check);
      if (Wrong(pm.check) <= ho.mirror_if_better * Wrong(push.check)) g.mirror = true, push = pm;
    }
    // A box takes the central inversion when it explains the view as the
    // half turn must (HullOptions::invert_boxes): it maps each seen face
    // onto the opposite one, parallel, also where the seen faces stand a
    // few degrees off square to the plane.
    const bool box = res.footprint == Footprint::kRect && !g.mirror;
    if ((ho.back == HullBack::kAuto && box && ho.invert_boxes) || ho.back == HullBack::kInversion) {
      HullGeometry iv = g;
      iv.invert = true;
      iv.height = top;
      const AxisPush pi = PushAxisBack(view, iv, max_push, ho);
      tried["inversion"] = Wrong(pi.check);
      const bool explains =
          Explains(pi.check, ho) && Wrong(pi.check) <= Wrong(push.check) + ho.invert_slack;
      if (ho.back == HullBack::kInversion || explains) g = iv, push = pi;
    }
    // A lying object (HullOptions::lying_*): the half turn about the
    // horizontal axis, taken when it explains the view clearly better than
    // the choice so far, or as well where the footprint is long for its height.
    if (ho.back == HullBack::kAuto || ho.back == HullBack::kLying) {
      const LyingTry t = TryLying(view, g, base_centre, rect, e1, e2, d, top, flat_top, obs.points_,
                                  obs.normals_, max_push, ho);
      if (t.ok) tried["lying"] = Wrong(t.push.check);
      if (t.round) tried["lying_revolution"] = Wrong(t.round_check);
      // "Better" needs something wrong with the choice so far: at a tie at 0
      // (a box's inversion that explains all) the choice stays.
      const bool better =
          Wrong(push.check) > 0 && Wrong(t.push.check) <= ho.lying_if_better * Wrong(push.check);
      const bool as_well = ho.lying_tie_aspect > 0 && t.aspect >= ho.lying_tie_aspect &&
                           !g.invert && Wrong(t.push.check) <= Wrong(push.check) + 0.01;
      if ((ho.back == HullBack::kLying && t.ok) ||
          (t.ok && t.plausible && Explains(t.push.check, ho) && (better || as_well)))
        g = t.g, push = t.push;
      // A round section on the plane is a solid of revolution about its
      // centre, whatever else the shares say (HullOptions::lying_round_tol).
      if (t.round && Explains(t.round_check, ho)) {
        g = t.round_g;
        push = AxisPush();
        push.axis_point = g.axis_point, push.check = t.round_check;
      }
    }
    g.axis_point = push.axis_point;
    res.axis_push_m = push.push_m;
    res.cam_from_obj.translation() = g.axis_point;
    // A pushed axis is not the centre of the fitted circle: the footprint is
    // not that circle, so no solid of revolution about it; nor after another
    // symmetry was chosen. A lying geometry revolves only where its section
    // was round (LyingTry::round_g), about that circle's centre.
    if (!g.lying && (push.push_m > 0 || g.mirror || g.invert)) g.revolution = false;
    // The grid holds the seen points, their symmetric images and their feet.
    g.lo = Eigen::Vector3d::Constant(1e300), g.hi = -g.lo;
    for (const auto& p : obs.points_) {
      const Eigen::Vector3d m = g.Image(p);
      const Eigen::Vector3d b = p - (up.dot(p) + d) * up;  // foot on the plane
      g.lo = g.lo.cwiseMin(p).cwiseMin(m).cwiseMin(b),
      g.hi = g.hi.cwiseMax(p).cwiseMax(m).cwiseMax(b);
    }
    // No symmetry explains the view: the tube, which makes no image, in
    // the symmetry's place (HullOptions::tube_if_wrong).
    const bool tube =
        ho.back == HullBack::kAuto && Wrong(push.check) > ho.tube_if_wrong && !flat_top;
    res.mesh = SymmetricHullMesh(view, g, ho, &res.hull_back, tube);
    res.cloud.points_ = res.mesh.vertices_;
    res.cloud.colors_ = res.mesh.vertex_colors_;
    if (!res.mesh.vertices_.empty()) {
      res.mesh.ComputeVertexNormals();
      res.cloud.normals_ = res.mesh.vertex_normals_;
    }
    return res;
  }
  const Intrinsics& K = frame.camera;
  for (size_t i = 0; i < obs.points_.size(); ++i) {
    const Eigen::Vector3d p = R * (obs.points_[i] - base_centre) + base_centre;
    // Free-space constraint: nothing can be in front of the observed surface.
    if (p.z() > 0) {
      const Eigen::Vector2d uv = K.Project(p);
      const int u = int(std::lround(uv.x())), v = int(std::lround(uv.y()));
      if (u >= 0 && v >= 0 && u < K.width && v < K.height) {
        const float z = frame.depth.at(u, v);
        if (z > 0 && p.z() < z - o.free_space_tol_m) {
          ++res.carved;
          continue;
        }
      }
    }
    res.cloud.points_.push_back(p);
    res.cloud.normals_.push_back(R * obs.normals_[i]);
    if (obs.HasColors()) res.cloud.colors_.push_back(obs.colors_[i]);
  }

  // Close the bottom on the base plane within the footprint hull.
  std::vector<Eigen::Vector2d> all;
  for (const auto& p : res.cloud.points_) all.emplace_back(p.dot(e1), p.dot(e2));
  const auto hull = ConvexHull2(all);
  if (hull.size() >= 3) {
    Eigen::Vector2d lo = hull[0], hi = hull[0];
    for (const auto& h : hull) lo = lo.cwiseMin(h), hi = hi.cwiseMax(h);
    Eigen::Vector3d bottom_color(0.3, 0.3, 0.3);
    if (obs.HasColors()) {  // the colour of the lowest observed points
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      int n = 0;
      for (size_t i = 0; i < obs.points_.size(); ++i)
        if (up.dot(obs.points_[i]) + d < 0.1 * top) sum += obs.colors_[i], ++n;
      if (n) bottom_color = sum / n;
    }
    auto inside = [&](const Eigen::Vector2d& q) {
      for (size_t i = 0; i < hull.size(); ++i) {
        const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % hull.size()];
        if ((b - a).x() * (q - a).y() - (b - a).y() * (q - a).x() < 0) return false;
      }
      return true;
    };
    for (double x = lo.x(); x <= hi.x(); x += o.bottom_spacing_m)
      for (double y = lo.y(); y <= hi.y(); y += o.bottom_spacing_m) {
        if (!inside({x, y})) continue;
        res.cloud.points_.push_back(x * e1 + y * e2 - d * up);
        res.cloud.normals_.push_back(-up);
        if (obs.HasColors()) res.cloud.colors_.push_back(bottom_color);
      }
  }
  return res;
}

}  // namespace

ShapePriorResult BuildShapePrior(const PointCloud& partial, const RgbdFrame& frame,
                                 const MaskImage& silhouette, const MaskImage& depth_mask,
                                 const std::optional<Eigen::Vector4d>& plane,
                                 const ShapePriorOptions& o) {
  o.Check();
  if (o.axis != AxisMethod::kBest)
    return BuildOne(partial, frame, silhouette, depth_mask, plane, o);
  ShapePriorOptions a = o, b = o;
  a.axis = AxisMethod::kFit;
  b.axis = AxisMethod::kContour;
  if (o.variant != PriorVariant::kHull)
    return BuildOne(partial, frame, silhouette, depth_mask, plane, a);
  ShapePriorResult ra = BuildOne(partial, frame, silhouette, depth_mask, plane, a);
  if (!ra.mesh.triangles_.empty()) return ra;
  return BuildOne(partial, frame, silhouette, depth_mask, plane, b);
}

}  // namespace hippo
