// Tests of the CPU rasteriser (src/hippo/geometry/rasterizer.h) against analytic geometry:
// exact depth at pixel centres, perspective-correct depth and texture coordinates, the
// z-buffer, Coverage(), near-plane clipping, texturing/shading, and a differential check
// against Open3D's distance queries on a real YCB scan. Suite: RasterizerTest.
#include "hippo/geometry/rasterizer.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "../test_data.h"
#include "hippo/io/mesh_io.h"
#include "hippo/util/error.h"
#include "../synth/synth_test_util.h"

namespace hippo {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

// A small camera with a non-centred, non-half-integer principal point so that a
// half-pixel convention error shows up.
Intrinsics SmallCamera() {
  Intrinsics c;
  c.fx = 70, c.fy = 72;
  c.cx = 38.3, c.cy = 27.6;
  c.width = 80, c.height = 60;
  return c;
}

Vector3d Ray(const Intrinsics& c, int u, int v) { return {(u - c.cx) / c.fx, (v - c.cy) / c.fy, 1.0}; }

// Quad a-b-c-d as triangles (a,b,c), (a,c,d) with per-corner UVs (0,0),(1,0),(1,1),(0,1).
Mesh Quad(const Vector3d& a, const Vector3d& b, const Vector3d& c, const Vector3d& d) {
  Mesh m;
  m.vertices_ = {a, b, c, d};
  m.triangles_ = {{0, 1, 2}, {0, 2, 3}};
  const Vector2d uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (const auto& t : m.triangles_)
    for (int k = 0; k < 3; ++k) m.triangle_uvs_.push_back(uv[t[k]]);
  return m;
}

open3d::geometry::Image MakeTexture(int w, int h) {
  open3d::geometry::Image img;
  img.Prepare(w, h, 3, 1);
  return img;
}
void SetTexel(open3d::geometry::Image* img, int x, int y, int r, int g, int b) {
  uint8_t* p = &img->data_[(size_t(y) * img->width_ + x) * 3];
  p[0] = uint8_t(r), p[1] = uint8_t(g), p[2] = uint8_t(b);
}

TEST(RasterizerTest, FrontParallelTriangleHasExactDepthAndPixelCentreCoverage) {
  const Intrinsics cam = SmallCamera();
  const double z = 1.7;
  // Vertices at half-integer pixel coordinates: a pixel is covered iff its integer centre
  // lies inside, so the covered set is known exactly (no centre lies on an edge).
  Mesh tri;
  tri.vertices_ = {cam.Backproject(10.5, 5.5, z), cam.Backproject(60.5, 5.5, z),
                   cam.Backproject(10.5, 45.5, z)};
  tri.triangles_ = {{0, 1, 2}};
  Rasterizer r(cam);
  EXPECT_EQ(r.Add(tri, Isometry3d::Identity()), 0);
  const RenderResult res = r.Resolve();
  int covered = 0, expected_covered = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const bool inside = u > 10.5 && v > 5.5 && (u - 10.5) / 50.0 + (v - 5.5) / 40.0 < 1.0;
      expected_covered += inside;
      const float d = res.depth.at(u, v);
      if (inside) {
        ASSERT_NEAR(d, z, 1e-5) << "pixel " << u << "," << v;
        ASSERT_EQ(res.object_index.at(u, v), 0) << "pixel " << u << "," << v;
        ++covered;
      } else {
        ASSERT_EQ(d, 0.f) << "pixel " << u << "," << v << " outside the triangle";
        ASSERT_EQ(res.object_index.at(u, v), -1) << "pixel " << u << "," << v;
      }
    }
  }
  EXPECT_EQ(covered, expected_covered);
  EXPECT_GT(covered, 900);
  // The same triangle placed by a pose instead of by its vertices.
  Mesh local = tri;
  const Vector3d shift(0.01, -0.02, 0.3);
  for (auto& p : local.vertices_) p -= shift;
  Isometry3d T = Isometry3d::Identity();
  T.translation() = shift;
  Rasterizer r2(cam);
  r2.Add(local, T);
  for (size_t i = 0; i < res.depth.data.size(); ++i)
    ASSERT_NEAR(r2.depth().data[i], res.depth.data[i], 1e-5) << "pixel index " << i;
}

