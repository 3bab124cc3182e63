// Tabletop segmentation, mask cleanup and the support plane on rendered
// frames of the demo box (table = world z = 0, so up_cam = R_gt · z).
#include "hippo/segment/segment.h"

#include "hippo/geometry/masks.h"
#include "hippo/geometry/plane.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "../test_data.h"
#include "hippo/io/scene.h"
#include "hippo/synth/procedural.h"
#include "hippo/synth/synth.h"
#include "hippo/util/error.h"

namespace hippo {
namespace {

namespace fs = std::filesystem;

double Iou(const MaskImage& a, const MaskImage& b) {
  int inter = 0, uni = 0;
  for (size_t i = 0; i < a.data.size(); ++i) {
    const bool x = a.data[i] != 0, y = b.data[i] != 0;
    inter += x && y;
    uni += x || y;
  }
  return uni ? double(inter) / uni : 0.0;
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

struct Shot {
  RgbdFrame frame;
  MaskImage visib;
  Eigen::Vector3d up_cam;
};

Shot Render(const std::string& name, bool noise) {
  const fs::path dir = test::TempDir(name) / "scene";
  SynthOptions o;
  o.trajectory.kind = TrajectoryKind::kOrbit;
  o.trajectory.num_frames = 2;
  o.depth_noise.enabled = noise;
  o.color_noise.enabled = noise;
  o.seed = 3;
  SynthesizeScene(MakeDemoObject(), o, dir);
  const Scene scene = Scene::Open(dir);
  Shot s;
  s.frame = scene.LoadFrame(0);
  s.visib = scene.LoadMask(0, 0, true);
  s.up_cam = scene.gt().at(0)[0].cam_from_model.linear() * Eigen::Vector3d::UnitZ();
  return s;
}

class SegmentTabletopTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    clean_ = new Shot(Render("segment_clean", false));
    noisy_ = new Shot(Render("segment_noisy", true));
  }
  static void TearDownTestSuite() {
    delete clean_;
    delete noisy_;
    clean_ = noisy_ = nullptr;
  }
  static Shot* clean_;
  static Shot* noisy_;
};
Shot* SegmentTabletopTest::clean_ = nullptr;
Shot* SegmentTabletopTest::noisy_ = nullptr;

void ExpectGoodSegmentation(const Shot& s, const char* what) {
  const TabletopResult r = SegmentTabletop(s.frame, Prompt{});
  ASSERT_EQ(r.status, SegmentStatus::kOk) << what;
  const double iou = Iou(r.mask, s.visib);
  const double angle = AngleDeg(r.plane.head<3>(), s.up_cam);
  std::cout << "[ measured ] " << what << ": IoU " << iou << ", plane normal error " << angle
            << " deg, clusters " << r.num_clusters << "\n";
  EXPECT_GT(iou, 0.8) << what;
  EXPECT_LT(angle, 3.0) << what;
  EXPECT_NEAR(r.plane.head<3>().norm(), 1.0, 1e-6);
  EXPECT_GT(r.plane[3], 0) << "camera must be on the positive side";
  EXPECT_GE(r.num_clusters, 1);
}

TEST_F(SegmentTabletopTest, CleanFrameFindsObjectAndTable) { ExpectGoodSegmentation(*clean_, "clean"); }

TEST_F(SegmentTabletopTest, NoisyFrameFindsObjectAndTable) { ExpectGoodSegmentation(*noisy_, "noisy"); }

// The mask pixel nearest the centroid of mask_visib.
Eigen::Vector2i ObjectPixel(const MaskImage& m) {
  double cx = 0, cy = 0;
  int n = 0;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      if (m.at(x, y)) cx += x, cy += y, ++n;
  cx /= n, cy /= n;
  Eigen::Vector2i best(-1, -1);
  double bd = 1e30;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      if (m.at(x, y) && std::hypot(x - cx, y - cy) < bd) bd = std::hypot(x - cx, y - cy), best = {x, y};
  return best;
}

TEST_F(SegmentTabletopTest, PixelPromptOnObjectPicksIt) {
  for (const Shot* s : {clean_, noisy_}) {
    Prompt p;
    p.pixel = ObjectPixel(s->visib);
    const TabletopResult r = SegmentTabletop(s->frame, p);
    ASSERT_EQ(r.status, SegmentStatus::kOk);
    EXPECT_TRUE(r.mask.at(p.pixel->x(), p.pixel->y()));
    EXPECT_GT(Iou(r.mask, s->visib), 0.8);
  }
}

TEST_F(SegmentTabletopTest, PixelPromptOnEmptyTableGivesNoCluster) {
  const Shot& s = *clean_;
  // A table pixel (valid depth, not the object) far from the object's box.
  int x0 = s.visib.width, x1 = -1;
  for (int y = 0; y < s.visib.height; ++y)
    for (int x = 0; x < s.visib.width; ++x)
      if (s.visib.at(x, y)) x0 = std::min(x0, x), x1 = std::max(x1, x);
  Eigen::Vector2i table(-1, -1);
  for (int y = s.visib.height - 1; y >= 0 && table.x() < 0; --y)
    for (int x = 0; x < s.visib.width; ++x)
      if (s.frame.depth.at(x, y) > 0 && (x < x0 - 40 || x > x1 + 40)) {
        table = {x, y};
        break;
      }
  ASSERT_GE(table.x(), 0) << "no table pixel found";
  Prompt p;
  p.pixel = table;
  const TabletopResult r = SegmentTabletop(s.frame, p);
  EXPECT_EQ(r.status, SegmentStatus::kNoCluster);
  EXPECT_EQ(CountMask(r.mask), 0);
  // The plane is still found.
  EXPECT_LT(AngleDeg(r.plane.head<3>(), s.up_cam), 3.0);
}

TEST_F(SegmentTabletopTest, AllZeroDepthGivesNoPlane) {
  RgbdFrame f = clean_->frame;
  std::fill(f.depth.data.begin(), f.depth.data.end(), 0.f);
  TabletopResult r;
  ASSERT_NO_THROW(r = SegmentTabletop(f, Prompt{}));
  EXPECT_EQ(r.status, SegmentStatus::kNoPlane);
  EXPECT_EQ(CountMask(r.mask), 0);
  EXPECT_STREQ(ToString(r.status), "no_support_plane");
}

TEST_F(SegmentTabletopTest, EstimateSupportPlaneWithinTwoDegrees) {
  for (const Shot* s : {clean_, noisy_}) {
    const auto plane = EstimateSupportPlane(s->frame, s->visib);
    ASSERT_TRUE(plane.has_value());
    const double angle = AngleDeg(plane->head<3>(), s->up_cam);
    std::cout << "[ measured ] support plane normal error " << angle << " deg\n";
    EXPECT_LT(angle, 2.0);
    EXPECT_GT((*plane)[3], 0);
  }
}

TEST_F(SegmentTabletopTest, EstimateSupportPlaneOfEmptyMaskIsNullopt) {
  EXPECT_FALSE(EstimateSupportPlane(clean_->frame, MaskImage(clean_->visib.width, clean_->visib.height, 1, 0)));
}

}  // namespace
}  // namespace hippo
