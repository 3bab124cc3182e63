// `hippo track`: the whole pipeline over a scene (paper Fig. 2): dreamer
// on the first frame with the object, then tracking and mesh updates.
// Exit codes: 0 every frame from the start has a pose; 4 some frames lost
// (poses written for the others); 3 no pose at all (object never seen,
// dreamer or external prior failed); 2 bad input.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "hippo/io/mesh_io.h"
#include "hippo/pipeline/pose_stream.h"
#include "hippo/pipeline/run_outputs.h"
#include "hippo/util/error.h"
#include "hippo/util/files.h"

namespace hippo::cli {

namespace {

// A progress bar on stderr: redrawn in place on a terminal, a line per 10 %
// otherwise (logs).
void Progress(int done, int total) {
  static int last_tenth = -1;
  const bool tty = ::isatty(2);
  const int tenth = done * 10 / std::max(1, total);
  if (!tty && tenth == last_tenth && done != total) return;
  last_tenth = tenth;
  const int width = 30, fill = done * width / std::max(1, total);
  std::fprintf(stderr, "%s[%s%s] %d/%d frames%s", tty ? "\r" : "", std::string(fill, '#').c_str(),
               std::string(width - fill, '.').c_str(), done, total,
               tty && done != total ? "" : "\n");
}

}  // namespace

void AddSceneOptions(CLI::App* cmd, SceneOptions* o) {
  cmd->add_option("--camera", o->camera_file,
                  "intrinsics JSON {fx, fy, cx, cy[, depth_scale mm/count]}; TUM default: fx=fy=525, "
                  "cx=319.5, cy=239.5");
  cmd->add_option("--tum-max-dt", o->tum_max_dt_s, "TUM: largest rgb-depth timestamp gap paired [s]")
      ->capture_default_str();
}

Eigen::Vector2d ParsePixel(const std::string& text, const std::string& flag) {
  double u = 0, v = 0;
  char end = 0;
  Require(std::sscanf(text.c_str(), "%lf,%lf%c", &u, &v, &end) == 2 && std::isfinite(u) && std::isfinite(v),
          flag, "expected a pixel u,v (e.g. 320,240), got '" + text + "'");
  return {u, v};
}

int RunTrackToDir(const TrackIo& io, RunSceneOptions o, const OutputOptions& oo, const nlohmann::json& extra) {
  const Scene scene = Scene::Open(io.scene_dir, io.scene);
  o.SetMask(io.mask, scene.layout());
  std::optional<fs::path> model =
      io.model_path.empty() ? scene.FindModel(o.obj_id) : std::optional<fs::path>(io.model_path);
  std::optional<Mesh> gt_model;
  if (model && fs::exists(*model)) gt_model = ReadMesh(*model);
  StagedDir out(io.out_dir);
  RunSceneCallbacks cb;
  // With poses on stdout, stderr carries the rest (a consumer reads lines).
  const bool bar = !io.quiet && !(io.stream_poses && !::isatty(2));
  if (bar) cb.progress = Progress;
  PoseStream stream;
  if (io.stream_poses)
    cb.frame = [&stream](const SceneFrameRecord& f, const Pipeline& p) {
      std::cout << stream.Line(f, p).dump() << std::endl;  // flushed: the robot waits for it
    };
  const auto t0 = std::chrono::steady_clock::now();
  const RunSceneResult run = RunScene(scene, o, cb);
  nlohmann::json more = extra;
  more["layout"] = ToString(scene.layout());
  // Wall time of the frame loop (reading, masks, tracking, updates), without outputs.
  more["loop_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json s =
      WriteRunOutputs(out.path(), scene, run, o, gt_model ? &*gt_model : nullptr, oo, more);
  s["loop_s"] = more["loop_s"];
  out.Commit();
  nlohmann::json brief;
  for (const char* k : {"status", "message", "frames", "frames_with_pose", "frames_lost", "frames_unreadable", "frames_skipped",
                        "keyframes", "mesh_updates", "track_fps", "first_mesh_ms", "add_auc",
                        "adds_auc", "cd_x1e3_prior", "cd_x1e3_final", "peak_rss_mib", "loop_s"})
    if (s.contains(k)) brief[k] = s[k];
  brief["layout"] = ToString(scene.layout());
  brief["mask"] = o.MaskName();
  brief["out"] = io.out_dir;
  (io.stream_poses ? std::cerr : std::cout) << brief.dump(1) << "\n";
  if (run.status == RunStatus::kOk) return 0;
  if (run.status == RunStatus::kPartial) return 4;
  return 3;
}

void AddTrack(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "track", "dreamer + tracking + mesh updates over a BOP scene (the whole pipeline)");
  struct Args {
    std::string prior = "builtin", mode = ToString(UpdateOptions().mode), config, prompt;
    TrackIo io;
    std::vector<std::string> prior_cmd;
    RunSceneOptions o;
    OutputOptions oo;
    bool no_update = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--scene", a->io.scene_dir,
                  "scene folder: BOP, FoundationPose/BundleSDF (rgb/ depth/ cam_K.txt [masks/]) or TUM "
                  "RGB-D (rgb.txt depth.txt)")
      ->required();
  AddSceneOptions(cmd, &a->io.scene);
  cmd->add_option("--obj-id", a->o.obj_id, "object id (dataset masks, GT)")->capture_default_str();
  cmd->add_option("--mask", a->io.mask,
                  "auto (BOP: gt, FoundationPose: first, TUM: tabletop) | gt (the layout's masks, every "
                  "frame) | first (the start frame's only) | tabletop | folder of <im_id:06d>.png")
      ->capture_default_str();
  cmd->add_option("--prompt", a->prompt, "tabletop segmenter: a pixel u,v on the object in the start frame");
  cmd->add_flag("--follow", a->o.follow.enabled,
                "take frames as they appear in the scene folder (a camera driver writing files)");
  cmd->add_option("--idle-timeout", a->o.follow.idle_timeout_s, "--follow: stop after this long without a new frame [s]")
      ->capture_default_str();
  cmd->add_flag("--latest", a->o.follow.latest_only,
                "--follow: when frames queue up, track the newest and skip the rest (skipped_stale)");
  cmd->add_flag("--stream-poses", a->io.stream_poses,
                "one JSON line per frame on stdout (pose, status, score, oriented box); the summary goes to stderr");
  cmd->add_option("--prior", a->prior, "builtin | external")
      ->check(CLI::IsMember({"builtin", "external"}));
  cmd->add_option("--prior-cmd", a->prior_cmd, "external prior command (argv; DESIGN.md §3)");
  cmd->add_option("--prior-timeout", a->o.pipeline.dreamer.external.timeout_s, "[s]")
      ->capture_default_str();
  cmd->add_option("--viewpoints", a->o.pipeline.viewpoints.count, "N on the viewpoint sphere")
      ->capture_default_str();
  cmd->add_option("--viewpoint-tolerance", a->o.pipeline.viewpoints.tolerance_deg, "[deg]")
      ->capture_default_str();
  cmd->add_option("--max-points", a->o.pipeline.update.max_points, "FPS budget of an update")
      ->capture_default_str();
  cmd->add_option("--update-mode", a->mode, "nearest (paper) | carve | fuse (default)")
      ->check(CLI::IsMember({"nearest", "carve", "fuse"}));
  cmd->add_option("--fuse-min-piece", a->o.pipeline.update.fuse_min_piece,
                  "fuse updates: drop mesh pieces below this share of the largest piece's area")
      ->capture_default_str();
  cmd->add_option("--fuse-piece-support", a->o.pipeline.update.fuse_piece_support,
                  "fuse updates: drop pieces (but the largest) with less than this share of "
                  "measured vertices")
      ->capture_default_str();
  cmd->add_flag("--no-update", a->no_update, "keep the dreamer's mesh");
  cmd->add_flag("!--no-gate", a->o.pipeline.gate.enabled,
                "swap in every update, also one that explains the recent keyframes' depth worse than the mesh in use");
  cmd->add_flag("!--no-color-fusion", a->o.pipeline.fusion.enabled,
                "keep the mesh's colours (do not paint the tracked frames' colours onto it)");
  cmd->add_option("--fuse-every", a->o.pipeline.fusion.every_frames, "fuse the colours of every n-th tracked frame")
      ->capture_default_str();
  cmd->add_option("--fuse-refresh", a->o.pipeline.fusion.refresh_fused,
                  "hand the fused colours to the tracker every n-th fused frame")
      ->capture_default_str();
  cmd->add_option("--new-surface-share", a->o.pipeline.new_surface_share,
                  "a frame seeing this share of surface no keyframe measured becomes a keyframe (0: off)")
      ->capture_default_str();
  AddTrackerFlags(cmd, &a->o.pipeline.tracker);
  cmd->add_option("--rotation-damping", a->o.pipeline.tracker.refine.rotation_damping,
                  "damping floor of each tracking step's rotation, a share of its mean curvature")
      ->capture_default_str();
  cmd->add_option("--unseen-color-weight", a->o.pipeline.tracker.refine.unseen_color_weight,
                  "photometric weight of the colours the prior invented (the unseen side), against "
                  "1 for measured ones")
      ->capture_default_str();
  cmd->add_option("--swap-after", a->o.pipeline.swap_after_frames,
                  "frames until an update is swapped in (-1: as soon as done)")
      ->capture_default_str();
  cmd->add_option("--update-threads", a->o.pipeline.update_threads,
                  "OpenMP threads of the background mesh update (0: all; 1 leaves the other cores to tracking)")
      ->capture_default_str();
  cmd->add_option("--camera-fps", a->o.camera_fps,
                  "hand frames over no faster than this [Hz]; 0: as fast as tracking")
      ->capture_default_str();
  cmd->add_option("--model", a->io.model_path,
                  "GT mesh for ADD/Chamfer; default: the scene's models/ if present");
  cmd->add_option("--report-every", a->oo.report_every, "report panels every k-th frame")
      ->capture_default_str();
  cmd->add_flag("--quiet", a->io.quiet, "no progress bar");
  cmd->add_flag("--strict", a->o.strict,
                "stop (exit 2) at an unreadable frame instead of skipping it (frame_unreadable)");
  cmd->add_flag("!--no-report", a->oo.report, "skip report/");
  AddDreamerConfig(cmd, &a->config);
  cmd->add_option("--out", a->io.out_dir, "output folder")->required();
  cmd->callback([a] {
    if (!a->prompt.empty()) a->o.prompt_px = ParsePixel(a->prompt, "--prompt");
    a->o.pipeline.dreamer.backend = PriorBackendFromString(a->prior);
    a->o.pipeline.dreamer.external.command = a->prior_cmd;
    a->o.pipeline.dreamer = WithDreamerConfig(a->o.pipeline.dreamer, a->config);
    a->o.pipeline.update.mode = ReplaceModeFromString(a->mode);
    a->o.pipeline.updates = !a->no_update;
    const DreamerOptions& d = a->o.pipeline.dreamer;  // after the flags and the config
    Require(d.backend != PriorBackend::kExternal || !d.external.command.empty(), "--prior-cmd",
            "needed with --prior external");
    const int code =
        RunTrackToDir(a->io, a->o, a->oo, {{"scene", a->io.scene_dir}, {"prior_cmd", d.external.command}});
    if (code != 0) throw ExitCode{code};
  });
}

}  // namespace hippo::cli
