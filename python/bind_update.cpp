// The mesh update (paper §III-C): viewpoint sphere and update options.
#include "convert.h"
#include "hippo/update/mesh_update.h"
#include "hippo/update/viewpoint_sphere.h"

namespace hippo::py_bind {

void BindUpdate(py::module_& m) {
  py::class_<ViewpointOptions>(m, "ViewpointOptions")
      .def(py::init<>())
      .def_readwrite("count", &ViewpointOptions::count)
      .def_readwrite("tolerance_deg", &ViewpointOptions::tolerance_deg);
  py::enum_<ReplaceMode>(m, "ReplaceMode")
      .value("nearest", ReplaceMode::kNearest)
      .value("carve", ReplaceMode::kCarve)
      .value("fuse", ReplaceMode::kFuse);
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
      .def_readwrite("far_carve_views", &UpdateOptions::far_carve_views)
      .def_readwrite("fuse_prior_weight", &UpdateOptions::fuse_prior_weight)
      .def_readwrite("outside_margin_px", &UpdateOptions::outside_margin_px)
      .def_readwrite("fuse_min_piece", &UpdateOptions::fuse_min_piece)
      .def_readwrite("fuse_piece_support", &UpdateOptions::fuse_piece_support)
      .def_readwrite("meshing", &UpdateOptions::meshing);
  py::enum_<UpdateStatus>(m, "UpdateStatus")
      .value("not_run", UpdateStatus::kNotRun)
      .value("ok", UpdateStatus::kOk)
      .value("no_measured_points", UpdateStatus::kNoMeasuredPoints)
      .value("meshing_failed", UpdateStatus::kMeshingFailed);
}

}  // namespace hippo::py_bind
