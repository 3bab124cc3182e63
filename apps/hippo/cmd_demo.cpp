// `hippo demo`: the main job on data the project generates itself. For now:
// synthesise a noisy orbit of the procedural demo object, track it with the
// known model from the first GT pose (dreamer and mesh update join with the
// pipeline issue), and run the tracked poses, the ground-truth poses (and a
// perturbed copy, to show the metrics respond) and the written model
// through the evaluation.
#include <iostream>
#include <algorithm>
#include <random>

#include "commands.h"
#include "hippo/util/files.h"
#include <nlohmann/json.hpp>
#include "hippo/eval/mesh_metrics.h"
#include "hippo/eval/sequence_eval.h"
#include "hippo/io/mesh_io.h"
#include "hippo/synth/procedural.h"
#include "hippo/synth/synth.h"
#include "hippo/track/sequence.h"
#include "hippo/util/json_file.h"
#include "hippo/util/stats.h"

namespace hippo::cli {

namespace {

std::vector<PoseResult> PosesFromGt(const BopScene& scene, int obj_id, double noise_m, double noise_deg,
                                    unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<PoseResult> out;
  for (const auto& [im_id, list] : scene.gt()) {
    for (const BopGt& gt : list) {
      if (gt.obj_id != obj_id) continue;
      PoseResult r;
      r.scene_id = scene.scene_id();
      r.im_id = im_id;
      r.obj_id = obj_id;
      r.cam_from_model = gt.cam_from_model;
      if (noise_m > 0 || noise_deg > 0) {
        const Eigen::Vector3d axis = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
        r.cam_from_model.prerotate(Eigen::AngleAxisd(noise_deg * M_PI / 180 * g(rng), axis));
        r.cam_from_model.pretranslate(noise_m * Eigen::Vector3d(g(rng), g(rng), g(rng)));
      }
      r.time_s = 0;
      out.push_back(r);
    }
  }
  return out;
}

}  // namespace

void AddDemo(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "synthesise the demo sequence and evaluate it");
  auto out = std::make_shared<std::string>("demo_out");
  auto frames = std::make_shared<int>(60);
  cmd->add_option("--out", *out, "output folder")->capture_default_str();
  cmd->add_option("--frames", *frames, "frames of the orbit")->capture_default_str();
  cmd->callback([out, frames] {
    const fs::path dir = *out;
    const Mesh object = MakeDemoObject();
    SynthOptions so;
    so.trajectory.kind = "handheld";
    so.trajectory.num_frames = *frames;
    so.depth_noise.enabled = so.color_noise.enabled = true;
    std::cerr << "demo: rendering " << *frames << " noisy RGB-D frames of the demo object...\n";
    const SynthResult sr = SynthesizeScene(object, so, dir / "scene");

    const BopScene scene = BopScene::Open(dir / "scene");
    const Mesh model = ReadMesh(*scene.FindModel(so.obj_id));
    PoseEvalOptions po;
    po.obj_id = so.obj_id;
    const auto gt_poses = PosesFromGt(scene, so.obj_id, 0, 0, 0);
    const auto noisy = PosesFromGt(scene, so.obj_id, 0.01, 2.0, 1);
    WriteResultsCsv(dir / "poses_gt.csv", gt_poses);
    WriteResultsCsv(dir / "poses_perturbed.csv", noisy);
    const PoseEvalResult e_gt = EvaluatePoses(scene.gt(), ReadResultsCsv(dir / "poses_gt.csv"), model, po);
    const PoseEvalResult e_noisy =
        EvaluatePoses(scene.gt(), ReadResultsCsv(dir / "poses_perturbed.csv"), model, po);
    const MeshMetrics mm = CompareMeshes(model, object);
    std::cerr << "demo: tracking the object with its model...\n";
    SequenceOptions track;
    track.obj_id = so.obj_id;
    track.use_gt_mask = true;
    const SequenceResult tracked = TrackSceneFromGt(scene, model, track);
    WriteResultsCsv(dir / "poses_tracked.csv", tracked.poses);
    const PoseEvalResult e_tracked = EvaluatePoses(scene.gt(), tracked.poses, model, po);

    nlohmann::json j = {
        {"scene", (dir / "scene").string()},
        {"frames", sr.num_frames},
        {"render_ms_per_frame", sr.render_ms_mean},
        {"synth_total_s", sr.total_s},
        {"tracked_poses", e_tracked.ToJson()},
        {"tracking_ms_median", Median(tracked.ms)},
        {"gt_poses", e_gt.ToJson()},
        {"perturbed_poses_1cm_2deg", e_noisy.ToJson()},
        {"written_model_vs_generated", {{"chamfer_x1e3", mm.chamfer_x1e3}, {"fscore_5mm", mm.fscore}}},
        {"note", "model-based tracking from the first GT pose; the dreamer-built model and mesh updates come with the pipeline issue"}};
    WriteJsonFile(dir / "summary.json", j);
    std::cout << j.dump(1) << "\n";
    std::cerr << "demo: outputs in " << dir.string() << "/ (summary.json, scene/, poses_*.csv)\n";
  });
}

}  // namespace hippo::cli