// A strongly tilted plane: depth at each pixel centre is the ray-plane intersection.
struct TiltedPlane {
  Vector3d p0{0.05, -0.02, 1.5};
  Vector3d n = Vector3d(0.8, -0.4, -1.0).normalized();
  Vector3d e1, e2;  // orthonormal in-plane axes
  TiltedPlane() {
    e1 = n.cross(Vector3d::UnitY()).normalized();
    e2 = n.cross(e1).normalized();
  }
  Vector3d At(double a, double b) const { return p0 + a * e1 + b * e2; }
  // Intersection of the pixel ray with the plane and its in-plane coordinates.
  Vector3d Hit(const Vector3d& ray, double* a, double* b) const {
    const double t = n.dot(p0) / n.dot(ray);
    const Vector3d x = t * ray;
    *a = (x - p0).dot(e1), *b = (x - p0).dot(e2);
    return x;
  }
};

TEST(RasterizerTest, TiltedPlaneDepthIsTheRayPlaneIntersection) {
  const Intrinsics cam = SmallCamera();
  const TiltedPlane P;
  const double s = 0.9;
  const Mesh quad = Quad(P.At(-s, -s), P.At(s, -s), P.At(s, s), P.At(-s, s));
  double zmin = 1e9, zmax = 0;
  for (const auto& v : quad.vertices_) zmin = std::min(zmin, v.z()), zmax = std::max(zmax, v.z());
  ASSERT_GT(zmin, 0.2);
  ASSERT_GT(zmax / zmin, 2.0) << "the plane must be tilted enough to reveal affine depth";
  Rasterizer r(cam);
  r.Add(quad, Isometry3d::Identity());
  int checked = 0;
  double worst = 0, worst_affine = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      double a, b;
      const Vector3d x = P.Hit(Ray(cam, u, v), &a, &b);
      const float d = r.depth().at(u, v);
      if (std::abs(a) < s - 1e-3 && std::abs(b) < s - 1e-3) {
        ASSERT_GT(d, 0.f) << "pixel " << u << "," << v << " should see the plane";
        worst = std::max(worst, std::abs(d - x.z()));
        ++checked;
      } else if (std::abs(a) > s + 1e-3 || std::abs(b) > s + 1e-3) {
        ASSERT_EQ(d, 0.f) << "pixel " << u << "," << v << " is off the quad";
      }
    }
  }
  // What a (wrong) screen-space-linear depth interpolation would give, for scale.
  {
    const Vector3d a = quad.vertices_[0], b = quad.vertices_[1], c3 = quad.vertices_[2];
    const Vector2d sa = cam.Project(a), sb = cam.Project(b), sc = cam.Project(c3);
    const Vector2d m = (sa + sb + sc) / 3;  // screen centroid of triangle 0
    const double z_affine = (a.z() + b.z() + c3.z()) / 3;
    double ua, ub;
    const Vector3d hit = P.Hit(Vector3d((m.x() - cam.cx) / cam.fx, (m.y() - cam.cy) / cam.fy, 1), &ua, &ub);
    worst_affine = std::abs(z_affine - hit.z());
  }
  EXPECT_GT(checked, 1000);
  EXPECT_LT(worst, 1e-5) << "max |depth - analytic| [m]";
  EXPECT_GT(worst_affine, 1e-2) << "test plane not tilted enough to discriminate";
}

