#include "convert.h"

#include <cmath>
#include <cstring>

namespace hippo::py_bind {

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

MaskImage MakeMask(const py::object& obj, const RgbdFrame& f, const std::string& arg) {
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
py::array_t<uint8_t> MaskArray(const MaskImage& m) {
  py::array_t<uint8_t> a({m.height, m.width});
  std::memcpy(a.mutable_data(), m.data.data(), m.data.size());
  return a;
}
py::array_t<float> DepthArray(const RgbdFrame& f) {
  py::array_t<float> a({f.camera.height, f.camera.width});
  std::memcpy(a.mutable_data(), f.depth.data.data(), f.depth.data.size() * sizeof(float));
  return a;
}

}  // namespace hippo::py_bind
