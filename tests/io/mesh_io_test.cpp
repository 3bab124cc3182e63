// Mesh I/O: PLY/OBJ round trips, hand-written files, the real models, and
// malformed input that must throw InputError naming the file.
#include "hippo/io/mesh_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../test_data.h"
#include "hippo/io/image_io.h"
#include "hippo/util/error.h"

namespace hippo {
namespace {

namespace fs = std::filesystem;

using test::ExpectInputErrorContaining;

void WriteText(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

size_t CountEntries(const fs::path& dir) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) (void)e, ++n;
  return n;
}

Eigen::Vector3d Extents(const Mesh& m) {
  Eigen::Vector3d lo = m.vertices_[0], hi = m.vertices_[0];
  for (const auto& v : m.vertices_) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  return hi - lo;
}

open3d::geometry::Image ToO3d(const ColorImage& img) {
  open3d::geometry::Image o;
  o.Prepare(img.width, img.height, 3, 1);
  std::memcpy(o.data_.data(), img.data.data(), img.data.size());
  return o;
}

// A texture whose every texel is distinct: rgb = (16x, 16y, 40 + x + 8y).
ColorImage TestTexture(int w, int h) {
  ColorImage img(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      img.at(x, y, 0) = uint8_t(16 * x + 5);
      img.at(x, y, 1) = uint8_t(16 * y + 3);
      img.at(x, y, 2) = uint8_t(40 + x + 8 * y);
    }
  return img;
}

// UV (OBJ convention, v = 0 at the bottom row) of the centre of texel (x, y).
Eigen::Vector2d TexelUv(int x, int y, int w, int h) {
  return {(x + 0.5) / w, 1.0 - (y + 0.5) / h};
}

Eigen::Vector3d Texel(const ColorImage& img, int x, int y) {
  return Eigen::Vector3d(img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2)) / 255.0;
}

// A tetrahedron in metres with colours and normals.
Mesh SmallMesh() {
  Mesh m;
  m.vertices_ = {{0.0123456, -0.0456789, 0.1},
                 {0.1987654, 0.0011111, 0.05},
                 {-0.07, 0.1333333, 0.02},
                 {0.0, 0.0, -0.1999999}};
  m.triangles_ = {{0, 1, 2}, {0, 3, 1}, {1, 3, 2}, {2, 3, 0}};
  m.vertex_colors_ = {{1.0, 0.0, 0.5}, {0.2, 0.4, 0.6}, {0.0, 1.0, 0.333}, {0.9, 0.1, 0.0}};
  m.vertex_normals_ = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, Eigen::Vector3d(1, 1, 1).normalized()};
  return m;
}

// ---------------------------------------------------------------- round trips

TEST(MeshIo, PlyRoundTripKeepsPositionsColoursNormals) {
  const auto dir = test::TempDir("meshio_roundtrip");
  const Mesh in = SmallMesh();
  WritePly(dir / "m.ply", in);
  const Mesh out = ReadMesh(dir / "m.ply");
  ASSERT_EQ(out.vertices_.size(), in.vertices_.size());
  ASSERT_EQ(out.triangles_.size(), in.triangles_.size());
  ASSERT_EQ(out.vertex_colors_.size(), in.vertices_.size());
  ASSERT_EQ(out.vertex_normals_.size(), in.vertices_.size());
  for (size_t i = 0; i < in.vertices_.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      // float mm: relative precision ~6e-8, i.e. < 1e-7 m at 0.2 m.
      EXPECT_NEAR(out.vertices_[i][c], in.vertices_[i][c], 1e-7) << "vertex " << i;
      EXPECT_NEAR(out.vertex_colors_[i][c], in.vertex_colors_[i][c], 1.0 / 255) << "colour " << i;
      EXPECT_NEAR(out.vertex_normals_[i][c], in.vertex_normals_[i][c], 1e-6) << "normal " << i;
    }
  }
  for (size_t f = 0; f < in.triangles_.size(); ++f) EXPECT_EQ(out.triangles_[f], in.triangles_[f]);
  EXPECT_FALSE(HasTexture(out));
  // The file really holds millimetres: reading it as metres gives 1000x.
  const Mesh raw = ReadMesh(dir / "m.ply", {MeshUnits::kMetres, true});
  EXPECT_NEAR(raw.vertices_[1].x(), 198.7654, 1e-4);
  EXPECT_EQ(CountEntries(dir), 1u);  // no texture, no temp file
}

