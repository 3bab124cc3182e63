#include "hippo/track/refiner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "hippo/geometry/distance_transform.h"
#include "hippo/geometry/vertex_confidence.h"
#include "hippo/io/mesh_io.h"
#include "hippo/track/align.h"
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
  Require(max_rotation_step_deg > 0 && max_rotation_step_deg <= 180 && fine_rotation_step_deg > 0 &&
              fine_rotation_step_deg <= 180,
          "refine", "bad rotation clamp");
  Require(color_iterations >= 1, "refine", "color_iterations must be >= 1");
  Require(color_levels >= 1 && color_levels <= 5, "refine", "color_levels must be in [1, 5]");
  Require(level_iterations >= 1 && level_iterations <= 20,
          "refine", "level_iterations must be in [1, 20]");
  Require(color_window_px >= 1 && color_window_px <= 8, "refine", "color_window_px must be in [1, 8]");
  Require(color_sigma0 > 0, "refine", "color_sigma0 must be > 0");
  Require(unseen_color_weight >= 0 && unseen_color_weight <= 1, "refine", "unseen_color_weight must be in [0, 1]");
  Require(gate_m > 0 && huber_m > 0 && inlier_m > 0 && color_weight >= 0, "refine",
          "bad thresholds");
  Require(color_fine_weight >= 0 && color_fine_weight <= 1, "refine",
          "color_fine_weight must be in [0, 1]");
  Require(search_px >= 0 && search_px <= 8, "refine", "search_px must be in [0, 8]");
  Require(normal_cos >= -1 && normal_cos <= 1, "refine", "normal_cos must be in [-1, 1]");
  Require(texture_max_px >= 16, "refine", "texture_max_px must be >= 16");
  Require(rotation_damping >= 0 && rotation_damping < 10, "refine", "rotation_damping must be in [0, 10)");
}

Refiner::Refiner(const Mesh& input, const RefineOptions& options, const std::vector<float>& vertex_confidence)
    : options_(options) {
  options_.Check();
  Require(!input.vertices_.empty() && !input.triangles_.empty(), "refiner",
          "the mesh has no vertices or no faces");
  for (const auto& v : input.vertices_)
    Require(v.allFinite(), "refiner", "mesh vertex is not finite");
  // The meshes are needed only here: the renderers keep what they draw, so
  // that a copy of the refiner (WithColors) costs no mesh copy.
  Mesh mesh = input;
  if (!mesh.HasVertexNormals()) mesh.ComputeVertexNormals();
  vertices_ = int(mesh.vertices_.size());
  textured_ = HasTexture(mesh);
  center_ = 0.5 * (mesh.GetMinBound() + mesh.GetMaxBound());
  const bool decimated = int(mesh.triangles_.size()) > options_.coarse_triangles;
  Mesh coarse;
  if (decimated) {
    // Quadric decimation keeps the shape; colours come along per vertex.
    Mesh colored = mesh;
    if (!colored.HasVertexColors() && HasTexture(colored))
      colored.vertex_colors_ = BakeVertexColors(colored);
    colored.textures_.clear();
    colored.triangle_uvs_.clear();
    colored.triangle_material_ids_.clear();
    // Open3D's quadric decimation costs about 20 us a triangle: 2.4 s for a
    // 117k-triangle update mesh, which held every live update back by that
    // long. Vertex clustering first, at half the target triangles' edge, to
    // about ten times the target: 0.22 s in all, and the coarse mesh as
    // close to the full one (mean surface distance 0.72 mm against 0.89 on
    // that mesh).
    if (options_.coarse_clustering &&
        int(colored.triangles_.size()) > 4 * options_.coarse_triangles) {
      const double cell = 0.5 * std::sqrt(colored.GetSurfaceArea() / options_.coarse_triangles);
      if (cell > 0) colored = *colored.SimplifyVertexClustering(cell);
    }
    coarse = *colored.SimplifyQuadricDecimation(options_.coarse_triangles,
                                                std::numeric_limits<double>::infinity(), 1.0);
    coarse.ComputeVertexNormals();
    coarse_source_ = NearestIndices(mesh.vertices_, coarse.vertices_);
  } else {
    coarse = mesh;
    coarse_source_.resize(mesh.vertices_.size());
    std::iota(coarse_source_.begin(), coarse_source_.end(), 0);
  }
  for (const auto& v : mesh.vertices_) radius_ = std::max(radius_, (v - center_).norm());
  symmetry_ = FindSymmetryAxis(mesh, center_);
  const std::vector<float> weight = ColorWeights(vertex_confidence);
  render_ = std::make_shared<const CropRenderer>(mesh, options_.texture_max_px, weight);
  coarse_render_ = std::make_shared<const CropRenderer>(coarse, options_.texture_max_px, ToCoarse(weight));
}

