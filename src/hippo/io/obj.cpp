// Wavefront OBJ + MTL reader: positions, optional per-vertex colour
// (`v x y z r g b`), per-corner texture coordinates and one texture per
// material (map_Kd). Tolerates trailing spaces and map options (DESIGN.md §6).
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>

#include "hippo/io/image_io.h"
#include "hippo/io/mesh_io.h"
#include "hippo/util/error.h"
#include "hippo/util/files.h"

namespace hippo {
namespace {

std::string Trim(const std::string& s) {
  const char* ws = " \t\r\n";
  const size_t b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

struct Material {
  Eigen::Vector3d kd{0.7, 0.7, 0.7};
  std::string map_kd;
};

std::map<std::string, Material> ReadMtl(const fs::path& path) {
  std::map<std::string, Material> mats;
  std::istringstream in(ReadTextFile(path));
  std::string line;
  Material* cur = nullptr;
  while (std::getline(in, line)) {
    line = Trim(line);
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "newmtl") {
      cur = &mats[Trim(line.substr(6))];
    } else if (cur && key == "Kd") {
      ls >> cur->kd.x() >> cur->kd.y() >> cur->kd.z();
    } else if (cur && key == "map_Kd") {
      // The file name is the last token; options such as -s u v come first.
      std::string tok, last;
      while (ls >> tok) last = tok;
      cur->map_kd = last;
    }
  }
  return mats;
}

open3d::geometry::Image ToOpen3d(const ColorImage& img) {
  open3d::geometry::Image o3d;
  o3d.Prepare(img.width, img.height, 3, 1);
  std::memcpy(o3d.data_.data(), img.data.data(), img.data.size());
  return o3d;
}

open3d::geometry::Image SolidTexture(const Eigen::Vector3d& rgb) {
  ColorImage img(1, 1, 3);
  for (int c = 0; c < 3; ++c)  // a NaN Kd from the MTL reads as mid grey, not an undefined cast
    img.data[c] = uint8_t(std::clamp(std::isfinite(rgb[c]) ? rgb[c] : 0.5, 0.0, 1.0) * 255.0 + 0.5);
  return ToOpen3d(img);
}

// Resolves an OBJ index (1-based, or negative = relative to the end).
int ResolveIndex(long idx, size_t count, const std::string& where) {
  const long r = idx > 0 ? idx - 1 : long(count) + idx;
  Require(idx != 0 && r >= 0 && r < long(count), where,
          "face refers to element " + std::to_string(idx) + " of " + std::to_string(count));
  return int(r);
}

}  // namespace

namespace detail {

Mesh ReadObj(const fs::path& path, bool load_texture) {
  const std::string where = path.string();
  std::istringstream in(ReadTextFile(path));
  Mesh mesh;
  std::vector<Eigen::Vector2d> uvs;
  std::vector<Eigen::Vector2d> corner_uvs;
  std::vector<int> tri_material;
  std::map<std::string, Material> mats;
  std::map<std::string, int> mat_index;  // material name -> texture slot
  std::vector<std::string> mat_order;
  int cur_mat = -1;
  bool all_corners_have_uv = true;
  std::string line;
  size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string at = where + ":" + std::to_string(line_no);
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "v") {
      double x, y, z;
      ls >> x >> y >> z;
      Require(!ls.fail() && std::isfinite(x) && std::isfinite(y) && std::isfinite(z), at,
              "malformed vertex line");
      mesh.vertices_.emplace_back(x, y, z);
      double r, g, b;
      if (ls >> r >> g >> b) mesh.vertex_colors_.emplace_back(r, g, b);
    } else if (key == "vt") {
      double u, v;
      ls >> u >> v;
      Require(!ls.fail() && std::isfinite(u) && std::isfinite(v), at, "malformed texture coordinate line");
      uvs.emplace_back(u, v);
    } else if (key == "f") {
      std::vector<int> vi, ti;
      std::string tok;
      while (ls >> tok) {
        char* end = nullptr;
        const long a = std::strtol(tok.c_str(), &end, 10);
        Require(end != tok.c_str(), at, "malformed face token '" + tok + "'");
        vi.push_back(ResolveIndex(a, mesh.vertices_.size(), at));
        long t = 0;
        if (*end == '/' && end[1] != '/' && end[1] != '\0') t = std::strtol(end + 1, nullptr, 10);
        ti.push_back(t == 0 ? -1 : ResolveIndex(t, uvs.size(), at));
      }
      Require(vi.size() >= 3, at, "face has fewer than 3 vertices");
      for (size_t k = 1; k + 1 < vi.size(); ++k) {
        mesh.triangles_.emplace_back(vi[0], vi[k], vi[k + 1]);
        for (size_t c : {size_t(0), k, k + 1}) {
          all_corners_have_uv &= ti[c] >= 0;
          corner_uvs.push_back(ti[c] >= 0 ? uvs[ti[c]] : Eigen::Vector2d(0, 0));
        }
        tri_material.push_back(cur_mat);
      }
    } else if (key == "mtllib" && load_texture) {
      const fs::path mtl = path.parent_path() / Trim(line.substr(6));
      if (IsFile(mtl)) {
        auto more = ReadMtl(mtl);
        mats.insert(more.begin(), more.end());
      }
    } else if (key == "usemtl") {
      const std::string name = Trim(line.substr(6));
      auto [it, inserted] = mat_index.try_emplace(name, int(mat_order.size()));
      if (inserted) mat_order.push_back(name);
      cur_mat = it->second;
    }
  }
  Require(!mesh.vertices_.empty(), where, "mesh has no vertices");
  Require(!mesh.triangles_.empty(), where, "mesh has no faces");
  if (mesh.vertex_colors_.size() != mesh.vertices_.size()) mesh.vertex_colors_.clear();

  // Textures: one slot per used material; a material without map_Kd becomes
  // a 1x1 texture of its Kd colour so that every triangle samples a texture.
  bool any_map = false;
  for (const auto& name : mat_order) any_map |= mats.count(name) && !mats[name].map_kd.empty();
  // A texture file that is not there leaves the whole mesh untextured, as the
  // PLY reader does for BOP models shipped without their texture.
  bool all_maps_exist = true;
  for (const auto& name : mat_order)
    if (mats.count(name) && !mats[name].map_kd.empty())
      all_maps_exist &= IsFile(path.parent_path() / mats[name].map_kd);
  if (load_texture && any_map && all_maps_exist && all_corners_have_uv) {
    for (const auto& name : mat_order) {
      const Material m = mats.count(name) ? mats[name] : Material{};
      if (!m.map_kd.empty()) {
        mesh.textures_.push_back(ToOpen3d(ReadColorImage(path.parent_path() / m.map_kd)));
      } else {
        mesh.textures_.push_back(SolidTexture(m.kd));
      }
    }
    mesh.triangle_uvs_ = std::move(corner_uvs);
    mesh.triangle_material_ids_.resize(tri_material.size());
    for (size_t i = 0; i < tri_material.size(); ++i)
      mesh.triangle_material_ids_[i] = std::max(tri_material[i], 0);
  }
  return mesh;
}

}  // namespace detail
}  // namespace hippo
