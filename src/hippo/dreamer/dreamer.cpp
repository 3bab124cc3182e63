#include "hippo/dreamer/dreamer.h"

#include "hippo/geometry/vertex_confidence.h"

#include <chrono>

#include "hippo/geometry/plane.h"
#include "hippo/util/enum_names.h"
#include "hippo/util/error.h"

namespace hippo {

HIPPO_ENUM_NAMES(DreamStatus, "dream status", {DreamStatus::kOk, "ok"},
                 {DreamStatus::kEmptyMask, "empty_mask"},
                 {DreamStatus::kNoDepth, "no_valid_depth_in_mask"},
                 {DreamStatus::kTooFewPoints, "too_few_points"},
                 {DreamStatus::kPriorFailed, "prior_failed"},
                 {DreamStatus::kMeshingFailed, "meshing_failed"})
HIPPO_ENUM_NAMES(PriorBackend, "dreamer: backend", {PriorBackend::kBuiltin, "builtin"},
                 {PriorBackend::kExternal, "external"}, {PriorBackend::kCallback, "callback"})

void DreamerOptions::Check() const {
  Require(backend != PriorBackend::kCallback || bool(prior_callback), "dreamer",
          "backend callback needs a prior_callback");
  cleanup.Check();
  sor.Check();
  prior.Check();
  if (backend == PriorBackend::kExternal) external.Check();
  scale.Check();
  meshing.Check();
  Require(min_points >= 20, "dreamer", "min_points must be >= 20");
}

namespace {
class Timer {
 public:
  explicit Timer(std::map<std::string, double>* out) : out_(out) {}
  void Lap(const std::string& name) {
    const auto now = std::chrono::steady_clock::now();
    (*out_)[name] = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
  }

 private:
  std::map<std::string, double>* out_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

DreamerResult Fail(DreamerResult r, DreamStatus s, const std::string& why) {
  r.status = s;
  r.message = why;
  r.mesh = Mesh();
  return r;
}
}  // namespace

DreamerResult Dream(const RgbdFrame& frame, const MaskImage& mask, const DreamerOptions& o) {
  o.Check();
  frame.Check();
  Require(mask.SameSize(frame.camera.width, frame.camera.height), "mask",
          "mask is " + std::to_string(mask.width) + "x" + std::to_string(mask.height) +
              ", frame is " + std::to_string(frame.camera.width) + "x" +
              std::to_string(frame.camera.height));
  DreamerResult r;
  Timer timer(&r.timings_ms);
  const auto t0 = std::chrono::steady_clock::now();
  if (CountMask(mask) == 0) return Fail(r, DreamStatus::kEmptyMask, "the mask is empty");
  if (MaskTouchesBorder(mask))
    r.warnings.push_back(
        "the mask touches the image border: the object may be cut off, so its size may be "
        "underestimated");

  const MaskImage clean = CleanMask(frame, mask, o.cleanup);
  if (CountMask(clean) == 0)
    return Fail(r, DreamStatus::kNoDepth, "no valid depth inside the mask (after erosion)");
  PointCloud raw = BackprojectMasked(frame, clean);
  timer.Lap("segment_cleanup");
  r.partial = SorFilter(raw, o.sor);
  timer.Lap("sor");
  if (int(r.partial.points_.size()) < o.min_points)
    return Fail(r, DreamStatus::kTooFewPoints,
                std::to_string(r.partial.points_.size()) + " measured points (need " +
                    std::to_string(o.min_points) + ")");
  r.partial_obb = ComputeObb(r.partial.points_);
  timer.Lap("obb");

  Mesh prior_mesh;
  if (o.backend == PriorBackend::kBuiltin) {
    const auto plane = EstimateSupportPlane(frame, mask);
    timer.Lap("support_plane");
    ShapePriorResult sp = BuildShapePrior(r.partial, frame, mask, clean, plane, o.prior);
    r.prior = std::move(sp.cloud);
    prior_mesh = std::move(sp.mesh);
    r.cam_from_obj = sp.cam_from_obj;
    r.hull_back = sp.hull_back;
    r.axis_push_m = sp.axis_push_m;
    r.footprint = sp.footprint;
    r.depth_assumed = sp.depth_assumed;
    r.depth_from_top = sp.depth_from_top;
    r.flat_top = sp.flat_top;
    r.raised_base = sp.raised_base;
    r.back_contradicted = std::move(sp.back_contradicted);
    if (!sp.used_plane) r.warnings.push_back("no support plane found: up is taken as image up");
    timer.Lap("shape_prior");
  } else {
    ExternalPrior ext;
    try {
      ext = o.backend == PriorBackend::kCallback ? o.prior_callback(frame, mask)
                                                 : RunExternalPrior(frame, mask, o.external);
    } catch (const std::exception& e) {  // InputError, or an error raised in a callback
      return Fail(r, DreamStatus::kPriorFailed, e.what());
    }
    timer.Lap("external_prior");
    const PointCloud first = SorFilter(ext.first_view, o.sor);
    const PointCloud prior = SorFilter(ext.prior, o.sor);
    if (first.points_.size() < 10 || prior.points_.size() < 10)
      return Fail(r, DreamStatus::kPriorFailed, "the external prior returned too few points");
    // r_max of Eq. 1 from the whole mask (no erosion, which would shrink the
    // box by a few pixels per side); SOR removes the edge noise instead, as
    // the paper does.
    MaskCleanupOptions keep_edges = o.cleanup;
    keep_edges.erode_px = 0;
    const PointCloud measured =
        SorFilter(BackprojectMasked(frame, CleanMask(frame, mask, keep_edges)), o.sor);
    const ScaleResult sr = RecoverScale(first, measured, frame.camera, o.scale);
    r.scale = sr.s;
    r.prior = ApplyScale(prior, sr);
    if (!r.prior.HasNormals()) EstimateNormals(&r.prior, r.prior.GetCenter(), /*toward=*/false);
    r.cam_from_obj = Eigen::Isometry3d::Identity();
    r.cam_from_obj.translation() = r.prior.GetCenter();
    timer.Lap("scale_align");
  }

  // The hull prior is a closed mesh already; point priors are meshed here.
  r.mesh =
      prior_mesh.triangles_.empty() ? MeshFromPoints(r.prior, o.meshing) : std::move(prior_mesh);
  if (r.mesh.triangles_.empty())
    return Fail(r, DreamStatus::kMeshingFailed, "meshing produced no triangles");
  r.mesh.Transform(r.cam_from_obj.inverse().matrix());
  timer.Lap("meshing");
  {
    PointCloud seen = r.partial;
    seen.Transform(r.cam_from_obj.inverse().matrix());
    r.vertex_confidence = SeenConfidence(r.mesh, seen.points_, ConfidenceRadius(r.mesh));
    timer.Lap("confidence");
  }
  r.timings_ms["total"] =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace hippo