TEST(RasterizerTest, TiltedTextureIsPerspectiveCorrect) {
  const Intrinsics cam = SmallCamera();
  const TiltedPlane P;
  const double s = 0.9;
  // Corners with UV (0,0),(1,0),(1,1),(0,1) at (a,b) = (-s,-s),(s,-s),(s,s),(-s,s):
  // u = (a/s + 1)/2. The texture is red for u < 0.5 and blue for u > 0.5.
  Mesh quad = Quad(P.At(-s, -s), P.At(s, -s), P.At(s, s), P.At(-s, s));
  quad.textures_.push_back(MakeTexture(64, 8));
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 64; ++x) SetTexel(&quad.textures_[0], x, y, x < 32 ? 255 : 0, 0, x < 32 ? 0 : 255);
  quad.triangle_material_ids_ = {0, 0};
  ASSERT_TRUE(HasTexture(quad));
  Rasterizer r(cam);
  r.Add(quad, Isometry3d::Identity());
  ShadeOptions flat;
  flat.shading = false;
  const RenderResult res = r.Resolve(flat);

  // Screen-space-affine interpolation of u (the bug this test guards against), per triangle.
  Vector2d scr[4];
  for (int i = 0; i < 4; ++i) scr[i] = cam.Project(quad.vertices_[i]);
  const double corner_u[4] = {0, 1, 1, 0};
  auto affine_u = [&](double x, double y, double* out) {
    for (const auto& t : quad.triangles_) {
      const Vector2d A = scr[t[0]], B = scr[t[1]], C = scr[t[2]];
      const double area = (B - A).x() * (C - A).y() - (C - A).x() * (B - A).y();
      const double l1 = ((x - A.x()) * (C - A).y() - (C - A).x() * (y - A.y())) / area;
      const double l2 = ((B - A).x() * (y - A.y()) - (x - A.x()) * (B - A).y()) / area;
      const double l0 = 1 - l1 - l2;
      if (l0 >= 0 && l1 >= 0 && l2 >= 0) {
        *out = l0 * corner_u[t[0]] + l1 * corner_u[t[1]] + l2 * corner_u[t[2]];
        return true;
      }
    }
    return false;
  };
  int checked = 0, discriminating = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      double a, b;
      P.Hit(Ray(cam, u, v), &a, &b);
      if (std::abs(a) > s - 0.02 || std::abs(b) > s - 0.02) continue;
      const double tu = (a / s + 1) / 2;
      if (std::abs(tu - 0.5) < 0.04 || tu < 0.04 || tu > 0.96) continue;  // bilinear footprint
      const bool red = tu < 0.5;
      const uint8_t* px = &res.color.at(u, v, 0);
      ASSERT_EQ(int(px[0]), red ? 255 : 0) << "pixel " << u << "," << v << " u=" << tu;
      ASSERT_EQ(int(px[1]), 0) << "pixel " << u << "," << v;
      ASSERT_EQ(int(px[2]), red ? 0 : 255) << "pixel " << u << "," << v << " u=" << tu;
      ++checked;
      double ua;
      if (affine_u(u, v, &ua) && (ua < 0.5) != red) ++discriminating;
    }
  }
  EXPECT_GT(checked, 1000);
  // Affine UV interpolation would paint these pixels the wrong colour.
  EXPECT_GT(discriminating, 30);
}

TEST(RasterizerTest, ZBufferKeepsTheNearerSurfaceInEitherOrder) {
  const Intrinsics cam = SmallCamera();
  // Two front-parallel quads overlapping in the middle third of the image.
  auto rect = [&](double u0, double u1, double z) {
    return Quad(cam.Backproject(u0, -5, z), cam.Backproject(u1, -5, z), cam.Backproject(u1, 65, z),
                cam.Backproject(u0, 65, z));
  };
  const Mesh far = rect(-5.5, 50.5, 2.0), near = rect(25.5, 85.5, 1.0);
  for (bool far_first : {true, false}) {
    Rasterizer r(cam);
    const int i_far = far_first ? r.Add(far, Isometry3d::Identity()) : 1;
    const int i_near = r.Add(near, Isometry3d::Identity());
    if (!far_first) ASSERT_EQ(r.Add(far, Isometry3d::Identity()), i_far);
    const RenderResult res = r.Resolve();
    const MaskImage cov_far = r.Coverage(i_far), cov_near = r.Coverage(i_near);
    for (int v = 0; v < cam.height; ++v) {
      for (int u = 0; u < cam.width; ++u) {
        const int want = u > 25.5 ? i_near : i_far;
        ASSERT_EQ(res.object_index.at(u, v), want) << "pixel " << u << "," << v << " far_first=" << far_first;
        ASSERT_NEAR(res.depth.at(u, v), want == i_near ? 1.0 : 2.0, 1e-6);
        ASSERT_EQ(cov_far.at(u, v) != 0, want == i_far) << "Coverage(far) at " << u << "," << v;
        ASSERT_EQ(cov_near.at(u, v) != 0, want == i_near) << "Coverage(near) at " << u << "," << v;
      }
    }
  }
}

