#include "hippo/track/align.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "hippo/util/parallel.h"

namespace hippo {

Eigen::Matrix<double, 6, 6> NormalEquations::H() const {
  Eigen::Matrix<double, 6, 6> m;
  for (int i = 0; i < 6; ++i)
    for (int k = i; k < 6; ++k) m(i, k) = m(k, i) = h[i][k];
  return m;
}

void ComputeObservedSurface(const CropObservation& obs, const Intrinsics& K, ObservedSurface* out) {
  const int S = K.width;
  out->xyz.resize(size_t(S) * S);
  out->normal.resize(size_t(S) * S);
  ParallelBlocks(S, kCropBlocks, [&](int, int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < S; ++x) {
        const float z = obs.depth.at(x, y);
        out->xyz[size_t(y) * S + x] = z > 0 ? K.Backproject(x, y, z) : Eigen::Vector3d::Zero();
      }
  });
  ParallelBlocks(S, kCropBlocks, [&](int, int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < S; ++x) {
        const size_t i = size_t(y) * S + x;
        out->normal[i].setZero();
        if (x == 0 || y == 0 || x == S - 1 || y == S - 1) continue;
        const auto &l = out->xyz[i - 1], &r = out->xyz[i + 1], &u = out->xyz[i - S],
                   &d = out->xyz[i + S];
        if (out->xyz[i].z() <= 0 || l.z() <= 0 || r.z() <= 0 || u.z() <= 0 || d.z() <= 0) continue;
        Eigen::Vector3d n = (d - u).cross(r - l);
        if (!(n.norm() > 0)) continue;
        n.normalize();
        if (n.dot(out->xyz[i]) > 0) n = -n;  // face the camera, like the rendered normals
        out->normal[i] = n;
      }
  });
}

Image<float> LocalNormalize(const Image<float>& gray, const std::vector<uint8_t>& valid, int half,
                            double sigma0) {
  const int W = gray.width, Hh = gray.height;
  // Summed-area tables of the valid pixels' I, I² and count: O(pixels).
  // Reused buffers, seen by the worker threads through a reference (a
  // thread_local named inside the lambda would be the worker's own, empty).
  thread_local std::vector<double> sat_buffer[3];
  std::vector<double>* sat = sat_buffer;
  for (int k = 0; k < 3; ++k) sat[k].assign(size_t(W + 1) * (Hh + 1), 0.0);
  auto at = [W](std::vector<double>& v, int x, int y) -> double& { return v[size_t(y) * (W + 1) + x]; };
  for (int y = 0; y < Hh; ++y)
    for (int x = 0; x < W; ++x) {
      const bool in = valid.empty() || valid[size_t(y) * W + x];
      const double g = in ? gray.at(x, y) : 0.0;
      const double add[3] = {g, g * g, in ? 1.0 : 0.0};
      for (int k = 0; k < 3; ++k)
        at(sat[k], x + 1, y + 1) = add[k] + at(sat[k], x, y + 1) + at(sat[k], x + 1, y) - at(sat[k], x, y);
    }
  Image<float> out(W, Hh, 1, 0.f);
  const double s02 = sigma0 * sigma0;
  ParallelBlocks(Hh, kCropBlocks, [&](int, int ya, int yb) {
    for (int y = ya; y < yb; ++y)
      for (int x = 0; x < W; ++x) {
        if (!valid.empty() && !valid[size_t(y) * W + x]) continue;
        const int x0 = std::max(0, x - half), y0 = std::max(0, y - half), x1 = std::min(W, x + half + 1),
                  y1 = std::min(Hh, y + half + 1);
        auto box = [&](std::vector<double>& v) { return at(v, x1, y1) - at(v, x0, y1) - at(v, x1, y0) + at(v, x0, y0); };
        const double n = box(sat[2]);
        if (n <= 0) continue;
        const double mean = box(sat[0]) / n, var = std::max(0.0, box(sat[1]) / n - mean * mean);
        out.at(x, y) = float((gray.at(x, y) - mean) / std::sqrt(var + s02));
      }
  });
  return out;
}

