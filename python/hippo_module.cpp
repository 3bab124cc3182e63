// The Python module `hippo`: a thin layer over the same C++ pipeline the CLI
// drives. Option structs are bound field by field (Python's config *is* the
// C++ struct); frames and meshes cross as numpy arrays, validated here with
// ValueErrors that name the argument; the GIL is released around heavy calls.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "hippo/dreamer/dreamer.h"
#include "hippo/eval/mesh_metrics.h"
#include "hippo/eval/pose_metrics.h"
#include "hippo/io/mesh_io.h"
#include "hippo/pipeline/pipeline.h"
#include "hippo/track/register.h"
#include "hippo/util/error.h"

namespace py = pybind11;
using namespace hippo;

namespace {

using Pose = Eigen::Isometry3d;
using F64 = py::array_t<double, py::array::c_style>;

[[noreturn]] void Bad(const std::string& arg, const std::string& what) {
  throw py::value_error(arg + ": " + what);
}

std::string Shape(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + ")";
}

std::string DtypeName(const py::dtype& d) {
  return py::str(static_cast<const py::handle&>(d)).cast<std::string>();
}

// Checks dtype, rank, trailing dimensions (-1 = any) and C contiguity.
void CheckArray(const py::array& a, const std::string& arg, const py::dtype& dtype,
                std::vector<py::ssize_t> dims) {
  if (!a.dtype().is(dtype))
    Bad(arg, "dtype must be " + DtypeName(dtype) + ", got " + DtypeName(a.dtype()));
  if (a.ndim() != py::ssize_t(dims.size()))
    Bad(arg, "must have " + std::to_string(dims.size()) + " dimensions, got shape " + Shape(a));
  for (size_t i = 0; i < dims.size(); ++i)
    if (dims[i] >= 0 && a.shape(i) != dims[i]) Bad(arg, "bad shape " + Shape(a));
  if (!(a.flags() & py::array::c_style))
    Bad(arg, "must be C-contiguous (use numpy.ascontiguousarray)");
}

Pose PoseFrom(const py::array& a, const std::string& arg) {
  CheckArray(a, arg, py::dtype::of<double>(), {4, 4});
  Eigen::Matrix4d m;
  const double* p = static_cast<const double*>(a.data());
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = p[r * 4 + c];
  if (!m.allFinite()) Bad(arg, "holds non-finite values");
  if (!m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-9))
    Bad(arg, "last row must be [0, 0, 0, 1]");
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || R.determinant() < 0)
    Bad(arg, "rotation part is not a rotation");
  Pose T = Pose::Identity();
  T.matrix() = m;
  return T;
}

F64 PoseTo(const Pose& T) {
  F64 out({4, 4});
  double* p = out.mutable_data();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) p[r * 4 + c] = T.matrix()(r, c);
  return out;
}

F64 Points(const std::vector<Eigen::Vector3d>& v) {
  F64 out({py::ssize_t(v.size()), py::ssize_t(3)});
  double* p = out.mutable_data();
  for (size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) p[3 * i + k] = v[i][k];
  return out;
}

