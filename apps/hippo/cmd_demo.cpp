// `hippo demo`: the main job on data the project generates itself: render a
// noisy orbit of the procedural demo object (D435-like depth noise), then run
// the whole pipeline on it (dreamer on the first frame, tracking, mesh
// updates at keyframes) and write the outputs and the visual report.
#include <iostream>

#include "commands.h"
#include "hippo/synth/procedural.h"
#include "hippo/synth/synth.h"
#include "hippo/util/files.h"

namespace hippo::cli {

void AddDemo(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "render the demo sequence and run the whole pipeline on it");
  auto out = std::make_shared<std::string>("demo_out");
  auto frames = std::make_shared<int>(120);
  cmd->add_option("--out", *out, "output folder")->capture_default_str();
  cmd->add_option("--frames", *frames, "frames of the orbit")->capture_default_str();
  cmd->callback([out, frames] {
    const fs::path dir = *out;
    SynthOptions so;
    so.trajectory.kind = TrajectoryKind::kOrbit;
    so.trajectory.num_frames = *frames;
    so.depth_noise.enabled = so.color_noise.enabled = true;
    std::cerr << "demo: rendering " << *frames << " noisy RGB-D frames of the demo object into "
              << (dir / "scene").string() << "\n";
    SynthesizeScene(MakeDemoObject(), so, dir / "scene");
    std::cerr << "demo: dreamer on the first frame, then tracking and mesh updates...\n";
    RunSceneOptions ro;
    ro.obj_id = so.obj_id;
    OutputOptions oo;
    oo.report_every = std::max(1, *frames / 8);
    TrackIo io;
    io.scene_dir = (dir / "scene").string();
    io.out_dir = (dir / "track").string();
    const int code = RunTrackToDir(io, ro, oo, {{"scene", io.scene_dir}, {"demo", true}});
    std::cerr << "demo: report: " << (dir / "track" / "report" / "index.html").string() << "\n";
    if (code != 0) throw ExitCode{code};
  });
}

}  // namespace hippo::cli
