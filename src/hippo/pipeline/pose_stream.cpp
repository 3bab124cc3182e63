#include "hippo/pipeline/pose_stream.h"

#include <cmath>

namespace hippo {

namespace {

nlohmann::json Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json RowMajor(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

nlohmann::ordered_json PoseStream::Line(const SceneFrameRecord& f, const Pipeline& pipeline) {
  nlohmann::ordered_json j = {{"im_id", f.im_id}, {"frame", f.name}, {"status", f.StatusName()}};
  if (!f.has_pose) {
    j["cam_from_obj"] = nullptr;
    j["box"] = nullptr;
    return j;
  }
  j["score"] = f.result.score;
  j["mesh_version"] = f.result.mesh_version;
  j["track_ms"] = f.result.track_ms;
  j["cam_from_obj"] = RowMajor(f.result.cam_from_obj.matrix());
  const std::shared_ptr<const Mesh> mesh = pipeline.mesh();
  if (mesh && mesh != boxed_ && mesh->vertices_.size() >= 4) {
    // Minimum volume, not PCA: a gripper closes across the true width.
    box_ = ComputeObb(mesh->vertices_, ObbMethod::kMinVolume);
    boxed_ = mesh;
  }
  if (!boxed_) {
    j["box"] = nullptr;
    return j;
  }
  const Eigen::Isometry3d& T = f.result.cam_from_obj;
  j["box"] = {{"center", Vector(T * box_.center)},
              {"cam_from_box", RowMajor(T.linear() * box_.axes)},
              {"size", Vector(box_.extent)}};
  return j;
}

}  // namespace hippo
