// Evaluation (DESIGN.md §4): ADD, ADD-S, VOCap AUC, Chamfer.
#include <pybind11/stl.h>

#include "convert.h"
#include "hippo/eval/mesh_metrics.h"
#include "hippo/eval/pose_metrics.h"

namespace hippo::py_bind {

void BindEval(py::module_& m) {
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

}  // namespace hippo::py_bind