std::vector<float> Refiner::ColorWeights(const std::vector<float>& vertex_confidence) const {
  // Weight 1 everywhere is no weight: no extra channel to render.
  std::vector<float> weight;
  if (vertex_confidence.empty() || options_.unseen_color_weight >= 1) return weight;
  Require(int(vertex_confidence.size()) == vertices_, "refiner", "one confidence per vertex needed");
  const double u = options_.unseen_color_weight;
  for (float c : vertex_confidence) weight.push_back(float(u + (1 - u) * std::clamp(c, 0.f, 1.f)));
  return weight;
}

std::shared_ptr<const Refiner> Refiner::WithColors(const std::vector<Eigen::Vector3d>& colors,
                                                   const std::vector<float>& vertex_confidence) const {
  Require(!textured_, "refiner", "the mesh is textured: its colours are not per vertex");
  Require(int(colors.size()) == vertices_, "refiner", "one colour per vertex needed");
  auto r = std::make_shared<Refiner>(*this);
  std::vector<Eigen::Vector3d> coarse_colors(coarse_source_.size());
  for (size_t i = 0; i < coarse_source_.size(); ++i) coarse_colors[i] = colors[coarse_source_[i]];
  const std::vector<float> weight = ColorWeights(vertex_confidence);
  r->render_ = std::make_shared<const CropRenderer>(render_->WithVertexColors(colors, weight));
  r->coarse_render_ =
      std::make_shared<const CropRenderer>(coarse_render_->WithVertexColors(coarse_colors, ToCoarse(weight)));
  return r;
}

