#include "hippo/track/refiner.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "hippo/dreamer/hull_prior.h"
#include "hippo/io/mesh_io.h"
#include "hippo/synth/rasterizer.h"
#include "hippo/util/error.h"

namespace hippo {

void RefineOptions::Check() const {
  crop.Check();
  Require(iterations >= 0 && iterations <= 100, "refine", "iterations must be in [0, 100]");
  Require(max_rotation_step_deg > 0 && max_rotation_step_deg <= 180, "refine", "bad rotation clamp");
  Require(gate_m > 0 && huber_m > 0 && inlier_m > 0 && color_weight >= 0, "refine", "bad thresholds");
  Require(search_px >= 0 && search_px <= 8, "refine", "search_px must be in [0, 8]");
  Require(normal_cos >= -1 && normal_cos <= 1, "refine", "normal_cos must be in [-1, 1]");
}

Refiner::Refiner(const Mesh& mesh, const RefineOptions& options) : mesh_(mesh), options_(options) {
  options_.Check();
  Require(!mesh_.vertices_.empty() && !mesh_.triangles_.empty(), "refiner",
          "the mesh has no vertices or no faces");
  for (const auto& v : mesh_.vertices_) Require(v.allFinite(), "refiner", "mesh vertex is not finite");
  if (!mesh_.HasVertexNormals()) mesh_.ComputeVertexNormals();
  center_ = 0.5 * (mesh_.GetMinBound() + mesh_.GetMaxBound());
  if (int(mesh_.triangles_.size()) > options_.coarse_triangles) {
    // Quadric decimation keeps the shape; colours come along per vertex.
    Mesh colored = mesh_;
    if (!colored.HasVertexColors() && HasTexture(colored)) colored.vertex_colors_ = BakeVertexColors(colored);
    colored.textures_.clear();
    colored.triangle_uvs_.clear();
    colored.triangle_material_ids_.clear();
    coarse_mesh_ = *colored.SimplifyQuadricDecimation(options_.coarse_triangles, std::numeric_limits<double>::infinity(), 1.0);
    coarse_mesh_.ComputeVertexNormals();
  } else {
    coarse_mesh_ = mesh_;
  }
  for (const auto& v : mesh_.vertices_) radius_ = std::max(radius_, (v - center_).norm());
}

RefineResult Refiner::Refine(const RgbdFrame& frame, const Eigen::Isometry3d& init,
                             const MaskImage* mask) const {
  return Refine(frame, init, mask, options_);
}

namespace {

// Intensity in [0, 1] of a rendered colour pixel.
float Gray(const ColorImage& c, int x, int y) { return float(Luma(c, x, y)); }

// d(pixel)/d(point) of the pinhole projection at camera-frame point p.
Eigen::Matrix<double, 2, 3> ProjectionJacobian(const Intrinsics& K, const Eigen::Vector3d& p) {
  Eigen::Matrix<double, 2, 3> J;
  J << K.fx / p.z(), 0, -K.fx * p.x() / (p.z() * p.z()), 0, K.fy / p.z(), -K.fy * p.y() / (p.z() * p.z());
  return J;
}

struct Stats {
  double mean = 0, std = 1;
};

}  // namespace

RefineResult Refiner::Refine(const RgbdFrame& frame, const Eigen::Isometry3d& init, const MaskImage* mask,
                             const RefineOptions& o) const {
  o.Check();
  RefineResult res;
  res.cam_from_obj = init;
  if (!init.matrix().allFinite()) {
    res.status = "pose_not_finite";
    return res;
  }
  ShadeOptions shade;
  shade.shading = false;  // albedo: compared after normalisation, lighting aside
  shade.normals = true;
  Eigen::Isometry3d T = init;
  const double max_rot = o.max_rotation_step_deg * M_PI / 180.0;
  int last_size = -1;
  Crop crop;
  CropObservation obs;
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
        res.status = "crop_outside_image";
        return res;
      }
      obs = WarpToCrop(frame, crop, mask);
      last_size = co.size;
    }
    const Intrinsics& K = crop.camera;
    const int S = K.width;
    Rasterizer raster(K);
    raster.Add(S <= o.coarse_crop_max ? coarse_mesh_ : mesh_, T);
    const RenderResult r = raster.Resolve(shade);

    // Association and photometric normalisation over the overlap.
    FitScore fit;
    double sr = 0, sr2 = 0, so = 0, so2 = 0, sro = 0;
    int n_pair = 0, n_in = 0, inter = 0, uni = 0;
    for (int y = 0; y < S; ++y)
      for (int x = 0; x < S; ++x) {
        const float zr = r.depth.at(x, y), zo = obs.depth.at(x, y);
        if (!obs.mask.empty()) {
          const bool a = zr > 0, b = obs.mask.at(x, y) != 0;
          inter += a && b, uni += a || b;
        }
        if (zr <= 0) continue;
        ++fit.rendered_px;
        if (zo <= 0 || std::abs(zr - zo) > o.inlier_m) continue;
        ++n_in;
        const double gr = Gray(r.color, x, y), go = obs.gray.at(x, y);
        sr += gr, sr2 += gr * gr, so += go, so2 += go * go, sro += gr * go, ++n_pair;
      }
    if (fit.rendered_px < 30) {
      res.status = "object_not_visible";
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
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    int used = 0;
    // Photometric term only once the geometry is close (the last iteration):
    // its basin is a few pixels wide, and far from it texture misleads.
    const bool last = it + 1 == o.iterations;
    const bool color = o.use_color && last && n_pair > 50 && !frame.color.empty();
    // The window pulls from afar but prefers the nearest of several noisy
    // depths (a bias): the last iteration associates pixel to pixel.
    const int search = it + 1 == o.iterations && o.iterations > 1 ? 0 : o.search_px;
    // Photometric residuals on locally zero-mean intensities: subtracting a
    // 7×7 mean removes the per-face shading that an albedo render lacks.
    Image<float> lo, lr;
    if (color) {
      Image<float> rg(S, S, 1, 0.f);
      for (int y = 0; y < S; ++y)
        for (int x = 0; x < S; ++x) rg.at(x, y) = Gray(r.color, x, y);
      // Box means over the rendered pixels by summed-area tables: O(pixels).
      std::vector<double> sum_o((S + 1) * (S + 1), 0.0), sum_r(sum_o), cnt(sum_o);
      auto at = [S](std::vector<double>& v, int x, int y) -> double& { return v[size_t(y) * (S + 1) + x]; };
      for (int y = 0; y < S; ++y)
        for (int x = 0; x < S; ++x) {
          const bool in = r.depth.at(x, y) > 0;
          at(sum_o, x + 1, y + 1) = (in ? obs.gray.at(x, y) : 0.0) + at(sum_o, x, y + 1) + at(sum_o, x + 1, y) - at(sum_o, x, y);
          at(sum_r, x + 1, y + 1) = (in ? rg.at(x, y) : 0.0) + at(sum_r, x, y + 1) + at(sum_r, x + 1, y) - at(sum_r, x, y);
          at(cnt, x + 1, y + 1) = (in ? 1.0 : 0.0) + at(cnt, x, y + 1) + at(cnt, x + 1, y) - at(cnt, x, y);
        }
      auto local = [&](const Image<float>& im, std::vector<double>& sums) {
        Image<float> out(S, S, 1, 0.f);
        const int h = 3;
        for (int y = 0; y < S; ++y)
          for (int x = 0; x < S; ++x) {
            const int x0 = std::max(0, x - h), y0 = std::max(0, y - h), x1 = std::min(S, x + h + 1), y1 = std::min(S, y + h + 1);
            const double n = at(cnt, x1, y1) - at(cnt, x0, y1) - at(cnt, x1, y0) + at(cnt, x0, y0);
            if (n <= 0) continue;
            const double sum = at(sums, x1, y1) - at(sums, x0, y1) - at(sums, x1, y0) + at(sums, x0, y0);
            out.at(x, y) = float((im.at(x, y) - sum / n) / os.std);
          }
        return out;
      };
      lo = local(obs.gray, sum_o);
      lr = local(rg, sum_r);
    }
    for (int y = 1; y < S - 1; ++y)
      for (int x = 1; x < S - 1; ++x) {
        const float zr = r.depth.at(x, y);
        if (zr <= 0) continue;
        const Eigen::Vector3d p = K.Backproject(x, y, zr);
        // Association: the nearest observed point among the pixels within
        // search_px of the projection (projective association widened a
        // little, so that points at edges pull the object sideways too).
        Eigen::Vector3d q = Eigen::Vector3d::Zero();
        double best = o.gate_m * o.gate_m;
        bool found = false;
        for (int dy = -search; dy <= search; ++dy)
          for (int dx = -search; dx <= search; ++dx) {
            const int xx = x + dx, yy = y + dy;
            if (xx < 0 || yy < 0 || xx >= S || yy >= S) continue;
            const float zo = obs.depth.at(xx, yy);
            if (zo <= 0) continue;
            const Eigen::Vector3d cand = K.Backproject(xx, yy, zo);
            const double d2 = (cand - p).squaredNorm();
            if (d2 < best) best = d2, q = cand, found = true;
          }
        if (!found) continue;
        {
          // Normal compatibility: a side of the object must not latch onto
          // the table it stands on. Observed normal from the crop's depth.
          const Eigen::Vector2d qq = K.Project(q);
          const int qx = std::clamp(int(std::lround(qq.x())), 1, S - 2), qy = std::clamp(int(std::lround(qq.y())), 1, S - 2);
          const float zl = obs.depth.at(qx - 1, qy), zr2 = obs.depth.at(qx + 1, qy), zu = obs.depth.at(qx, qy - 1),
                      zd = obs.depth.at(qx, qy + 1);
          if (zl > 0 && zr2 > 0 && zu > 0 && zd > 0) {
            const Eigen::Vector3d dx3 = K.Backproject(qx + 1, qy, zr2) - K.Backproject(qx - 1, qy, zl);
            const Eigen::Vector3d dy3 = K.Backproject(qx, qy + 1, zd) - K.Backproject(qx, qy - 1, zu);
            Eigen::Vector3d no = dy3.cross(dx3);
            const Eigen::Vector3d nr(r.normal.at(x, y, 0), r.normal.at(x, y, 1), r.normal.at(x, y, 2));
            if (no.norm() > 0) {
              no.normalize();
              if (no.dot(q) > 0) no = -no;  // face the camera, like the rendered normals
              if (no.dot(nr) < o.normal_cos) continue;
            }
          }
          if (!obs.mask.empty() && !obs.mask.at(qx, qy)) continue;  // only the object's pixels
        }
        const Eigen::Vector3d n(r.normal.at(x, y, 0), r.normal.at(x, y, 1), r.normal.at(x, y, 2));
        if (n.squaredNorm() < 0.5) continue;
        // Point-to-plane depth term.
        const double e = n.dot(p - q);
        const double w = std::abs(e) <= o.huber_m ? 1.0 : o.huber_m / std::abs(e);
        Eigen::Matrix<double, 6, 1> J;
        J << (p - c).cross(n), n;
        H += w * J * J.transpose();
        g += w * J * e;
        ++used;
        if (!color) continue;
        // Photometric term: normalised observed intensity at the moved
        // point's projection against the normalised rendered intensity.
        auto io = [&](int xx, int yy) { return double(lo.at(xx, yy)); };
        const double ec = io(x, y) - lr.at(x, y) * os.std / rs.std;
        const Eigen::Vector2d grad(0.5 * (io(x + 1, y) - io(x - 1, y)), 0.5 * (io(x, y + 1) - io(x, y - 1)));
        const Eigen::Vector3d gp = ProjectionJacobian(K, p).transpose() * grad;
        const double s = o.color_weight;
        Eigen::Matrix<double, 6, 1> Jc;
        Jc << s * (p - c).cross(gp), s * gp;
        const double wc = std::abs(s * ec) <= o.huber_m ? 1.0 : o.huber_m / std::abs(s * ec);
        H += wc * Jc * Jc.transpose();
        g += wc * Jc * (s * ec);
      }
    // Silhouette term (with a mask): the rendered occluding contour should lie
    // on the mask's boundary. Residual = signed distance to that boundary at
    // the contour point's projection (pixels → metres by z / f); this is what
    // pins sliding along faces seen head-on, which depth cannot see.
    if (!obs.mask.empty() && o.silhouette_weight > 0) {
      if (sil_size != S) {
        sil = SignedDistancePx(obs.mask);
        sil_size = S;
      }
      for (int y = 1; y < S - 1; ++y)
        for (int x = 1; x < S - 1; ++x) {
          const float zr = r.depth.at(x, y);
          if (zr <= 0) continue;
          const bool contour = r.depth.at(x - 1, y) <= 0 || r.depth.at(x + 1, y) <= 0 ||
                               r.depth.at(x, y - 1) <= 0 || r.depth.at(x, y + 1) <= 0;
          if (!contour) continue;
          const Eigen::Vector3d p = K.Backproject(x, y, zr);
          const double m_per_px = zr / K.fx;
          // A contour pixel of a perfect render is itself a boundary pixel of
          // the mask, whose signed distance is -0.5 px: that is the target.
          const double e = o.silhouette_weight * (sil.at(x, y) + 0.5) * m_per_px;
          const Eigen::Vector2d grad(0.5 * (sil.at(x + 1, y) - sil.at(x - 1, y)), 0.5 * (sil.at(x, y + 1) - sil.at(x, y - 1)));
          const Eigen::Vector3d gp = o.silhouette_weight * m_per_px * (ProjectionJacobian(K, p).transpose() * grad);
          Eigen::Matrix<double, 6, 1> Js;
          Js << (p - c).cross(gp), gp;
          const double ws = std::abs(e) <= o.huber_m ? 1.0 : o.huber_m / std::abs(e);
          H += ws * Js * Js.transpose();
          g += ws * Js * e;
        }
    }
    if (used < 20) {
      res.status = "too_few_correspondences";
      break;
    }
    // Damping keeps weakly constrained directions still (a face seen head-on
    // says nothing about sliding along it): a Marquardt term plus a floor of
    // 1 % of the mean rotation / translation curvature.
    const double rot_floor = 1e-2 * H.diagonal().head<3>().mean() + 1e-12;
    const double trans_floor = 1e-2 * H.diagonal().tail<3>().mean() + 1e-12;
    H.diagonal() *= 1.0 + 1e-3;
    H.diagonal().head<3>().array() += rot_floor;
    H.diagonal().tail<3>().array() += trans_floor;
    const Eigen::Matrix<double, 6, 1> delta = -H.ldlt().solve(g);
    if (!delta.allFinite()) {
      res.status = "degenerate_system";
      break;
    }
    Eigen::Vector3d omega = delta.head<3>();
    const double angle = omega.norm();
    if (angle > max_rot) omega *= max_rot / angle;  // clamp each step's rotation
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    if (omega.norm() > 0) R = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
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
  res.valid = true;
  return res;
}

}  // namespace hippo
