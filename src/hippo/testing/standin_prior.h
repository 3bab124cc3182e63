#pragma once
// A stand-in for the learned image-to-3D prior (DESIGN.md §3), for tests and
// benchmarks without weights: it answers a job folder with a known mesh,
// posed, scaled about the camera centre by an arbitrary factor (as MASt3R's
// up-to-scale reconstruction would be), with noise and outliers.
#include <Eigen/Geometry>
#include <filesystem>

#include "hippo/types/mesh.h"

namespace hippo {

struct StandinOptions {
  double scale = 1.0;        // the unknown scale the dreamer must recover
  double noise = 0.003;      // Gaussian noise, fraction of the model diameter
  double outliers = 0.02;    // fraction of points replaced by uniform outliers
  int prior_points = 20000;  // surface samples of the complete prior
  unsigned seed = 0;
  void Check() const;
};

// Reads job/input/{camera.json, mask.png}, writes job/output/{prior.ply,
// first_view.ply, meta.json}.
void GenerateStandinPrior(const Mesh& model, const Eigen::Isometry3d& cam_from_model,
                          const std::filesystem::path& job, const StandinOptions& options);

}  // namespace hippo
