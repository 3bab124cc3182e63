// PLY reader and writer (see mesh_io.h for why these are hand-written).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "hippo/io/image_io.h"
#include "hippo/io/mesh_io.h"
#include "hippo/util/error.h"
#include "hippo/util/files.h"

namespace hippo {
namespace {

enum class Format { kAscii, kBinaryLE, kBinaryBE };

struct Property {
  std::string name;
  std::string type;            // scalar type, or the item type of a list
  std::string count_type;      // non-empty for a list
  bool is_list() const { return !count_type.empty(); }
};

struct Element {
  std::string name;
  size_t count = 0;
  std::vector<Property> props;
};

int TypeSize(const std::string& t) {
  static const std::map<std::string, int> sizes = {
      {"char", 1},  {"int8", 1},   {"uchar", 1},  {"uint8", 1},  {"short", 2},   {"int16", 2},
      {"ushort", 2}, {"uint16", 2}, {"int", 4},    {"int32", 4},  {"uint", 4},    {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  auto it = sizes.find(t);
  return it == sizes.end() ? 0 : it->second;
}

// Sequential reader over the body of the file, ASCII or binary.
class BodyReader {
 public:
  BodyReader(const std::string& where, const char* begin, const char* end, Format f)
      : where_(where), p_(begin), end_(end), format_(f) {}

  double Read(const std::string& type) {
    if (format_ == Format::kAscii) return ReadAscii();
    const int n = TypeSize(type);
    Require(p_ + n <= end_, where_, "file ends early (truncated binary data)");
    unsigned char b[8];
    std::memcpy(b, p_, n);
    p_ += n;
    if (format_ == Format::kBinaryBE) std::reverse(b, b + n);
    const std::string& t = type;
    if (t == "char" || t == "int8") return double(*reinterpret_cast<int8_t*>(b));
    if (t == "uchar" || t == "uint8") return double(b[0]);
    if (t == "short" || t == "int16") return double(Load<int16_t>(b));
    if (t == "ushort" || t == "uint16") return double(Load<uint16_t>(b));
    if (t == "int" || t == "int32") return double(Load<int32_t>(b));
    if (t == "uint" || t == "uint32") return double(Load<uint32_t>(b));
    if (t == "float" || t == "float32") return double(Load<float>(b));
    return Load<double>(b);
  }

 private:
  template <typename T>
  static T Load(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  double ReadAscii() {
    while (p_ < end_ && std::isspace(static_cast<unsigned char>(*p_))) ++p_;
    Require(p_ < end_, where_, "file ends early (missing ASCII values)");
    char* next = nullptr;
    const double v = std::strtod(p_, &next);
    Require(next != p_, where_, "malformed number near '" + std::string(p_, std::min<size_t>(12, end_ - p_)) + "'");
    p_ = next;
    return v;
  }

  std::string where_;
  const char* p_;
  const char* end_;
  Format format_;
};

}  // namespace

namespace detail {

Mesh ReadPly(const fs::path& path, bool require_faces) {
  const std::string where = path.string();
  const std::string data = ReadTextFile(path);
  const size_t header_end = data.find("end_header");
  Require(data.compare(0, 3, "ply") == 0 && header_end != std::string::npos, where,
          "not a PLY file (missing 'ply' magic or 'end_header')");

  std::istringstream header(data.substr(0, header_end));
  std::string line, texture_file;
  Format format = Format::kAscii;
  std::vector<Element> elements;
  bool have_format = false;
  while (std::getline(header, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "format") {
      std::string f;
      ls >> f;
      have_format = true;
      if (f == "ascii") format = Format::kAscii;
      else if (f == "binary_little_endian") format = Format::kBinaryLE;
      else if (f == "binary_big_endian") format = Format::kBinaryBE;
      else throw InputError(where + ": unknown PLY format '" + f + "'");
    } else if (key == "comment") {
      std::string word;
      ls >> word;
      if (word == "TextureFile") ls >> texture_file;
    } else if (key == "element") {
      Element e;
      long long count = -1;
      ls >> e.name >> count;
      Require(!ls.fail() && count >= 0, where, "malformed element line '" + line + "'");
      e.count = size_t(count);
      elements.push_back(e);
    } else if (key == "property") {
      Require(!elements.empty(), where, "property before any element");
      Property p;
      std::string t;
      ls >> t;
      if (t == "list") ls >> p.count_type >> p.type >> p.name;
      else { p.type = t; ls >> p.name; }
      Require(!ls.fail() && TypeSize(p.type) > 0 && (!p.is_list() || TypeSize(p.count_type) > 0),
              where, "malformed property line '" + line + "'");
      elements.back().props.push_back(p);
    }
  }
  Require(have_format, where, "PLY header has no format line");

  size_t body = header_end + std::strlen("end_header");
  if (body < data.size() && data[body] == '\r') ++body;
  if (body < data.size() && data[body] == '\n') ++body;
  BodyReader reader(where, data.data() + body, data.data() + data.size(), format);
  // Counts in the header must fit in the body (each value takes at least one
  // byte) so that a corrupt header cannot ask for terabytes.
  for (const Element& e : elements) {
    const size_t min_bytes = e.count * std::max<size_t>(1, e.props.size());
    Require(e.count <= data.size() && min_bytes <= data.size() - body, where,
            "element '" + e.name + "' count " + std::to_string(e.count) + " exceeds the file size");
  }

  Mesh mesh;
  std::vector<Eigen::Vector2d> vertex_uv;
  for (const Element& e : elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    std::map<std::string, int> col;
    for (size_t i = 0; i < e.props.size(); ++i) col[e.props[i].name] = int(i);
    auto has = [&](const char* n) { return col.count(n) > 0; };
    if (is_vertex) {
      Require(has("x") && has("y") && has("z"), where, "vertex element lacks x/y/z");
      mesh.vertices_.reserve(e.count);
    }
    const bool normals = is_vertex && has("nx") && has("ny") && has("nz");
    const bool colors = is_vertex && has("red") && has("green") && has("blue");
    const char* u_name = has("texture_u") ? "texture_u" : has("s") ? "s" : "u";
    const char* v_name = has("texture_v") ? "texture_v" : has("t") ? "t" : "v";
    const bool uvs = is_vertex && has(u_name) && has(v_name);
    std::vector<double> row;
    for (size_t r = 0; r < e.count; ++r) {
      row.clear();
      std::vector<int> face;
      for (const Property& p : e.props) {
        if (!p.is_list()) {
          row.push_back(reader.Read(p.type));
          continue;
        }
        const double n = reader.Read(p.count_type);
        Require(n >= 0 && n < 1e6, where, "bad list length in element '" + e.name + "'");
        const bool indices = is_face && (p.name == "vertex_indices" || p.name == "vertex_index");
        for (int k = 0; k < int(n); ++k) {
          const double v = reader.Read(p.type);
          // Range first: casting 4e9 (a uint index) or NaN to int is undefined (found by fuzzing).
          if (indices) {
            Require(v >= 0 && v < 2147483647.0, where, "face index out of range");
            face.push_back(int(v));
          }
        }
        row.push_back(n);
      }
      if (is_vertex) {
        mesh.vertices_.emplace_back(row[col["x"]], row[col["y"]], row[col["z"]]);
        if (normals) mesh.vertex_normals_.emplace_back(row[col["nx"]], row[col["ny"]], row[col["nz"]]);
        if (colors) {
          const bool is_byte = TypeSize(e.props[col["red"]].type) == 1;
          const double s = is_byte ? 1.0 / 255.0 : 1.0;
          mesh.vertex_colors_.emplace_back(row[col["red"]] * s, row[col["green"]] * s,
                                           row[col["blue"]] * s);
        }
        if (uvs) {
          vertex_uv.emplace_back(row[col[u_name]], row[col[v_name]]);
          Require(vertex_uv.back().allFinite(), where, "texture coordinate is not finite");
        }
      } else if (is_face) {
        Require(face.size() >= 3, where, "face " + std::to_string(r) + " has fewer than 3 vertices");
        for (size_t k = 1; k + 1 < face.size(); ++k)  // fan triangulation of polygons
          mesh.triangles_.emplace_back(face[0], face[k], face[k + 1]);
      }
    }
  }
  const int nv = int(mesh.vertices_.size());
  Require(nv > 0, where, "mesh has no vertices");
  Require(!require_faces || !mesh.triangles_.empty(), where, "mesh has no faces");
  for (const auto& t : mesh.triangles_)
    Require(t.minCoeff() >= 0 && t.maxCoeff() < nv, where, "face index out of range");
  for (const auto& v : mesh.vertices_)
    Require(v.allFinite(), where, "vertex coordinate is not finite");

  if (!vertex_uv.empty() && !texture_file.empty()) {
    mesh.triangle_uvs_.reserve(3 * mesh.triangles_.size());
    for (const auto& t : mesh.triangles_)
      for (int k = 0; k < 3; ++k) mesh.triangle_uvs_.push_back(vertex_uv[t[k]]);
    const fs::path tex = path.parent_path() / texture_file;
    if (IsFile(tex)) {
      const ColorImage img = ReadColorImage(tex);
      open3d::geometry::Image o3d;
      o3d.Prepare(img.width, img.height, 3, 1);
      std::memcpy(o3d.data_.data(), img.data.data(), img.data.size());
      mesh.textures_.push_back(std::move(o3d));
      mesh.triangle_material_ids_.assign(mesh.triangles_.size(), 0);
    } else {
      mesh.triangle_uvs_.clear();  // geometry-only model (texture not shipped)
    }
  }
  return mesh;
}

}  // namespace detail

namespace {

// A vertex of the written PLY: source vertex plus, when textured, the UV that
// distinguishes vertices split at texture seams.
struct OutVertex {
  int src;
  Eigen::Vector2d uv;
};

}  // namespace

PointCloud ReadPointCloud(const fs::path& path) {
  Mesh m = detail::ReadPly(path, /*require_faces=*/false);
  PointCloud c;
  c.points_ = std::move(m.vertices_);
  c.colors_ = std::move(m.vertex_colors_);
  c.normals_ = std::move(m.vertex_normals_);
  return c;
}

void WritePointCloud(const fs::path& path, const PointCloud& cloud) {
  const std::string where = path.string();
  Require(!cloud.points_.empty(), where, "refusing to write an empty point cloud");
  const bool colors = cloud.HasColors(), normals = cloud.HasNormals();
  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\ncomment written by hippo\nelement vertex "
    << cloud.points_.size() << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) h << "property float nx\nproperty float ny\nproperty float nz\n";
  if (colors) h << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  h << "end_header\n";
  std::string body = h.str();
  auto put = [&body](const auto& value) {
    body.append(reinterpret_cast<const char*>(&value), sizeof(value));
  };
  for (size_t i = 0; i < cloud.points_.size(); ++i) {
    for (int k = 0; k < 3; ++k) put(float(cloud.points_[i][k]));
    if (normals)
      for (int k = 0; k < 3; ++k) put(float(cloud.normals_[i][k]));
    if (colors)
      for (int k = 0; k < 3; ++k)
        put(uint8_t(std::lround(std::clamp(cloud.colors_[i][k], 0.0, 1.0) * 255.0)));
  }
  WriteFileAtomic(path, body);
}

void WritePly(const fs::path& path, const Mesh& mesh, const MeshWriteOptions& options) {
  const std::string where = path.string();
  Require(!mesh.vertices_.empty() && !mesh.triangles_.empty(), where,
          "refusing to write an empty mesh (no vertices or no faces)");
  const double scale = options.units == MeshUnits::kMillimetres ? 1000.0 : 1.0;
  // BOP PLY holds one texture: multi-material meshes are written with colours only.
  const bool textured = options.texture && HasTexture(mesh) && mesh.textures_.size() == 1;

  // Split vertices at UV seams: one output vertex per distinct (vertex, uv).
  std::vector<OutVertex> out;
  std::vector<Eigen::Vector3i> faces(mesh.triangles_.size());
  if (textured) {
    std::map<std::tuple<int, double, double>, int> index;
    for (size_t f = 0; f < mesh.triangles_.size(); ++f) {
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.triangles_[f][k];
        const Eigen::Vector2d uv = mesh.triangle_uvs_[3 * f + k];
        auto [it, inserted] = index.try_emplace({v, uv.x(), uv.y()}, int(out.size()));
        if (inserted) out.push_back({v, uv});
        faces[f][k] = it->second;
      }
    }
  } else {
    for (size_t v = 0; v < mesh.vertices_.size(); ++v) out.push_back({int(v), {0, 0}});
    for (size_t f = 0; f < mesh.triangles_.size(); ++f) faces[f] = mesh.triangles_[f];
  }

  std::vector<Eigen::Vector3d> colors;
  if (options.vertex_colors) {
    if (mesh.HasVertexColors()) colors = mesh.vertex_colors_;
    else if (HasTexture(mesh)) colors = BakeVertexColors(mesh);
  }
  const bool normals = mesh.HasVertexNormals();
  const std::vector<float>* conf = options.confidence;
  Require(!conf || conf->size() == mesh.vertices_.size(), where, "one confidence value per vertex needed");
  const fs::path texture_name = path.stem().string() + ".png";

  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\ncomment written by hippo\n";
  if (textured) h << "comment TextureFile " << texture_name.string() << "\n";
  h << "element vertex " << out.size() << "\n"
    << "property float x\nproperty float y\nproperty float z\n";
  if (normals) h << "property float nx\nproperty float ny\nproperty float nz\n";
  if (!colors.empty()) h << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (textured) h << "property float texture_u\nproperty float texture_v\n";
  if (conf) h << "property float confidence\n";
  h << "element face " << faces.size() << "\nproperty list uchar int vertex_indices\nend_header\n";

  std::string body = h.str();
  auto put = [&body](const auto& value) {
    body.append(reinterpret_cast<const char*>(&value), sizeof(value));
  };
  for (const OutVertex& o : out) {
    const Eigen::Vector3d p = mesh.vertices_[o.src] * scale;
    put(float(p.x())), put(float(p.y())), put(float(p.z()));
    if (normals) {
      const Eigen::Vector3d& n = mesh.vertex_normals_[o.src];
      put(float(n.x())), put(float(n.y())), put(float(n.z()));
    }
    if (!colors.empty()) {
      for (int c = 0; c < 3; ++c)
        put(uint8_t(std::lround(std::clamp(colors[o.src][c], 0.0, 1.0) * 255.0)));
    }
    if (textured) put(float(o.uv.x())), put(float(o.uv.y()));
    if (conf) put(float((*conf)[o.src]));
  }
  for (const Eigen::Vector3i& f : faces) {
    put(uint8_t(3));
    put(int32_t(f[0])), put(int32_t(f[1])), put(int32_t(f[2]));
  }
  if (textured) {
    const auto& t = mesh.textures_[0];
    Image<uint8_t> img(t.width_, t.height_, 3);
    if (t.num_of_channels_ == 3 && t.bytes_per_channel_ == 1) {
      std::memcpy(img.data.data(), t.data_.data(), img.data.size());
    } else {
      for (int y = 0; y < t.height_; ++y)
        for (int x = 0; x < t.width_; ++x)
          for (int c = 0; c < 3; ++c)
            img.at(x, y, c) = *t.PointerAt<uint8_t>(x, y, std::min(c, t.num_of_channels_ - 1));
    }
    WritePng(path.parent_path() / texture_name, img);
  }
  WriteFileAtomic(path, body);
}

}  // namespace hippo