TEST(MeshIo, PlyRoundTripInMetres) {
  const auto dir = test::TempDir("meshio_roundtrip_m");
  const Mesh in = SmallMesh();
  MeshWriteOptions w;
  w.units = MeshUnits::kMetres;
  w.vertex_colors = false;
  WritePly(dir / "m.ply", in, w);
  const Mesh out = ReadMesh(dir / "m.ply", {MeshUnits::kMetres, true});
  ASSERT_EQ(out.vertices_.size(), 4u);
  EXPECT_TRUE(out.vertex_colors_.empty());
  for (size_t i = 0; i < 4; ++i) EXPECT_NEAR((out.vertices_[i] - in.vertices_[i]).norm(), 0, 1e-7);
}

// A mesh with per-corner UVs where vertex 0 has different UVs in different
// triangles (a seam), and an 8x4 texture.
struct TexturedFixture {
  Mesh mesh;
  ColorImage tex = TestTexture(8, 4);
  std::vector<std::pair<int, int>> corner_texels;  // per corner
  TexturedFixture() {
    mesh.vertices_ = {{0, 0, 0}, {0.1, 0, 0}, {0.1, 0.1, 0}, {0, 0.1, 0.05}};
    mesh.triangles_ = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}};
    corner_texels = {{0, 0}, {1, 0}, {1, 1},   // tri 0
                     {0, 0}, {1, 1}, {0, 1},   // tri 1 (shares uvs with tri 0)
                     {7, 3}, {0, 1}, {6, 2}};  // tri 2: vertices 0 and 1 on a seam
    for (auto [x, y] : corner_texels) mesh.triangle_uvs_.push_back(TexelUv(x, y, 8, 4));
    mesh.textures_.push_back(ToO3d(tex));
    mesh.triangle_material_ids_.assign(3, 0);
  }
};

TEST(MeshIo, TexturedPlyRoundTripKeepsUvsAndTexture) {
  const auto dir = test::TempDir("meshio_textured");
  TexturedFixture fx;
  ASSERT_TRUE(HasTexture(fx.mesh));
  // The fixture itself: SampleTexture at texel centres returns the texel.
  for (size_t c = 0; c < fx.corner_texels.size(); ++c) {
    const auto [x, y] = fx.corner_texels[c];
    const Eigen::Vector2d& uv = fx.mesh.triangle_uvs_[c];
    EXPECT_NEAR((SampleTexture(fx.mesh.textures_[0], uv.x(), uv.y()) - Texel(fx.tex, x, y)).norm(), 0,
                1e-9);
  }
  WritePly(dir / "tex_model.ply", fx.mesh);
  ASSERT_TRUE(fs::exists(dir / "tex_model.png")) << "texture PNG not written beside the PLY";
  EXPECT_EQ(ReadColorImage(dir / "tex_model.png").data, fx.tex.data);

  const Mesh out = ReadMesh(dir / "tex_model.ply");
  ASSERT_TRUE(HasTexture(out));
  ASSERT_EQ(out.triangles_.size(), 3u);
  // Distinct (vertex, uv) pairs: v0 has 2 uvs, v1 2, v2 1, v3 1.
  EXPECT_EQ(out.vertices_.size(), 6u);
  ASSERT_EQ(out.textures_.size(), 1u);
  ASSERT_EQ(out.textures_[0].width_, 8);
  ASSERT_EQ(out.textures_[0].height_, 4);
  ASSERT_EQ(out.textures_[0].num_of_channels_, 3);
  EXPECT_TRUE(std::equal(out.textures_[0].data_.begin(), out.textures_[0].data_.end(),
                         fx.tex.data.begin()));
  for (size_t f = 0; f < 3; ++f) {
    for (int k = 0; k < 3; ++k) {
      const size_t c = 3 * f + k;
      EXPECT_NEAR((out.vertices_[out.triangles_[f][k]] - fx.mesh.vertices_[fx.mesh.triangles_[f][k]]).norm(),
                  0, 1e-7)
          << "corner " << c;
      const Eigen::Vector2d& uv_in = fx.mesh.triangle_uvs_[c];
      const Eigen::Vector2d& uv_out = out.triangle_uvs_[c];
      EXPECT_NEAR((uv_out - uv_in).norm(), 0, 1e-6) << "corner " << c;
      const auto [x, y] = fx.corner_texels[c];
      EXPECT_NEAR((SampleTexture(out.textures_[0], uv_out.x(), uv_out.y()) - Texel(fx.tex, x, y)).norm(),
                  0, 1e-5)
          << "corner " << c;
    }
  }
  // Vertex colours were baked from the texture (mean over each vertex's corners).
  const auto baked = BakeVertexColors(fx.mesh);
  ASSERT_EQ(out.vertex_colors_.size(), out.vertices_.size());
  for (size_t f = 0; f < 3; ++f)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR((out.vertex_colors_[out.triangles_[f][k]] - baked[fx.mesh.triangles_[f][k]]).norm(), 0,
                  1.0 / 255 * std::sqrt(3.0));
  // load_texture = false drops the texture.
  const Mesh plain = ReadMesh(dir / "tex_model.ply", {MeshUnits::kAuto, false});
  EXPECT_FALSE(HasTexture(plain));
  EXPECT_TRUE(plain.textures_.empty());
  EXPECT_EQ(plain.triangles_.size(), 3u);
}

