#pragma once
// Everything a `hippo track` run writes (DESIGN.md §4 formats): poses.csv
// (BOP), mesh_final.ply and meshes/keyframe_<im_id>.ply (mm, vertex
// colours), timings.json, options.json, summary.json and report/.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "hippo/pipeline/run_scene.h"

namespace hippo {

struct OutputOptions {
  int report_every = 25;   // panels for every k-th frame (and every keyframe); 0: no report
  bool report = true;
};

// Writes into `dir` (which must exist; the caller stages it). `gt_model`
// (metres) adds ADD / ADD-S and Chamfer distances. Returns summary.json.
nlohmann::json WriteRunOutputs(const std::filesystem::path& dir, const Scene& scene, const RunSceneResult& run,
                               const RunSceneOptions& options, const Mesh* gt_model, const OutputOptions& out,
                               const nlohmann::json& extra_options = {});


}  // namespace hippo
