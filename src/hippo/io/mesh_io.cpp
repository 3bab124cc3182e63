#include "hippo/io/mesh_io.h"

#include <algorithm>
#include <cmath>

#include "hippo/util/error.h"
#include "hippo/util/files.h"

namespace hippo {

Mesh ReadMesh(const fs::path& path, const MeshReadOptions& options) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  Require(ext == ".ply" || ext == ".obj", path.string(),
          "unsupported mesh format '" + ext + "' (expected .ply or .obj)");
  Mesh mesh = ext == ".ply" ? detail::ReadPly(path) : detail::ReadObj(path, options.load_texture);
  if (!options.load_texture) {
    mesh.textures_.clear();
    mesh.triangle_uvs_.clear();
    mesh.triangle_material_ids_.clear();
  }
  MeshUnits units = options.units;
  if (units == MeshUnits::kAuto) units = ext == ".ply" ? MeshUnits::kMillimetres : MeshUnits::kMetres;
  if (units == MeshUnits::kMillimetres) {
    for (auto& v : mesh.vertices_) v *= 1e-3;
  }
  for (auto& n : mesh.vertex_normals_) {
    const double len = n.norm();
    if (len > 0) n /= len;
  }
  return mesh;
}

Eigen::Vector3d SampleTexture(const open3d::geometry::Image& tex, double u, double v) {
  // OBJ convention: v = 0 is the bottom row. Wrap-around addressing.
  const int w = tex.width_, h = tex.height_, ch = tex.num_of_channels_;
  // Coordinates inside [0, 1] are used as they are (v = 1 is the top row);
  // only those outside wrap around.
  auto wrap = [](double t) { return (t >= 0 && t <= 1) ? t : t - std::floor(t); };
  const double x = wrap(u) * w - 0.5;
  const double y = (1.0 - wrap(v)) * h - 0.5;
  const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  auto px = [&](int xi, int yi, int c) {
    xi = ((xi % w) + w) % w;
    yi = std::clamp(yi, 0, h - 1);
    return double(tex.data_[(size_t(yi) * w + xi) * ch + std::min(c, ch - 1)]);
  };
  Eigen::Vector3d rgb;
  for (int c = 0; c < 3; ++c) {
    rgb[c] = ((1 - fx) * (1 - fy) * px(x0, y0, c) + fx * (1 - fy) * px(x0 + 1, y0, c) +
              (1 - fx) * fy * px(x0, y0 + 1, c) + fx * fy * px(x0 + 1, y0 + 1, c)) /
             255.0;
  }
  return rgb;
}

std::vector<Eigen::Vector3d> BakeVertexColors(const Mesh& mesh) {
  std::vector<Eigen::Vector3d> sum(mesh.vertices_.size(), Eigen::Vector3d::Zero());
  std::vector<int> count(mesh.vertices_.size(), 0);
  if (!HasTexture(mesh)) return std::vector<Eigen::Vector3d>(sum.size(), Eigen::Vector3d::Constant(0.7));
  for (size_t f = 0; f < mesh.triangles_.size(); ++f) {
    const int m = mesh.triangle_material_ids_.empty() ? 0 : mesh.triangle_material_ids_[f];
    const auto& tex = mesh.textures_[std::clamp(m, 0, int(mesh.textures_.size()) - 1)];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d& uv = mesh.triangle_uvs_[3 * f + k];
      sum[mesh.triangles_[f][k]] += SampleTexture(tex, uv.x(), uv.y());
      ++count[mesh.triangles_[f][k]];
    }
  }
  for (size_t v = 0; v < sum.size(); ++v)
    sum[v] = count[v] ? Eigen::Vector3d(sum[v] / count[v]) : Eigen::Vector3d::Constant(0.7);
  return sum;
}

}  // namespace hippo