TEST(MeshIo, BakeVertexColorsAveragesCorners) {
  TexturedFixture fx;
  const auto baked = BakeVertexColors(fx.mesh);
  ASSERT_EQ(baked.size(), 4u);
  const Eigen::Vector3d v0 = (2 * Texel(fx.tex, 0, 0) + Texel(fx.tex, 7, 3)) / 3;
  const Eigen::Vector3d v3 = (Texel(fx.tex, 0, 1) + Texel(fx.tex, 0, 1)) / 2;
  EXPECT_NEAR((baked[0] - v0).norm(), 0, 1e-9);
  EXPECT_NEAR((baked[3] - v3).norm(), 0, 1e-9);
}

TEST(MeshIo, SampleTextureBilinearAndEdges) {
  // 2x2 texture: top row red/green, bottom row blue/white.
  ColorImage img(2, 2, 3, 0);
  img.at(0, 0, 0) = 255;                                     // top-left red
  img.at(1, 0, 1) = 255;                                     // top-right green
  img.at(0, 1, 2) = 255;                                     // bottom-left blue
  img.at(1, 1, 0) = img.at(1, 1, 1) = img.at(1, 1, 2) = 255;  // bottom-right white
  const auto tex = ToO3d(img);
  auto near = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm() < 1e-9; };
  EXPECT_TRUE(near(SampleTexture(tex, 0.25, 0.75), {1, 0, 0}));  // top-left texel centre
  EXPECT_TRUE(near(SampleTexture(tex, 0.75, 0.75), {0, 1, 0}));
  EXPECT_TRUE(near(SampleTexture(tex, 0.25, 0.25), {0, 0, 1}));
  EXPECT_TRUE(near(SampleTexture(tex, 0.75, 0.25), {1, 1, 1}));
  EXPECT_TRUE(near(SampleTexture(tex, 0.5, 0.75), {0.5, 0.5, 0}));  // halfway red-green
  // v = 0 is the bottom edge, v = 1 the top edge of the texture.
  EXPECT_TRUE(near(SampleTexture(tex, 0.25, 0.0), {0, 0, 1})) << SampleTexture(tex, 0.25, 0.0).transpose();
  EXPECT_TRUE(near(SampleTexture(tex, 0.25, 1.0), {1, 0, 0}))
      << "v = 1.0 must sample the TOP row, got " << SampleTexture(tex, 0.25, 1.0).transpose();
}

// ------------------------------------------------------------ hand-written files

