// `hippo track-only`: model-based tracking of one object through a BOP scene
// from its first GT pose or by registration on the first frame.
#include <algorithm>
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "hippo/eval/sequence_eval.h"
#include "hippo/io/mesh_io.h"
#include "hippo/track/sequence.h"
#include "hippo/util/error.h"
#include "hippo/util/files.h"
#include "hippo/util/json_file.h"
#include "hippo/util/stats.h"

namespace hippo::cli {

void AddTrackerFlags(CLI::App* cmd, TrackerOptions* o) {
  cmd->add_option("--threads", o->threads,
                  "tracker threads per frame (0: one or all, whichever has cost less lately)")
      ->capture_default_str();
  cmd->add_flag(
      "!--absolute-scores", o->relative_scores,
      "judge the track by the fixed lost/recover scores, not by shares of the first frame's score");
  cmd->add_option("--velocity-gain", o->velocity_gain,
                  "share of the last frame-to-frame motion each frame starts from (0: off)")
      ->capture_default_str();
  cmd->add_option(
         "--spin-check-drop", o->spin.drop,
         "try turns about the object's up axis when a frame's score falls this share below the "
         "recent ones (0: off)")
      ->capture_default_str();
  cmd->add_option("--color-fine-weight", o->refine.color_fine_weight,
                  "share of the colour weight on the finest pyramid level (the crop's pixels)")
      ->capture_default_str();
  cmd->add_option("--depth-band", o->refine.crop.depth_band_m,
                  "observed depth is interpolated where its 4 pixels span less than this [m] (0: "
                  "nearest pixel)")
      ->capture_default_str();
  cmd->add_option("--spin-screen-keep", o->spin.screen_keep,
                  "spin check: turns refined in full after a cheap screen of all (0: no screen)")
      ->capture_default_str();
  cmd->add_option("--spin-screen-crop", o->spin.screen_crop_px,
                  "spin check: the screen's crop side [px]")
      ->capture_default_str();
  cmd->add_option("--spin-axis-share", o->spin.axis_share,
                  "spin check: turn about the mesh's symmetry axis when turning it there moves its "
                  "surface at most this share of a turn about z (0: always z)")
      ->capture_default_str();
  cmd->add_option("--spin-screen-apart", o->spin.screen_apart_deg,
                  "spin check: turns kept after the screen at least this far apart [deg]")
      ->capture_default_str();
}

void AddTrackOnly(CLI::App& app) {
  auto* cmd = app.add_subcommand("track-only",
                                 "track a known mesh through a BOP scene from the first GT pose");
  struct Args {
    std::string scene, model, out, init = "gt";
    SceneOptions scene_options;
    SequenceOptions o;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--scene", a->scene, "scene folder with GT poses (BOP, or FoundationPose with annotated_poses/)")
      ->required();
  AddSceneOptions(cmd, &a->scene_options);
  cmd->add_option("--obj-id", a->o.obj_id, "object id")->capture_default_str();
  cmd->add_option("--model", a->model, "mesh (PLY mm / OBJ m); default: the scene's models/");
  cmd->add_option("--init", a->init, "gt | register (on the first frame's GT mask)")
      ->check(CLI::IsMember({"gt", "register"}));
  cmd->add_option("--iterations", a->o.tracker.refine.iterations, "refiner iterations per frame")
      ->capture_default_str();
  cmd->add_option("--color-iterations", a->o.tracker.refine.color_iterations,
                  "the appearance term runs in the last N iterations")
      ->capture_default_str();
  cmd->add_option("--color-levels", a->o.tracker.refine.color_levels,
                  "pyramid levels of the appearance term (1: the crop only)")
      ->capture_default_str();
  cmd->add_option("--level-iterations", a->o.tracker.refine.level_iterations,
                  "Gauss-Newton steps on each pyramid level per render")
      ->capture_default_str();
  cmd->add_option("--color-weight", a->o.tracker.refine.color_weight,
                  "metres of depth residual per unit of normalised intensity")
      ->capture_default_str();
  cmd->add_option("--max-rotation-step", a->o.tracker.refine.max_rotation_step_deg,
                  "rotation clamp of a render's first Gauss-Newton step [deg]")
      ->capture_default_str();
  cmd->add_option("--rotation-damping", a->o.tracker.refine.rotation_damping,
                  "damping floor of each step's rotation, a share of its mean curvature")
      ->capture_default_str();
  cmd->add_option("--fine-rotation-step", a->o.tracker.refine.fine_rotation_step_deg,
                  "rotation clamp of its later steps [deg]")
      ->capture_default_str();
  cmd->add_flag("--silhouette-rotates", a->o.tracker.refine.silhouette_rotates,
                "the silhouette term also turns the pose");
  cmd->add_flag("!--no-coarse", a->o.tracker.refine.coarse_to_fine,
                "all iterations at the full crop size");
  cmd->add_option("--crop", a->o.tracker.refine.crop.size, "crop side [px]")->capture_default_str();
  cmd->add_flag("--color,!--no-color", a->o.tracker.refine.use_color,
                "appearance term (default on)");
  AddTrackerFlags(cmd, &a->o.tracker);
  cmd->add_flag("--gt-mask", a->o.use_gt_mask, "give the dataset mask to the score");
  cmd->add_option("--out", a->out, "output folder")->required();
  cmd->callback([a] {
    const Scene scene = Scene::Open(a->scene, a->scene_options);
    std::optional<fs::path> model =
        a->model.empty() ? scene.FindModel(a->o.obj_id) : std::optional<fs::path>(a->model);
    Require(model.has_value(), a->scene, "no model found; pass --model");
    const Mesh mesh = ReadMesh(*model);
    a->o.init_register = a->init == "register";
    if (a->o.init_register) a->o.use_gt_mask = true;
    const SequenceResult r = TrackSceneFromGt(scene, mesh, a->o);
    PoseEvalOptions po;
    po.obj_id = a->o.obj_id;
    const PoseEvalResult e = EvaluatePoses(scene.gt(), r.poses, mesh, po);
    nlohmann::json j = {{"frames", r.poses.size()},
                        {"median_ms", Median(r.ms)},
                        {"fps", 1000.0 / std::max(1e-9, Median(r.ms))},
                        {"eval", e.ToJson()},
                        {"lost_frames", std::count(r.status.begin(), r.status.end(), TrackStatus::kLost)}};
    StagedDir out(a->out);
    WriteResultsCsv(out.path() / "poses.csv", r.poses);
    std::vector<std::string> status;
    for (const TrackStatus s : r.status) status.push_back(ToString(s));
    WriteJsonFile(out.path() / "timings.json", {{"per_frame_ms", r.ms}, {"threads", r.threads}, {"status", status}});
    WriteJsonFile(out.path() / "options.json",
                  {{"obj_id", a->o.obj_id},
                   {"iterations", a->o.tracker.refine.iterations},
                   {"crop", a->o.tracker.refine.crop.size},
                   {"depth_band_m", a->o.tracker.refine.crop.depth_band_m},
                   {"use_color", a->o.tracker.refine.use_color},
                   {"color_levels", a->o.tracker.refine.color_levels},
                   {"level_iterations", a->o.tracker.refine.level_iterations},
                   {"color_weight", a->o.tracker.refine.color_weight},
                   {"color_fine_weight", a->o.tracker.refine.color_fine_weight},
                   {"max_rotation_step_deg", a->o.tracker.refine.max_rotation_step_deg},
                   {"fine_rotation_step_deg", a->o.tracker.refine.fine_rotation_step_deg},
                   {"rotation_damping", a->o.tracker.refine.rotation_damping},
                   {"velocity_gain", a->o.tracker.velocity_gain},
                   {"spin_check_drop", a->o.tracker.spin.drop},
                   {"spin_screen_keep", a->o.tracker.spin.screen_keep},
                   {"spin_screen_crop_px", a->o.tracker.spin.screen_crop_px},
                   {"spin_screen_apart_deg", a->o.tracker.spin.screen_apart_deg},
                   {"spin_axis_share", a->o.tracker.spin.axis_share},
                   {"relative_scores", a->o.tracker.relative_scores},
                   {"threads", a->o.tracker.threads},
                   {"gt_mask", a->o.use_gt_mask},
                   {"model", model->string()}});
    out.Commit();
    std::cout << j.dump(1) << "\n";
  });
}

}  // namespace hippo::cli
