#include <iostream>

#include "commands.h"
#include "hippo/util/files.h"
#include <nlohmann/json.hpp>
#include "hippo/io/mesh_io.h"
#include "hippo/synth/procedural.h"
#include "hippo/synth/synth.h"
#include "hippo/util/error.h"

namespace hippo::cli {

void AddSynth(CLI::App& app) {
  auto* cmd = app.add_subcommand("synth", "render a BOP-format RGB-D test scene of a mesh");
  struct Args {
    std::string mesh, out, units = "auto", trajectory = "orbit";
    bool paint = false;
    bool noise = false;
    SynthOptions o;
  };
  auto args = std::make_shared<Args>();
  SynthOptions& o = args->o;
  cmd->add_option("--mesh", args->mesh, "PLY (mm) or OBJ (m) mesh; default: the demo object");
  cmd->add_option("--units", args->units, "mesh units: auto (PLY mm, OBJ m), mm, m")
      ->check(CLI::IsMember({"auto", "mm", "m"}));
  cmd->add_option("--out", args->out, "output scene folder")->required();
  cmd->add_option("--trajectory", args->trajectory, "loop16 | orbit | handheld | views")
      ->capture_default_str();
  cmd->add_option("--frames", o.trajectory.num_frames, "frames (orbit, handheld)")->capture_default_str();
  cmd->add_option("--distance", o.trajectory.distance_m, "camera distance [m]; 0 = fit the object");
  cmd->add_option("--elevation", o.trajectory.elevation_deg, "mean elevation [deg]")->capture_default_str();
  cmd->add_option("--width", o.width, "image width [px]; 0 = 512 (loop16) or 640");
  cmd->add_option("--height", o.height, "image height [px]; 0 = 512 (loop16) or 480");
  cmd->add_option("--focal", o.focal_px, "focal length [px]; 0 = 0.96 × width");
  cmd->add_option("--up", o.up_axis, "model axis pointing up")->capture_default_str();
  cmd->add_option("--pose", o.pose,
                  "upright | side (up axis laid horizontal: turned 90° about its longer horizontal axis)")
      ->check(CLI::IsMember({"upright", "side"}))
      ->capture_default_str();
  cmd->add_option("--azimuths", o.trajectory.view_azimuths,
                  "views: azimuths per elevation, 360°/N apart from 0° (12 = every 30°)")
      ->capture_default_str();
  cmd->add_option("--elevations", o.trajectory.view_elevations_deg,
                  "views: elevations [deg], comma separated; frame k = elevation (k / azimuths), azimuth (k % azimuths)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--obj-id", o.obj_id, "BOP object id")->capture_default_str();
  cmd->add_flag("--noise", args->noise, "D435-like depth noise and RGB noise");
  cmd->add_flag("!--no-table", o.table, "no table plane");
  cmd->add_option("--seed", o.seed, "noise seed")->capture_default_str();
  cmd->add_option("--trajectory-seed", o.trajectory.seed, "handheld jitter seed")->capture_default_str();
  cmd->add_option("--threads", o.threads, "render threads")->capture_default_str();
  cmd->add_option("--occluder-start", o.occluder.start_frame,
                  "frame at which a board starts to slide across the line of sight (-1: none)")
      ->capture_default_str();
  cmd->add_option("--occluder-frames", o.occluder.frames,
                  "frames its crossing takes (partial, then full for half of them, then partial)")
      ->capture_default_str();
  cmd->add_flag("--paint", args->paint,
                "replace the mesh's appearance with a procedural, non-repeating colouring (geometry-only models)");
  cmd->callback([args] {
    SynthOptions opt = args->o;
    opt.trajectory.kind = TrajectoryKindFromString(args->trajectory);
    opt.depth_noise.enabled = opt.color_noise.enabled = args->noise;
    Mesh mesh;
    if (args->mesh.empty()) {
      mesh = MakeDemoObject();
    } else {
      MeshReadOptions ro;
      ro.units = args->units == "mm" ? MeshUnits::kMillimetres
                 : args->units == "m" ? MeshUnits::kMetres
                                      : MeshUnits::kAuto;
      mesh = ReadMesh(args->mesh, ro);
    }
    if (args->paint) PaintProcedural(&mesh);
    const SynthResult r = SynthesizeScene(mesh, opt, args->out);
    nlohmann::json j = {{"scene", args->out},
                        {"frames", r.num_frames},
                        {"render_ms_mean", r.render_ms_mean},
                        {"total_s", r.total_s}};
    if (opt.trajectory.kind == TrajectoryKind::kViews) {
      nlohmann::json views = nlohmann::json::array();
      for (int k = 0; k < r.num_frames; ++k) {
        double az, el;
        ViewAngles(opt.trajectory, k, &az, &el);
        views.push_back({{"im_id", k}, {"azimuth_deg", az}, {"elevation_deg", el}});
      }
      j["pose"] = opt.pose;
      j["views"] = views;
    }
    std::cout << j.dump(1) << "\n";
  });
}

}  // namespace hippo::cli
