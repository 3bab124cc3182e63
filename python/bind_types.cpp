// Types and I/O: intrinsics, frames, meshes from files.
#include "convert.h"
#include "hippo/io/mesh_io.h"

namespace hippo::py_bind {

void BindTypes(py::module_& m) {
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
  m.def(
      "read_mesh", [](const std::string& path) { return MeshDict(ReadMesh(path)); },
      py::arg("path"), "PLY (mm) or OBJ (m) -> dict(vertices [m], faces, colors)");
}

}  // namespace hippo::py_bind
