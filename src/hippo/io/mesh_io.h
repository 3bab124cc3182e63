#pragma once
// Mesh files: PLY (ASCII or binary; vertex colours, normals, BOP per-vertex
// texture_u/texture_v with `comment TextureFile`) and OBJ + MTL + texture (the
// YCB files). Own parsers because Open3D 0.16 drops BOP texture coordinates and
// rejects YCB .mtl files whose map_Kd line ends in a space (DESIGN.md §6).
#include <filesystem>

#include "hippo/types/mesh.h"

namespace hippo {

// Units of the coordinates in a file. The library works in metres.
enum class MeshUnits { kAuto, kMillimetres, kMetres };

struct MeshReadOptions {
  // kAuto: PLY is millimetres (BOP convention, DESIGN.md §4), OBJ is metres
  // (YCB Google-16k scans).
  MeshUnits units = MeshUnits::kAuto;
  bool load_texture = true;  // a missing texture file leaves the mesh untextured
};

// Reads a PLY or OBJ mesh into metres. Throws InputError naming the file on a
// missing or malformed file and on a mesh with no vertices or no faces.
Mesh ReadMesh(const std::filesystem::path& path, const MeshReadOptions& options = {});

struct MeshWriteOptions {
  MeshUnits units = MeshUnits::kMillimetres;  // BOP models and results are mm
  // Write vertex colours; taken from the texture when the mesh has no colours.
  bool vertex_colors = true;
  // With a texture: also write texture_u/v (vertices split at UV seams) and
  // the texture PNG beside the PLY, named in `comment TextureFile`.
  bool texture = true;
  // One value per vertex in [0, 1], written as `property float confidence`
  // (hippo's colour confidence; readers that do not know it skip it).
  const std::vector<float>* confidence = nullptr;
};

// Writes a binary little-endian PLY atomically.
void WritePly(const std::filesystem::path& path, const Mesh& mesh,
              const MeshWriteOptions& options = {});

// A PLY point cloud (faces, if any, ignored), coordinates as stored.
PointCloud ReadPointCloud(const std::filesystem::path& path);
// Binary PLY point cloud (positions as given, normals and colours if present).
void WritePointCloud(const std::filesystem::path& path, const PointCloud& cloud);

// Per-vertex colours sampled from the texture (mean over a vertex's corners).
std::vector<Eigen::Vector3d> BakeVertexColors(const Mesh& mesh);

// Bilinear texture lookup at (u, v) in OBJ convention, returning RGB in [0, 1].
// The texture box-filtered by the power of two that brings its longer side to
// at most max_side (unchanged if it is already small or not 8-bit).
open3d::geometry::Image ShrinkTexture(const open3d::geometry::Image& texture, int max_side);
Eigen::Vector3d SampleTexture(const open3d::geometry::Image& texture, double u, double v);

namespace detail {
Mesh ReadPly(const std::filesystem::path& path, bool require_faces = true);
Mesh ReadObj(const std::filesystem::path& path, bool load_texture);
}  // namespace detail

}  // namespace hippo
