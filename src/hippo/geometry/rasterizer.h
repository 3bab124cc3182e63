#pragma once
// A CPU z-buffer rasteriser with a visibility buffer: Add() scan-converts
// meshes (depth, object index, triangle, perspective-correct barycentrics);
// Resolve() shades each visible pixel once (texture or vertex colour, Lambert).
// Chosen over ray casting because Open3D 0.16's ray casting returns no hits
// here (DESIGN.md §6) and a rasteriser needs no acceleration structure rebuild
// when the pose changes.
#include <Eigen/Geometry>
#include <vector>

#include "hippo/types/camera.h"
#include "hippo/types/image.h"
#include "hippo/types/mesh.h"

namespace hippo {

struct ShadeOptions {
  bool shading = true;         // Lambert shading; false = flat albedo
  double ambient = 0.45;       // ambient term [0, 1]
  double diffuse = 0.55;       // diffuse term [0, 1]
  // Direction towards the light in the camera frame (up-left of the camera).
  Eigen::Vector3d light_dir_cam{-0.3, -0.6, -1.0};
  Eigen::Vector3d background{0.25, 0.27, 0.3};  // RGB in [0, 1]
  bool normals = false;        // also output camera-frame unit normals
  void Check() const;
};

struct RenderResult {
  ColorImage color;             // RGB
  DepthImage depth;             // camera-frame z [m], 0 = nothing
  Image<int32_t> object_index;  // index of the Add() call, -1 = background
  Image<float> normal;          // ShadeOptions::normals: 3 channels, camera frame, facing the camera
};

class Rasterizer {
 public:
  explicit Rasterizer(const Intrinsics& camera, double near_m = 0.01);

  // Forgets all meshes and clears the buffers.
  void Clear();
  // Scan-converts `mesh` at cam_from_obj against what is already drawn and
  // returns its object index. The mesh must outlive Resolve().
  int Add(const Mesh& mesh, const Eigen::Isometry3d& cam_from_obj);
  // Pixels currently covered by object `index` (non-zero = covered).
  MaskImage Coverage(int index) const;
  // Depth only (cheap): the z-buffer as it is now.
  const DepthImage& depth() const { return depth_; }
  // Shades the visible surface.
  RenderResult Resolve(const ShadeOptions& options = {}) const;

 private:
  struct Drawn {
    const Mesh* mesh;
    Eigen::Isometry3d cam_from_obj;
  };
  void DrawTriangle(const Eigen::Vector3d* p, int object, int tri);

  Intrinsics camera_;
  double near_;
  std::vector<Drawn> drawn_;
  DepthImage depth_;
  Image<int32_t> object_, triangle_;
  Image<float> bary_;  // 2 channels: barycentric weights of vertices 1 and 2
};

}  // namespace hippo