TEST(RasterizerTest, ZBufferResolvesIntersectingTiltedPlanesPerPixel) {
  const Intrinsics cam = SmallCamera();
  // Two planes crossing along a line through the image: visible depth = min of the two.
  const Vector3d n1 = Vector3d(0.6, 0.1, -1).normalized(), n2 = Vector3d(-0.5, -0.2, -1).normalized();
  const Vector3d p0(0.0, 0.0, 1.2);
  auto plane_quad = [&](const Vector3d& n) {
    const Vector3d e1 = n.cross(Vector3d::UnitY()).normalized(), e2 = n.cross(e1).normalized();
    const double s = 0.8;
    return Quad(p0 + s * (-e1 - e2), p0 + s * (e1 - e2), p0 + s * (e1 + e2), p0 + s * (-e1 + e2));
  };
  const Mesh q1 = plane_quad(n1), q2 = plane_quad(n2);
  Rasterizer r(cam);
  r.Add(q1, Isometry3d::Identity());
  r.Add(q2, Isometry3d::Identity());
  const MaskImage c0 = r.Coverage(0), c1 = r.Coverage(1);
  const RenderResult res = r.Resolve();
  int n_each[2] = {0, 0};
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Vector3d ray = Ray(cam, u, v);
      const double z1 = n1.dot(p0) / n1.dot(ray), z2 = n2.dot(p0) / n2.dot(ray);
      const int idx = res.object_index.at(u, v);
      ASSERT_EQ(c0.at(u, v) != 0, idx == 0);
      ASSERT_EQ(c1.at(u, v) != 0, idx == 1);
      const Vector3d x1 = z1 * ray, x2 = z2 * ray;
      // Only pixels where both quads surely cover the ray and the depths clearly differ.
      if ((x1 - p0).norm() > 0.7 || (x2 - p0).norm() > 0.7 || std::abs(z1 - z2) < 1e-4) continue;
      const int want = z1 < z2 ? 0 : 1;
      ASSERT_EQ(idx, want) << "pixel " << u << "," << v << " z1=" << z1 << " z2=" << z2;
      ASSERT_NEAR(res.depth.at(u, v), std::min(z1, z2), 1e-5);
      ++n_each[want];
    }
  }
  EXPECT_GT(n_each[0], 300);
  EXPECT_GT(n_each[1], 300);
}

