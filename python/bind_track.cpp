// The tracker (paper §III-B): refiner, registration and tracker options, their
// results, the Refiner class and the refine() / register() calls.
#include <pybind11/stl.h>

#include "convert.h"
#include "hippo/track/register.h"
#include "hippo/track/tracker.h"

namespace hippo::py_bind {

void BindTrack(py::module_& m) {
  py::class_<CropOptions>(m, "CropOptions")
      .def(py::init<>())
      .def_readwrite("size", &CropOptions::size)
      .def_readwrite("pad", &CropOptions::pad)
      .def_readwrite("depth_band_m", &CropOptions::depth_band_m);
  py::class_<RefineOptions>(m, "RefineOptions")
      .def(py::init<>())
      .def_readwrite("iterations", &RefineOptions::iterations)
      .def_readwrite("crop", &RefineOptions::crop)
      .def_readwrite("coarse_to_fine", &RefineOptions::coarse_to_fine)
      .def_readwrite("max_rotation_step_deg", &RefineOptions::max_rotation_step_deg)
      .def_readwrite("fine_rotation_step_deg", &RefineOptions::fine_rotation_step_deg)
      .def_readwrite("rotation_damping", &RefineOptions::rotation_damping)
      .def_readwrite("color_levels", &RefineOptions::color_levels)
      .def_readwrite("level_iterations", &RefineOptions::level_iterations)
      .def_readwrite("gate_m", &RefineOptions::gate_m)
      .def_readwrite("search_px", &RefineOptions::search_px)
      .def_readwrite("normal_cos", &RefineOptions::normal_cos)
      .def_readwrite("huber_m", &RefineOptions::huber_m)
      .def_readwrite("use_color", &RefineOptions::use_color)
      .def_readwrite("color_weight", &RefineOptions::color_weight)
      .def_readwrite("color_fine_weight", &RefineOptions::color_fine_weight)
      .def_readwrite("unseen_color_weight", &RefineOptions::unseen_color_weight)
      .def_readwrite("inlier_m", &RefineOptions::inlier_m)
      .def_readwrite("silhouette_weight", &RefineOptions::silhouette_weight)
      .def_readwrite("silhouette_rotates", &RefineOptions::silhouette_rotates)
      .def_readwrite("coarse_crop_max", &RefineOptions::coarse_crop_max)
      .def_readwrite("coarse_triangles", &RefineOptions::coarse_triangles)
      .def_readwrite("coarse_clustering", &RefineOptions::coarse_clustering)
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
      .def_readwrite("silhouette_rotates", &RegisterOptions::silhouette_rotates);
  py::class_<SpinCheckOptions>(m, "SpinCheckOptions")
      .def(py::init<>())
      .def_readwrite("drop", &SpinCheckOptions::drop)
      .def_readwrite("margin", &SpinCheckOptions::margin)
      .def_readwrite("ncc_margin", &SpinCheckOptions::ncc_margin)
      .def_readwrite("ncc_floor_share", &SpinCheckOptions::ncc_floor_share)
      .def_readwrite("gap_frames", &SpinCheckOptions::gap_frames)
      .def_readwrite("angles_deg", &SpinCheckOptions::angles_deg)
      .def_readwrite("screen_keep", &SpinCheckOptions::screen_keep)
      .def_readwrite("screen_crop_px", &SpinCheckOptions::screen_crop_px)
      .def_readwrite("screen_apart_deg", &SpinCheckOptions::screen_apart_deg)
      .def_readwrite("axis_share", &SpinCheckOptions::axis_share)
      .def_readwrite("distinct_deg", &SpinCheckOptions::distinct_deg)
      .def_readwrite("tie", &SpinCheckOptions::tie)
      .def("check", &SpinCheckOptions::Check);

  py::class_<TrackerOptions>(m, "TrackerOptions")
      .def(py::init<>())
      .def_readwrite("refine", &TrackerOptions::refine)
      .def_readwrite("lost_score", &TrackerOptions::lost_score)
      .def_readwrite("recover_score", &TrackerOptions::recover_score)
      .def_readwrite("relative_scores", &TrackerOptions::relative_scores)
      .def_readwrite("bad_frames_to_lose", &TrackerOptions::bad_frames_to_lose)
      .def_readwrite("reregister_when_lost", &TrackerOptions::reregister_when_lost)
      .def_readwrite("velocity_gain", &TrackerOptions::velocity_gain)
      .def_readwrite("spin", &TrackerOptions::spin)
      .def_readwrite("threads", &TrackerOptions::threads)
      .def_readwrite("reg", &TrackerOptions::reg);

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
  py::enum_<RefineStatus>(m, "RefineStatus")
      .value("not_run", RefineStatus::kNotRun)
      .value("ok", RefineStatus::kOk)
      .value("too_few_correspondences", RefineStatus::kTooFewCorrespondences)
      .value("degenerate_system", RefineStatus::kDegenerateSystem)
      .value("pose_not_finite", RefineStatus::kPoseNotFinite)
      .value("crop_outside_image", RefineStatus::kCropOutsideImage)
      .value("object_not_visible", RefineStatus::kObjectNotVisible);
  py::class_<RefineResult>(m, "RefineResult")
      .def_readonly("status", &RefineResult::status)
      .def_readonly("message", &RefineResult::message)
      .def_property_readonly("has_pose", &RefineResult::has_pose)
      .def_property_readonly("cam_from_obj",
                             [](const RefineResult& r) { return PoseTo(r.cam_from_obj); })
      .def_readonly("fit", &RefineResult::fit)
      .def_readonly("iterations", &RefineResult::iterations);
  py::enum_<RegisterStatus>(m, "RegisterStatus")
      .value("not_run", RegisterStatus::kNotRun)
      .value("ok", RegisterStatus::kOk)
      .value("empty_mask", RegisterStatus::kEmptyMask)
      .value("too_little_depth_in_mask", RegisterStatus::kTooLittleDepthInMask)
      .value("no_hypothesis_in_view", RegisterStatus::kNoHypothesisInView)
      .value("refinement_failed", RegisterStatus::kRefinementFailed);
  py::class_<RegisterResult>(m, "RegisterResult")
      .def_readonly("status", &RegisterResult::status)
      .def_readonly("message", &RegisterResult::message)
      .def_property_readonly("ok", &RegisterResult::ok)
      .def_property_readonly("cam_from_obj",
                             [](const RegisterResult& r) { return PoseTo(r.cam_from_obj); })
      .def_readonly("fit", &RegisterResult::fit)
      .def_readonly("hypotheses", &RegisterResult::hypotheses);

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
}

}  // namespace hippo::py_bind
