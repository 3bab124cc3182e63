// The refiner's crop renderer against the general synth rasteriser: same
// depth, normals and albedo intensity on the same crop, with and without
// back-face culling.
#include "hippo/track/crop_render.h"

#include <gtest/gtest.h>

#include <limits>

#include "../test_data.h"
#include "hippo/io/mesh_io.h"
#include "hippo/synth/procedural.h"
#include "hippo/geometry/rasterizer.h"
#include "hippo/synth/trajectory.h"
#include "hippo/track/crop.h"
#include "hippo/util/error.h"

namespace hippo {
namespace {

struct Agreement {
  int covered_ref = 0, covered = 0, both = 0;
  double max_dz = 0, mean_dgray = 0, min_normal_dot = 1;
};

Agreement Compare(const Mesh& mesh, const Eigen::Isometry3d& cam_from_obj, int texture_max_px) {
  Mesh m = mesh;
  if (!m.HasVertexNormals()) m.ComputeVertexNormals();
  const Eigen::Vector3d c = 0.5 * (m.GetMinBound() + m.GetMaxBound());
  double radius = 0;
  for (const auto& v : m.vertices_) radius = std::max(radius, (v - c).norm());
  Intrinsics cam;
  cam.width = 640, cam.height = 480, cam.fx = cam.fy = 615, cam.cx = 319.5, cam.cy = 239.5;
  CropOptions co;
  const Crop crop = MakeCrop(cam, cam_from_obj, c, radius, co);
  EXPECT_TRUE(crop.valid);
  Rasterizer raster(crop.camera);
  raster.Add(m, cam_from_obj);
  ShadeOptions shade;
  shade.shading = false, shade.normals = true;
  const RenderResult ref = raster.Resolve(shade);
  const CropRenderer renderer(m, texture_max_px);
  CropRender r;
  renderer.Render(crop.camera, cam_from_obj, &r);
  Agreement a;
  const int S = crop.camera.width;
  double sum_dgray = 0;
  for (int y = 0; y < S; ++y)
    for (int x = 0; x < S; ++x) {
      const size_t i = size_t(y) * S + x;
      const bool in_ref = ref.depth.at(x, y) > 0, in = r.depth[i] > 0;
      a.covered_ref += in_ref, a.covered += in;
      if (!in_ref || !in) continue;
      ++a.both;
      a.max_dz = std::max(a.max_dz, double(std::abs(ref.depth.at(x, y) - r.depth[i])));
      sum_dgray += std::abs(Luma(ref.color, x, y) - r.gray[i]);
      const Eigen::Vector3f nref(ref.normal.at(x, y, 0), ref.normal.at(x, y, 1),
                                 ref.normal.at(x, y, 2));
      a.min_normal_dot = std::min(a.min_normal_dot, double(nref.dot(r.normal[i])));
    }
  a.mean_dgray = a.both ? sum_dgray / a.both : 1;
  EXPECT_EQ(a.covered, r.covered);
  return a;
}

Eigen::Isometry3d ViewOf(const Mesh& m, double az, double dist) {
  const Eigen::Vector3d c = 0.5 * (m.GetMinBound() + m.GetMaxBound());
  return LookAt(c + dist * Eigen::Vector3d(std::cos(az) * 0.8, std::sin(az) * 0.8, 0.6), c)
      .inverse();
}

// The full-resolution render agrees with the rasteriser at azimuth `az`;
// normals agree to cos ≥ min_normal_dot.
void ExpectAgreement(const Mesh& mesh, double az, double min_normal_dot) {
  const Agreement a = Compare(mesh, ViewOf(mesh, az, 0.6), 4096);
  ASSERT_GT(a.covered_ref, 1000);
  // Edge pixels may flip between the float and the double rasteriser.
  EXPECT_LT(std::abs(a.covered - a.covered_ref), 0.01 * a.covered_ref) << az;
  EXPECT_LT(a.max_dz, 1e-4) << az;
  EXPECT_GT(a.min_normal_dot, min_normal_dot) << az;
  // Full-resolution texture: the intensity is the rasteriser's luma.
  EXPECT_LT(a.mean_dgray, 0.01) << az;
}

TEST(CropRender, MatchesTheRasteriserOnTheDemoObject) {
  const Mesh mesh = MakeDemoObject(24);  // closed and consistently wound: culled
  ASSERT_TRUE(CropRenderer(mesh, 512).culls_back_faces());
  for (double az : {0.3, 1.9, 4.0}) ExpectAgreement(mesh, az, 0.999);
}

TEST(CropRender, MatchesTheRasteriserOnATexturedYcbMesh) {
  HIPPO_REQUIRE_SHARED("ycb_textured");
  const Mesh mesh =
      ReadMesh(test::SharedData() / "ycb_textured/004_sugar_box/004_sugar_box_textured.obj");
  ASSERT_TRUE(HasTexture(mesh));
  for (double az : {0.5, 2.5}) {
    ExpectAgreement(mesh, az, 0.99);
    // The box-filtered texture differs only by the filtering.
    EXPECT_LT(Compare(mesh, ViewOf(mesh, az, 0.6), 512).mean_dgray, 0.05) << az;
  }
}

TEST(CropRender, CullsOnlyClosedConsistentMeshes) {
  Mesh mesh = MakeDemoObject(16);
  EXPECT_TRUE(CropRenderer(mesh, 512).culls_back_faces());
  // One flipped face: the winding is no longer consistent.
  std::swap(mesh.triangles_[7][0], mesh.triangles_[7][1]);
  EXPECT_FALSE(CropRenderer(mesh, 512).culls_back_faces());
  // An open mesh (one face removed) is not culled either.
  Mesh open = MakeDemoObject(16);
  open.triangles_.pop_back();
  EXPECT_FALSE(CropRenderer(open, 512).culls_back_faces());
  EXPECT_THROW(CropRenderer(Mesh(), 512), InputError);
}

TEST(CropRender, NonFiniteTextureCoordinateIsAnInputError) {
  Mesh mesh = MakeDemoObject(16);
  ASSERT_TRUE(HasTexture(mesh));
  mesh.triangle_uvs_[5].x() = std::numeric_limits<double>::quiet_NaN();
  test::ExpectInputErrorContaining([&] { CropRenderer(mesh, 512); },
                                   {"renderer", "texture coordinate"});
}

}  // namespace
}  // namespace hippo
