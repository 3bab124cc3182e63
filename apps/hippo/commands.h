#pragma once
// The hippo CLI is a table of subcommands, each a thin layer that fills a
// library options struct, calls the library and prints JSON.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "hippo/pipeline/run_outputs.h"
#include "hippo/track/tracker.h"

namespace hippo::cli {

void AddDemo(CLI::App& app);
void AddSynth(CLI::App& app);
void AddEval(CLI::App& app);
void AddBench(CLI::App& app);
void AddDream(CLI::App& app);
void AddStandinPrior(CLI::App& app);
void AddTrackOnly(CLI::App& app);
void AddBenchUpdate(CLI::App* bench);  // `bench update`, `bench recon`
void AddBenchRegister(CLI::App* bench);
void AddBenchSpin(CLI::App* bench);  // `bench spin`
void AddTrack(CLI::App& app);
void AddConvert(CLI::App& app);

// Where `hippo track` reads and writes, and how it talks.
struct TrackIo {
  std::string scene_dir, model_path, out_dir;
  SceneOptions scene;        // --camera, --tum-max-dt
  std::string mask = "auto"; // --mask, resolved once the layout is known
  bool quiet = false;        // no progress bar
  bool stream_poses = false; // a JSON line per frame on stdout; the brief goes to stderr
};

// `hippo track` into out_dir (staged); prints a brief JSON; returns the exit
// code (0 ok, 4 some frames lost, 3 no pose).
int RunTrackToDir(const TrackIo& io, RunSceneOptions options, const OutputOptions& output,
                  const nlohmann::json& extra);

// --camera and --tum-max-dt, shared by the commands that read scenes.
void AddSceneOptions(CLI::App* cmd, SceneOptions* o);
// --threads, --absolute-scores and --velocity-gain, shared by the commands
// that track (`track`, `track-only`).
void AddTrackerFlags(CLI::App* cmd, TrackerOptions* o);
// "u,v" → pixel; throws InputError naming `flag`.
Eigen::Vector2d ParsePixel(const std::string& text, const std::string& flag);


// `--dreamer-config FILE.json`: a patch of options.json's "dreamer" block
// (DreamerOptions::ToJson()), applied after the flags; an empty path returns
// `o` unchanged. Errors name the file and the key.
void AddDreamerConfig(CLI::App* cmd, std::string* path);
DreamerOptions WithDreamerConfig(const DreamerOptions& o, const std::string& path);

// Thrown by a subcommand to end with a given exit code after printing its
// own result (e.g. 3: ran, but produced no result; the status says why).
struct ExitCode {
  int code;
};

}  // namespace hippo::cli