// A floor y = h below the camera, x and z in [-10, 10]: both triangles pass behind the
// camera (one with two corners behind it, one with one) and must be clipped.
void CheckFloor(double near_m, double h) {
  const Intrinsics cam = SmallCamera();
  const double L = 10;
  const Mesh floor = Quad({-L, h, -L}, {L, h, -L}, {L, h, L}, {-L, h, L});
  Rasterizer r(cam, near_m);
  r.Add(floor, Isometry3d::Identity());
  const RenderResult res = r.Resolve();
  int seen = 0, clipped = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const float d = res.depth.at(u, v);
      ASSERT_TRUE(std::isfinite(d) && d >= 0) << "pixel " << u << "," << v << " depth " << d;
      const Vector3d ray = Ray(cam, u, v);
      if (ray.y() <= 0) {  // at or above the horizon
        ASSERT_EQ(d, 0.f) << "pixel " << u << "," << v << " above the horizon has depth " << d;
        ASSERT_EQ(res.object_index.at(u, v), -1);
        continue;
      }
      const double t = h / ray.y();  // = z of the hit
      const Vector3d x = t * ray;
      if (t > L * 0.99 || std::abs(x.x()) > L * 0.99) continue;  // near the far edges
      if (t < near_m * 0.99) {
        ASSERT_EQ(d, 0.f) << "pixel " << u << "," << v << " hits the floor in front of the near plane";
        ++clipped;
      } else if (t > near_m * 1.01) {
        ASSERT_NEAR(d, t, 1e-5 * t) << "pixel " << u << "," << v;
        ASSERT_EQ(res.object_index.at(u, v), 0);
        ++seen;
      }
    }
  }
  EXPECT_GT(seen, 500) << "near=" << near_m;
  if (near_m > 0.3) EXPECT_GT(clipped, 100) << "the near plane should cut away the closest floor";
}

TEST(RasterizerTest, NearPlaneClippingOfAPlanePassingBehindTheCamera) {
  CheckFloor(0.01, 0.3);  // default near plane: nothing visible is clipped
  CheckFloor(0.5, 0.1);   // near plane cuts the floor inside the view
}

TEST(RasterizerTest, TexturedQuadShowsItsTextureAndShadingScalesIt) {
  const Intrinsics cam = SmallCamera();
  const double z = 1.0;
  // Quad on pixels [10.5, 69.5] × [5.5, 54.5]; UV (0,0) at the image's bottom-left, so an
  // upright texture (data row 0 = top, OBJ v = 1) appears upright.
  const double u0 = 10.5, u1 = 69.5, v0 = 5.5, v1 = 54.5;
  Mesh quad = Quad(cam.Backproject(u0, v1, z), cam.Backproject(u1, v1, z), cam.Backproject(u1, v0, z),
                   cam.Backproject(u0, v0, z));
  // 4×4 texture, 2×2 texel blocks: top-left red, top-right green, bottom-left blue,
  // bottom-right yellow.
  quad.textures_.push_back(MakeTexture(4, 4));
  const int colors[4][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 0}};
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      const int* c = colors[(y / 2) * 2 + x / 2];
      SetTexel(&quad.textures_[0], x, y, c[0], c[1], c[2]);
    }
  Rasterizer r(cam);
  r.Add(quad, Isometry3d::Identity());
  ShadeOptions flat;
  flat.shading = false;
  const RenderResult res = r.Resolve(flat);
  ShadeOptions lit;  // defaults: Lambert with the default light
  const RenderResult shaded = r.Resolve(lit);
  // Front-facing quad, normal (0,0,-1): factor = ambient + diffuse * (n·l).
  const double factor = lit.ambient + lit.diffuse * (Vector3d(0, 0, -1).dot(lit.light_dir_cam.normalized()));
  int checked = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const double tu = (u - u0) / (u1 - u0), tv_img = (v - v0) / (v1 - v0);  // 0 = top
      if (tu < 0 || tu > 1 || tv_img < 0 || tv_img > 1) {
        // Background colour outside.
        if (u < u0 || u > u1 || v < v0 || v > v1)
          for (int c = 0; c < 3; ++c)
            ASSERT_EQ(res.color.at(u, v, c), uint8_t(std::lround(flat.background[c] * 255)));
        continue;
      }
      auto pure = [](double t) { return (t > 0.15 && t < 0.35) || (t > 0.65 && t < 0.85); };
      if (!pure(tu) || !pure(tv_img)) continue;
      const int* c = colors[(tv_img < 0.5 ? 0 : 2) + (tu < 0.5 ? 0 : 1)];
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(int(res.color.at(u, v, k)), c[k]) << "pixel " << u << "," << v << " channel " << k;
        ASSERT_NEAR(int(shaded.color.at(u, v, k)), c[k] * factor, 1.0) << "shaded pixel " << u << "," << v;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 400);

  // Vertex colours (no texture) are interpolated and shown as is with shading off.
  Mesh grey = quad;
  grey.textures_.clear();
  grey.triangle_uvs_.clear();
  grey.vertex_colors_.assign(4, Vector3d(0.2, 0.4, 0.6));
  Rasterizer r2(cam);
  r2.Add(grey, Isometry3d::Identity());
  const RenderResult g = r2.Resolve(flat);
  EXPECT_EQ(int(g.color.at(40, 30, 0)), 51);
  EXPECT_EQ(int(g.color.at(40, 30, 1)), 102);
  EXPECT_EQ(int(g.color.at(40, 30, 2)), 153);
}

