#pragma once
// `hippo synth`: renders a BOP-format test scene of one object standing on a
// textured table along a camera trajectory, with optional sensor noise.
#include <filesystem>
#include <string>

#include "hippo/geometry/rasterizer.h"
#include "hippo/synth/sensor_noise.h"
#include "hippo/synth/trajectory.h"
#include "hippo/types/mesh.h"

namespace hippo {

// A board that slides across the line of sight to the object (issue 18):
// it enters from the left at `start_frame`, covers the object fully in the
// middle of its crossing and leaves on the right `frames` frames later, so a
// sequence goes partial -> full -> partial occlusion -> free. It hangs in the
// camera frame at `depth_ratio` of the object's distance; its side is
// `size_ratio` times the diameter of the object's bounding sphere there, so
// the object is fully hidden for at least (size_ratio - 1) / (size_ratio + 1)
// of the crossing (more where its outline is narrower than the sphere).
struct OccluderOptions {
  int start_frame = -1;      // -1: no occluder
  int frames = 30;           // frames the crossing takes
  double depth_ratio = 0.5;  // board distance / object distance, in (0, 1)
  double size_ratio = 3.0;   // board side / bounding-sphere diameter at the board, > 1
  bool enabled() const { return start_frame >= 0; }
  // The board centre's offset along the camera's x axis at frame k, in
  // bounding-sphere radii at the board's depth; false when there is no board
  // at frame k (before or after its crossing).
  bool OffsetAt(int k, double* offset_radii) const;
  void Check() const;
};

struct SynthOptions {
  TrajectoryOptions trajectory;  // distance_m <= 0: fit the object in view
  int width = 0, height = 0;     // [px]; 0: 512×512 for loop16, else 640×480
  double focal_px = 0;           // fx = fy [px]; 0: 0.96 × width (D435 colour-like)
  bool table = true;             // textured table plane under the object
  double table_size_m = 1.2;
  std::string up_axis = "z";     // model axis that points up: x y z -x -y -z
  // How the object rests on the table: "upright" (on its base, `up_axis` up) or "side"
  // (the up axis laid horizontal: from upright, turned +90° about the longer of its two
  // horizontal AABB axes, the lower of the two such turns, so that the shorter horizontal
  // extent becomes the height; the up axis ends along world -y or +x; see WorldFromModel).
  // A tall object (a bottle, a box on its end) then lies on its broadest side; a flat one
  // whose up axis is its thin axis (YCB-V scissors, banana, gelatin box) stands on its long edge.
  std::string pose = "upright";
  int obj_id = 1;
  double depth_scale = 0.1;      // BOP depth unit [mm per PNG count]
  DepthNoiseOptions depth_noise;
  ColorNoiseOptions color_noise;
  ShadeOptions shade;
  OccluderOptions occluder;
  unsigned seed = 0;             // noise seed (trajectory has its own)
  int threads = 2;               // frames rendered in parallel
  void Check() const;
};

struct SynthResult {
  int num_frames = 0;
  double render_ms_mean = 0;  // rasterise + shade per frame, one thread [ms]
  double total_s = 0;         // including noise and file writing [s]
};

// Writes rgb/ depth/ mask/ mask_visib/ scene_camera.json scene_gt.json
// scene_gt_info.json and models/ (obj_XXXXXX.ply in mm, models_info.json)
// into `out_dir`, which appears only when everything was written.
SynthResult SynthesizeScene(const Mesh& model, const SynthOptions& options,
                            const std::filesystem::path& out_dir);

// Where synth puts the model: up axis and pose as in `options`, centred over the world
// origin in x and y, lowest point at z = 0 (the table plane). The GT poses are
// cam_from_world × this.
Eigen::Isometry3d WorldFromModel(const Mesh& model, const SynthOptions& options);

// The model's bounding-sphere radius about its AABB centre [m].
double BoundingRadius(const Mesh& mesh);

}  // namespace hippo
