#include "hippo/synth/procedural.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "hippo/util/error.h"

namespace hippo {
namespace {

// Integer hash to [0, 1): value noise without global state.
double Hash(int x, int y, int s) {
  uint32_t h = uint32_t(x) * 374761393u + uint32_t(y) * 668265263u + uint32_t(s) * 2246822519u;
  h = (h ^ (h >> 13)) * 1274126177u;
  return double((h ^ (h >> 16)) & 0xffffff) / double(0x1000000);
}

double ValueNoise(double x, double y, int s) {
  const int xi = int(std::floor(x)), yi = int(std::floor(y));
  const double fx = x - xi, fy = y - yi;
  const double u = fx * fx * (3 - 2 * fx), v = fy * fy * (3 - 2 * fy);
  const double a = Hash(xi, yi, s), b = Hash(xi + 1, yi, s), c = Hash(xi, yi + 1, s),
               d = Hash(xi + 1, yi + 1, s);
  return (a * (1 - u) + b * u) * (1 - v) + (c * (1 - u) + d * u) * v;
}

open3d::geometry::Image NewTexture(int w, int h) {
  open3d::geometry::Image img;
  img.Prepare(w, h, 3, 1);
  return img;
}

void Put(open3d::geometry::Image* img, int x, int y, const Eigen::Vector3d& rgb) {
  for (int c = 0; c < 3; ++c)
    img->data_[(size_t(y) * img->width_ + x) * 3 + c] =
        uint8_t(std::lround(std::clamp(rgb[c], 0.0, 1.0) * 255));
}

// Pattern of face `f` at tile coordinates (s, t) in [0, 1]².
Eigen::Vector3d FacePattern(int f, double s, double t) {
  static const Eigen::Vector3d base[6] = {{0.85, 0.2, 0.15}, {0.15, 0.45, 0.85}, {0.95, 0.8, 0.2},
                                          {0.2, 0.7, 0.35},  {0.6, 0.25, 0.7},   {0.95, 0.55, 0.2}};
  const Eigen::Vector3d white(0.95, 0.95, 0.92), dark(0.1, 0.1, 0.12);
  Eigen::Vector3d c = base[f];
  switch (f) {
    case 0: c = std::fmod(s * 6 + t * 2, 1.0) < 0.5 ? base[f] : white; break;       // slanted stripes
    case 1: c = (int(s * 5) + int(t * 7)) % 2 ? base[f] : white; break;             // checker
    case 2: c = std::hypot(std::fmod(s * 4, 1.0) - 0.5, std::fmod(t * 4, 1.0) - 0.5) < 0.3 ? dark : base[f]; break;  // dots
    case 3: c = std::sin(t * 40 + 6 * std::sin(s * 8)) > 0 ? base[f] : white; break;  // waves
    case 4: c = (t > 0.7 || (s > 0.2 && s < 0.35)) ? white : base[f]; break;        // bar and band
    default: c = ValueNoise(s * 10, t * 10, 7) > 0.5 ? base[f] : dark; break;       // blotches
  }
  // An off-centre disc and a dark border make every face orientation unique.
  if (std::hypot(s - 0.3, t - 0.72) < 0.12) c = dark;
  if (s < 0.03 || s > 0.97 || t < 0.03 || t > 0.97) c = dark;
  return c * (0.85 + 0.15 * ValueNoise(s * 40, t * 40, f));
}

}  // namespace

Mesh MakeDemoObject(int subdiv) {
  Require(subdiv >= 1 && subdiv <= 400, "MakeDemoObject", "subdiv must be in [1, 400]");
  const Eigen::Vector3d half(0.04, 0.03, 0.07);
  const int tile = 256;
  Mesh mesh;
  mesh.textures_.push_back(NewTexture(3 * tile, 2 * tile));
  auto& tex = mesh.textures_[0];
  // Faces: +x, -x, +y, -y, +z, -z as (normal axis, sign); u and v span the face.
  const int axis[6] = {0, 0, 1, 1, 2, 2};
  const double sign[6] = {1, -1, 1, -1, 1, -1};
  for (int f = 0; f < 6; ++f) {
    const int a = axis[f], ua = (a + 1) % 3, va = (a + 2) % 3;
    const int tx = f % 3, ty = f / 3;  // tile in the 3 × 2 atlas
    for (int y = 0; y < tile; ++y)
      for (int x = 0; x < tile; ++x)
        Put(&tex, tx * tile + x, ty * tile + y, FacePattern(f, (x + 0.5) / tile, 1 - (y + 0.5) / tile));
    const int base = int(mesh.vertices_.size());
    for (int j = 0; j <= subdiv; ++j) {
      for (int i = 0; i <= subdiv; ++i) {
        Eigen::Vector3d p;
        p[a] = sign[f] * half[a];
        p[ua] = (2.0 * i / subdiv - 1) * half[ua];
        p[va] = (2.0 * j / subdiv - 1) * half[va];
        p.z() += half.z();  // base on z = 0
        mesh.vertices_.push_back(p);
        Eigen::Vector3d n = Eigen::Vector3d::Zero();
        n[a] = sign[f];
        mesh.vertex_normals_.push_back(n);
      }
    }
    auto uv = [&](int i, int j) {
      // Inset by half a texel so bilinear lookups stay inside the tile.
      const double s = (0.5 + (tile - 1.0) * i / subdiv) / tile, t = (0.5 + (tile - 1.0) * j / subdiv) / tile;
      return Eigen::Vector2d((tx + s) / 3.0, 1.0 - (ty + 1 - t) / 2.0);
    };
    for (int j = 0; j < subdiv; ++j) {
      for (int i = 0; i < subdiv; ++i) {
        const int v00 = base + j * (subdiv + 1) + i, v10 = v00 + 1, v01 = v00 + subdiv + 1, v11 = v01 + 1;
        // Winding chosen so that the face normal points outwards.
        const bool flip = sign[f] < 0;
        const Eigen::Vector3i t1 = flip ? Eigen::Vector3i(v00, v11, v10) : Eigen::Vector3i(v00, v10, v11);
        const Eigen::Vector3i t2 = flip ? Eigen::Vector3i(v00, v01, v11) : Eigen::Vector3i(v00, v11, v01);
        mesh.triangles_.push_back(t1);
        mesh.triangles_.push_back(t2);
        for (const auto& t : {t1, t2})
          for (int k = 0; k < 3; ++k) {
            const int local = t[k] - base;
            mesh.triangle_uvs_.push_back(uv(local % (subdiv + 1), local / (subdiv + 1)));
          }
      }
    }
  }
  mesh.triangle_material_ids_.assign(mesh.triangles_.size(), 0);
  return mesh;
}

Mesh MakeTable(double size_m) {
  Require(size_m > 0, "MakeTable", "size must be > 0");
  const int n = 8, res = 512;
  const double repeat = std::max(1.0, std::round(size_m / 0.4));  // one texture tile per 40 cm
  Mesh mesh;
  mesh.textures_.push_back(NewTexture(res, res));
  for (int y = 0; y < res; ++y) {
    for (int x = 0; x < res; ++x) {
      const double s = double(x) / res, t = double(y) / res;
      // Wood: wavy growth rings along y plus fine grain, tileable in x.
      const double warp = 0.08 * std::sin(2 * M_PI * s * 2) + 0.05 * ValueNoise(s * 8, t * 8, 3);
      const double ring = 0.5 + 0.5 * std::sin(2 * M_PI * (t * 9 + warp * 3));
      const double grain = ValueNoise(s * 128, t * 16, 5);
      const Eigen::Vector3d light(0.72, 0.52, 0.33), dark(0.45, 0.29, 0.16);
      Put(&mesh.textures_[0], x, y, dark + (light - dark) * (0.6 * ring + 0.4 * grain));
    }
  }
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      mesh.vertices_.emplace_back((double(i) / n - 0.5) * size_m, (double(j) / n - 0.5) * size_m, 0.0);
      mesh.vertex_normals_.emplace_back(0, 0, 1);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int v00 = j * (n + 1) + i, v10 = v00 + 1, v01 = v00 + n + 1, v11 = v01 + 1;
      for (const Eigen::Vector3i& t : {Eigen::Vector3i(v00, v10, v11), Eigen::Vector3i(v00, v11, v01)}) {
        mesh.triangles_.push_back(t);
        for (int k = 0; k < 3; ++k)
          mesh.triangle_uvs_.emplace_back(repeat * (t[k] % (n + 1)) / n, repeat * (t[k] / (n + 1)) / n);
      }
    }
  mesh.triangle_material_ids_.assign(mesh.triangles_.size(), 0);
  return mesh;
}

