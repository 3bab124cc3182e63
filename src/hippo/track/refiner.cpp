#include "hippo/track/refiner.h"

#include "hippo/geometry/vertex_confidence.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "hippo/geometry/distance_transform.h"
#include "hippo/io/mesh_io.h"
#include "hippo/util/enum_names.h"
#include "hippo/util/error.h"
#include "hippo/util/parallel.h"

namespace hippo {

HIPPO_ENUM_NAMES(RefineStatus, "refine status", {RefineStatus::kNotRun, "not_run"},
                 {RefineStatus::kOk, "ok"},
                 {RefineStatus::kTooFewCorrespondences, "too_few_correspondences"},
                 {RefineStatus::kDegenerateSystem, "degenerate_system"},
                 {RefineStatus::kPoseNotFinite, "pose_not_finite"},
                 {RefineStatus::kCropOutsideImage, "crop_outside_image"},
                 {RefineStatus::kObjectNotVisible, "object_not_visible"}, )

void RefineOptions::Check() const {
  crop.Check();
  Require(iterations >= 0 && iterations <= 100, "refine", "iterations must be in [0, 100]");
  Require(max_rotation_step_deg > 0 && max_rotation_step_deg <= 180, "refine",
          "bad rotation clamp");
  Require(color_iterations >= 1, "refine", "color_iterations must be >= 1");
  Require(unseen_color_weight >= 0 && unseen_color_weight <= 1, "refine", "unseen_color_weight must be in [0, 1]");
  Require(gate_m > 0 && huber_m > 0 && inlier_m > 0 && color_weight >= 0, "refine",
          "bad thresholds");
  Require(search_px >= 0 && search_px <= 8, "refine", "search_px must be in [0, 8]");
  Require(normal_cos >= -1 && normal_cos <= 1, "refine", "normal_cos must be in [-1, 1]");
  Require(texture_max_px >= 16, "refine", "texture_max_px must be >= 16");
}

Refiner::Refiner(const Mesh& mesh, const RefineOptions& options, const std::vector<float>& vertex_confidence)
    : mesh_(mesh), options_(options) {
  options_.Check();
  Require(!mesh_.vertices_.empty() && !mesh_.triangles_.empty(), "refiner",
          "the mesh has no vertices or no faces");
  for (const auto& v : mesh_.vertices_)
    Require(v.allFinite(), "refiner", "mesh vertex is not finite");
  if (!mesh_.HasVertexNormals()) mesh_.ComputeVertexNormals();
  center_ = 0.5 * (mesh_.GetMinBound() + mesh_.GetMaxBound());
  const bool decimated = int(mesh_.triangles_.size()) > options_.coarse_triangles;
  if (decimated) {
    // Quadric decimation keeps the shape; colours come along per vertex.
    Mesh colored = mesh_;
    if (!colored.HasVertexColors() && HasTexture(colored))
      colored.vertex_colors_ = BakeVertexColors(colored);
    colored.textures_.clear();
    colored.triangle_uvs_.clear();
    colored.triangle_material_ids_.clear();
    coarse_mesh_ = *colored.SimplifyQuadricDecimation(options_.coarse_triangles,
                                                      std::numeric_limits<double>::infinity(), 1.0);
    coarse_mesh_.ComputeVertexNormals();
  } else {
    coarse_mesh_ = mesh_;
  }
  for (const auto& v : mesh_.vertices_) radius_ = std::max(radius_, (v - center_).norm());
  std::vector<float> weight, coarse_weight;
  // Weight 1 everywhere is no weight: no extra channel to render.
  if (!vertex_confidence.empty() && options_.unseen_color_weight < 1) {
    Require(vertex_confidence.size() == mesh_.vertices_.size(), "refiner", "one confidence per vertex needed");
    const double u = options_.unseen_color_weight;
    for (float c : vertex_confidence) weight.push_back(float(u + (1 - u) * std::clamp(c, 0.f, 1.f)));
    coarse_weight = decimated ? NearestValues(mesh_.vertices_, weight, coarse_mesh_.vertices_) : weight;
  }
  render_ = std::make_shared<const CropRenderer>(mesh_, options_.texture_max_px, weight);
  coarse_render_ = std::make_shared<const CropRenderer>(coarse_mesh_, options_.texture_max_px, coarse_weight);
}

RefineResult Refiner::Refine(const RgbdFrame& frame, const Eigen::Isometry3d& init,
                             const MaskImage* mask) const {
  return Refine(frame, init, mask, options_);
}

namespace {

// d(pixel)/d(point) of the pinhole projection at camera-frame point p.
Eigen::Matrix<double, 2, 3> ProjectionJacobian(const Intrinsics& K, const Eigen::Vector3d& p) {
  Eigen::Matrix<double, 2, 3> J;
  J << K.fx / p.z(), 0, -K.fx * p.x() / (p.z() * p.z()), 0, K.fy / p.z(),
      -K.fy * p.y() / (p.z() * p.z());
  return J;
}

struct Stats {
  double mean = 0, std = 1;
};

// Gauss–Newton normal equations H δ = -g accumulated as weighted rank-one
// updates on the upper triangle (Eigen's 6×6 outer products with their
// temporaries were a tenth of a tracked frame).
struct NormalEquations {
  double h[6][6] = {};
  double g[6] = {};
  void Add(const double* J, double w, double e) {
    for (int i = 0; i < 6; ++i) {
      const double wj = w * J[i];
      g[i] += wj * e;
      for (int k = i; k < 6; ++k) h[i][k] += wj * J[k];
    }
  }
  void Add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double w, double e) {
    const double J[6] = {a.x(), a.y(), a.z(), b.x(), b.y(), b.z()};
    Add(J, w, e);
  }
  void Add(const NormalEquations& o) {
    for (int i = 0; i < 6; ++i) {
      g[i] += o.g[i];
      for (int k = i; k < 6; ++k) h[i][k] += o.h[i][k];
    }
  }
  Eigen::Matrix<double, 6, 6> H() const {
    Eigen::Matrix<double, 6, 6> m;
    for (int i = 0; i < 6; ++i)
      for (int k = i; k < 6; ++k) m(i, k) = m(k, i) = h[i][k];
    return m;
  }
  Eigen::Matrix<double, 6, 1> G() const { return Eigen::Map<const Eigen::Matrix<double, 6, 1>>(g); }
};

// Observed camera-frame points and normals of the crop, computed once per
// crop rather than once per association candidate.
struct ObservedSurface {
  std::vector<Eigen::Vector3d> xyz;     // zero where there is no depth
  std::vector<Eigen::Vector3d> normal;  // facing the camera; zero where not computable
};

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

// Sums over the crop for the fit score and the photometric normalisation.
struct OverlapSums {
  double sr = 0, sr2 = 0, so = 0, so2 = 0, sro = 0;
  int n_pair = 0, n_in = 0, inter = 0, uni = 0, rendered = 0;
  void Add(const OverlapSums& b) {
    sr += b.sr, sr2 += b.sr2, so += b.so, so2 += b.so2, sro += b.sro;
    n_pair += b.n_pair, n_in += b.n_in, inter += b.inter, uni += b.uni, rendered += b.rendered;
  }
};

}  // namespace

