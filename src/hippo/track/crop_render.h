#pragma once
// The refiner's renderer: a lean z-buffer rasteriser for one mesh in a small
// crop (paper §III-B renders the mesh at each pose hypothesis). It outputs
// only what render-and-compare reads, depth, camera-frame normals and albedo
// intensity, in float, into buffers that are reused from call to call. The
// general synth Rasterizer (several meshes, RGB, shading) costs about three
// times as much per crop; this one also culls back faces, but only for meshes
// checked to be closed and consistently oriented (a YCB scan's winding is not
// always reliable, and culling a wrongly wound face makes a hole).
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "hippo/types/camera.h"
#include "hippo/types/mesh.h"

namespace hippo {

// One render, size × size pixels, row-major. depth 0 = background.
struct CropRender {
  int size = 0;
  std::vector<float> depth;             // camera-frame z [m]
  std::vector<Eigen::Vector3f> normal;  // unit, camera frame, facing the camera
  std::vector<float> gray;              // albedo intensity in [0, 1]
  std::vector<float> weight;            // the photometric weight of `gray` (empty: all 1)
  int covered = 0;                      // pixels with depth > 0
};

class CropRenderer {
 public:
  // Takes the geometry, vertex normals (computed if missing) and the texture
  // (converted to intensity, box-filtered to at most texture_max_px) or the
  // vertex colours. `vertex_weight` (one per vertex, or empty) is rendered
  // into CropRender::weight. Throws InputError for a mesh without faces.
  CropRenderer(const Mesh& mesh, int texture_max_px, std::vector<float> vertex_weight = {});

  // Renders with the square crop intrinsics K (K.width = K.height = size).
  // Triangles with a vertex nearer than near_m are dropped (the object is
  // never that close to the camera when it can be tracked).
  void Render(const Intrinsics& K, const Eigen::Isometry3d& cam_from_obj, CropRender* out,
              double near_m = 0.01) const;

  // A copy with new vertex colours (one per vertex, RGB in [0, 1]) and
  // weights (one per vertex, or empty: none), the geometry shared in value:
  // O(vertices), for colours fused while tracking (update/color_fusion.h).
  // Throws InputError for a textured mesh's renderer or wrong sizes.
  CropRenderer WithVertexColors(const std::vector<Eigen::Vector3d>& colors,
                                std::vector<float> vertex_weight) const;

  bool culls_back_faces() const { return cull_sign_ != 0; }
  int triangles() const { return int(tri_.size()); }

 private:
  std::vector<Eigen::Vector3f> v_, n_;
  std::vector<Eigen::Vector3i> tri_;
  std::vector<float> vertex_gray_;   // used without a texture
  std::vector<float> vertex_weight_; // empty: no weight channel
  std::vector<Eigen::Vector2f> uv_;  // 3 per triangle, in texel units (x right, y down)
  std::vector<uint8_t> tex_;         // intensity texture
  int tex_w_ = 0, tex_h_ = 0;
  int cull_sign_ = 0;  // +1: outward winding, -1: inward, 0: do not cull
};

}  // namespace hippo
