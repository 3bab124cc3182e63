#pragma once
// The external (learned) prior protocol of DESIGN.md §3: hippo writes a job
// folder, runs the user's command (argv, no shell) with the folder as its
// last argument under a time limit, and reads back output/prior.ply and
// output/first_view.ply (coloured point clouds, camera frame, unknown scale).
#include <filesystem>
#include <string>
#include <vector>

#include "hippo/types/frame.h"
#include "hippo/types/mesh.h"

namespace hippo {

struct ExternalPriorOptions {
  std::vector<std::string> command;  // argv; the job folder is appended
  double timeout_s = 600;            // the command is killed after this [s]
  std::string job_dir;               // empty: a fresh temporary folder
  bool keep_job = false;             // keep a temporary job folder
  // An output PLY larger than this is rejected before it is read, so a runaway
  // command cannot make hippo allocate without bound (reading takes at most
  // ~10x the file size) [MB].
  double max_output_mb = 256;
  void Check() const;
};

struct ExternalPrior {
  PointCloud prior;       // complete object, camera frame, up to scale
  PointCloud first_view;  // the original view's estimated points, same scale
  std::string meta;       // output/meta.json as text, if any
};

// Throws InputError for a failing command (exit code, signal, time-out) or a
// missing or malformed output, naming the file or the command.
ExternalPrior RunExternalPrior(const RgbdFrame& frame, const MaskImage& mask,
                               const ExternalPriorOptions& options);

// Reads a job folder's output/ (prior.ply, first_view.ply, meta.json) with the
// checks of RunExternalPrior. Exposed for the fuzz target and tests.
ExternalPrior ReadExternalPriorOutput(const std::filesystem::path& output_dir,
                                      const ExternalPriorOptions& options);

// Writes the job folder's input/ (rgb.png, mask.png, depth.png in mm,
// camera.json). Exposed for stand-in generators and tests.
void WriteJobInput(const std::filesystem::path& job, const RgbdFrame& frame, const MaskImage& mask);

}  // namespace hippo
