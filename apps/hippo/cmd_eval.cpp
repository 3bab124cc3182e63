#include <iostream>

#include "commands.h"
#include "hippo/util/files.h"
#include <nlohmann/json.hpp>
#include "hippo/eval/mesh_metrics.h"
#include "hippo/eval/sequence_eval.h"
#include "hippo/io/mesh_io.h"
#include "hippo/util/error.h"

namespace hippo::cli {

namespace {

Mesh LoadModel(const Scene& scene, const std::string& model_arg, int obj_id) {
  if (!model_arg.empty()) return ReadMesh(model_arg);
  const auto path = scene.FindModel(obj_id);
  Require(path.has_value(), scene.dir().string(),
          "no model " + BopModelName(obj_id) + " in models/ beside or above the scene; pass --model");
  return ReadMesh(*path);
}

}  // namespace

void AddEval(CLI::App& app) {
  auto* eval = app.add_subcommand("eval", "evaluate poses or meshes against ground truth");
  eval->require_subcommand(1);

  struct PoseArgs {
    std::string scene, results, model;
    bool per_frame = false;
    PoseEvalOptions o;
  };
  auto pa = std::make_shared<PoseArgs>();
  auto* poses = eval->add_subcommand("poses", "ADD / ADD-S and their VOCap AUC (DESIGN.md §4)");
  poses->add_option("--scene", pa->scene, "BOP scene folder")->required();
  poses->add_option("--results", pa->results, "BOP results CSV")->required();
  poses->add_option("--obj-id", pa->o.obj_id, "object id")->capture_default_str();
  poses->add_option("--model", pa->model, "model PLY (mm); default: the scene's models/");
  poses->add_flag("--align-first-frame", pa->o.align_first_frame,
                  "model-free protocol: pred_k · pred_0⁻¹ · gt_0");
  poses->add_flag("--per-frame", pa->per_frame, "include per-frame errors");
  poses->callback([pa] {
    const Scene scene = Scene::Open(pa->scene);
    const auto results = ReadResultsCsv(pa->results);
    const Mesh model = LoadModel(scene, pa->model, pa->o.obj_id);
    const PoseEvalResult r = EvaluatePoses(scene.gt(), results, model, pa->o);
    nlohmann::json j = r.ToJson(pa->per_frame);
    j["align_first_frame"] = pa->o.align_first_frame;
    std::cout << j.dump(1) << "\n";
  });

  struct MeshArgs {
    std::string pred, gt, scene, results;
    int obj_id = 1;
    MeshMetricsOptions o;
  };
  auto ma = std::make_shared<MeshArgs>();
  auto* mesh = eval->add_subcommand("mesh", "Chamfer ×10³ (unit-sphere normalised), mean distance, F-score");
  mesh->add_option("--pred", ma->pred, "predicted mesh (PLY mm)")->required();
  mesh->add_option("--gt", ma->gt, "ground-truth model (PLY mm or OBJ m)")->required();
  mesh->add_option("--scene", ma->scene, "scene whose first GT frame fixes the alignment");
  mesh->add_option("--results", ma->results, "results CSV whose first pose is pred_0");
  mesh->add_option("--obj-id", ma->obj_id, "object id")->capture_default_str();
  mesh->add_option("--samples", ma->o.n_samples, "surface samples per mesh")->capture_default_str();
  mesh->add_option("--seed", ma->o.seed, "sampling seed")->capture_default_str();
  mesh->callback([ma] {
    Mesh pred = ReadMesh(ma->pred);
    const Mesh gt = ReadMesh(ma->gt);
    Require(ma->scene.empty() == ma->results.empty(), "eval mesh",
            "--scene and --results go together (they fix gt_0⁻¹ · pred_0)");
    if (!ma->scene.empty()) {
      // DESIGN.md §4: bring the prediction into the GT model frame by frame 0.
      const Scene scene = Scene::Open(ma->scene);
      const auto results = ReadResultsCsv(ma->results);
      bool done = false;
      for (const auto& [im_id, list] : scene.gt()) {
        for (const PoseResult& r : results) {
          if (r.im_id != im_id || r.obj_id != ma->obj_id) continue;
          for (const BopGt& g : list) {
            if (g.obj_id != ma->obj_id) continue;
            pred = TransformedCopy(pred, GtFromPred(g.cam_from_model, r.cam_from_obj));
            done = true;
            break;
          }
          if (done) break;
        }
        if (done) break;
      }
      Require(done, ma->results, "no result matches a GT frame of object " + std::to_string(ma->obj_id));
    }
    const MeshMetrics m = CompareMeshes(pred, gt, ma->o);
    nlohmann::json j = {{"chamfer_x1e3", m.chamfer_x1e3}, {"mean_sym_dist_mm", m.mean_sym_dist_m * 1e3},
                        {"fscore_5mm", m.fscore},          {"precision", m.precision},
                        {"recall", m.recall}};
    std::cout << j.dump(1) << "\n";
  });
}

}  // namespace hippo::cli
