#pragma once
// BOP scene format (https://bop.felk.cvut.cz, "format" docs): scene_camera.json,
// scene_gt.json, scene_gt_info.json, rgb/ depth/ mask/ mask_visib/, and
// models/models_info.json. Files hold millimetres; these structs hold metres.
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <vector>

#include "hippo/types/frame.h"

namespace hippo {

struct BopCamera {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  double depth_scale = 1.0;  // depth_mm = png value × depth_scale
};

struct BopGt {
  int obj_id = 0;
  Eigen::Isometry3d cam_from_model = Eigen::Isometry3d::Identity();  // metres
};

struct BopGtInfo {
  std::array<int, 4> bbox_obj{-1, -1, -1, -1};    // x, y, w, h [px]
  std::array<int, 4> bbox_visib{-1, -1, -1, -1};  // x, y, w, h [px]
  int px_count_all = 0, px_count_valid = 0, px_count_visib = 0;
  double visib_fract = 0;
};

struct ModelInfo {
  double diameter = 0;  // metres
  Eigen::Vector3d min = Eigen::Vector3d::Zero();   // AABB corner, metres
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // AABB extents, metres
  std::vector<Eigen::Isometry3d> symmetries_discrete;  // translations in metres
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> symmetries_continuous;  // axis, offset
};

using FrameMap = std::map<int, BopCamera>;
using GtMap = std::map<int, std::vector<BopGt>>;
using GtInfoMap = std::map<int, std::vector<BopGtInfo>>;

FrameMap ReadSceneCamera(const std::filesystem::path& path);
GtMap ReadSceneGt(const std::filesystem::path& path);
GtInfoMap ReadSceneGtInfo(const std::filesystem::path& path);
std::map<int, ModelInfo> ReadModelsInfo(const std::filesystem::path& path);

void WriteSceneCamera(const std::filesystem::path& path, const FrameMap& cameras);
void WriteSceneGt(const std::filesystem::path& path, const GtMap& gt);
void WriteSceneGtInfo(const std::filesystem::path& path, const GtInfoMap& info);
void WriteModelsInfo(const std::filesystem::path& path, const std::map<int, ModelInfo>& info);

// BOP file names: rgb/000012.png, mask_visib/000012_000003.png, obj_000005.ply.
std::string BopImageName(int im_id, const std::string& ext = ".png");
std::string BopMaskName(int im_id, int gt_index);
std::string BopModelName(int obj_id);

// Conversions between BOP's mm/row-major arrays and an Isometry3d in metres.
Eigen::Isometry3d PoseFromBop(const std::vector<double>& R, const std::vector<double>& t_mm);
void PoseToBop(const Eigen::Isometry3d& pose, std::vector<double>* R, std::vector<double>* t_mm);

}  // namespace hippo
