// The dreamer (paper §III-A): its options (every HullOptions field too),
// result and the dream() call.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "convert.h"
#include "hippo/dreamer/dreamer.h"

namespace hippo::py_bind {

void BindDreamer(py::module_& m) {
  py::enum_<PriorVariant>(m, "PriorVariant")
      .value("raw", PriorVariant::kRaw)
      .value("mirror_rect", PriorVariant::kMirrorRect)
      .value("mirror_auto", PriorVariant::kMirrorAuto)
      .value("hull", PriorVariant::kHull);
  py::enum_<AxisMethod>(m, "AxisMethod")
      .value("contour", AxisMethod::kContour)
      .value("fit", AxisMethod::kFit)
      .value("best", AxisMethod::kBest);
  py::enum_<HullBack>(m, "HullBack")
      .value("auto", HullBack::kAuto)
      .value("half_turn", HullBack::kHalfTurn)
      .value("mirror", HullBack::kMirror)
      .value("inversion", HullBack::kInversion)
      .value("lying", HullBack::kLying)
      .value("columns", HullBack::kColumns)
      .value("tube", HullBack::kTube);
  py::class_<HullOptions>(m, "HullOptions")
      .def(py::init<>())
      .def_readwrite("resolution", &HullOptions::resolution)
      .def_readwrite("silhouette_dilate_px", &HullOptions::silhouette_dilate_px)
      .def_readwrite("depth_tol_m", &HullOptions::depth_tol_m)
      .def_readwrite("rim_extrapolate_px", &HullOptions::rim_extrapolate_px)
      .def_readwrite("rim_max_step_m", &HullOptions::rim_max_step_m)
      .def_readwrite("mirror_tol_m", &HullOptions::mirror_tol_m)
      .def_readwrite("filled_bound_spread_m", &HullOptions::filled_bound_spread_m)
      .def_readwrite("occlusion_aware", &HullOptions::occlusion_aware)
      .def_readwrite("occluder_gap_m", &HullOptions::occluder_gap_m)
      .def_readwrite("min_component_fraction", &HullOptions::min_component_fraction)
      .def_readwrite("max_out_of_round", &HullOptions::max_out_of_round)
      .def_readwrite("back", &HullOptions::back)
      .def_readwrite("min_columns_kept", &HullOptions::min_columns_kept)
      .def_readwrite("axis_push_step_m", &HullOptions::axis_push_step_m)
      .def_readwrite("axis_push_trigger", &HullOptions::axis_push_trigger)
      .def_readwrite("axis_push_target", &HullOptions::axis_push_target)
      .def_readwrite("axis_push_max_outside", &HullOptions::axis_push_max_outside)
      .def_readwrite("mirror_if_better", &HullOptions::mirror_if_better)
      .def_readwrite("lying_if_better", &HullOptions::lying_if_better)
      .def_readwrite("lying_min_aspect", &HullOptions::lying_min_aspect)
      .def_readwrite("lying_min_height", &HullOptions::lying_min_height)
      .def_readwrite("lying_max_axis_cos", &HullOptions::lying_max_axis_cos)
      .def_readwrite("lying_tie_aspect", &HullOptions::lying_tie_aspect)
      .def_readwrite("lying_flat_top_upright", &HullOptions::lying_flat_top_upright)
      .def_readwrite("lying_round_tol", &HullOptions::lying_round_tol)
      .def_readwrite("lying_round_rest", &HullOptions::lying_round_rest)
      .def_readwrite("tube_if_wrong", &HullOptions::tube_if_wrong)
      .def_readwrite("invert_boxes", &HullOptions::invert_boxes)
      .def_readwrite("invert_slack", &HullOptions::invert_slack)
      .def_readwrite("axis_push_ratio", &HullOptions::axis_push_ratio)
      .def("check", &HullOptions::Check);
  py::class_<ShapePriorOptions>(m, "ShapePriorOptions")
      .def(py::init<>())
      .def_readwrite("axis", &ShapePriorOptions::axis)
      .def_readwrite("variant", &ShapePriorOptions::variant)
      .def_readwrite("min_depth_ratio", &ShapePriorOptions::min_depth_ratio)
      .def_readwrite("circle_width_tol", &ShapePriorOptions::circle_width_tol)
      .def_readwrite("circle_rim_slack_m", &ShapePriorOptions::circle_rim_slack_m)
      .def_readwrite("top_span_share", &ShapePriorOptions::top_span_share)
      .def_readwrite("top_normal_cos", &ShapePriorOptions::top_normal_cos)
      .def_readwrite("top_flat_tol_m", &ShapePriorOptions::top_flat_tol_m)
      .def_readwrite("free_space_tol_m", &ShapePriorOptions::free_space_tol_m)
      .def_readwrite("bottom_spacing_m", &ShapePriorOptions::bottom_spacing_m)
      .def_readwrite("normal_neighbours", &ShapePriorOptions::normal_neighbours)
      .def_readwrite("base_gap_m", &ShapePriorOptions::base_gap_m)
      .def_readwrite("hull", &ShapePriorOptions::hull);
  py::class_<ExternalPriorOptions>(m, "ExternalPriorOptions")
      .def(py::init<>())
      .def_readwrite("command", &ExternalPriorOptions::command)
      .def_readwrite("timeout_s", &ExternalPriorOptions::timeout_s)
      .def_readwrite("job_dir", &ExternalPriorOptions::job_dir)
      .def_readwrite("keep_job", &ExternalPriorOptions::keep_job);
  py::enum_<AlignMethod>(m, "AlignMethod")
      .value("obb_icp", AlignMethod::kObbIcp)
      .value("similarity", AlignMethod::kSimilarity);
  py::class_<ScaleOptions>(m, "ScaleOptions")
      .def(py::init<>())
      .def_readwrite("method", &ScaleOptions::method)
      .def_readwrite("obb", &ScaleOptions::obb)
      .def_readwrite("trim", &ScaleOptions::trim)
      .def_readwrite("icp_max_dist_m", &ScaleOptions::icp_max_dist_m)
      .def_readwrite("icp_iterations", &ScaleOptions::icp_iterations);
  py::enum_<PriorBackend>(m, "PriorBackend")
      .value("builtin", PriorBackend::kBuiltin)
      .value("external", PriorBackend::kExternal)
      .value("callback", PriorBackend::kCallback);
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
      .def("check", &DreamerOptions::Check)
      .def("to_json", [](const DreamerOptions& o) { return o.ToJson().dump(); })
      .def(
          "patched",
          [](const DreamerOptions& o, const std::string& json_patch) {
            const nlohmann::json j = nlohmann::json::parse(json_patch, nullptr, false);
            if (j.is_discarded()) Bad("json_patch", "is not valid JSON");
            return o.Patched(j, "json_patch");
          },
          py::arg("json_patch"), "a copy with the keys of a JSON patch of to_json() replaced");

  py::enum_<DreamStatus>(m, "DreamStatus")
      .value("ok", DreamStatus::kOk)
      .value("empty_mask", DreamStatus::kEmptyMask)
      .value("no_depth", DreamStatus::kNoDepth)
      .value("too_few_points", DreamStatus::kTooFewPoints)
      .value("prior_failed", DreamStatus::kPriorFailed)
      .value("meshing_failed", DreamStatus::kMeshingFailed);
  py::enum_<BuiltBack>(m, "BuiltBack")
      .value("none", BuiltBack::kNone)
      .value("half_turn", BuiltBack::kHalfTurn)
      .value("mirror", BuiltBack::kMirror)
      .value("inversion", BuiltBack::kInversion)
      .value("revolution", BuiltBack::kRevolution)
      .value("lying", BuiltBack::kLying)
      .value("lying_revolution", BuiltBack::kLyingRevolution)
      .value("columns", BuiltBack::kColumns)
      .value("tube", BuiltBack::kTube);
  py::enum_<Footprint>(m, "Footprint")
      .value("none", Footprint::kNone)
      .value("contour", Footprint::kContour)
      .value("rect", Footprint::kRect)
      .value("circle", Footprint::kCircle);
  py::class_<DreamerResult>(m, "DreamerResult")
      .def_readonly("status", &DreamerResult::status)
      .def_readonly("message", &DreamerResult::message)
      .def_readonly("warnings", &DreamerResult::warnings)
      .def_readonly("scale", &DreamerResult::scale)
      .def_readonly("hull_back", &DreamerResult::hull_back)
      .def_readonly("footprint", &DreamerResult::footprint)
      .def_readonly("axis_push_m", &DreamerResult::axis_push_m)
      .def_readonly("depth_assumed", &DreamerResult::depth_assumed)
      .def_readonly("depth_from_top", &DreamerResult::depth_from_top)
      .def_readonly("flat_top", &DreamerResult::flat_top)
      .def_readonly("raised_base", &DreamerResult::raised_base)
      .def_readonly("back_contradicted", &DreamerResult::back_contradicted)
      .def_readonly("timings_ms", &DreamerResult::timings_ms)
      .def_property_readonly("ok", &DreamerResult::ok)
      .def_property_readonly("cam_from_obj",
                             [](const DreamerResult& r) { return PoseTo(r.cam_from_obj); })
      .def_property_readonly("mesh", [](const DreamerResult& r) { return MeshDict(r.mesh); });

  m.def(
      "dream",
      [](const RgbdFrame& f, const py::object& mask, const DreamerOptions& o) {
        const MaskImage mk = MakeMask(mask, f);
        py::gil_scoped_release r;
        return Dream(f, mk, o);
      },
      py::arg("frame"), py::arg("mask"), py::arg("options") = DreamerOptions());
}

}  // namespace hippo::py_bind