RefineResult Refiner::Refine(const RgbdFrame& frame, const Eigen::Isometry3d& init,
                             const MaskImage* mask, const RefineOptions& o) const {
  o.Check();
  RefineResult res;
  res.cam_from_obj = init;
  if (!init.matrix().allFinite()) {
    res.status = RefineStatus::kPoseNotFinite;
    return res;
  }
  Eigen::Isometry3d T = init;
  const double max_rot = o.max_rotation_step_deg * M_PI / 180.0;
  int last_size = -1;
  Crop crop;
  // Buffers reused from call to call. The crop loops run on several threads
  // and see these through references (a thread_local named inside a lambda
  // would be the running thread's own, empty one).
  thread_local CropObservation obs_buffer;
  thread_local ObservedSurface surf_buffer;
  thread_local CropRender render_buffer;
  CropObservation& obs = obs_buffer;
  ObservedSurface& surf = surf_buffer;
  CropRender& r = render_buffer;
  Image<float> sil;  // signed distance to the mask boundary in the crop [px]
  int sil_size = -1;
  const int n_iter = std::max(o.iterations, 1);  // 0 iterations: score only
  for (int it = 0; it < n_iter; ++it) {
    const bool coarse = o.coarse_to_fine && o.iterations > 1 && it < o.iterations / 2;
    CropOptions co = o.crop;
    if (coarse) co.size = std::max(16, co.size / 2);
    if (co.size != last_size) {
      // The window is fixed by the input pose; only its sampling changes.
      crop = MakeCrop(frame.camera, init, center_, radius_, co);
      if (!crop.valid) {
        res.status = RefineStatus::kCropOutsideImage;
        return res;
      }
      WarpToCrop(frame, crop, mask, &obs);
      ComputeObservedSurface(obs, crop.camera, &surf);
      last_size = co.size;
    }
    const Intrinsics& K = crop.camera;
    const int S = K.width;
    (S <= o.coarse_crop_max ? *coarse_render_ : *render_).Render(K, T, &r);
    auto rdepth = [&](int x, int y) { return r.depth[size_t(y) * S + x]; };

    // Association and photometric normalisation over the overlap: one
    // partial per row block, summed in block order (the same bits on any
    // number of threads).
    FitScore fit;
    OverlapSums part[kCropBlocks];
    ParallelBlocks(S, kCropBlocks, [&](int b, int y0, int y1) {
      OverlapSums a;
      for (int y = y0; y < y1; ++y)
        for (int x = 0; x < S; ++x) {
          const float zr = rdepth(x, y), zo = obs.depth.at(x, y);
          if (!obs.mask.empty()) {
            const bool in_r = zr > 0, in_m = obs.mask.at(x, y) != 0;
            a.inter += in_r && in_m, a.uni += in_r || in_m;
          }
          if (zr <= 0) continue;
          ++a.rendered;
          if (zo <= 0 || std::abs(zr - zo) > o.inlier_m) continue;
          ++a.n_in;
          const double gr = r.gray[size_t(y) * S + x], go = obs.gray.at(x, y);
          a.sr += gr, a.sr2 += gr * gr, a.so += go, a.so2 += go * go, a.sro += gr * go, ++a.n_pair;
        }
      part[b] = a;
    });
    OverlapSums sum;
    for (const OverlapSums& a : part) sum.Add(a);
    const double sr = sum.sr, sr2 = sum.sr2, so = sum.so, so2 = sum.so2, sro = sum.sro;
    const int n_pair = sum.n_pair, n_in = sum.n_in, inter = sum.inter, uni = sum.uni;
    fit.rendered_px = sum.rendered;
    if (fit.rendered_px < 30) {
      res.status = RefineStatus::kObjectNotVisible;
      res.message = std::to_string(fit.rendered_px) + " rendered crop pixels";
      res.fit = fit;
      return res;
    }
    fit.depth_inlier = double(n_in) / fit.rendered_px;
    Stats rs, os;
    if (n_pair > 10) {
      rs.mean = sr / n_pair, os.mean = so / n_pair;
      rs.std = std::sqrt(std::max(1e-8, sr2 / n_pair - rs.mean * rs.mean));
      os.std = std::sqrt(std::max(1e-8, so2 / n_pair - os.mean * os.mean));
      fit.color_ncc = (sro / n_pair - rs.mean * os.mean) / (rs.std * os.std);
    }
    if (uni > 0) fit.mask_iou = double(inter) / uni;
    fit.score = fit.depth_inlier * (0.5 + 0.5 * std::max(0.0, fit.color_ncc)) *
                (fit.mask_iou >= 0 ? fit.mask_iou : 1.0);
    res.fit = fit;
    res.cam_from_obj = T;
    res.iterations = it;
    if (o.iterations == 0) break;

    // Gauss–Newton normal equations in δ = (ω, v), rotating about the object
    // centre c (camera frame) so that rotation and translation decouple:
    // p' = c + R(ω)(p − c) + v ≈ p + ω × (p − c) + v.
    const Eigen::Vector3d c = T * center_;
    NormalEquations ne;
    int used = 0;
    // Photometric term only once the geometry is close (the last iteration):
    // its basin is a few pixels wide, and far from it texture misleads.
    const bool last = it + 1 == o.iterations;
    const bool color = o.use_color && it + o.color_iterations >= o.iterations && n_pair > 50 &&
                       !frame.color.empty();
    // The window pulls from afar but prefers the nearest of several noisy
    // depths (a bias): the last iteration associates pixel to pixel.
    const int search = it + 1 == o.iterations && o.iterations > 1 ? 0 : o.search_px;
    // Photometric residuals on locally zero-mean intensities: subtracting a
    // 7×7 mean removes the per-face shading that an albedo render lacks.
    Image<float> lo, lr;
    if (color) {
      Image<float> rg(S, S, 1, 0.f);
      for (int y = 0; y < S; ++y)
        for (int x = 0; x < S; ++x) rg.at(x, y) = r.gray[size_t(y) * S + x];
      // Box means over the rendered pixels by summed-area tables: O(pixels).
      thread_local std::vector<double> sat[3];  // reused: 200 kB each at 160 px
      std::vector<double>&sum_o = sat[0], &sum_r = sat[1], &cnt = sat[2];
      sum_o.assign(size_t(S + 1) * (S + 1), 0.0), sum_r.assign(sum_o.size(), 0.0),
          cnt.assign(sum_o.size(), 0.0);
      auto at = [S](std::vector<double>& v, int x, int y) -> double& {
        return v[size_t(y) * (S + 1) + x];
      };
      for (int y = 0; y < S; ++y)
        for (int x = 0; x < S; ++x) {
          const bool in = rdepth(x, y) > 0;
          at(sum_o, x + 1, y + 1) = (in ? obs.gray.at(x, y) : 0.0) + at(sum_o, x, y + 1) +
                                    at(sum_o, x + 1, y) - at(sum_o, x, y);
          at(sum_r, x + 1, y + 1) = (in ? rg.at(x, y) : 0.0) + at(sum_r, x, y + 1) +
                                    at(sum_r, x + 1, y) - at(sum_r, x, y);
          at(cnt, x + 1, y + 1) =
              (in ? 1.0 : 0.0) + at(cnt, x, y + 1) + at(cnt, x + 1, y) - at(cnt, x, y);
        }
      auto local = [&](const Image<float>& im, std::vector<double>& sums) {
        Image<float> out(S, S, 1, 0.f);
        const int h = 3;
        ParallelBlocks(S, kCropBlocks, [&](int, int ya, int yb) {
          for (int y = ya; y < yb; ++y)
            for (int x = 0; x < S; ++x) {
              const int x0 = std::max(0, x - h), y0 = std::max(0, y - h),
                        x1 = std::min(S, x + h + 1), y1 = std::min(S, y + h + 1);
              const double n =
                  at(cnt, x1, y1) - at(cnt, x0, y1) - at(cnt, x1, y0) + at(cnt, x0, y0);
              if (n <= 0) continue;
              const double sum =
                  at(sums, x1, y1) - at(sums, x0, y1) - at(sums, x1, y0) + at(sums, x0, y0);
              out.at(x, y) = float((im.at(x, y) - sum / n) / os.std);
            }
        });
        return out;
      };
      lo = local(obs.gray, sum_o);
      lr = local(rg, sum_r);
    }
    // Depth and photometric terms: one set of normal equations per row
    // block, summed in block order.
    NormalEquations block_ne[kCropBlocks];
    int block_used[kCropBlocks] = {};
    ParallelBlocks(S - 2, kCropBlocks, [&](int b, int r0, int r1) {
      NormalEquations ne;  // local: neighbouring blocks' sums would share cache lines
      int used = 0;
      for (int y = 1 + r0; y < 1 + r1; ++y)
        for (int x = 1; x < S - 1; ++x) {
          const float zr = rdepth(x, y);
          if (zr <= 0) continue;
          const Eigen::Vector3d p = K.Backproject(x, y, zr);
          // Association: the nearest observed point among the pixels within
          // search_px of the projection (projective association widened a
          // little, so that points at edges pull the object sideways too).
          size_t qi = 0;
          double best = o.gate_m * o.gate_m;
          bool found = false;
          for (int dy = -search; dy <= search; ++dy)
            for (int dx = -search; dx <= search; ++dx) {
              const int xx = x + dx, yy = y + dy;
              if (xx < 0 || yy < 0 || xx >= S || yy >= S) continue;
              const size_t j = size_t(yy) * S + xx;
              if (surf.xyz[j].z() <= 0) continue;
              const double d2 = (surf.xyz[j] - p).squaredNorm();
              if (d2 < best) best = d2, qi = j, found = true;
            }
          if (!found) continue;
          const Eigen::Vector3d& q = surf.xyz[qi];
          {
            // Normal compatibility: a side of the object must not latch onto
            // the table it stands on. Observed normal from the crop's depth.
            const Eigen::Vector3d& no = surf.normal[qi];
            if (no.z() != 0 || no.x() != 0 || no.y() != 0) {
              const Eigen::Vector3d nr = r.normal[size_t(y) * S + x].cast<double>();
              if (no.dot(nr) < o.normal_cos) continue;
            }
            if (!obs.mask.empty() && !obs.mask.data[qi]) continue;  // only the object's pixels
          }
          const Eigen::Vector3d n = r.normal[size_t(y) * S + x].cast<double>();
          if (n.squaredNorm() < 0.5) continue;
          // Point-to-plane depth term.
          const double e = n.dot(p - q);
          const double w = std::abs(e) <= o.huber_m ? 1.0 : o.huber_m / std::abs(e);
          ne.Add((p - c).cross(n), n, w, e);
          ++used;
          if (!color) continue;
          // Photometric term: normalised observed intensity at the moved
          // point's projection against the normalised rendered intensity.
          auto io = [&](int xx, int yy) { return double(lo.at(xx, yy)); };
          const double ec = io(x, y) - lr.at(x, y) * os.std / rs.std;
          const Eigen::Vector2d grad(0.5 * (io(x + 1, y) - io(x - 1, y)),
                                     0.5 * (io(x, y + 1) - io(x, y - 1)));
          const Eigen::Vector3d gp = ProjectionJacobian(K, p).transpose() * grad;
          const double s = o.color_weight * (r.weight.empty() ? 1.0 : double(r.weight[size_t(y) * S + x]));
          const double wc = std::abs(s * ec) <= o.huber_m ? 1.0 : o.huber_m / std::abs(s * ec);
          ne.Add(s * (p - c).cross(gp), s * gp, wc, s * ec);
        }
      block_ne[b] = ne, block_used[b] = used;
    });
    for (int b = 0; b < kCropBlocks; ++b) ne.Add(block_ne[b]), used += block_used[b];
    // Silhouette term (with a mask): the rendered occluding contour should lie
    // on the mask's boundary. Residual = signed distance to that boundary at
    // the contour point's projection (pixels → metres by z / f); this is what
    // pins sliding along faces seen head-on, which depth cannot see.
    if (!obs.mask.empty() && o.silhouette_weight > 0) {
      if (sil_size != S) {
        sil = SignedDistancePx(obs.mask);
        sil_size = S;
      }
      const bool sil_rotates = !last || o.silhouette_rotation_last;
      NormalEquations sil_ne[kCropBlocks];
      ParallelBlocks(S - 2, kCropBlocks, [&](int b, int r0, int r1) {
        NormalEquations ne;
        for (int y = 1 + r0; y < 1 + r1; ++y)
          for (int x = 1; x < S - 1; ++x) {
            const float zr = rdepth(x, y);
            if (zr <= 0) continue;
            const bool contour = rdepth(x - 1, y) <= 0 || rdepth(x + 1, y) <= 0 ||
                                 rdepth(x, y - 1) <= 0 || rdepth(x, y + 1) <= 0;
            if (!contour) continue;
            const Eigen::Vector3d p = K.Backproject(x, y, zr);
            const double m_per_px = zr / K.fx;
            // A contour pixel of a perfect render is itself a boundary pixel of
            // the mask, whose signed distance is -0.5 px: that is the target.
            const double e = o.silhouette_weight * (sil.at(x, y) + 0.5) * m_per_px;
            const Eigen::Vector2d grad(0.5 * (sil.at(x + 1, y) - sil.at(x - 1, y)),
                                       0.5 * (sil.at(x, y + 1) - sil.at(x, y - 1)));
            const Eigen::Vector3d gp =
                o.silhouette_weight * m_per_px * (ProjectionJacobian(K, p).transpose() * grad);
            const double ws = std::abs(e) <= o.huber_m ? 1.0 : o.huber_m / std::abs(e);
            const Eigen::Vector3d rot = sil_rotates ? (p - c).cross(gp) : Eigen::Vector3d::Zero();
            ne.Add(rot, gp, ws, e);
          }
        sil_ne[b] = ne;
      });
      for (const NormalEquations& b : sil_ne) ne.Add(b);
    }
    if (used < 20) {
      res.status = RefineStatus::kTooFewCorrespondences;
      res.message = "iteration " + std::to_string(it + 1) + ": " + std::to_string(used) +
                    " correspondences";
      break;
    }
    // Damping keeps weakly constrained directions still (a face seen head-on
    // says nothing about sliding along it): a Marquardt term plus a floor of
    // 1 % of the mean rotation / translation curvature.
    Eigen::Matrix<double, 6, 6> H = ne.H();
    const Eigen::Matrix<double, 6, 1> g = ne.G();
    const double rot_floor = 1e-2 * H.diagonal().head<3>().mean() + 1e-12;
    const double trans_floor = 1e-2 * H.diagonal().tail<3>().mean() + 1e-12;
    H.diagonal() *= 1.0 + 1e-3;
    H.diagonal().head<3>().array() += rot_floor;
    H.diagonal().tail<3>().array() += trans_floor;
    const Eigen::Matrix<double, 6, 1> delta = -H.ldlt().solve(g);
    if (!delta.allFinite()) {
      res.status = RefineStatus::kDegenerateSystem;
      res.message = "iteration " + std::to_string(it + 1);
      break;
    }
    Eigen::Vector3d omega = delta.head<3>();
    const double angle = omega.norm();
    if (angle > max_rot) omega *= max_rot / angle;  // clamp each step's rotation
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    if (omega.norm() > 0)
      R = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.linear() = R;
    // Clamp the translation too: a step longer than half the object is a
    // sign of a weakly constrained system, not of a real motion.
    Eigen::Vector3d v = delta.tail<3>();
    if (v.norm() > 0.5 * radius_) v *= 0.5 * radius_ / v.norm();
    step.translation() = c + v - R * c;
    T = step * T;
    res.cam_from_obj = T;
    res.iterations = it + 1;
  }
  if (res.status == RefineStatus::kNotRun) res.status = RefineStatus::kOk;
  return res;
}

}  // namespace hippo
