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
  // A non-finite coordinate reads texel (0, 0): floor(NaN) cast to int is
  // undefined (found by fuzzing; the readers also reject such files).
  auto wrap = [](double t) { return !std::isfinite(t) ? 0.0 : (t >= 0 && t <= 1) ? t : t - std::floor(t); };
  const double x = wrap(u) * w - 0.5;
  const double y = (1.0 - wrap(v)) * h - 0.5;
  const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  // The four texel addresses once (wrap in u, clamp in v), then the channels.
  const int xa = ((x0 % w) + w) % w, xb = (xa + 1) % w;
  const int ya = std::clamp(y0, 0, h - 1), yb = std::clamp(y0 + 1, 0, h - 1);
  const uint8_t* d = tex.data_.data();
  const size_t i00 = (size_t(ya) * w + xa) * ch, i10 = (size_t(ya) * w + xb) * ch;
  const size_t i01 = (size_t(yb) * w + xa) * ch, i11 = (size_t(yb) * w + xb) * ch;
  const double w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy, w11 = fx * fy;
  Eigen::Vector3d rgb;
  for (int c = 0; c < 3; ++c) {
    const int k = std::min(c, ch - 1);
    rgb[c] = (w00 * d[i00 + k] + w10 * d[i10 + k] + w01 * d[i01 + k] + w11 * d[i11 + k]) / 255.0;
  }
  return rgb;
}

open3d::geometry::Image ShrinkTexture(const open3d::geometry::Image& tex, int max_side) {
  Require(max_side >= 1, "ShrinkTexture", "max_side must be >= 1");
  int f = 1;
  while (std::max(tex.width_, tex.height_) / f > max_side && tex.width_ % (2 * f) == 0 &&
         tex.height_ % (2 * f) == 0)
    f *= 2;
  if (f == 1 || tex.bytes_per_channel_ != 1) return tex;
  // Box filter over f × f texels: the texture seen from a crop is minified,
  // and the mean is what a pixel sees (no aliasing).
  open3d::geometry::Image out;
  const int ch = tex.num_of_channels_;
  out.Prepare(tex.width_ / f, tex.height_ / f, ch, 1);
  for (int y = 0; y < out.height_; ++y)
    for (int x = 0; x < out.width_; ++x)
      for (int c = 0; c < ch; ++c) {
        int sum = 0;
        for (int dy = 0; dy < f; ++dy)
          for (int dx = 0; dx < f; ++dx)
            sum += tex.data_[(size_t(y * f + dy) * tex.width_ + x * f + dx) * ch + c];
        out.data_[(size_t(y) * out.width_ + x) * ch + c] = uint8_t((sum + f * f / 2) / (f * f));
      }
  return out;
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
