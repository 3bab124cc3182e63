#include "hippo/update/color_fusion.h"

#include <algorithm>
#include <cmath>

#include "hippo/geometry/vertex_confidence.h"
#include "hippo/util/error.h"

namespace hippo {

void ColorFusionOptions::Check() const {
  Require(every_frames >= 1, "color fusion", "every_frames must be >= 1");
  Require(depth_tol_m > 0 && std::isfinite(depth_tol_m), "color fusion",
          "depth_tol_m must be > 0 [m]");
  Require(min_cos >= 0 && min_cos < 1, "color fusion", "min_cos must be in [0, 1)");
  Require(max_weight >= 1 && std::isfinite(max_weight), "color fusion", "max_weight must be >= 1");
  Require(refresh_fused >= 1, "color fusion", "refresh_fused must be >= 1");
}

ColorFusion::ColorFusion(const Mesh& mesh, const std::vector<float>& measured,
                         const ColorFusionOptions& options,
                         const std::vector<float>& color_confidence)
    : options_(options) {
  options_.Check();
  const size_t n = mesh.vertices_.size();
  Require(measured.size() == n, "color fusion", "one measured value per vertex needed");
  Require(color_confidence.empty() || color_confidence.size() == n, "color fusion",
          "one colour confidence per vertex needed");
  v_ = mesh.vertices_;
  if (mesh.HasVertexNormals()) {
    n_ = mesh.vertex_normals_;
  } else {  // copy the mesh only then (this runs on the tracking thread at every swap)
    Mesh m = mesh;
    m.ComputeVertexNormals();
    n_ = m.vertex_normals_;
  }
  color_ = mesh.HasVertexColors() ? mesh.vertex_colors_
                                  : std::vector<Eigen::Vector3d>(n, Eigen::Vector3d::Constant(0.7));
  const std::vector<float>& w = color_confidence.empty() ? measured : color_confidence;
  weight_.resize(n);
  measured_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    weight_[i] = std::clamp(w[i], 0.f, 1.f);
    measured_[i] = measured[i] >= 0.5f;
  }
}

std::vector<float> ColorFusion::confidence() const {
  std::vector<float> c(weight_.size());
  for (size_t i = 0; i < c.size(); ++i) c[i] = std::min(weight_[i], 1.f);
  return c;
}

ColorFusionResult ColorFusion::Fuse(const RgbdFrame& frame, const Eigen::Isometry3d& cam_from_obj,
                                    const MaskImage* mask) {
  ColorFusionResult r;
  const Intrinsics& K = frame.camera;
  const bool use_mask = mask && mask->SameSize(K.width, K.height);
  const Eigen::Matrix3d R = cam_from_obj.linear();
  const Eigen::Vector3d t = cam_from_obj.translation();
  const double tol = options_.depth_tol_m;
  double residual = 0;
  int confident = 0;
  last_visible_.clear();
  for (size_t i = 0; i < v_.size(); ++i) {
    const Eigen::Vector3d p = R * v_[i] + t;
    if (p.z() <= 1e-3) continue;
    const double cos_view = -(R * n_[i]).dot(p) / p.norm();
    if (cos_view < options_.min_cos) continue;
    const Eigen::Vector2d uv = K.Project(p);
    const int x = int(std::lround(uv.x())), y = int(std::lround(uv.y()));
    if (x < 0 || y < 0 || x >= K.width || y >= K.height) continue;
    if (use_mask && !mask->at(x, y)) continue;
    const float z = frame.depth.at(x, y);
    const double dz = z - p.z();
    if (!(z > 0) || std::abs(dz) >= tol) continue;
    const Eigen::Vector3d obs(frame.color.at(x, y, 0) / 255.0, frame.color.at(x, y, 1) / 255.0,
                              frame.color.at(x, y, 2) / 255.0);
    ++r.visible;
    last_visible_.push_back(int(i));
    r.newly_seen += !measured_[i];
    if (weight_[i] >= 0.5f) {
      residual += std::abs(obs.mean() - color_[i].mean());
      ++confident;
    }
    const double w = cos_view * (1 - (dz / tol) * (dz / tol));
    const double W = weight_[i];
    color_[i] = (W * color_[i] + w * obs) / (W + w);
    weight_[i] = float(std::min(W + w, options_.max_weight));
  }
  r.newly_seen_share = r.visible ? double(r.newly_seen) / r.visible : 0;
  r.residual = confident ? residual / confident : -1;
  return r;
}

void ColorFusion::MarkLastVisibleMeasured() {
  for (int i : last_visible_) measured_[i] = 1;
}

std::vector<float> TransferColors(const ColorFusion& fused, double radius_m, Mesh* mesh,
                                  const std::vector<float>& confidence) {
  Require(mesh && confidence.size() == mesh->vertices_.size(), "color fusion",
          "one confidence per vertex needed");
  std::vector<float> out = confidence;
  if (fused.empty()) return out;
  if (!mesh->HasVertexColors())
    mesh->vertex_colors_.assign(mesh->vertices_.size(), Eigen::Vector3d::Constant(0.7));
  const std::vector<float> fc = fused.confidence();
  const std::vector<int> nearest = NearestIndices(fused.vertices(), mesh->vertices_);
  const double r2 = radius_m * radius_m;
  for (size_t i = 0; i < out.size(); ++i) {
    if (out[i] >= 1) continue;  // measured colour of a keyframe
    const int idx = nearest[i];
    if ((mesh->vertices_[i] - fused.vertices()[idx]).squaredNorm() > r2 || fc[idx] <= out[i])
      continue;
    mesh->vertex_colors_[i] = fused.colors()[idx];
    out[i] = fc[idx];
  }
  return out;
}

}  // namespace hippo
