#include "hippo/update/mesh_update.h"

#include "hippo/geometry/vertex_confidence.h"

#include <algorithm>
#include <chrono>

#include "hippo/geometry/distance_transform.h"
#include "hippo/geometry/rasterizer.h"
#include "hippo/update/fps.h"
#include "hippo/update/volume_fusion.h"
#include "hippo/util/enum_names.h"
#include "hippo/util/error.h"
#include "hippo/util/kdtree.h"
#include "hippo/util/timer.h"

namespace hippo {

HIPPO_ENUM_NAMES(ReplaceMode, "update: replace mode", {ReplaceMode::kNearest, "nearest"},
                 {ReplaceMode::kCarve, "carve"}, {ReplaceMode::kFuse, "fuse"})
HIPPO_ENUM_NAMES(UpdateStatus, "update status", {UpdateStatus::kNotRun, "not_run"},
                 {UpdateStatus::kOk, "ok"}, {UpdateStatus::kNoMeasuredPoints, "no_measured_points"},
                 {UpdateStatus::kMeshingFailed, "meshing_failed"})

void UpdateOptions::Check() const {
  Require(max_points >= 100, "update", "max_points must be >= 100");
  Require(stride >= 1 && stride <= 16, "update", "stride must be in [1, 16]");
  cleanup.Check();
  sor.Check();
  Require(normal_neighbours >= 3, "update", "normal_neighbours must be >= 3");
  Require(replace_radius_m >= 0 && replace_radius_m < 0.1, "update",
          "replace_radius_m must be in [0, 0.1)");
  Require(free_space_tol_m > 0, "update", "free_space_tol_m must be > 0");
  Require(carve_support_m >= 0, "update", "carve_support_m must be >= 0");
  Require(far_carve_views >= 0, "update", "far_carve_views must be >= 0");
  Require(fuse_prior_weight > 0, "update", "fuse_prior_weight must be > 0");
  Require(outside_margin_px >= 0, "update", "outside_margin_px must be >= 0");
  Require(fuse_min_piece >= 0 && fuse_min_piece <= 1, "update", "fuse_min_piece must be in [0, 1]");
  Require(fuse_piece_support >= 0 && fuse_piece_support <= 1, "update",
          "fuse_piece_support must be in [0, 1]");
  meshing.Check();
}

Keyframe MakeKeyframe(const RgbdFrame& frame, const MaskImage& mask,
                      const Eigen::Isometry3d& cam_from_obj, int frame_index,
                      const UpdateOptions& o) {
  Keyframe kf;
  kf.frame_index = frame_index;
  kf.cam_from_obj = cam_from_obj;
  kf.camera = frame.camera;
  if (o.mode != ReplaceMode::kNearest) kf.depth = frame.depth;
  const MaskImage clean = CleanMask(frame, mask, o.cleanup);
  if (o.mode == ReplaceMode::kFuse) {
    kf.color = frame.color;
    const Image<float> sd = SignedDistancePx(mask);
    kf.pixel_class = MaskImage(mask.width, mask.height, 1, kPixelEdge);
    for (size_t i = 0; i < sd.data.size(); ++i)
      kf.pixel_class.data[i] = clean.data[i]                      ? kPixelObject
                               : sd.data[i] > o.outside_margin_px ? kPixelOther
                               : mask.data[i]                     ? kPixelRejected
                                                                  : kPixelEdge;
  }
  PointCloud cloud = SorFilter(BackprojectMasked(frame, clean, o.stride), o.sor);
  if (cloud.points_.size() < size_t(o.normal_neighbours)) return kf;
  EstimateNormals(&cloud, Eigen::Vector3d::Zero(), /*toward=*/true, o.normal_neighbours);
  cloud.Transform(cam_from_obj.inverse().matrix());
  kf.points = std::move(cloud);
  return kf;
}

namespace {

void Append(PointCloud* to, const PointCloud& from, size_t i) {
  to->points_.push_back(from.points_[i]);
  to->normals_.push_back(from.normals_[i]);
  to->colors_.push_back(from.HasColors() ? from.colors_[i] : Eigen::Vector3d(0.5, 0.5, 0.5));
}

// A prior point (object frame) in front of a keyframe's measured depth lies
// in space that keyframe saw to be empty.
bool InFreeSpace(const Eigen::Vector3d& p_obj, const Keyframe& kf, double tol) {
  if (kf.depth.empty()) return false;
  const Eigen::Vector3d p = kf.cam_from_obj * p_obj;
  if (p.z() <= 0) return false;
  const Eigen::Vector2d uv = kf.camera.Project(p);
  const int u = int(std::lround(uv.x())), v = int(std::lround(uv.y()));
  if (u < 0 || v < 0 || u >= kf.depth.width || v >= kf.depth.height) return false;
  const float z = kf.depth.at(u, v);
  return z > 0 && p.z() < z - tol;
}

}  // namespace

UpdateResult UpdateMesh(const PointCloud& prior,
                        const std::vector<std::shared_ptr<const Keyframe>>& keyframes,
                        const UpdateOptions& o) {
  o.Check();
  Require(prior.HasNormals(), "update", "the prior cloud needs normals");
  UpdateResult r;
  auto t = std::chrono::steady_clock::now();

  // Step one: all measured points in the object frame.
  PointCloud measured;
  for (const auto& kf : keyframes)
    for (size_t i = 0; i < kf->points.points_.size(); ++i) Append(&measured, kf->points, i);
  r.measured_points = measured.points_.size();
  if (measured.points_.empty()) {
    r.status = UpdateStatus::kNoMeasuredPoints;
    r.message = std::to_string(keyframes.size()) + " keyframes hold no measured point";
    return r;
  }
  if (measured.points_.size() > o.max_points) {
    // kFuse meshes the keyframes' depth, not these points (they only find
    // the prior points they enclose): every k-th point does, at no cost.
    std::vector<size_t> keep;
    if (o.mode == ReplaceMode::kFuse) {
      const double step = double(measured.points_.size()) / double(o.max_points);
      for (size_t k = 0; k < o.max_points; ++k) keep.push_back(size_t(k * step));
    } else {
      keep = FarthestPointSample(measured.points_, o.max_points);
    }
    measured = *measured.SelectByIndex(keep);
  }
  r.sampled_points = measured.points_.size();
  r.timings_ms[o.mode == ReplaceMode::kFuse ? "sample" : "fps"] = MsSince(t);
  t = std::chrono::steady_clock::now();

  // Step two: replace the prior.
  PointCloud& out = r.cloud;
  if (o.mode == ReplaceMode::kFuse) {
    FuseUpdate(prior, measured, keyframes, o, &r);
  } else if (o.mode == ReplaceMode::kNearest) {
    out = prior;
    if (!out.HasColors()) out.colors_.assign(out.points_.size(), Eigen::Vector3d(0.5, 0.5, 0.5));
    PointsAdaptor adaptor{&prior.points_};
    KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    tree.buildIndex();
    std::vector<bool> replaced(prior.points_.size(), false);
    for (size_t i = 0; i < measured.points_.size(); ++i) {
      size_t idx = 0;
      double d2 = 0;
      tree.knnSearch(measured.points_[i].data(), 1, &idx, &d2);
      out.points_[idx] = measured.points_[i];
      out.colors_[idx] = measured.colors_[i];
      out.normals_[idx] = measured.normals_[i];
      replaced[idx] = true;
    }
    r.prior_kept = size_t(std::count(replaced.begin(), replaced.end(), false));
  } else {
    out = measured;
    PointsAdaptor adaptor{&measured.points_};
    KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    tree.buildIndex();
    const double r2 = o.replace_radius_m * o.replace_radius_m;
    const double support2 = o.carve_support_m * o.carve_support_m;
    for (size_t i = 0; i < prior.points_.size(); ++i) {
      size_t idx = 0;
      double d2 = 0;
      tree.knnSearch(prior.points_[i].data(), 1, &idx, &d2);
      if (d2 < r2) continue;
      bool free = false;
      if (o.free_space && d2 < support2) {
        for (const auto& kf : keyframes)
          if ((free = InFreeSpace(prior.points_[i], *kf, o.free_space_tol_m))) break;
      } else if (o.free_space && o.far_carve_views > 0) {
        int views = 0;
        for (const auto& kf : keyframes)
          if (InFreeSpace(prior.points_[i], *kf, o.free_space_tol_m) &&
              (free = ++views >= o.far_carve_views))
            break;
      }
      if (free) continue;
      Append(&out, prior, i);
      ++r.prior_kept;
    }
  }
  if (o.mode != ReplaceMode::kFuse) {
    r.timings_ms["replace"] = MsSince(t);
    t = std::chrono::steady_clock::now();
    // kCarve: the prior points (after the measured ones) are weak in meshing.
    r.mesh = MeshFromPoints(out, o.meshing,
                            o.mode == ReplaceMode::kCarve ? r.sampled_points : out.points_.size());
    r.timings_ms["mesh"] = MsSince(t);
  }
  if (r.mesh.triangles_.empty()) {
    r.status = UpdateStatus::kMeshingFailed;
    r.message = "no triangles from " + std::to_string(out.points_.size()) + " points";
    return r;
  }
  r.vertex_confidence = SeenConfidence(r.mesh, measured.points_, ConfidenceRadius(r.mesh));
  r.status = UpdateStatus::kOk;
  return r;
}

}  // namespace hippo

namespace hippo {
MaskImage MaskFromRender(const RgbdFrame& frame, const Mesh& mesh,
                         const Eigen::Isometry3d& cam_from_obj, double gate_m) {
  Rasterizer raster(frame.camera);
  raster.Add(mesh, cam_from_obj);
  const DepthImage& rendered = raster.depth();
  MaskImage mask(frame.camera.width, frame.camera.height, 1, 0);
  for (size_t i = 0; i < mask.data.size(); ++i) {
    const float r = rendered.data[i], z = frame.depth.data[i];
    if (r > 0 && z > 0 && std::abs(z - r) < gate_m) mask.data[i] = 255;
  }
  return mask;
}
}  // namespace hippo