TEST(MeshIo, AsciiPlyWithQuadParses) {
  const auto dir = test::TempDir("meshio_ascii");
  WriteText(dir / "a.ply",
            "ply\n"
            "format ascii 1.0\n"
            "comment made by hand\n"
            "element vertex 5\n"
            "property float x\nproperty float y\nproperty float z\n"
            "property float nx\nproperty float ny\nproperty float nz\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n"
            "element face 2\n"
            "property list uchar int vertex_indices\n"
            "end_header\n"
            "0 0 0 0 0 2 255 0 0 255\n"
            "10 0 0 0 0 1 0 255 0 255\n"
            "10 10 0 0 0 1 0 0 255 255\n"
            "0 10 0 0 0 1 51 102 153 255\n"
            "5 5 -20.5 1 0 0 0 0 0 255\n"
            "4 0 1 2 3\n"
            "3 0 4 1\n");
  const Mesh m = ReadMesh(dir / "a.ply");
  ASSERT_EQ(m.vertices_.size(), 5u);
  ASSERT_EQ(m.triangles_.size(), 3u);  // quad -> 2 triangles, + 1
  EXPECT_EQ(m.triangles_[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(m.triangles_[1], Eigen::Vector3i(0, 2, 3));
  EXPECT_EQ(m.triangles_[2], Eigen::Vector3i(0, 4, 1));
  EXPECT_NEAR((m.vertices_[2] - Eigen::Vector3d(0.01, 0.01, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((m.vertices_[4] - Eigen::Vector3d(0.005, 0.005, -0.0205)).norm(), 0, 1e-12);
  ASSERT_EQ(m.vertex_colors_.size(), 5u);
  EXPECT_NEAR((m.vertex_colors_[3] - Eigen::Vector3d(0.2, 0.4, 0.6)).norm(), 0, 1e-9);
  EXPECT_NEAR((m.vertex_colors_[1] - Eigen::Vector3d(0, 1, 0)).norm(), 0, 1e-9);
  ASSERT_EQ(m.vertex_normals_.size(), 5u);
  EXPECT_NEAR((m.vertex_normals_[0] - Eigen::Vector3d(0, 0, 1)).norm(), 0, 1e-12);  // normalised
}

TEST(MeshIo, BigEndianBinaryPlyParses) {
  const auto dir = test::TempDir("meshio_be");
  std::string s =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\n"
      "property double x\nproperty double y\nproperty double z\n"
      "element face 1\nproperty list uchar uint vertex_indices\nend_header\n";
  auto put_be = [&s](const auto& value) {
    char b[sizeof(value)];
    std::memcpy(b, &value, sizeof(value));
    std::reverse(b, b + sizeof(value));
    s.append(b, sizeof(value));
  };
  const double xyz[9] = {1, 2, 3, -4, 5.5, 6, 7, 8, -9.25};
  for (double v : xyz) put_be(v);
  put_be(uint8_t(3)), put_be(uint32_t(2)), put_be(uint32_t(0)), put_be(uint32_t(1));
  WriteText(dir / "be.ply", s);
  const Mesh m = ReadMesh(dir / "be.ply");
  ASSERT_EQ(m.vertices_.size(), 3u);
  ASSERT_EQ(m.triangles_.size(), 1u);
  EXPECT_EQ(m.triangles_[0], Eigen::Vector3i(2, 0, 1));
  EXPECT_NEAR((m.vertices_[1] - Eigen::Vector3d(-0.004, 0.0055, 0.006)).norm(), 0, 1e-15);
  EXPECT_NEAR((m.vertices_[2] - Eigen::Vector3d(0.007, 0.008, -0.00925)).norm(), 0, 1e-15);
}

TEST(MeshIo, ObjWithMtlTrailingSpaceAndNegativeIndicesParses) {
  const auto dir = test::TempDir("meshio_obj");
  const ColorImage tex = TestTexture(4, 4);
  WritePng(dir / "name.png", tex);
  WriteText(dir / "mat.mtl",
            "# hand-written\n"
            "newmtl skin\n"
            "Kd 1 1 1\n"
            "map_Kd name.png \n");  // trailing space, as in the YCB files
  WriteText(dir / "m.obj",
            "# hand-written\n"
            "mtllib mat.mtl\n"
            "v 0 0 0\n"
            "v 1 0 0\n"
            "v 1 1 0\n"
            "v 0 1 0.5\n"
            "vt " + std::to_string(TexelUv(0, 3, 4, 4).x()) + " " + std::to_string(TexelUv(0, 3, 4, 4).y()) + "\n"
            "vt 0.375 0.125\n"    // texel (1, 3)
            "vt 0.625 0.625\n"    // texel (2, 1)
            "vt 0.875 0.875\n"    // texel (3, 0)
            "vn 0 0 1\n"
            "vn 0 0 -1\n"
            "usemtl skin\n"
            "f 1/1/1 2/2/1 3/3/2\n"
            "f -4/-4/-2 -2/-2/-1 -1/-1/-1\n"   // = 1/1 3/3 4/4
            "f 4/4 1/1 2/2 3/3\n");            // quad, v/vt form -> 2 triangles
  const Mesh m = ReadMesh(dir / "m.obj");
  ASSERT_EQ(m.vertices_.size(), 4u);
  EXPECT_NEAR((m.vertices_[3] - Eigen::Vector3d(0, 1, 0.5)).norm(), 0, 1e-12);  // OBJ is metres
  ASSERT_EQ(m.triangles_.size(), 4u);
  EXPECT_EQ(m.triangles_[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(m.triangles_[1], Eigen::Vector3i(0, 2, 3));
  EXPECT_EQ(m.triangles_[2], Eigen::Vector3i(3, 0, 1));
  EXPECT_EQ(m.triangles_[3], Eigen::Vector3i(3, 1, 2));
  ASSERT_TRUE(HasTexture(m)) << "texture not loaded (map_Kd with trailing space?)";
  ASSERT_EQ(m.textures_.size(), 1u);
  ASSERT_EQ(m.textures_[0].width_, 4);
  EXPECT_TRUE(std::equal(m.textures_[0].data_.begin(), m.textures_[0].data_.end(), tex.data.begin()));
  const std::pair<int, int> texel_of_vt[4] = {{0, 3}, {1, 3}, {2, 1}, {3, 0}};
  const int corner_vt[12] = {0, 1, 2, 0, 2, 3, 3, 0, 1, 3, 1, 2};
  ASSERT_EQ(m.triangle_uvs_.size(), 12u);
  for (int c = 0; c < 12; ++c) {
    const auto [x, y] = texel_of_vt[corner_vt[c]];
    const Eigen::Vector2d expect = TexelUv(x, y, 4, 4);
    EXPECT_NEAR((m.triangle_uvs_[c] - expect).norm(), 0, 1e-6) << "corner " << c;
    EXPECT_NEAR((SampleTexture(m.textures_[0], m.triangle_uvs_[c].x(), m.triangle_uvs_[c].y()) -
                 Texel(tex, x, y)).norm(),
                0, 1e-5)
        << "corner " << c;
  }
  for (int id : m.triangle_material_ids_) EXPECT_EQ(id, 0);
  // The OBJ round-trips to PLY with the same texture lookups.
  WritePly(dir / "m.ply", m);
  const Mesh p = ReadMesh(dir / "m.ply");
  ASSERT_TRUE(HasTexture(p));
  for (int c = 0; c < 12; ++c) {
    const auto [x, y] = texel_of_vt[corner_vt[c]];
    EXPECT_NEAR((SampleTexture(p.textures_[0], p.triangle_uvs_[c].x(), p.triangle_uvs_[c].y()) -
                 Texel(tex, x, y)).norm(),
                0, 1e-5);
  }
}

TEST(MeshIo, ObjVertexNormalOnlyFacesParse) {
  const auto dir = test::TempDir("meshio_obj_vn");
  WriteText(dir / "n.obj",
            "v 0 0 0\nv 2 0 0\nv 0 3 0\nv 0 0 4\n"
            "vn 0 0 1\n"
            "f 1//1 2//1 3//1\n"
            "f -1//1 -3//1 -4//1\n"
            "f 2 3 4\n");
  const Mesh m = ReadMesh(dir / "n.obj");
  ASSERT_EQ(m.vertices_.size(), 4u);
  ASSERT_EQ(m.triangles_.size(), 3u);
  EXPECT_EQ(m.triangles_[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(m.triangles_[1], Eigen::Vector3i(3, 1, 0));
  EXPECT_EQ(m.triangles_[2], Eigen::Vector3i(1, 2, 3));
  EXPECT_FALSE(HasTexture(m));
  EXPECT_DOUBLE_EQ(m.vertices_[2].y(), 3.0);
}

TEST(MeshIo, ObjWithMissingTextureFileLoadsUntextured) {
  // mesh_io.h: "a missing texture file leaves the mesh untextured".
  const auto dir = test::TempDir("meshio_obj_notex");
  WriteText(dir / "mat.mtl", "newmtl a\nmap_Kd absent.png\n");
  WriteText(dir / "m.obj",
            "mtllib mat.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
            "usemtl a\nf 1/1 2/2 3/3\n");
  Mesh m;
  ASSERT_NO_THROW(m = ReadMesh(dir / "m.obj"));
  EXPECT_EQ(m.triangles_.size(), 1u);
  EXPECT_FALSE(HasTexture(m));
}

// ------------------------------------------------------------------ real files

TEST(MeshIo, RealYcbSugarBoxObj) {
  HIPPO_REQUIRE_SHARED("ycb_textured/004_sugar_box");
  const Mesh m =
      ReadMesh(test::SharedData() / "ycb_textured/004_sugar_box/004_sugar_box_textured.obj");
  EXPECT_EQ(m.triangles_.size(), 16384u);
  ASSERT_TRUE(HasTexture(m));
  ASSERT_EQ(m.textures_.size(), 1u);
  EXPECT_EQ(m.textures_[0].width_, 2048);
  EXPECT_EQ(m.textures_[0].height_, 2048);
  EXPECT_EQ(m.textures_[0].num_of_channels_, 3);
  Eigen::Vector3d e = Extents(m);
  std::sort(e.data(), e.data() + 3);
  // YCB sugar box: ~ 0.049 x 0.094 x 0.176 m (models_info of YCB-V obj 3).
  EXPECT_NEAR(e[2], 0.175, 0.01);
  EXPECT_NEAR(e[1], 0.094, 0.01);
  EXPECT_NEAR(e[0], 0.049, 0.01);
  for (const auto& uv : m.triangle_uvs_) {
    ASSERT_GE(uv.x(), -1e-6);
    ASSERT_LE(uv.x(), 1 + 1e-6);
    ASSERT_GE(uv.y(), -1e-6);
    ASSERT_LE(uv.y(), 1 + 1e-6);
  }
  // The texture has colour: sampled corner colours vary.
  const auto baked = BakeVertexColors(m);
  Eigen::Vector3d lo = baked[0], hi = baked[0];
  for (const auto& c : baked) lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
  EXPECT_GT((hi - lo).maxCoeff(), 0.5);
}

TEST(MeshIo, RealYcbBananaObj) {
  HIPPO_REQUIRE_SHARED("ycb_textured/011_banana");
  const Mesh m =
      ReadMesh(test::SharedData() / "ycb_textured/011_banana/textured_simple_reoriented.obj");
  EXPECT_EQ(m.triangles_.size(), 15728u);
  ASSERT_TRUE(HasTexture(m));
  EXPECT_EQ(m.textures_[0].width_, 4096);
  EXPECT_EQ(m.textures_[0].height_, 4096);
  Eigen::Vector3d e = Extents(m);
  std::sort(e.data(), e.data() + 3);
  EXPECT_NEAR(e[2], 0.178, 0.02);  // YCB-V obj 10 size_y 178 mm
  EXPECT_NEAR(e[0], 0.037, 0.01);
}

nlohmann::json ReadJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(MeshIo, RealYcbvPlyInMetresMatchesModelsInfo) {
  HIPPO_REQUIRE_SHARED("ycbv_models");
  const auto dir = test::SharedData() / "ycbv_models";
  const auto info = ReadJson(dir / "models_info.json");
  for (int id : {3, 10}) {
    SCOPED_TRACE("obj " + std::to_string(id));
    char name[32];
    std::snprintf(name, sizeof name, "obj_%06d.ply", id);
    const Mesh m = ReadMesh(dir / name);
    EXPECT_EQ(m.triangles_.size(), 31456u);
    const Eigen::Vector3d e = Extents(m);
    const auto& mi = info.at(std::to_string(id));
    EXPECT_NEAR(e.x(), mi.at("size_x").get<double>() * 1e-3, 1e-3);
    EXPECT_NEAR(e.y(), mi.at("size_y").get<double>() * 1e-3, 1e-3);
    EXPECT_NEAR(e.z(), mi.at("size_z").get<double>() * 1e-3, 1e-3);
    EXPECT_EQ(m.vertex_normals_.size(), m.vertices_.size());
  }
  // obj 3 ships without its PNG: geometry only.
  const Mesh m3 = ReadMesh(dir / "obj_000003.ply");
  EXPECT_EQ(m3.vertices_.size(), 16600u);
  EXPECT_FALSE(HasTexture(m3));
}

TEST(MeshIo, RealYcbvBananaPlyLoadsItsTexture) {
  HIPPO_REQUIRE_SHARED("ycbv_models/obj_000010.png");
  const auto dir = test::SharedData() / "ycbv_models";
  const Mesh m = ReadMesh(dir / "obj_000010.ply");
  ASSERT_TRUE(HasTexture(m));
  const ColorImage png = ReadColorImage(dir / "obj_000010.png");
  EXPECT_EQ(m.textures_[0].width_, png.width);
  EXPECT_EQ(m.textures_[0].height_, png.height);
  EXPECT_EQ(m.triangle_uvs_.size(), 3 * m.triangles_.size());
  // Corners of one vertex share its UV (BOP per-vertex texture_u/v).
  std::vector<Eigen::Vector2d> uv_of(m.vertices_.size(), Eigen::Vector2d::Constant(-1));
  for (size_t f = 0; f < m.triangles_.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      auto& u = uv_of[m.triangles_[f][k]];
      const auto& c = m.triangle_uvs_[3 * f + k];
      if (u.x() < 0) u = c;
      ASSERT_EQ(u, c);
    }
  const auto colors = BakeVertexColors(m);
  ASSERT_EQ(colors.size(), m.vertices_.size());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& c : colors) mean += c;
  mean /= double(colors.size());
  double var = 0;
  for (const auto& c : colors) var += (c - mean).squaredNorm();
  var /= double(colors.size());
  EXPECT_GT(std::sqrt(var), 0.03) << "texture colours are all the same";
  EXPECT_GT(mean.x(), mean.z()) << "a banana is more red+green than blue";
  EXPECT_GT(mean.y(), mean.z());
}

TEST(MeshIo, RealLinemodPlyHasVertexColours) {
  HIPPO_REQUIRE_SHARED("lm_models");
  const auto dir = test::SharedData() / "lm_models";
  const Mesh m = ReadMesh(dir / "obj_000001.ply");
  EXPECT_EQ(m.vertices_.size(), 11682u);
  EXPECT_EQ(m.triangles_.size(), 23356u);
  ASSERT_EQ(m.vertex_colors_.size(), m.vertices_.size());
  Eigen::Vector3d lo = m.vertex_colors_[0], hi = m.vertex_colors_[0];
  for (const auto& c : m.vertex_colors_) lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
  EXPECT_GE(lo.minCoeff(), 0.0);
  EXPECT_LE(hi.maxCoeff(), 1.0);
  EXPECT_GT((hi - lo).maxCoeff(), 0.2);
  const auto info = ReadJson(dir / "models_info.json").at("1");
  const Eigen::Vector3d e = Extents(m);
  EXPECT_NEAR(e.x(), info.at("size_x").get<double>() * 1e-3, 1e-3);
  EXPECT_NEAR(e.y(), info.at("size_y").get<double>() * 1e-3, 1e-3);
  EXPECT_NEAR(e.z(), info.at("size_z").get<double>() * 1e-3, 1e-3);
}

// ------------------------------------------------------------------- bad input

const char* kHeader3 =
    "ply\nformat ascii 1.0\nelement vertex 3\n"
    "property float x\nproperty float y\nproperty float z\n";

TEST(MeshIo, PlyWithNoFacesThrowsNamingFile) {
  const auto dir = test::TempDir("meshio_nofaces");
  WriteText(dir / "noface.ply", std::string(kHeader3) +
                                    "element face 0\nproperty list uchar int vertex_indices\n"
                                    "end_header\n0 0 0\n1 0 0\n0 1 0\n");
  ExpectInputErrorContaining([&] { ReadMesh(dir / "noface.ply"); },
                             {(dir / "noface.ply").string(), "no faces"});
  WriteText(dir / "nothing.ply",
            "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
            "property float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n");
  ExpectInputErrorContaining([&] { ReadMesh(dir / "nothing.ply"); }, {"nothing.ply", "no vertices"});
  WriteText(dir / "noface.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  ExpectInputErrorContaining([&] { ReadMesh(dir / "noface.obj"); }, {"noface.obj", "no faces"});
}

TEST(MeshIo, TruncatedBinaryPlyThrows) {
  const auto dir = test::TempDir("meshio_truncated");
  WritePly(dir / "t.ply", SmallMesh());
  const auto size = fs::file_size(dir / "t.ply");
  fs::resize_file(dir / "t.ply", size - 7);  // cut inside the last face
  ExpectInputErrorContaining([&] { ReadMesh(dir / "t.ply"); }, {"t.ply", "truncated"});
  // Cut inside the header as well.
  WriteText(dir / "h.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\nprop");
  ExpectInputErrorContaining([&] { ReadMesh(dir / "h.ply"); }, {"h.ply"});
}

TEST(MeshIo, HugeElementCountInHeaderThrowsInputError) {
  // A corrupt count must not turn into std::bad_alloc / length_error.
  const auto dir = test::TempDir("meshio_huge");
  WriteText(dir / "huge.ply",
            "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\n"
            "property float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
            "0123456789ab");
  ExpectInputErrorContaining([&] { ReadMesh(dir / "huge.ply"); }, {"huge.ply"});
}

TEST(MeshIo, MissingFileThrowsNamingIt) {
  const auto dir = test::TempDir("meshio_missing");
  ExpectInputErrorContaining([&] { ReadMesh(dir / "absent.ply"); }, {(dir / "absent.ply").string()});
  ExpectInputErrorContaining([&] { ReadMesh(dir / "absent.obj"); }, {(dir / "absent.obj").string()});
}

TEST(MeshIo, FaceIndexOutOfRangeThrows) {
  const auto dir = test::TempDir("meshio_range");
  WriteText(dir / "r.ply", std::string(kHeader3) +
                               "element face 1\nproperty list uchar int vertex_indices\n"
                               "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  ExpectInputErrorContaining([&] { ReadMesh(dir / "r.ply"); }, {"r.ply", "out of range"});
  WriteText(dir / "n.ply", std::string(kHeader3) +
                               "element face 1\nproperty list uchar int vertex_indices\n"
                               "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n");
  ExpectInputErrorContaining([&] { ReadMesh(dir / "n.ply"); }, {"n.ply", "out of range"});
  WriteText(dir / "r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  ExpectInputErrorContaining([&] { ReadMesh(dir / "r.obj"); }, {"r.obj"});
  WriteText(dir / "z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");  // OBJ is 1-based
  ExpectInputErrorContaining([&] { ReadMesh(dir / "z.obj"); }, {"z.obj"});
  WriteText(dir / "neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n");
  ExpectInputErrorContaining([&] { ReadMesh(dir / "neg.obj"); }, {"neg.obj"});
}

TEST(MeshIo, UnsupportedExtensionThrows) {
  const auto dir = test::TempDir("meshio_ext");
  WriteText(dir / "m.stl", "solid x\nendsolid x\n");
  ExpectInputErrorContaining([&] { ReadMesh(dir / "m.stl"); }, {"m.stl", ".stl"});
}

TEST(MeshIo, NotAPlyThrows) {
  const auto dir = test::TempDir("meshio_notply");
  WriteText(dir / "x.ply", "this is not a ply file\n");
  ExpectInputErrorContaining([&] { ReadMesh(dir / "x.ply"); }, {"x.ply"});
  WriteText(dir / "nan.ply", std::string(kHeader3) +
                                 "element face 1\nproperty list uchar int vertex_indices\n"
                                 "end_header\n0 0 0\n1 zz 0\n0 1 0\n3 0 1 2\n");
  ExpectInputErrorContaining([&] { ReadMesh(dir / "nan.ply"); }, {"nan.ply"});
}

TEST(MeshIo, WritingAnEmptyMeshThrowsAndLeavesNoFile) {
  const auto dir = test::TempDir("meshio_write_empty");
  ExpectInputErrorContaining([&] { WritePly(dir / "e.ply", Mesh()); }, {"e.ply"});
  Mesh no_faces;
  no_faces.vertices_ = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  ExpectInputErrorContaining([&] { WritePly(dir / "nf.ply", no_faces); }, {"nf.ply"});
  EXPECT_EQ(CountEntries(dir), 0u);
}

}  // namespace
}  // namespace hippo
