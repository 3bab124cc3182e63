// Mask cleanup (erosion, depth outliers) and mask basics.
#include "hippo/geometry/masks.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "../test_data.h"
#include "hippo/util/error.h"

namespace hippo {
namespace {

// ---- CleanMask on a small synthetic frame ----

RgbdFrame FlatFrame(int w, int h, float z) {
  RgbdFrame f;
  f.im_id = 0;
  f.camera.fx = f.camera.fy = 60;
  f.camera.cx = 0.5 * (w - 1), f.camera.cy = 0.5 * (h - 1);
  f.camera.width = w, f.camera.height = h;
  f.depth = DepthImage(w, h, 1, z);
  return f;
}

MaskImage Square(int w, int h, int x0, int y0, int side) {
  MaskImage m(w, h, 1, 0);
  for (int y = y0; y < y0 + side; ++y)
    for (int x = x0; x < x0 + side; ++x) m.at(x, y) = 255;
  return m;
}

TEST(SegmentCleanMask, ErodesSquareByErodePxPerSide) {
  const RgbdFrame f = FlatFrame(48, 40, 0.8f);
  const MaskImage sq = Square(48, 40, 10, 8, 20);
  for (int e : {0, 1, 2, 3, 5}) {
    MaskCleanupOptions o;
    o.erode_px = e;
    const MaskImage m = CleanMask(f, sq, o);
    const int side = 20 - 2 * e;
    EXPECT_EQ(CountMask(m), side * side) << "erode_px " << e;
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 48; ++x) {
        const bool in = x >= 10 + e && x < 10 + e + side && y >= 8 + e && y < 8 + e + side;
        ASSERT_EQ(m.at(x, y) != 0, in) << "erode_px " << e << " at " << x << "," << y;
      }
  }
}

TEST(SegmentCleanMask, RemovesDepthOutlierAndHolesKeepsTheRest) {
  RgbdFrame f = FlatFrame(48, 40, 0.8f);
  // A gently sloped surface (±1 cm): all normal.
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 48; ++x) f.depth.at(x, y) = 0.8f + 0.0005f * float(x - 24);
  f.depth.at(20, 18) = 1.3f;  // flying pixel 0.5 m behind
  f.depth.at(25, 20) = 0.5f;  // and one in front
  f.depth.at(15, 15) = 0.f;   // a hole
  const MaskImage sq = Square(48, 40, 10, 8, 20);
  MaskCleanupOptions o;
  o.erode_px = 2;
  const MaskImage m = CleanMask(f, sq, o);
  EXPECT_FALSE(m.at(20, 18));
  EXPECT_FALSE(m.at(25, 20));
  EXPECT_FALSE(m.at(15, 15));
  EXPECT_TRUE(m.at(21, 18));
  EXPECT_TRUE(m.at(12, 10));
  EXPECT_TRUE(m.at(27, 25));
  EXPECT_EQ(CountMask(m), 16 * 16 - 3);
}

TEST(SegmentCleanMask, KeepsAGrazingTopThatRecedesSmoothlyDropsAJump) {
  // The lower rows of the square are a face at 0.8 m; the upper ones a top
  // seen at a grazing angle, receding 7 mm a row to 7 cm behind the face.
  // The median lies on the face, so the far top is beyond the 3 cm outlier
  // bound, but it joins the face by small steps: kept. A patch 10 cm behind
  // the top, with a jump, is dropped, and so is a flying pixel.
  RgbdFrame f = FlatFrame(48, 40, 0.8f);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 48; ++x) f.depth.at(x, y) = 0.8f + 0.007f * float(std::max(0, 14 - y));
  for (int y = 6; y < 9; ++y)
    for (int x = 30; x < 34; ++x) f.depth.at(x, y) += 0.1f;
  f.depth.at(20, 25) = 1.3f;
  const MaskImage sq = Square(48, 40, 8, 2, 30);  // rows 2..31; eroded 4..29
  MaskCleanupOptions o;
  const MaskImage m = CleanMask(f, sq, o);
  EXPECT_TRUE(m.at(20, 4)) << "the far top (7 cm behind the face) is joined by 7 mm steps";
  EXPECT_TRUE(m.at(20, 12));
  EXPECT_FALSE(m.at(31, 7)) << "a patch behind a 10 cm jump";
  EXPECT_FALSE(m.at(20, 25)) << "a flying pixel";
  o.connect_step_m = 0;  // the old rule: 3 cm from the median
  const MaskImage old = CleanMask(f, sq, o);
  EXPECT_FALSE(old.at(20, 4));
  EXPECT_TRUE(old.at(20, 20));
}

TEST(SegmentCleanMask, WrongSizeMaskThrowsNamingSizes) {
  const RgbdFrame f = FlatFrame(48, 40, 0.8f);
  try {
    CleanMask(f, MaskImage(30, 20, 1, 255));
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("30x20"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("48x40"), std::string::npos) << e.what();
  }
}

TEST(SegmentMaskBasics, CountMaskAndBorder) {
  MaskImage m(10, 8, 1, 0);
  EXPECT_EQ(CountMask(m), 0);
  EXPECT_FALSE(MaskTouchesBorder(m));
  m.at(4, 4) = 1;
  m.at(5, 4) = 255;
  EXPECT_EQ(CountMask(m), 2);
  EXPECT_FALSE(MaskTouchesBorder(m));
  for (auto [x, y] : {std::pair{0, 3}, {9, 3}, {4, 0}, {4, 7}}) {
    MaskImage b = m;
    b.at(x, y) = 255;
    EXPECT_TRUE(MaskTouchesBorder(b)) << x << "," << y;
    EXPECT_EQ(CountMask(b), 3);
  }
  MaskImage one(1, 1, 1, 255);
  EXPECT_TRUE(MaskTouchesBorder(one));
}

}  // namespace
}  // namespace hippo
