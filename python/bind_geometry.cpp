// The geometry layer's options: SOR (Eq. 2), mask cleanup, OBBs, meshing.
#include "convert.h"
#include "hippo/geometry/cloud_ops.h"
#include "hippo/geometry/masks.h"
#include "hippo/geometry/mesher.h"

namespace hippo::py_bind {

void BindGeometry(py::module_& m) {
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
      .def_readwrite("outlier_min_m", &MaskCleanupOptions::outlier_min_m)
      .def_readwrite("connect_step_m", &MaskCleanupOptions::connect_step_m);
  py::enum_<ObbMethod>(m, "ObbMethod")
      .value("pca", ObbMethod::kPca)
      .value("min_volume", ObbMethod::kMinVolume);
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
}

}  // namespace hippo::py_bind