namespace {

// Bilinear sample of channels [0, n) of a 3-channel image; false outside
// [0, W-1] × [0, H-1].
inline bool Sample3(const Image<float>& im, double x, double y, int n, double* out) {
  if (!(x >= 0 && y >= 0 && x <= im.width - 1 && y <= im.height - 1)) return false;
  const int x0 = std::min(int(x), im.width - 2), y0 = std::min(int(y), im.height - 2);
  const double ax = x - x0, ay = y - y0;
  const float* r0 = &im.data[(size_t(y0) * im.width + x0) * 3];
  const float* r1 = r0 + size_t(im.width) * 3;
  for (int c = 0; c < n; ++c)
    out[c] = (1 - ay) * ((1 - ax) * r0[c] + ax * r0[c + 3]) + ay * ((1 - ax) * r1[c] + ax * r1[c + 3]);
  return true;
}

// Bilinear sample of a 1-channel image; false outside [0, W-1] × [0, H-1].
inline bool Sample(const Image<float>& im, double x, double y, double* out) {
  if (!(x >= 0 && y >= 0 && x <= im.width - 1 && y <= im.height - 1)) return false;
  const int x0 = std::min(int(x), im.width - 2), y0 = std::min(int(y), im.height - 2);
  const double ax = x - x0, ay = y - y0;
  const float* r0 = &im.data[size_t(y0) * im.width + x0];
  const float* r1 = r0 + im.width;
  *out = (1 - ay) * ((1 - ax) * r0[0] + ax * r0[1]) + ay * ((1 - ax) * r1[0] + ax * r1[1]);
  return true;
}

// d(pixel)/d(point) of the pinhole projection at camera-frame point p.
Eigen::Matrix<double, 2, 3> ProjectionJacobian(const Intrinsics& K, const Eigen::Vector3d& p) {
  Eigen::Matrix<double, 2, 3> J;
  J << K.fx / p.z(), 0, -K.fx * p.x() / (p.z() * p.z()), 0, K.fy / p.z(), -K.fy * p.y() / (p.z() * p.z());
  return J;
}

constexpr int kMaxLevels = 5;

struct TemplatePoint {
  Eigen::Vector3d p, n;  // camera frame at the render pose
  int x = 0, y = 0;      // crop pixel
  bool contour = false;  // on the render's outline
  uint8_t color_levels = 0;  // bit L: the level-L appearance window lies inside the render
  float gray[kMaxLevels] = {};  // the render's normalised intensity on each level
  float weight = 1;      // photometric weight (colour confidence)
};

}  // namespace

void BuildPyramid(const Image<float>& level0, int levels, AppearancePyramid* out) {
  out->level.resize(levels);
  Image<float> a = level0, b;
  for (int l = 0; l < levels; ++l) {
    if (l > 0) {
      b = Image<float>(std::max(1, a.width / 2), std::max(1, a.height / 2), 1, 0.f);
      for (int y = 0; y < b.height; ++y)
        for (int x = 0; x < b.width; ++x) {
          const int xa = std::min(2 * x + 1, a.width - 1), ya = std::min(2 * y + 1, a.height - 1);
          b.at(x, y) = 0.25f * (a.at(2 * x, 2 * y) + a.at(xa, 2 * y) + a.at(2 * x, ya) + a.at(xa, ya));
        }
      a = std::move(b);
    }
    Image<float>& im = out->level[l];
    im = Image<float>(a.width, a.height, 3, 0.f);
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x) {
        im.at(x, y, 0) = a.at(x, y);
        if (x == 0 || y == 0 || x + 1 == a.width || y + 1 == a.height) continue;
        im.at(x, y, 1) = 0.5f * (a.at(x + 1, y) - a.at(x - 1, y));
        im.at(x, y, 2) = 0.5f * (a.at(x, y + 1) - a.at(x, y - 1));
      }
  }
}

