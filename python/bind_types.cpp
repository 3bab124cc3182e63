// Types and I/O: intrinsics, frames, meshes from files.

#include <pybind11/stl.h>

#include "convert.h"
#include "hippo/io/mesh_io.h"
#include "hippo/io/scene.h"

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
  py::class_<SceneOptions>(m, "SceneOptions")
      .def(py::init<>())
      .def_readwrite("camera_file", &SceneOptions::camera_file)
      .def_readwrite("tum_max_dt_s", &SceneOptions::tum_max_dt_s);
  // Frames one by one from a folder in any layout hippo reads (BOP,
  // FoundationPose, TUM): what examples/live_camera.py feeds a Pipeline.
  py::class_<Scene>(m, "Scene")
      .def(py::init([](const std::string& dir, const SceneOptions& o) { return Scene::Open(dir, o); }),
           py::arg("dir"), py::arg("options") = SceneOptions())
      .def_property_readonly("layout", [](const Scene& s) { return std::string(ToString(s.layout())); })
      .def("image_ids", &Scene::ImageIds)
      .def("frame_name", &Scene::FrameName, py::arg("im_id"))
      .def("load_frame", &Scene::LoadFrame, py::arg("im_id"))
      .def(
          "object_mask",
          [](const Scene& s, int im_id, int obj_id) -> py::object {
            const std::optional<MaskImage> m = s.ObjectMask(im_id, obj_id);
            if (!m) return py::none();
            return MaskArray(*m);
          },
          py::arg("im_id"), py::arg("obj_id") = 1, "HxW uint8, or None when the layout has no mask there")
      .def(
          "gt_pose",
          [](const Scene& s, int im_id, int obj_id) -> py::object {
            const auto k = s.GtIndex(im_id, obj_id);
            if (!k) return py::none();
            const Eigen::Matrix4d T = s.gt().at(im_id)[size_t(*k)].cam_from_model.matrix();
            py::array_t<double> a({4, 4});
            for (int r = 0; r < 4; ++r)
              for (int c = 0; c < 4; ++c) a.mutable_at(r, c) = T(r, c);
            return std::move(a);
          },
          py::arg("im_id"), py::arg("obj_id") = 1, "4x4 cam_from_obj [m], or None")
      .def("refresh", &Scene::Refresh, "list the folder again; returns the new image ids");
  m.def(
      "read_mesh", [](const std::string& path) { return MeshDict(ReadMesh(path)); },
      py::arg("path"), "PLY (mm) or OBJ (m) -> dict(vertices [m], faces, colors)");
}

}  // namespace hippo::py_bind
