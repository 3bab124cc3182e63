#pragma once
// BOP results CSV (DESIGN.md §4): scene_id,im_id,obj_id,score,R,t,time with R
// row-major (9 numbers separated by spaces), t in mm, time in seconds.
#include <Eigen/Geometry>
#include <filesystem>
#include <vector>

namespace hippo {

struct PoseResult {
  int scene_id = 0, im_id = 0, obj_id = 0;
  double score = 1.0;
  Eigen::Isometry3d cam_from_model = Eigen::Isometry3d::Identity();  // metres
  double time_s = -1;  // -1 = not measured (BOP convention)
};

// Throws InputError naming the file and line on any malformed field.
std::vector<PoseResult> ReadResultsCsv(const std::filesystem::path& path);
// Writes with 17 significant digits (round-trips doubles exactly), atomically.
void WriteResultsCsv(const std::filesystem::path& path, const std::vector<PoseResult>& results);

}  // namespace hippo
