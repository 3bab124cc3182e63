#pragma once
// numpy <-> hippo conversions shared by the binding files: frames and meshes
// cross as numpy arrays, checked here with ValueErrors that name the argument.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "hippo/types/frame.h"
#include "hippo/types/mesh.h"

namespace hippo::py_bind {

namespace py = pybind11;
using Pose = Eigen::Isometry3d;
using F64 = py::array_t<double, py::array::c_style>;

[[noreturn]] void Bad(const std::string& arg, const std::string& what);
std::string Shape(const py::array& a);
std::string DtypeName(const py::dtype& d);
// Checks dtype, rank, trailing dimensions (-1 = any) and C contiguity.
void CheckArray(const py::array& a, const std::string& arg, const py::dtype& dtype,
                std::vector<py::ssize_t> dims);
Pose PoseFrom(const py::array& a, const std::string& arg);
F64 PoseTo(const Pose& T);
F64 Points(const std::vector<Eigen::Vector3d>& v);
std::vector<Eigen::Vector3d> PointsFrom(const py::array& a, const std::string& arg);
py::dict MeshDict(const Mesh& m);
Mesh MeshFrom(const py::array& vertices, const py::array& faces, const py::object& colors);
// Frames: color HxWx3 uint8; depth HxW float32 metres or uint16 counts with
// depth_scale (mm per count, BOP); K 3x3 float64.
RgbdFrame MakeFrame(const py::array& color, const py::array& depth, const py::array& K,
                    double depth_scale);
MaskImage MakeMask(const py::object& obj, const RgbdFrame& f, const std::string& arg = "mask");
py::array_t<uint8_t> ColorArray(const RgbdFrame& f);
py::array_t<float> DepthArray(const RgbdFrame& f);
py::array_t<uint8_t> MaskArray(const MaskImage& m);  // HxW, one channel

// One function per stage binds that stage's options, results and calls
// (bind_<stage>.cpp), called in this order by hippo_module.cpp.
void BindTypes(py::module_& m);
void BindGeometry(py::module_& m);
void BindDreamer(py::module_& m);
void BindTrack(py::module_& m);
void BindUpdate(py::module_& m);
void BindPipeline(py::module_& m);
void BindEval(py::module_& m);
void BindSegment(py::module_& m);

}  // namespace hippo::py_bind