void PaintProcedural(Mesh* mesh, unsigned seed) {
  Require(mesh && !mesh->vertices_.empty(), "PaintProcedural", "empty mesh");
  const Eigen::Vector3d lo = mesh->GetMinBound(), hi = mesh->GetMaxBound();
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double size = std::max(1e-9, (hi - lo).norm());
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  struct Wave {
    Eigen::Vector3d k;  // direction x spatial frequency [rad / m]
    double phase, amp;
    int channel;        // 0: brightness, 1, 2: the two chroma axes
  };
  std::vector<Wave> waves;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d dir = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    const double cycles = 1.5 * std::pow(8.0, u(rng));  // 1.5 .. 12 across the diagonal
    waves.push_back({dir * (2 * M_PI * cycles / size), 2 * M_PI * u(rng), i < 4 ? 0.12 : 0.2, i % 3});
  }
  mesh->textures_.clear();
  mesh->triangle_uvs_.clear();
  mesh->triangle_material_ids_.clear();
  mesh->vertex_colors_.resize(mesh->vertices_.size());
  for (size_t v = 0; v < mesh->vertices_.size(); ++v) {
    const Eigen::Vector3d p = mesh->vertices_[v] - centre;
    Eigen::Vector3d ych(0.5, 0, 0);  // brightness, two chroma offsets
    for (const Wave& w : waves) ych[w.channel] += w.amp * std::sin(w.k.dot(p) + w.phase);
    const Eigen::Vector3d rgb(ych[0] + ych[1], ych[0] - 0.5 * ych[1] + 0.5 * ych[2], ych[0] - 0.5 * ych[1] - 0.5 * ych[2]);
    mesh->vertex_colors_[v] = rgb.cwiseMax(0.03).cwiseMin(0.97);
  }
}

}  // namespace hippo
