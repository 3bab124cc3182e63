#include "hippo/pipeline/run_outputs.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "hippo/eval/mesh_metrics.h"
#include "hippo/eval/sequence_eval.h"
#include "hippo/geometry/vertex_confidence.h"
#include "hippo/io/mesh_io.h"
#include "hippo/report/report.h"
#include "hippo/util/json_file.h"
#include "hippo/util/process.h"
#include "hippo/util/stats.h"

namespace hippo {

nlohmann::json WriteRunOutputs(const std::filesystem::path& dir, const Scene& scene, const RunSceneResult& run,
                               const RunSceneOptions& o, const Mesh* gt_model, const OutputOptions& out,
                               const nlohmann::json& extra_options) {
  namespace fs = std::filesystem;
  WriteResultsCsv(dir / "poses.csv", run.poses);
  nlohmann::json options = {{"obj_id", o.obj_id}, {"mask", o.MaskName()}, {"min_mask_px", o.min_mask_px},
                            {"pipeline", o.pipeline.ToJson()}, {"report_every", out.report_every}};
  for (auto it = extra_options.begin(); it != extra_options.end(); ++it) options[it.key()] = it.value();
  WriteJsonFile(dir / "options.json", options);

  // Meshes: the prior and one per update, named by its newest keyframe.
  fs::create_directories(dir / "meshes");
  // frame_index counts from the start frame; map it to image ids.
  std::vector<int> im_of_index;
  Eigen::Isometry3d start_pose = Eigen::Isometry3d::Identity();  // cam_from_obj of the start frame
  for (const auto& f : run.frames) {
    if (!f.started) continue;
    if (im_of_index.empty()) start_pose = f.result.cam_from_obj;
    im_of_index.push_back(f.im_id);
  }
  std::vector<std::string> labels;
  for (const auto& v : run.versions)
    labels.push_back(v.version == 0 ? "prior" : "keyframe_" + BopImageName(im_of_index.at(v.newest_keyframe), ""));
  // Each mesh with its colour confidence (a PLY vertex property).
  const auto with_confidence = [](const MeshVersion& v) {
    MeshWriteOptions w;
    if (v.confidence && v.confidence->size() == v.mesh->vertices_.size()) w.confidence = v.confidence.get();
    return w;
  };
  for (size_t i = 0; i < run.versions.size(); ++i)
    WritePly(dir / "meshes" / (labels[i] + ".ply"), *run.versions[i].mesh, with_confidence(run.versions[i]));
  if (!run.versions.empty())
    WritePly(dir / "mesh_final.ply", *run.versions.back().mesh, with_confidence(run.versions.back()));

  // Timings.
  nlohmann::json frames = nlohmann::json::array();
  std::vector<double> track_ms, wait_ms, with_fusion_ms;
  int keyframes = 0, lost = 0, tracked = 0, surface_keyframes = 0;
  for (const auto& f : run.frames) {
    frames.push_back({{"im_id", f.im_id},
                      {"status", f.StatusName()},
                      {"message", f.message},
                      {"score", f.result.score},
                      {"track_ms", f.result.track_ms},
                      {"threads", f.result.threads},
                      {"wait_ms", f.result.wait_ms},
                      {"waited", f.result.waited},
                      {"load_ms", f.load_ms},
                      {"rss_mib", f.rss_mib},
                      {"open_files", f.open_files},
                      {"threads_in_process", f.process_threads},
                      {"mask_ms", f.mask_ms},
                      {"mask_px", f.mask_px},
                      {"keyframe", f.result.keyframe},
                      {"viewpoint", f.result.viewpoint},
                      {"mesh_version", f.result.mesh_version},
                      {"surface_keyframe", f.result.surface_keyframe},
                      {"fuse_ms", f.result.fuse_ms},
                      {"new_surface_share", f.result.new_surface_share},
                      {"color_residual", f.result.color_residual},
                      {"ambiguous", f.result.ambiguous},
                      {"spin_checked", f.result.spin_checked},
                      {"spin_turn_deg", f.result.spin_turn_deg},
                      {"depth_inlier", f.result.fit.depth_inlier},
                      {"color_ncc", f.result.fit.color_ncc},
                      {"mask_iou", f.result.fit.mask_iou}});
    if (!f.started) continue;
    track_ms.push_back(f.result.track_ms);
    wait_ms.push_back(f.result.wait_ms);
    with_fusion_ms.push_back(f.result.track_ms + f.result.fuse_ms);
    keyframes += f.result.keyframe;
    surface_keyframes += f.result.surface_keyframe;
    lost += f.result.status == TrackStatus::kLost;
    tracked += f.has_pose;
  }
  nlohmann::json updates = nlohmann::json::array();
  for (size_t i = 1; i < run.versions.size(); ++i) {
    const auto& v = run.versions[i];
    updates.push_back({{"version", v.version}, {"mesh", labels[i]}, {"keyframes", v.keyframes},
                       {"started_frame_index", v.started_frame}, {"swapped_frame_index", v.swapped_frame},
                       {"measured_points", v.stats.measured_points}, {"sampled_points", v.stats.sampled_points},
                       {"prior_points_kept", v.stats.prior_kept}, {"steps_ms", v.stats.timings_ms},
                       {"vertices", v.mesh->vertices_.size()}});
  }
  WriteJsonFile(dir / "timings.json", {{"dreamer_ms", run.dream.timings_ms}, {"frames", frames}, {"updates", updates}});

  // Summary (+ accuracy when GT exists).
  const double med = track_ms.empty() ? 0 : Median(track_ms);
  nlohmann::json s = {{"status", ToString(run.status)}, {"message", run.message}, {"start_im_id", run.start_im_id},
                      {"frames", run.frames.size()}, {"frames_with_pose", tracked}, {"frames_lost", lost},
                      {"frames_unreadable", run.unreadable}, {"frames_skipped", run.skipped},
                      {"updates_gated", run.gated.size()},
                      {"keyframes", keyframes}, {"mesh_updates", int(run.versions.size()) - 1},
                      {"surface_keyframes", surface_keyframes},
                      {"track_ms_median", med}, {"track_fps", med > 0 ? 1000 / med : 0},
                      {"track_and_fuse_ms_median", with_fusion_ms.empty() ? 0 : Median(with_fusion_ms)},
                      {"wait_ms_total", std::accumulate(wait_ms.begin(), wait_ms.end(), 0.0)},
                      {"first_mesh_ms", run.dream.timings_ms.count("total") ? run.dream.timings_ms.at("total") : 0.0},
                      {"peak_rss_mib", PeakRssMiB()}};
  for (const auto& g : run.gated)
    s["gated_updates"].push_back({{"started_frame_index", g.started_frame}, {"gated_frame_index", g.gated_frame},
                                  {"explained_current", g.gate.current}, {"explained_candidate", g.gate.candidate}});
  if (!run.dream_attempts.empty()) s["dream_attempts"] = run.dream_attempts;
  if (!run.dream.warnings.empty()) s["dreamer_warnings"] = run.dream.warnings;
  std::vector<FramePoseError> errors;
  if (gt_model && !run.poses.empty()) {
    PoseEvalOptions po;
    po.obj_id = o.obj_id;
    po.align_first_frame = true;
    const PoseEvalResult aligned = EvaluatePoses(scene.gt(), run.poses, *gt_model, po);
    po.align_first_frame = false;
    const PoseEvalResult raw = EvaluatePoses(scene.gt(), run.poses, *gt_model, po);
    s["add_auc"] = aligned.add_auc;
    s["adds_auc"] = aligned.adds_auc;
    s["eval_aligned"] = aligned.ToJson();
    s["eval_raw"] = raw.ToJson();
    errors = aligned.frames;
    const auto gi = scene.GtIndex(run.start_im_id, o.obj_id);
    if (gi) {
      const Eigen::Isometry3d gt0 = scene.gt().at(run.start_im_id)[*gi].cam_from_model;
      auto cd = [&](const Mesh& m) {
        return CompareMeshes(TransformedCopy(m, GtFromPred(gt0, start_pose)), *gt_model).chamfer_x1e3;
      };
      s["cd_x1e3_prior"] = cd(*run.versions.front().mesh);
      s["cd_x1e3_final"] = cd(*run.versions.back().mesh);
      // Colour against the GT surface, on the side the first frame saw and the
      // rest: the dreamer's colours, and those of the final mesh (fused).
      const Mesh& first = run.dream.mesh;
      const std::vector<float>& c0 = run.dream.vertex_confidence;
      if (first.HasVertexColors() && c0.size() == first.vertices_.size() &&
          run.versions.back().mesh->HasVertexColors() && (gt_model->HasVertexColors() || HasTexture(*gt_model))) {
        const Eigen::Isometry3d gt_from_pred = GtFromPred(gt0, start_pose);
        std::vector<Eigen::Vector3d> seen;
        for (size_t i = 0; i < c0.size(); ++i)
          if (c0[i] >= 0.5f) seen.push_back(gt_from_pred * first.vertices_[i]);
        auto color = [&](const Mesh& m) {
          const ColorError e =
              CompareVertexColors(TransformedCopy(m, gt_from_pred), *gt_model, seen, ConfidenceRadius(first));
          return nlohmann::json{{"seen", e.seen}, {"unseen", e.unseen}, {"seen_vertices", e.seen_vertices},
                                {"unseen_vertices", e.unseen_vertices}};
        };
        s["color_error_prior"] = color(first);
        s["color_error_final"] = color(*run.versions.back().mesh);
      }
    }
  }
  WriteJsonFile(dir / "summary.json", s);

  if (out.report && !run.versions.empty()) {
    fs::create_directories(dir / "report");
    ReportInput in;
    in.title = "hippo track: scene " + std::to_string(scene.scene_id()) + ", object " + std::to_string(o.obj_id);
    in.summary = s;
    for (const auto& f : run.frames) {
      if (!f.started) continue;
      ReportFrame rf{f.im_id, f.StatusName(), f.result.score, f.result.track_ms, f.result.wait_ms, f.result.keyframe,
                     f.result.mesh_version, NAN, NAN, f.has_pose, f.result.cam_from_obj};
      for (const auto& e : errors)
        if (e.im_id == f.im_id && e.has_result) rf.add_m = e.add_m, rf.adds_m = e.adds_m;
      in.frames.push_back(rf);
    }
    for (size_t i = 0; i < run.versions.size(); ++i)
      in.meshes.push_back({run.versions[i].version, labels[i], run.versions[i].mesh.get()});
    in.view_rotation = start_pose.linear();
    if (!run.versions.empty() && run.versions.back().confidence) in.confidence = *run.versions.back().confidence;
    int n = 0;
    for (const auto& f : run.frames) {
      if (!f.started) continue;
      const bool every = out.report_every > 0 && n++ % out.report_every == 0;
      if (!(f.result.keyframe || every) || !f.has_pose) continue;
      const Mesh& mesh = *run.versions.at(f.result.mesh_version).mesh;
      char cap[200];
      std::snprintf(cap, sizeof cap, "image %d%s: %s, score %.2f, mesh v%d", f.im_id,
                    f.result.keyframe ? " (keyframe)" : "", f.StatusName(), f.result.score, f.result.mesh_version);
      in.panels.push_back({f.im_id, cap, SixPanels(scene.LoadFrame(f.im_id), mesh, f.result.cam_from_obj)});
    }
    WriteReport(dir / "report", in);
  }
  return s;
}

}  // namespace hippo