std::vector<Eigen::Vector3d> PointsFrom(const py::array& a, const std::string& arg) {
  CheckArray(a, arg, py::dtype::of<double>(), {-1, 3});
  std::vector<Eigen::Vector3d> v(a.shape(0));
  const double* p = static_cast<const double*>(a.data());
  for (size_t i = 0; i < v.size(); ++i)
    v[i] = Eigen::Vector3d(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
  return v;
}

py::dict MeshDict(const Mesh& m) {
  py::array_t<int32_t> faces({py::ssize_t(m.triangles_.size()), py::ssize_t(3)});
  int32_t* f = faces.mutable_data();
  for (size_t i = 0; i < m.triangles_.size(); ++i)
    for (int k = 0; k < 3; ++k) f[3 * i + k] = m.triangles_[i][k];
  py::dict d;
  d["vertices"] = Points(m.vertices_);
  d["faces"] = faces;
  d["colors"] = Points(m.vertex_colors_);
  return d;
}

Mesh MeshFrom(const py::array& vertices, const py::array& faces, const py::object& colors) {
  Mesh m;
  m.vertices_ = PointsFrom(vertices, "vertices");
  CheckArray(faces, "faces", py::dtype::of<int32_t>(), {-1, 3});
  const int32_t* f = static_cast<const int32_t*>(faces.data());
  for (py::ssize_t i = 0; i < faces.shape(0); ++i) {
    Eigen::Vector3i t(f[3 * i], f[3 * i + 1], f[3 * i + 2]);
    if (t.minCoeff() < 0 || t.maxCoeff() >= int(m.vertices_.size()))
      Bad("faces", "index out of range at row " + std::to_string(i));
    m.triangles_.push_back(t);
  }
  if (!colors.is_none()) {
    m.vertex_colors_ = PointsFrom(colors.cast<py::array>(), "colors");
    if (m.vertex_colors_.size() != m.vertices_.size()) Bad("colors", "needs one row per vertex");
  }
  if (m.vertices_.empty() || m.triangles_.empty())
    Bad("vertices", "the mesh needs vertices and faces");
  m.ComputeVertexNormals();
  return m;
}

// Frames: color HxWx3 uint8; depth HxW float32 metres or uint16 counts with
// depth_scale (mm per count, BOP); K 3x3 float64.
RgbdFrame MakeFrame(const py::array& color, const py::array& depth, const py::array& K,
                    double depth_scale) {
  CheckArray(color, "color", py::dtype::of<uint8_t>(), {-1, -1, 3});
  const int h = int(color.shape(0)), w = int(color.shape(1));
  if (depth.ndim() != 2 || depth.shape(0) != h || depth.shape(1) != w)
    Bad("depth", "shape must be (" + std::to_string(h) + ", " + std::to_string(w) +
                     ") like color, got " + Shape(depth));
  CheckArray(K, "K", py::dtype::of<double>(), {3, 3});
  RgbdFrame f;
  const double* k = static_cast<const double*>(K.data());
  f.camera.width = w, f.camera.height = h;
  f.camera.fx = k[0], f.camera.fy = k[4], f.camera.cx = k[2], f.camera.cy = k[5];
  if (!(f.camera.fx > 0 && f.camera.fy > 0)) Bad("K", "focal lengths must be > 0");
  f.color = ColorImage(w, h, 3);
  std::memcpy(f.color.data.data(), color.data(), f.color.data.size());
  if (depth.dtype().is(py::dtype::of<float>())) {
    CheckArray(depth, "depth", py::dtype::of<float>(), {h, w});
    f.depth = DepthImage(w, h, 1);
    std::memcpy(f.depth.data.data(), depth.data(), f.depth.data.size() * sizeof(float));
    for (float z : f.depth.data)
      if (!std::isfinite(z) || z < 0)
        Bad("depth", "metres must be finite and >= 0 (0 = no measurement)");
  } else if (depth.dtype().is(py::dtype::of<uint16_t>())) {
    CheckArray(depth, "depth", py::dtype::of<uint16_t>(), {h, w});
    if (!(depth_scale > 0)) Bad("depth_scale", "must be > 0 for uint16 depth");
    Image<uint16_t> raw(w, h, 1);
    std::memcpy(raw.data.data(), depth.data(), raw.data.size() * sizeof(uint16_t));
    f.depth = DepthFromRaw(raw, depth_scale);
  } else {
    Bad("depth", "dtype must be float32 (metres) or uint16 (with depth_scale), got " +
                     DtypeName(depth.dtype()));
  }
  return f;
}

MaskImage MakeMask(const py::object& obj, const RgbdFrame& f, const std::string& arg = "mask") {
  py::array a = py::array::ensure(obj);
  if (!a) Bad(arg, "must be a numpy array");
  if (a.dtype().is(py::dtype::of<bool>())) a = a.attr("astype")("uint8");
  CheckArray(a, arg, py::dtype::of<uint8_t>(), {f.camera.height, f.camera.width});
  MaskImage m(f.camera.width, f.camera.height, 1);
  std::memcpy(m.data.data(), a.data(), m.data.size());
  return m;
}

py::array_t<uint8_t> ColorArray(const RgbdFrame& f) {
  py::array_t<uint8_t> a({f.camera.height, f.camera.width, 3});
  std::memcpy(a.mutable_data(), f.color.data.data(), f.color.data.size());
  return a;
}
py::array_t<float> DepthArray(const RgbdFrame& f) {
  py::array_t<float> a({f.camera.height, f.camera.width});
  std::memcpy(a.mutable_data(), f.depth.data.data(), f.depth.data.size() * sizeof(float));
  return a;
}

// The stateful pipeline with optional Python hooks.
class PyPipeline {
 public:
  explicit PyPipeline(const PipelineOptions& o)
      : options_(o), pipe_(std::make_unique<Pipeline>(o)) {}

  void set_segmenter(py::object fn) { segmenter_ = std::move(fn); }

  // Your own image-to-3D model: fn(color, depth, mask, K) -> (prior_points,
  // prior_colors or None, first_view_points), camera frame, any scale.
  void set_prior_model(py::object fn) {
    options_.dreamer.backend = "callback";
    py::object model = std::move(fn);
    options_.dreamer.prior_callback = [model](const RgbdFrame& f, const MaskImage& m) {
      py::gil_scoped_acquire gil;
      py::array_t<uint8_t> mask({f.camera.height, f.camera.width});
      std::memcpy(mask.mutable_data(), m.data.data(), m.data.size());
      F64 K({3, 3});
      double* k = K.mutable_data();
      const double vals[9] = {f.camera.fx, 0, f.camera.cx, 0, f.camera.fy, f.camera.cy, 0, 0, 1};
      std::copy(vals, vals + 9, k);
      py::tuple r = model(ColorArray(f), DepthArray(f), mask, K);
      if (r.size() != 3)
        throw InputError(
            "prior model: must return (prior_points, prior_colors, first_view_points)");
      ExternalPrior e;
      e.prior.points_ = PointsFrom(r[0].cast<py::array>(), "prior_points");
      if (!r[1].is_none()) e.prior.colors_ = PointsFrom(r[1].cast<py::array>(), "prior_colors");
      e.first_view.points_ = PointsFrom(r[2].cast<py::array>(), "first_view_points");
      return e;
    };
    pipe_ = std::make_unique<Pipeline>(options_);
  }

  py::object start(const RgbdFrame& frame, const py::object& mask) {
    const MaskImage m = Mask(frame, mask);
    if (m.empty()) Bad("mask", "start() needs a mask (or a segmenter set with set_segmenter)");
    {
      py::gil_scoped_release release;
      last_dream_ = pipe_->Start(frame, m);
    }
    if (!last_dream_.ok()) return py::none();
    return PoseTo(pipe_->first().cam_from_obj);
  }

  FrameResult track(const RgbdFrame& frame, const py::object& mask) {
    if (!pipe_->started())
      throw py::value_error("track(): call start() first (and check that it returned a pose)");
    const MaskImage m = Mask(frame, mask);
    py::gil_scoped_release release;
    return pipe_->Track(frame, m.empty() ? nullptr : &m);
  }

  py::object mesh() const {
    const auto m = pipe_->mesh();
    if (!m) return py::none();
    return MeshDict(*m);
  }

  Pipeline& pipeline() { return *pipe_; }
  const DreamerResult& last_dream() const { return last_dream_; }

 private:
  MaskImage Mask(const RgbdFrame& frame, const py::object& mask) {
    if (!mask.is_none()) return MakeMask(mask, frame);
    if (segmenter_.is_none()) return MaskImage();
    py::object r = segmenter_(ColorArray(frame), DepthArray(frame));
    if (r.is_none()) return MaskImage();
    return MakeMask(r, frame, "segmenter result");
  }

  PipelineOptions options_;
  std::unique_ptr<Pipeline> pipe_;
  py::object segmenter_ = py::none();
  DreamerResult last_dream_;
};

}  // namespace

