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
  // In the estimator's object frame: the model's when tracking a given model, the
  // dreamer's when model-free (DESIGN.md §4 aligns it to the GT before ADD) [m].
  Eigen::Isometry3d cam_from_obj = Eigen::Isometry3d::Identity();
  double time_s = -1;  // -1 = not measured (BOP convention)
};

// Throws InputError naming the file and line on any malformed field.
std::vector<PoseResult> ReadResultsCsv(const std::filesystem::path& path);
// Writes with 17 significant digits (round-trips doubles exactly), atomically.
void WriteResultsCsv(const std::filesystem::path& path, const std::vector<PoseResult>& results);

}  // namespace hippo
