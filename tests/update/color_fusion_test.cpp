// Colour fusion from tracked frames (issue 18): a known coloured sphere
// rendered at known poses paints a grey copy of itself.
#include <gtest/gtest.h>

#include <cmath>

#include "hippo/geometry/rasterizer.h"
#include "hippo/track/crop_render.h"
#include "hippo/track/refiner.h"
#include "hippo/update/color_fusion.h"
#include "hippo/util/error.h"

namespace hippo {
namespace {

Eigen::Vector3d TrueColor(const Eigen::Vector3d& p) {
  return {0.5 + 0.4 * std::sin(60 * p.x()), 0.5 + 0.4 * std::cos(50 * p.y()),
          0.3 + 0.5 * (p.z() > 0)};
}

Mesh ColoredSphere(int resolution = 40) {
  Mesh m = *Mesh::CreateSphere(0.05, resolution);
  m.ComputeVertexNormals();
  for (const auto& v : m.vertices_) m.vertex_colors_.push_back(TrueColor(v));
  return m;
}

Mesh Grey(Mesh m) {
  m.vertex_colors_.assign(m.vertices_.size(), Eigen::Vector3d::Constant(0.5));
  return m;
}

Intrinsics Camera() { return Intrinsics{600, 600, 320, 240, 640, 480}; }

Eigen::Isometry3d Pose(double yaw_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.01, -0.005, 0.5);
  return T;
}

// Flat albedo: what the camera measures is the true colour.
RgbdFrame Render(const Mesh& mesh, const Eigen::Isometry3d& cam_from_obj) {
  Rasterizer r(Camera());
  r.Add(mesh, cam_from_obj);
  ShadeOptions so;
  so.shading = false;
  const RenderResult out = r.Resolve(so);
  RgbdFrame f;
  f.camera = Camera();
  f.color = out.color;
  f.depth = out.depth;
  return f;
}

// cos of the angle between the vertex normal and the direction to the camera.
double Facing(const Mesh& m, size_t i, const Eigen::Isometry3d& cam_from_obj) {
  const Eigen::Vector3d p = cam_from_obj * m.vertices_[i];
  return -(cam_from_obj.linear() * m.vertex_normals_[i]).dot(p.normalized());
}

TEST(ColorFusion, PaintsWhatTheCameraSeesAndNothingElse) {
  const Mesh truth = ColoredSphere();
  const Mesh prior = Grey(truth);
  const std::vector<float> unmeasured(prior.vertices_.size(), 0.f);
  ColorFusion fusion(prior, unmeasured, ColorFusionOptions{});
  const RgbdFrame f = Render(truth, Pose(0));
  const ColorFusionResult r = fusion.Fuse(f, Pose(0));
  EXPECT_GT(r.visible, int(truth.vertices_.size()) / 4);
  EXPECT_DOUBLE_EQ(r.newly_seen_share, 1.0);  // no keyframe measured any of it
  EXPECT_EQ(r.residual, -1);                  // nothing was confident before
  const auto conf = fusion.confidence();
  int front = 0, back = 0;
  for (size_t i = 0; i < truth.vertices_.size(); ++i) {
    const double c = Facing(truth, i, Pose(0));
    if (c > 0.6) {
      ++front;
      EXPECT_LT((fusion.colors()[i] - TrueColor(truth.vertices_[i])).cwiseAbs().maxCoeff(), 0.08)
          << i;
      EXPECT_GT(conf[i], 0.5f);
    } else if (c < -0.05) {
      ++back;
      EXPECT_EQ(fusion.colors()[i], Eigen::Vector3d::Constant(0.5)) << i;
      EXPECT_EQ(conf[i], 0.f);
    }
  }
  EXPECT_GT(front, 100);
  EXPECT_GT(back, 100);
}

TEST(ColorFusion, AnOccluderOrAWrongPosePaintsNothing) {
  const Mesh truth = ColoredSphere();
  const std::vector<float> unmeasured(truth.vertices_.size(), 0.f);
  // A red board 20 cm in front of the sphere over the left half of the image.
  RgbdFrame f = Render(truth, Pose(0));
  for (int y = 0; y < f.camera.height; ++y)
    for (int x = 0; x < f.camera.width / 2; ++x) {
      f.depth.at(x, y) = 0.3f;
      f.color.at(x, y, 0) = 255, f.color.at(x, y, 1) = f.color.at(x, y, 2) = 0;
    }
  ColorFusion fusion(Grey(truth), unmeasured, ColorFusionOptions{});
  EXPECT_GT(fusion.Fuse(f, Pose(0)).visible, 0);
  for (size_t i = 0; i < truth.vertices_.size(); ++i) {
    const Eigen::Vector2d uv = Camera().Project(Pose(0) * truth.vertices_[i]);
    if (uv.x() < f.camera.width / 2 - 1)
      EXPECT_EQ(fusion.colors()[i], Eigen::Vector3d::Constant(0.5)) << i;
  }
  // The pose 3 cm too far: no vertex meets the measured surface.
  Eigen::Isometry3d far = Pose(0);
  far.translation().z() += 0.03;
  ColorFusion fresh(Grey(truth), unmeasured, ColorFusionOptions{});
  EXPECT_EQ(fresh.Fuse(Render(truth, Pose(0)), far).visible, 0);
}

TEST(ColorFusion, ATurnCoversTheSideAndAMeshUpdateKeepsIt) {
  const Mesh truth = ColoredSphere();
  const std::vector<float> unmeasured(truth.vertices_.size(), 0.f);
  ColorFusion fusion(Grey(truth), unmeasured, ColorFusionOptions{});
  for (int k = 0; k < 12; ++k) fusion.Fuse(Render(truth, Pose(30 * k)), Pose(30 * k));
  const auto conf = fusion.confidence();
  double err = 0;
  int band = 0;
  for (size_t i = 0; i < truth.vertices_.size(); ++i) {
    if (std::abs(truth.vertex_normals_[i].y()) > 0.6) continue;  // the poles, seen grazing
    EXPECT_GE(conf[i], 0.3f) << i;
    err += (fusion.colors()[i] - TrueColor(truth.vertices_[i])).cwiseAbs().mean();
    ++band;
  }
  EXPECT_LT(err / band, 0.03);
  // A re-meshed sphere (another tessellation) takes the fused colours where
  // its own are invented, and keeps a keyframe's measured ones.
  Mesh next = Grey(ColoredSphere(33));
  std::vector<float> next_conf(next.vertices_.size(), 0.f);
  next_conf[0] = 1.f;
  next.vertex_colors_[0] = Eigen::Vector3d(0, 0, 1);
  const std::vector<float> moved = TransferColors(fusion, 0.004, &next, next_conf);
  EXPECT_EQ(next.vertex_colors_[0], Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(moved[0], 1.f);
  double next_err = 0;
  int next_band = 0;
  for (size_t i = 1; i < next.vertices_.size(); ++i) {
    if (std::abs(next.vertices_[i].y()) > 0.03) continue;
    EXPECT_GE(moved[i], 0.3f) << i;
    next_err += (next.vertex_colors_[i] - TrueColor(next.vertices_[i])).cwiseAbs().mean();
    ++next_band;
  }
  EXPECT_GT(next_band, 100);
  EXPECT_LT(next_err / next_band, 0.06);  // the nearest fused vertex is up to half a facet away
}

TEST(ColorFusion, MarkedVerticesAreNoLongerNewSurface) {
  const Mesh truth = ColoredSphere();
  ColorFusion fusion(Grey(truth), std::vector<float>(truth.vertices_.size(), 0.f),
                     ColorFusionOptions{});
  EXPECT_DOUBLE_EQ(fusion.Fuse(Render(truth, Pose(0)), Pose(0)).newly_seen_share, 1.0);
  fusion.MarkLastVisibleMeasured();
  const ColorFusionResult same = fusion.Fuse(Render(truth, Pose(0)), Pose(0));
  EXPECT_DOUBLE_EQ(same.newly_seen_share, 0.0);
  EXPECT_GE(same.residual, 0);
  EXPECT_LT(same.residual, 0.03);  // the colours it painted are what it sees again
  // Turned by 90 degrees, about half of what it sees is new.
  const double turned = fusion.Fuse(Render(truth, Pose(90)), Pose(90)).newly_seen_share;
  EXPECT_GT(turned, 0.3);
  EXPECT_LT(turned, 0.8);
}

TEST(ColorFusion, BadInputIsAnError) {
  const Mesh truth = ColoredSphere(10);
  EXPECT_THROW(ColorFusion(truth, std::vector<float>(3, 0.f), ColorFusionOptions{}), InputError);
  ColorFusionOptions o;
  o.depth_tol_m = 0;
  EXPECT_THROW(o.Check(), InputError);
  o = ColorFusionOptions{};
  o.every_frames = 0;
  EXPECT_THROW(o.Check(), InputError);
}

// Recolouring a renderer in place renders what a renderer built from the
// recoloured mesh renders, to the bit; the refiner's poses follow.
TEST(ColorFusion, RecolouredRendererEqualsARebuiltOne) {
  const Mesh truth = ColoredSphere(20);
  const Mesh grey = Grey(truth);
  std::vector<float> weight(truth.vertices_.size());
  for (size_t i = 0; i < weight.size(); ++i) weight[i] = float(i % 7) / 6;
  const CropRenderer rebuilt(truth, 512, weight);
  const CropRenderer recoloured =
      CropRenderer(grey, 512).WithVertexColors(truth.vertex_colors_, weight);
  Intrinsics K{200, 200, 48, 48, 96, 96};
  CropRender a, b;
  rebuilt.Render(K, Pose(20), &a);
  recoloured.Render(K, Pose(20), &b);
  ASSERT_GT(a.covered, 1000);
  EXPECT_EQ(a.gray, b.gray);
  EXPECT_EQ(a.weight, b.weight);
  EXPECT_EQ(a.depth, b.depth);

  RefineOptions ro;
  ro.unseen_color_weight = 0.2;
  std::vector<float> conf(truth.vertices_.size());
  for (size_t i = 0; i < conf.size(); ++i) conf[i] = float(i % 2);
  const RgbdFrame f = Render(truth, Pose(10));
  const Refiner direct(truth, ro, conf);
  const auto via = Refiner(grey, ro).WithColors(truth.vertex_colors_, conf);
  const RefineResult x = direct.Refine(f, Pose(14)), y = via->Refine(f, Pose(14));
  ASSERT_TRUE(x.has_pose());
  EXPECT_TRUE(x.cam_from_obj.matrix() == y.cam_from_obj.matrix());
  EXPECT_THROW(via->WithColors({}, {}), InputError);
}

}  // namespace
}  // namespace hippo