PYBIND11_MODULE(hippo, m) {
  m.doc() =
      "hippo: model-free 6D object pose estimation and tracking (HIPPo), the C++ pipeline from "
      "Python";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);

  py::class_<Intrinsics>(m, "Intrinsics")
      .def(py::init<>())
      .def_readwrite("width", &Intrinsics::width)
      .def_readwrite("height", &Intrinsics::height)
      .def_readwrite("fx", &Intrinsics::fx)
      .def_readwrite("fy", &Intrinsics::fy)
      .def_readwrite("cx", &Intrinsics::cx)
      .def_readwrite("cy", &Intrinsics::cy);

  py::class_<RgbdFrame>(m, "Frame")
      .def_readonly("camera", &RgbdFrame::camera)
      .def_property_readonly("color", &ColorArray)
      .def_property_readonly("depth", &DepthArray);
  m.def("make_frame", &MakeFrame, py::arg("color"), py::arg("depth"), py::arg("K"),
        py::arg("depth_scale") = 1.0,
        "color HxWx3 uint8, depth HxW float32 [m] or uint16 (× depth_scale mm), K 3x3 float64");

  // ---- options, field by field ----
  py::enum_<SorMode>(m, "SorMode")
      .value("eq2", SorMode::kEq2)
      .value("mean_distance", SorMode::kMeanDistance);
  py::class_<SorOptions>(m, "SorOptions")
      .def(py::init<>())
      .def_readwrite("enabled", &SorOptions::enabled)
      .def_readwrite("mode", &SorOptions::mode)
      .def_readwrite("neighbours", &SorOptions::neighbours)
      .def_readwrite("k", &SorOptions::k)
      .def_readwrite("robust_sigma", &SorOptions::robust_sigma);
  py::class_<MaskCleanupOptions>(m, "MaskCleanupOptions")
      .def(py::init<>())
      .def_readwrite("erode_px", &MaskCleanupOptions::erode_px)
      .def_readwrite("outlier_mad", &MaskCleanupOptions::outlier_mad)
      .def_readwrite("outlier_min_m", &MaskCleanupOptions::outlier_min_m);
  py::enum_<PriorVariant>(m, "PriorVariant")
      .value("raw", PriorVariant::kRaw)
      .value("mirror_rect", PriorVariant::kMirrorRect)
      .value("mirror_auto", PriorVariant::kMirrorAuto)
      .value("hull", PriorVariant::kHull);
  py::enum_<AxisMethod>(m, "AxisMethod")
      .value("contour", AxisMethod::kContour)
      .value("fit", AxisMethod::kFit)
      .value("best", AxisMethod::kBest);
  py::class_<ShapePriorOptions>(m, "ShapePriorOptions")
      .def(py::init<>())
      .def_readwrite("axis", &ShapePriorOptions::axis)
      .def_readwrite("variant", &ShapePriorOptions::variant)
      .def_readwrite("hull_resolution", &ShapePriorOptions::hull_resolution)
      .def_readwrite("min_depth_ratio", &ShapePriorOptions::min_depth_ratio)
      .def_readwrite("axis_push_ratio", &ShapePriorOptions::axis_push_ratio)
      .def_readwrite("free_space_tol_m", &ShapePriorOptions::free_space_tol_m)
      .def_readwrite("bottom_spacing_m", &ShapePriorOptions::bottom_spacing_m)
      .def_readwrite("normal_neighbours", &ShapePriorOptions::normal_neighbours)
      .def_readwrite("base_gap_m", &ShapePriorOptions::base_gap_m);
  py::class_<ExternalPriorOptions>(m, "ExternalPriorOptions")
      .def(py::init<>())
      .def_readwrite("command", &ExternalPriorOptions::command)
      .def_readwrite("timeout_s", &ExternalPriorOptions::timeout_s)
      .def_readwrite("job_dir", &ExternalPriorOptions::job_dir)
      .def_readwrite("keep_job", &ExternalPriorOptions::keep_job);
  py::enum_<AlignMethod>(m, "AlignMethod")
      .value("obb_icp", AlignMethod::kObbIcp)
      .value("similarity", AlignMethod::kSimilarity);
  py::enum_<ObbMethod>(m, "ObbMethod")
      .value("pca", ObbMethod::kPca)
      .value("min_volume", ObbMethod::kMinVolume);
  py::class_<ScaleOptions>(m, "ScaleOptions")
      .def(py::init<>())
      .def_readwrite("method", &ScaleOptions::method)
      .def_readwrite("obb", &ScaleOptions::obb)
      .def_readwrite("icp_max_dist_m", &ScaleOptions::icp_max_dist_m);
  py::enum_<MeshMethod>(m, "MeshMethod")
      .value("sdf", MeshMethod::kSdf)
      .value("poisson", MeshMethod::kPoisson);
  py::class_<MeshingOptions>(m, "MeshingOptions")
      .def(py::init<>())
      .def_readwrite("method", &MeshingOptions::method)
      .def_readwrite("resolution", &MeshingOptions::resolution)
      .def_readwrite("poisson_depth", &MeshingOptions::poisson_depth)
      .def_readwrite("largest_component", &MeshingOptions::largest_component)
      .def_readwrite("weak_band", &MeshingOptions::weak_band)
      .def_readwrite("weak_weight", &MeshingOptions::weak_weight);
  py::class_<DreamerOptions>(m, "DreamerOptions")
      .def(py::init<>())
      .def_readwrite("backend", &DreamerOptions::backend)
      .def_readwrite("cleanup", &DreamerOptions::cleanup)
      .def_readwrite("sor", &DreamerOptions::sor)
      .def_readwrite("prior", &DreamerOptions::prior)
      .def_readwrite("external", &DreamerOptions::external)
      .def_readwrite("scale", &DreamerOptions::scale)
      .def_readwrite("meshing", &DreamerOptions::meshing)
      .def_readwrite("min_points", &DreamerOptions::min_points)
      .def("check", &DreamerOptions::Check);
  py::class_<CropOptions>(m, "CropOptions")
      .def(py::init<>())
      .def_readwrite("size", &CropOptions::size)
      .def_readwrite("pad", &CropOptions::pad);
  py::class_<RefineOptions>(m, "RefineOptions")
      .def(py::init<>())
      .def_readwrite("iterations", &RefineOptions::iterations)
      .def_readwrite("crop", &RefineOptions::crop)
      .def_readwrite("coarse_to_fine", &RefineOptions::coarse_to_fine)
      .def_readwrite("max_rotation_step_deg", &RefineOptions::max_rotation_step_deg)
      .def_readwrite("gate_m", &RefineOptions::gate_m)
      .def_readwrite("search_px", &RefineOptions::search_px)
      .def_readwrite("normal_cos", &RefineOptions::normal_cos)
      .def_readwrite("huber_m", &RefineOptions::huber_m)
      .def_readwrite("use_color", &RefineOptions::use_color)
      .def_readwrite("color_weight", &RefineOptions::color_weight)
      .def_readwrite("inlier_m", &RefineOptions::inlier_m)
      .def_readwrite("silhouette_weight", &RefineOptions::silhouette_weight)
      .def_readwrite("silhouette_rotation_last", &RefineOptions::silhouette_rotation_last)
      .def_readwrite("coarse_crop_max", &RefineOptions::coarse_crop_max)
      .def_readwrite("coarse_triangles", &RefineOptions::coarse_triangles)
      .def_readwrite("texture_max_px", &RefineOptions::texture_max_px)
      .def("check", &RefineOptions::Check);
  py::class_<RegisterOptions>(m, "RegisterOptions")
      .def(py::init<>())
      .def_readwrite("icosphere_subdivisions", &RegisterOptions::icosphere_subdivisions)
      .def_readwrite("inplane", &RegisterOptions::inplane)
      .def_readwrite("coarse_crop", &RegisterOptions::coarse_crop)
      .def_readwrite("coarse_iterations", &RegisterOptions::coarse_iterations)
      .def_readwrite("keep", &RegisterOptions::keep)
      .def_readwrite("fine_iterations", &RegisterOptions::fine_iterations)
      .def_readwrite("silhouette_rotation_last", &RegisterOptions::silhouette_rotation_last);
  py::class_<TrackerOptions>(m, "TrackerOptions")
      .def(py::init<>())
      .def_readwrite("refine", &TrackerOptions::refine)
      .def_readwrite("lost_score", &TrackerOptions::lost_score)
      .def_readwrite("recover_score", &TrackerOptions::recover_score)
      .def_readwrite("bad_frames_to_lose", &TrackerOptions::bad_frames_to_lose)
      .def_readwrite("reregister_when_lost", &TrackerOptions::reregister_when_lost)
      .def_readwrite("velocity_gain", &TrackerOptions::velocity_gain)
      .def_readwrite("reg", &TrackerOptions::reg);
  py::class_<ViewpointOptions>(m, "ViewpointOptions")
      .def(py::init<>())
      .def_readwrite("count", &ViewpointOptions::count)
      .def_readwrite("tolerance_deg", &ViewpointOptions::tolerance_deg);
  py::enum_<ReplaceMode>(m, "ReplaceMode")
      .value("nearest", ReplaceMode::kNearest)
      .value("carve", ReplaceMode::kCarve);
  py::class_<UpdateOptions>(m, "UpdateOptions")
      .def(py::init<>())
      .def_readwrite("mode", &UpdateOptions::mode)
      .def_readwrite("max_points", &UpdateOptions::max_points)
      .def_readwrite("stride", &UpdateOptions::stride)
      .def_readwrite("cleanup", &UpdateOptions::cleanup)
      .def_readwrite("sor", &UpdateOptions::sor)
      .def_readwrite("normal_neighbours", &UpdateOptions::normal_neighbours)
      .def_readwrite("replace_radius_m", &UpdateOptions::replace_radius_m)
      .def_readwrite("free_space", &UpdateOptions::free_space)
      .def_readwrite("free_space_tol_m", &UpdateOptions::free_space_tol_m)
      .def_readwrite("carve_support_m", &UpdateOptions::carve_support_m)
      .def_readwrite("meshing", &UpdateOptions::meshing);
  py::class_<PipelineOptions>(m, "PipelineOptions")
      .def(py::init<>())
      .def_readwrite("dreamer", &PipelineOptions::dreamer)
      .def_readwrite("tracker", &PipelineOptions::tracker)
      .def_readwrite("viewpoints", &PipelineOptions::viewpoints)
      .def_readwrite("update", &PipelineOptions::update)
      .def_readwrite("updates", &PipelineOptions::updates)
      .def_readwrite("swap_after_frames", &PipelineOptions::swap_after_frames)
      .def("check", &PipelineOptions::Check)
      .def("to_json", [](const PipelineOptions& o) { return o.ToJson().dump(); });

  // ---- results ----
  py::enum_<TrackStatus>(m, "TrackStatus")
      .value("tracking", TrackStatus::kTracking)
      .value("uncertain", TrackStatus::kUncertain)
      .value("lost", TrackStatus::kLost);
  py::class_<FitScore>(m, "FitScore")
      .def_readonly("rendered_px", &FitScore::rendered_px)
      .def_readonly("depth_inlier", &FitScore::depth_inlier)
      .def_readonly("color_ncc", &FitScore::color_ncc)
      .def_readonly("mask_iou", &FitScore::mask_iou)
      .def_readonly("score", &FitScore::score);
  py::class_<FrameResult>(m, "FrameResult")
      .def_readonly("frame_index", &FrameResult::frame_index)
      .def_property_readonly("cam_from_obj",
                             [](const FrameResult& r) { return PoseTo(r.cam_from_obj); })
      .def_readonly("score", &FrameResult::score)
      .def_readonly("status", &FrameResult::status)
      .def_readonly("fit", &FrameResult::fit)
      .def_readonly("keyframe", &FrameResult::keyframe)
      .def_readonly("viewpoint", &FrameResult::viewpoint)
      .def_readonly("mesh_version", &FrameResult::mesh_version)
      .def_readonly("track_ms", &FrameResult::track_ms)
      .def_readonly("wait_ms", &FrameResult::wait_ms);
  py::enum_<DreamStatus>(m, "DreamStatus")
      .value("ok", DreamStatus::kOk)
      .value("empty_mask", DreamStatus::kEmptyMask)
      .value("no_depth", DreamStatus::kNoDepth)
      .value("too_few_points", DreamStatus::kTooFewPoints)
      .value("prior_failed", DreamStatus::kPriorFailed)
      .value("meshing_failed", DreamStatus::kMeshingFailed);
  py::class_<DreamerResult>(m, "DreamerResult")
      .def_readonly("status", &DreamerResult::status)
      .def_readonly("message", &DreamerResult::message)
      .def_readonly("warnings", &DreamerResult::warnings)
      .def_readonly("scale", &DreamerResult::scale)
      .def_readonly("hull_back", &DreamerResult::hull_back)
      .def_readonly("axis_push_m", &DreamerResult::axis_push_m)
      .def_readonly("timings_ms", &DreamerResult::timings_ms)
      .def_property_readonly("ok", &DreamerResult::ok)
      .def_property_readonly("cam_from_obj",
                             [](const DreamerResult& r) { return PoseTo(r.cam_from_obj); })
      .def_property_readonly("mesh", [](const DreamerResult& r) { return MeshDict(r.mesh); });
  py::class_<RefineResult>(m, "RefineResult")
      .def_readonly("valid", &RefineResult::valid)
      .def_readonly("status", &RefineResult::status)
      .def_property_readonly("cam_from_obj",
                             [](const RefineResult& r) { return PoseTo(r.cam_from_obj); })
      .def_readonly("fit", &RefineResult::fit)
      .def_readonly("iterations", &RefineResult::iterations);
  py::class_<RegisterResult>(m, "RegisterResult")
      .def_readonly("valid", &RegisterResult::valid)
      .def_readonly("status", &RegisterResult::status)
      .def_property_readonly("cam_from_obj",
                             [](const RegisterResult& r) { return PoseTo(r.cam_from_obj); })
      .def_readonly("fit", &RegisterResult::fit)
      .def_readonly("hypotheses", &RegisterResult::hypotheses);
  py::class_<MeshVersion>(m, "MeshVersion")
      .def_readonly("version", &MeshVersion::version)
      .def_readonly("newest_keyframe", &MeshVersion::newest_keyframe)
      .def_readonly("keyframes", &MeshVersion::keyframes)
      .def_readonly("started_frame", &MeshVersion::started_frame)
      .def_readonly("swapped_frame", &MeshVersion::swapped_frame)
      .def_property_readonly("timings_ms", [](const MeshVersion& v) { return v.stats.timings_ms; })
      .def_property_readonly("mesh", [](const MeshVersion& v) { return MeshDict(*v.mesh); });

  // ---- the stateful pipeline ----
  py::class_<PyPipeline>(m, "Pipeline")
      .def(py::init<const PipelineOptions&>(), py::arg("options") = PipelineOptions())
      .def("start", &PyPipeline::start, py::arg("frame"), py::arg("mask") = py::none(),
           "dreamer on this frame, then the first pose: 4x4 cam_from_obj, or None when the dream "
           "failed "
           "(see last_dream.status / .message)")
      .def("track", &PyPipeline::track, py::arg("frame"), py::arg("mask") = py::none())
      .def("finish",
           [](PyPipeline& p) {
             py::gil_scoped_release r;
             p.pipeline().Finish();
           })
      .def("mesh", &PyPipeline::mesh,
           "current mesh: dict(vertices Nx3, faces Mx3 int32, colors Nx3), object frame, metres")
      .def("set_segmenter", &PyPipeline::set_segmenter,
           "fn(color, depth) -> HxW uint8/bool mask or None")
      .def("set_prior_model", &PyPipeline::set_prior_model,
           "fn(color, depth, mask, K) -> (prior_points Nx3, prior_colors Nx3 or None, "
           "first_view_points Mx3)")
      .def_property_readonly("last_dream", &PyPipeline::last_dream)
      .def_property_readonly("started", [](PyPipeline& p) { return p.pipeline().started(); })
      .def_property_readonly("versions", [](PyPipeline& p) { return p.pipeline().versions(); });

  // A refiner built once per mesh (the build decimates the mesh and prepares
  // its renderers: 0.2-0.35 s on a 31k-face YCB-V model), then used for
  // every frame. The `refine` / `register` functions below build one per call.
  py::class_<Refiner, std::shared_ptr<Refiner>>(m, "Refiner")
      .def(py::init([](const py::array& v, const py::array& faces, const py::object& colors,
                       const RefineOptions& o) {
             const Mesh mesh = MeshFrom(v, faces, colors);
             py::gil_scoped_release r;
             return std::make_shared<Refiner>(mesh, o);
           }),
           py::arg("vertices"), py::arg("faces"), py::arg("colors") = py::none(),
           py::arg("options") = RefineOptions())
      .def(
          "refine",
          [](const Refiner& self, const RgbdFrame& f, const py::array& pose,
             const py::object& mask) {
            const Pose T = PoseFrom(pose, "cam_from_obj");
            MaskImage mk;
            if (!mask.is_none()) mk = MakeMask(mask, f);
            py::gil_scoped_release r;
            return self.Refine(f, T, mk.empty() ? nullptr : &mk);
          },
          py::arg("frame"), py::arg("cam_from_obj"), py::arg("mask") = py::none())
      .def(
          "register",
          [](const Refiner& self, const RgbdFrame& f, const py::object& mask,
             const RegisterOptions& o) {
            const MaskImage mk = MakeMask(mask, f);
            py::gil_scoped_release r;
            return Register(self, f, mk, o);
          },
          py::arg("frame"), py::arg("mask"), py::arg("options") = RegisterOptions())
      .def_property_readonly("radius", &Refiner::radius);

  // ---- stage functions ----
  m.def(
      "read_mesh", [](const std::string& path) { return MeshDict(ReadMesh(path)); },
      py::arg("path"), "PLY (mm) or OBJ (m) -> dict(vertices [m], faces, colors)");
  m.def(
      "dream",
      [](const RgbdFrame& f, const py::object& mask, const DreamerOptions& o) {
        const MaskImage mk = MakeMask(mask, f);
        py::gil_scoped_release r;
        return Dream(f, mk, o);
      },
      py::arg("frame"), py::arg("mask"), py::arg("options") = DreamerOptions());
  m.def(
      "refine",
      [](const py::array& v, const py::array& faces, const py::object& colors, const RgbdFrame& f,
         const py::array& pose, const py::object& mask, const RefineOptions& o) {
        const Mesh mesh = MeshFrom(v, faces, colors);
        const Pose T = PoseFrom(pose, "cam_from_obj");
        MaskImage mk;
        if (!mask.is_none()) mk = MakeMask(mask, f);
        py::gil_scoped_release r;
        const Refiner refiner(mesh, o);
        return refiner.Refine(f, T, mk.empty() ? nullptr : &mk);
      },
      py::arg("vertices"), py::arg("faces"), py::arg("colors"), py::arg("frame"),
      py::arg("cam_from_obj"), py::arg("mask") = py::none(), py::arg("options") = RefineOptions());
  m.def(
      "register",
      [](const py::array& v, const py::array& faces, const py::object& colors, const RgbdFrame& f,
         const py::object& mask, const RegisterOptions& o) {
        const Mesh mesh = MeshFrom(v, faces, colors);
        const MaskImage mk = MakeMask(mask, f);
        py::gil_scoped_release r;
        const Refiner refiner(mesh, RefineOptions());
        return Register(refiner, f, mk, o);
      },
      py::arg("vertices"), py::arg("faces"), py::arg("colors"), py::arg("frame"), py::arg("mask"),
      py::arg("options") = RegisterOptions());
  m.def(
      "add",
      [](const py::array& pts, const py::array& est, const py::array& gt) {
        return PoseErrorModel(PointsFrom(pts, "model_points"))
            .Add(PoseFrom(est, "est"), PoseFrom(gt, "gt"));
      },
      py::arg("model_points"), py::arg("est"), py::arg("gt"), "ADD [m] (DESIGN.md §4)");
  m.def(
      "adds",
      [](const py::array& pts, const py::array& est, const py::array& gt) {
        return PoseErrorModel(PointsFrom(pts, "model_points"))
            .Adds(PoseFrom(est, "est"), PoseFrom(gt, "gt"));
      },
      py::arg("model_points"), py::arg("est"), py::arg("gt"), "ADD-S [m] (DESIGN.md §4)");
  m.def("voc_auc", &VocAuc, py::arg("errors"), py::arg("n_frames"), py::arg("max_threshold") = 0.1,
        "VOCap AUC x100 (DESIGN.md §4)");
  m.def(
      "chamfer_x1e3",
      [](const py::array& pv, const py::array& pf, const py::array& gv, const py::array& gf) {
        const Mesh pred = MeshFrom(pv, pf, py::none()), gt = MeshFrom(gv, gf, py::none());
        py::gil_scoped_release r;
        return CompareMeshes(pred, gt).chamfer_x1e3;
      },
      py::arg("pred_vertices"), py::arg("pred_faces"), py::arg("gt_vertices"), py::arg("gt_faces"),
      "Chamfer x10^3 of two meshes in the same frame (DESIGN.md §4)");
}