std::vector<float> Refiner::ToCoarse(const std::vector<float>& values) const {
  if (values.empty()) return {};
  std::vector<float> out(coarse_source_.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = values[coarse_source_[i]];
  return out;
}

RefineResult Refiner::Refine(const RgbdFrame& frame, const Eigen::Isometry3d& init,
                             const MaskImage* mask) const {
  return Refine(frame, init, mask, options_);
}

namespace {
struct Stats {
  double mean = 0, std = 1;
};

// Sums over the crop for the fit score and the photometric normalisation.
struct OverlapSums {
  double sr = 0, sr2 = 0, so = 0, so2 = 0, sro = 0, sw = 0;  // weighted by colour confidence
  int n_pair = 0, n_in = 0, inter = 0, uni = 0, rendered = 0;
  void Add(const OverlapSums& b) {
    sr += b.sr, sr2 += b.sr2, so += b.so, so2 += b.so2, sro += b.sro, sw += b.sw;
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
    // The coarse pass finds the basin, the full-size one measures: depth is
    // interpolated there only (CropOptions::depth_band_m). Interpolated on
    // the coarse pass too, the first unmasked frame of a 15 deg-a-frame
    // orbit settled 10 mm off (SceneLayouts.FirstFrameMaskOnly).
    if (coarse) co.size = std::max(16, co.size / 2), co.depth_band_m = 0;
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
          // The score's appearance counts a colour by its confidence (issue
          // 18): invented colours must not make a flipped pose look right.
          const double gr = r.gray[size_t(y) * S + x], go = obs.gray.at(x, y);
          const double w = r.weight.empty() ? 1.0 : r.weight[size_t(y) * S + x];
          a.sr += w * gr, a.sr2 += w * gr * gr, a.so += w * go, a.so2 += w * go * go, a.sro += w * gr * go;
          a.sw += w, ++a.n_pair;
        }
      part[b] = a;
    });
    OverlapSums sum;
    for (const OverlapSums& a : part) sum.Add(a);
    const double sr = sum.sr, sr2 = sum.sr2, so = sum.so, so2 = sum.so2, sro = sum.sro, sw = sum.sw;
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
    if (n_pair > 10 && sw > 10) {
      rs.mean = sr / sw, os.mean = so / sw;
      rs.std = std::sqrt(std::max(1e-8, sr2 / sw - rs.mean * rs.mean));
      os.std = std::sqrt(std::max(1e-8, so2 / sw - os.mean * os.mean));
      fit.color_ncc = (sro / sw - rs.mean * os.mean) / (rs.std * os.std);
    }
    if (uni > 0) fit.mask_iou = double(inter) / uni;
    fit.score = fit.depth_inlier * (0.5 + 0.5 * std::max(0.0, fit.color_ncc)) *
                (fit.mask_iou >= 0 ? fit.mask_iou : 1.0);
    res.fit = fit;
    res.cam_from_obj = T;
    res.iterations = it;
    if (o.iterations == 0) break;

    // Gauss–Newton on this render (align.h): δ = (ω, v) rotates about the
    // object centre c (camera frame) so that rotation and translation
    // decouple: p' = c + R(ω)(p − c) + v ≈ p + ω × (p − c) + v.
    const bool last = it + 1 == o.iterations;
    AlignSettings as;
    as.color = o.use_color && it + o.color_iterations >= o.iterations && n_pair > 50 && !frame.color.empty();
    // The window pulls from afar but prefers the nearest of several noisy
    // depths (a bias): the last iteration associates pixel to pixel.
    as.search_px = last && o.iterations > 1 ? 0 : o.search_px;
    as.silhouette_rotates = o.silhouette_rotates;
    as.gate_m = o.gate_m, as.normal_cos = o.normal_cos, as.huber_m = o.huber_m;
    as.color_weight = o.color_weight, as.silhouette_weight = o.silhouette_weight;
    as.color_fine_weight = o.color_fine_weight;
    as.max_rotation_step = max_rot, as.max_translation_step = 0.5 * radius_;
    as.fine_rotation_step = o.fine_rotation_step_deg * M_PI / 180.0;
    as.rotation_damping = o.rotation_damping;
    thread_local AppearancePyramid obs_pyr, ren_pyr;
    AlignInput in;
    // Coarse to fine: the appearance basin of each level is 2× the one
    // below it; the depth term runs on every level (subsampled on the
    // coarse ones), so it takes several projective ICP steps per render.
    int levels = 1;
    while (levels < o.color_levels && (S >> levels) >= 16) ++levels;
    as.levels = levels, as.level_iterations = o.level_iterations;
    if (as.color) {
      std::vector<uint8_t> valid(size_t(S) * S);
      for (size_t i = 0; i < valid.size(); ++i) valid[i] = r.depth[i] > 0;
      Image<float> rg(S, S, 1, 0.f);
      std::copy(r.gray.begin(), r.gray.end(), rg.data.begin());
      BuildPyramid(LocalNormalize(obs.gray, {}, o.color_window_px, o.color_sigma0), levels, &obs_pyr);
      BuildPyramid(LocalNormalize(rg, valid, o.color_window_px, o.color_sigma0), levels, &ren_pyr);
      as.color_margin_px = o.color_window_px + 1;
      in.observed = &obs_pyr, in.rendered = &ren_pyr;
    }
    if (!obs.mask.empty() && o.silhouette_weight > 0 && sil_size != S) {
      sil = SignedDistancePx(obs.mask);
      sil_size = S;
    }
    in.K = &K, in.render = &r, in.surface = &surf, in.mask = &obs.mask;
    in.silhouette = obs.mask.empty() ? nullptr : &sil;
    in.center = T * center_;
    const AlignResult a = AlignRender(in, as);
    if (a.iterations == 0 && a.correspondences < 20) {
      res.status = RefineStatus::kTooFewCorrespondences;
      res.message = "iteration " + std::to_string(it + 1) + ": " + std::to_string(a.correspondences) +
                    " correspondences";
      break;
    }
    if (a.iterations == 0 && a.degenerate) {
      res.status = RefineStatus::kDegenerateSystem;
      res.message = "iteration " + std::to_string(it + 1);
      break;
    }
    T = a.delta * T;
    res.cam_from_obj = T;
    res.iterations = it + 1;
  }
  if (res.status == RefineStatus::kNotRun) res.status = RefineStatus::kOk;
  return res;
}

}  // namespace hippo