AlignResult AlignRender(const AlignInput& in, const AlignSettings& s) {
  const Intrinsics& K = *in.K;
  const CropRender& r = *in.render;
  const ObservedSurface& surf = *in.surface;
  const int S = K.width;
  AlignResult res;
  // The template: every rendered pixel off the crop's border. A level-L
  // appearance value mixes level-0 pixels up to ~2^(L+1) px away, each
  // normalised over its own window: a point takes the level-L term only if a
  // box of that reach around it is all rendered (a summed-area table of the
  // render's coverage), so that the outline's background stays out of both.
  thread_local std::vector<int> cover_buffer;
  std::vector<int>& cover = cover_buffer;
  const int color_levels = s.color && in.observed ? std::min({s.levels, in.observed->levels(), kMaxLevels}) : 0;
  if (color_levels > 0) {
    cover.assign(size_t(S + 1) * (S + 1), 0);
    for (int y = 0; y < S; ++y)
      for (int x = 0; x < S; ++x)
        cover[size_t(y + 1) * (S + 1) + x + 1] = (r.depth[size_t(y) * S + x] > 0) + cover[size_t(y + 1) * (S + 1) + x] +
                                                 cover[size_t(y) * (S + 1) + x + 1] - cover[size_t(y) * (S + 1) + x];
  }
  auto all_rendered = [&](int x, int y, int h) {
    const int x0 = x - h, y0 = y - h, x1 = x + h + 1, y1 = y + h + 1;
    if (x0 < 0 || y0 < 0 || x1 > S || y1 > S) return false;
    const int n = cover[size_t(y1) * (S + 1) + x1] - cover[size_t(y0) * (S + 1) + x1] -
                  cover[size_t(y1) * (S + 1) + x0] + cover[size_t(y0) * (S + 1) + x0];
    return n == (x1 - x0) * (y1 - y0);
  };
  thread_local std::vector<TemplatePoint> tpl_buffer;  // seen by the workers through a reference
  std::vector<TemplatePoint>& tpl = tpl_buffer;
  tpl.clear();
  for (int y = 1; y < S - 1; ++y)
    for (int x = 1; x < S - 1; ++x) {
      const size_t i = size_t(y) * S + x;
      const float zr = r.depth[i];
      if (zr <= 0) continue;
      const Eigen::Vector3d n = r.normal[i].cast<double>();
      if (n.squaredNorm() < 0.5) continue;
      TemplatePoint t;
      t.p = K.Backproject(x, y, zr), t.n = n, t.x = x, t.y = y;
      t.contour = r.depth[i - 1] <= 0 || r.depth[i + 1] <= 0 || r.depth[i - S] <= 0 || r.depth[i + S] <= 0;
      // Level-l values only for the points level l samples (below).
      for (int l = 0; l < color_levels && ((x | y) & ((1 << l) - 1)) == 0; ++l) {
        double g;
        const double scale = 1.0 / (1 << l);
        if (all_rendered(x, y, s.color_margin_px + (2 << l)) &&
            Sample3(in.rendered->level[l], (x + 0.5) * scale - 0.5, (y + 0.5) * scale - 0.5, 1, &g))
          t.color_levels |= uint8_t(1 << l), t.gray[l] = float(g);
      }
      if (!r.weight.empty()) t.weight = r.weight[i];
      tpl.push_back(t);
    }
  // Each level's points: every 2^l-th pixel of each 2^l-th row.
  thread_local std::vector<std::vector<int>> level_points_buffer;
  std::vector<std::vector<int>>& level_points = level_points_buffer;
  level_points.resize(s.levels);
  for (int l = 0; l < s.levels; ++l) {
    level_points[l].clear();
    const int mask = (1 << l) - 1;
    for (int i = 0; i < int(tpl.size()); ++i)
      if (((tpl[i].x | tpl[i].y) & mask) == 0) level_points[l].push_back(i);
  }
  const bool sil = in.silhouette && !in.mask->empty() && s.silhouette_weight > 0;
  const Eigen::Vector3d c0 = in.center;
  // One pass over level L's points at D: the normal equations, with the
  // association window `search`.
  struct Pass {
    NormalEquations ne;
    int used = 0;
  };
  auto evaluate = [&](const Eigen::Isometry3d& D, int L, int search, bool color, Pass* out) {
    const int step = 1 << L;
    const double scale = 1.0 / step;
    const Eigen::Matrix3d R = D.linear();
    const Eigen::Vector3d c = D * c0;
    Pass part[kCropBlocks];
    const std::vector<int>& points = level_points[L];
    ParallelBlocks(int(points.size()), kCropBlocks, [&](int b, int i0, int i1) {
      Pass a;  // local: neighbouring blocks' sums would share cache lines
      for (int k = i0; k < i1; ++k) {
        const TemplatePoint& t = tpl[points[k]];
        const Eigen::Vector3d p = D * t.p;
        if (p.z() <= 1e-3) continue;
        const Eigen::Vector2d uv = K.Project(p);
        const Eigen::Vector3d nr = R * t.n;
        const Eigen::Vector3d pc = p - c;
        // Depth: point-to-plane to the observed point at the projection
        // (nearest within the window on the first iteration). Normal
        // compatibility: a side of the object must not latch onto the table
        // it stands on; only the object's pixels when masked.
        const int xi = int(std::lround(uv.x())), yi = int(std::lround(uv.y()));
        auto usable = [&](size_t j) {
          if (surf.xyz[j].z() <= 0) return false;
          const Eigen::Vector3d& no = surf.normal[j];
          if ((no.x() != 0 || no.y() != 0 || no.z() != 0) && no.dot(nr) < s.normal_cos) return false;
          return in.mask->empty() || in.mask->data[j] != 0;
        };
        size_t qi = 0;
        double best = s.gate_m * s.gate_m;
        bool found = false;
        for (int dy = -search; dy <= search; ++dy)
          for (int dx = -search; dx <= search; ++dx) {
            const int xx = xi + dx, yy = yi + dy;
            if (xx < 0 || yy < 0 || xx >= S || yy >= S) continue;
            const size_t j = size_t(yy) * S + xx;
            if (surf.xyz[j].z() <= 0) continue;
            const double d2 = (surf.xyz[j] - p).squaredNorm();
            if (d2 < best) best = d2, qi = j, found = true;
          }
        if (found && !usable(qi)) found = false;
        if (found) {
          const double e = nr.dot(p - surf.xyz[qi]);
          const double w = std::abs(e) <= s.huber_m ? 1.0 : s.huber_m / std::abs(e);
          a.ne.Add(pc.cross(nr), nr, w, e);
          ++a.used;
        }
        const Eigen::Matrix<double, 2, 3> Jp = ProjectionJacobian(K, p);
        // Appearance: the observed normalised intensity at the moved
        // point's projection against the template's, on level L.
        if (color && (t.color_levels >> L & 1)) {
          const double xl = (uv.x() + 0.5) * scale - 0.5, yl = (uv.y() + 0.5) * scale - 0.5;
          const double w = s.color_weight * t.weight * (L == 0 ? s.color_fine_weight : 1.0);
          double v[3];  // observed value, d/dx, d/dy on level L
          if (Sample3(in.observed->level[L], xl, yl, 3, v)) {
            const Eigen::Vector3d gp = Jp.transpose() * (Eigen::Vector2d(v[1], v[2]) * scale);
            const double e = w * (v[0] - t.gray[L]);
            const double wc = std::abs(e) <= s.huber_m ? 1.0 : s.huber_m / std::abs(e);
            a.ne.Add(w * pc.cross(gp), w * gp, wc, e);
          }
        }
        // Silhouette: the rendered outline on the mask's boundary; the
        // residual is the signed distance there (pixels → metres by z / f).
        // A contour pixel of a perfect render is itself a boundary pixel of
        // the mask, whose signed distance is -0.5 px: that is the target.
        if (sil && t.contour) {
          const Image<float>& sd = *in.silhouette;
          const double m_per_px = p.z() / K.fx;
          double d, xp, xm, yp, ym;
          if (Sample(sd, uv.x(), uv.y(), &d) && Sample(sd, uv.x() + 1, uv.y(), &xp) &&
              Sample(sd, uv.x() - 1, uv.y(), &xm) && Sample(sd, uv.x(), uv.y() + 1, &yp) &&
              Sample(sd, uv.x(), uv.y() - 1, &ym)) {
            const double e = s.silhouette_weight * (d + 0.5) * m_per_px;
            const Eigen::Vector3d gp = s.silhouette_weight * m_per_px *
                                       (Jp.transpose() * Eigen::Vector2d(0.5 * (xp - xm), 0.5 * (yp - ym)));
            const double ws = std::abs(e) <= s.huber_m ? 1.0 : s.huber_m / std::abs(e);
            a.ne.Add(s.silhouette_rotates ? pc.cross(gp) : Eigen::Vector3d::Zero(), gp, ws, e);
          }
        }
      }
      part[b] = a;
    });
    *out = Pass();
    for (const Pass& a : part) out->ne.Add(a.ne), out->used += a.used;
  };

  // Gauss–Newton, coarse to fine. The first step of a render may turn the
  // pose by max_rotation_step (it follows the motion since the last frame);
  // later steps by fine_rotation_step only, a trust region: one long step in a
  // direction only a smooth texture constrains jumped a painted mug 25°
  // (docs/tracker-tuning.md).
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  bool first = true;
  for (int L = s.levels - 1; L >= 0; --L) {
    // A coarse level with few points is skipped: on a thin object (scissors,
    // 20–40 points on the quarter-resolution level of the 80 px crop) its
    // steps lost the pose. 50, not more: the sugar box converging from 10°
    // and 2 cm needs its coarse levels of 50–100 points (70 failed).
    if (L > 0 && int(level_points[L].size()) < s.min_level_points) continue;
    const bool color = L < color_levels;
    for (int k = 0; k < s.level_iterations; ++k) {
      Pass cur;
      evaluate(D, L, first ? s.search_px : 0, color, &cur);
      const double max_rot = first ? s.max_rotation_step : s.fine_rotation_step;
      first = false;
      res.correspondences = cur.used;
      if (cur.used < 20) return res;
      // Damping keeps weakly constrained directions still (a face seen
      // head-on says nothing about sliding along it, a smooth paint little
      // about a can's spin): a Marquardt term plus a floor of a share of the
      // mean rotation / translation curvature.
      Eigen::Matrix<double, 6, 6> H = cur.ne.H();
      const Eigen::Matrix<double, 6, 1> g = cur.ne.G();
      const double rot_floor = s.rotation_damping * H.diagonal().head<3>().mean() + 1e-12;
      const double trans_floor = s.translation_damping * H.diagonal().tail<3>().mean() + 1e-12;
      H.diagonal() *= 1.0 + 1e-3;
      H.diagonal().head<3>().array() += rot_floor;
      H.diagonal().tail<3>().array() += trans_floor;
      const Eigen::Matrix<double, 6, 1> delta = -H.ldlt().solve(g);
      if (!delta.allFinite()) {
        res.degenerate = true;
        return res;
      }
      Eigen::Vector3d omega = delta.head<3>();
      if (omega.norm() > max_rot) omega *= max_rot / omega.norm();
      Eigen::Matrix3d Rs = Eigen::Matrix3d::Identity();
      if (omega.norm() > 0) Rs = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
      // A step longer than half the object is a sign of a weakly
      // constrained system, not of a real motion.
      Eigen::Vector3d v = delta.tail<3>();
      if (v.norm() > s.max_translation_step) v *= s.max_translation_step / v.norm();
      const Eigen::Vector3d c = D * c0;
      Eigen::Isometry3d st = Eigen::Isometry3d::Identity();
      st.linear() = Rs;
      st.translation() = c + v - Rs * c;
      D = st * D;
      res.delta = D;
      ++res.iterations;
    }
  }
  return res;
}

}  // namespace hippo