TEST(RasterizerTest, BadArgumentsThrowInputError) {
  Intrinsics bad = SmallCamera();
  bad.fx = 0;
  EXPECT_THROW(Rasterizer r(bad), InputError);
  EXPECT_THROW(Rasterizer r(SmallCamera(), 0.0), InputError);
  ShadeOptions o;
  o.light_dir_cam = Vector3d::Zero();
  Rasterizer r(SmallCamera());
  EXPECT_THROW(r.Resolve(o), InputError);
}

// Differential test against Open3D distance queries on a real scan: every rendered pixel,
// back-projected and moved into the model frame, lies on the mesh surface.
TEST(RasterizerTest, YcbSugarBoxDepthLiesOnTheSurface) {
  HIPPO_REQUIRE_SHARED("ycb_textured/004_sugar_box/004_sugar_box_textured.obj");
  MeshReadOptions ro;
  ro.load_texture = false;
  const Mesh mesh =
      ReadMesh(test::SharedData() / "ycb_textured/004_sugar_box/004_sugar_box_textured.obj", ro);
  ASSERT_GT(mesh.triangles_.size(), 1000u);
  Intrinsics cam;
  cam.fx = cam.fy = 500;
  cam.cx = 159.5, cam.cy = 119.5;
  cam.width = 320, cam.height = 240;
  const Vector3d centre = 0.5 * (mesh.GetMinBound() + mesh.GetMaxBound());
  std::vector<Vector3d> pts;
  const Vector3d axes[3] = {Vector3d(1, 2, 0.5).normalized(), Vector3d(-0.3, 1, -2).normalized(),
                            Vector3d(2, -1, 1).normalized()};
  const double angles[3] = {0.7, 2.1, -1.3};
  for (int k = 0; k < 3; ++k) {
    Isometry3d cam_from_model = Isometry3d::Identity();
    cam_from_model.linear() = Eigen::AngleAxisd(angles[k], axes[k]).toRotationMatrix();
    cam_from_model.translation() = Vector3d(0.01 * k, -0.005, 0.45) - cam_from_model.linear() * centre;
    Rasterizer r(cam);
    r.Add(mesh, cam_from_model);
    const Isometry3d model_from_cam = cam_from_model.inverse();
    int n = 0;
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u)
        if (const float d = r.depth().at(u, v); d > 0) {
          pts.push_back(model_from_cam * cam.Backproject(u, v, d));
          ++n;
        }
    EXPECT_GT(n, 3000) << "pose " << k;
  }
  const auto dist = test::DistanceToSurface(mesh, pts);
  const double med = test::Median(dist), p99 = test::Quantile(dist, 0.99);
  std::printf("[ sugar box ] %zu pixels: distance to surface median %.4f mm, p99 %.4f mm, max %.4f mm\n",
              dist.size(), med * 1e3, p99 * 1e3, test::Quantile(dist, 1.0) * 1e3);
  EXPECT_LT(med, 1e-4);
  EXPECT_LT(p99, 1e-3);
  // Control: the same points 2 mm off the pose are detected.
  for (auto& p : pts) p += 0.002 * Vector3d(1, 1, 1).normalized();
  EXPECT_GT(test::Median(test::DistanceToSurface(mesh, pts)), 3e-4);
}

}  // namespace
}  // namespace hippo
