// The whole system (paper Fig. 2) as one stateful object, with Python hooks
// for a segmenter and an image-to-3D model; the GIL is released around the
// heavy calls.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <cstring>

#include "convert.h"
#include "hippo/pipeline/pipeline.h"
#include "hippo/util/error.h"

namespace hippo::py_bind {

namespace {

// The stateful pipeline with optional Python hooks.
class PyPipeline {
 public:
  explicit PyPipeline(const PipelineOptions& o)
      : options_(o), pipe_(std::make_unique<Pipeline>(o)) {}

  void set_segmenter(py::object fn) { segmenter_ = std::move(fn); }

  // Your own image-to-3D model: fn(color, depth, mask, K) -> (prior_points,
  // prior_colors or None, first_view_points), camera frame, any scale.
  void set_prior_model(py::object fn) {
    options_.dreamer.backend = PriorBackend::kCallback;
    py::object model = std::move(fn);
    options_.dreamer.prior_callback = [model](const RgbdFrame& f, const MaskImage& m) {
      py::gil_scoped_acquire gil;
      const py::array_t<uint8_t> mask = MaskArray(m);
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

void BindPipeline(py::module_& m) {
  py::class_<ColorFusionOptions>(m, "ColorFusionOptions")
      .def(py::init<>())
      .def_readwrite("enabled", &ColorFusionOptions::enabled)
      .def_readwrite("every_frames", &ColorFusionOptions::every_frames)
      .def_readwrite("depth_tol_m", &ColorFusionOptions::depth_tol_m)
      .def_readwrite("min_cos", &ColorFusionOptions::min_cos)
      .def_readwrite("max_weight", &ColorFusionOptions::max_weight)
      .def_readwrite("refresh_fused", &ColorFusionOptions::refresh_fused)
      .def("check", &ColorFusionOptions::Check);
  py::class_<PipelineOptions>(m, "PipelineOptions")
      .def(py::init<>())
      .def_readwrite("dreamer", &PipelineOptions::dreamer)
      .def_readwrite("tracker", &PipelineOptions::tracker)
      .def_readwrite("viewpoints", &PipelineOptions::viewpoints)
      .def_readwrite("update", &PipelineOptions::update)
      .def_readwrite("updates", &PipelineOptions::updates)
      .def_readwrite("swap_after_frames", &PipelineOptions::swap_after_frames)
      .def_readwrite("update_threads", &PipelineOptions::update_threads)
      .def_readwrite("fusion", &PipelineOptions::fusion)
      .def_readwrite("new_surface_share", &PipelineOptions::new_surface_share)
      .def_readwrite("new_surface_gap", &PipelineOptions::new_surface_gap)
      .def("check", &PipelineOptions::Check)
      .def("to_json", [](const PipelineOptions& o) { return o.ToJson().dump(); });

  py::class_<FrameResult>(m, "FrameResult")
      .def_readonly("frame_index", &FrameResult::frame_index)
      .def_property_readonly("cam_from_obj",
                             [](const FrameResult& r) { return PoseTo(r.cam_from_obj); })
      .def_readonly("score", &FrameResult::score)
      .def_readonly("status", &FrameResult::status)
      .def_readonly("message", &FrameResult::message)
      .def_readonly("fit", &FrameResult::fit)
      .def_readonly("keyframe", &FrameResult::keyframe)
      .def_readonly("viewpoint", &FrameResult::viewpoint)
      .def_readonly("mesh_version", &FrameResult::mesh_version)
      .def_readonly("track_ms", &FrameResult::track_ms)
      .def_readonly("threads", &FrameResult::threads)
      .def_readonly("wait_ms", &FrameResult::wait_ms)
      .def_readonly("fuse_ms", &FrameResult::fuse_ms)
      .def_readonly("new_surface_share", &FrameResult::new_surface_share)
      .def_readonly("color_residual", &FrameResult::color_residual)
      .def_readonly("surface_keyframe", &FrameResult::surface_keyframe)
      .def_readonly("ambiguous", &FrameResult::ambiguous)
      .def_readonly("spin_checked", &FrameResult::spin_checked)
      .def_readonly("spin_turn_deg", &FrameResult::spin_turn_deg);
  py::class_<MeshVersion>(m, "MeshVersion")
      .def_readonly("version", &MeshVersion::version)
      .def_readonly("newest_keyframe", &MeshVersion::newest_keyframe)
      .def_readonly("keyframes", &MeshVersion::keyframes)
      .def_readonly("started_frame", &MeshVersion::started_frame)
      .def_readonly("swapped_frame", &MeshVersion::swapped_frame)
      .def_property_readonly("timings_ms", [](const MeshVersion& v) { return v.stats.timings_ms; })
      .def_property_readonly("mesh", [](const MeshVersion& v) { return MeshDict(*v.mesh); });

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
}

}  // namespace hippo::py_bind
