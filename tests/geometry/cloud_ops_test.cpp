// SOR (Eq. 2 and classic), OBBs, 2-D hull / rectangle and the signed
// distance transform of the hull prior, on synthetic point sets.
#include "hippo/geometry/cloud_ops.h"
#include "hippo/geometry/distance_transform.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "hippo/dreamer/hull_prior.h"
#include "hippo/util/error.h"
#include "hippo/util/parallel.h"

namespace hippo {
namespace {

// A 0.2 × 0.2 m plane patch (2 mm grid, 0.3 mm noise) followed by `n_out`
// outliers 5–20 cm off the plane on either side.
PointCloud NoisyPlaneWithOutliers(size_t* n_in, size_t* n_out) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.0003);
  std::uniform_real_distribution<double> u(0, 1);
  PointCloud c;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) c.points_.emplace_back(0.002 * i, 0.002 * j, noise(rng));
  *n_in = c.points_.size();
  *n_out = *n_in / 50;  // 2 %
  for (size_t k = 0; k < *n_out; ++k) {
    const double h = 0.05 + 0.15 * u(rng);
    c.points_.emplace_back(-0.1 + 0.4 * u(rng), -0.1 + 0.4 * u(rng), u(rng) < 0.5 ? h : -h);
  }
  return c;
}

void ExpectSeparates(const SorOptions& o, const char* what) {
  size_t n_in, n_out;
  const PointCloud c = NoisyPlaneWithOutliers(&n_in, &n_out);
  const auto keep = SorInliers(c, o);
  size_t kept_in = 0, kept_out = 0;
  for (size_t i : keep) (i < n_in ? kept_in : kept_out)++;
  const double in_frac = double(kept_in) / n_in, out_removed = 1.0 - double(kept_out) / n_out;
  std::cout << "[ measured ] " << what << ": inliers kept " << 100 * in_frac
            << " %, outliers removed " << 100 * out_removed << " %\n";
  EXPECT_GE(in_frac, 0.95) << what;
  EXPECT_GE(out_removed, 0.95) << what;
  EXPECT_EQ(SorFilter(c, o).points_.size(), keep.size());
  EXPECT_TRUE(std::is_sorted(keep.begin(), keep.end()));
}

TEST(CloudOpsSor, Eq2DefaultRemovesOutliersKeepsPlane) {
  SorOptions o;
  EXPECT_TRUE(o.enabled);
  EXPECT_EQ(o.mode, SorMode::kEq2);
  EXPECT_EQ(o.k, 3.0);
  EXPECT_FALSE(o.robust_sigma);
  ExpectSeparates(o, "Eq. 2, plain sigma, k=3");
}

TEST(CloudOpsSor, Eq2RobustSigma) {
  SorOptions o;
  o.robust_sigma = true;
  ExpectSeparates(o, "Eq. 2, robust sigma, k=3");
}

TEST(CloudOpsSor, MeanDistanceMode) {
  SorOptions o;
  o.mode = SorMode::kMeanDistance;
  ExpectSeparates(o, "mean distance, k=3");
}

TEST(CloudOpsSor, DisabledKeepsEverything) {
  size_t n_in, n_out;
  const PointCloud c = NoisyPlaneWithOutliers(&n_in, &n_out);
  SorOptions o;
  o.enabled = false;
  EXPECT_EQ(SorInliers(c, o).size(), n_in + n_out);
  EXPECT_EQ(SorFilter(c, o).points_.size(), n_in + n_out);
}

// The neighbour queries run in parallel blocks; each point writes its own
// slot, so one thread and all threads give the same inliers.
TEST(CloudOpsSor, SameInliersOnOneThread) {
  size_t n_in, n_out;
  const PointCloud c = NoisyPlaneWithOutliers(&n_in, &n_out);
  const SorOptions o;
  const auto parallel = SorInliers(c, o);
  std::vector<size_t> serial;
  {
    const SerialOpenMpScope one_thread;
    serial = SorInliers(c, o);
  }
  EXPECT_EQ(parallel, serial);
}

TEST(CloudOpsSor, BadOptionsThrow) {
  PointCloud c;
  c.points_.resize(50, Eigen::Vector3d::Zero());
  SorOptions o;
  o.k = 0;
  EXPECT_THROW(SorInliers(c, o), InputError);
  o = SorOptions();
  o.neighbours = 1;
  EXPECT_THROW(SorInliers(c, o), InputError);
}

// Points on the surface of a box of full sides `ext`, posed by R, t.
std::vector<Eigen::Vector3d> BoxSurface(const Eigen::Vector3d& ext, const Eigen::Matrix3d& R,
                                        const Eigen::Vector3d& t, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p(u(rng) * ext.x(), u(rng) * ext.y(), u(rng) * ext.z());
    const int axis = i % 3;
    p[axis] = (i / 3) % 2 ? 0.5 * ext[axis] : -0.5 * ext[axis];
    pts.push_back(R * p + t);
  }
  return pts;
}

TEST(CloudOpsObb, MinVolumeRecoversRotatedBoxExtents) {
  const Eigen::Vector3d ext(0.05, 0.1, 0.2);
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 1);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3d t(0.3 * g(rng), 0.3 * g(rng), 0.5 + 0.1 * g(rng));
    const auto pts = BoxSurface(ext, q.toRotationMatrix(), t, 6000, 100 + trial);
    const Obb b = ComputeObb(pts, ObbMethod::kMinVolume);
    Eigen::Vector3d got = b.extent;
    std::sort(got.data(), got.data() + 3);
    std::cout << "[ measured ] trial " << trial << ": extents " << got.transpose() * 1e3 << " mm\n";
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(got[k] / ext[k], 1.0, 0.01) << "trial " << trial << " side " << k;
    EXPECT_NEAR(b.MaxSide(), 0.2, 0.002);
    EXPECT_LT((b.center - t).norm(), 0.002);
    EXPECT_NEAR(b.axes.determinant(), 1.0, 1e-6);
    EXPECT_TRUE((b.axes.transpose() * b.axes).isIdentity(1e-6));
    // Every point lies in the box.
    for (const auto& p : pts) {
      const Eigen::Vector3d l = b.axes.transpose() * (p - b.center);
      ASSERT_TRUE((l.cwiseAbs() - 0.5 * b.extent).maxCoeff() < 1e-9);
    }
  }
}

// A flat cloud has no 3-D convex hull (qhull refuses it): the box search
// then runs on all the points.
TEST(CloudOpsObb, FlatCloudKeepsItsRectangle) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 2000; ++i) pts.push_back(R * Eigen::Vector3d(0.12 * u(rng), 0.3 * u(rng), 0));
  const Obb b = ComputeObb(pts, ObbMethod::kMinVolume);
  Eigen::Vector3d got = b.extent;
  std::sort(got.data(), got.data() + 3);
  EXPECT_LT(got[0], 1e-6);
  EXPECT_NEAR(got[1], 0.12, 0.003);
  EXPECT_NEAR(got[2], 0.3, 0.003);
}

TEST(CloudOpsObb, FewerThanFourPointsThrows) {
  EXPECT_THROW(
      ComputeObb({Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()}),
      InputError);
}

TEST(CloudOpsRect, MinAreaRectOfRotatedRectangle) {
  const double a = 0.4, w = 0.3, h = 0.1;
  const Eigen::Vector2d c(1.0, 2.0);
  const Eigen::Rotation2Dd R(a);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Eigen::Vector2d> pts;
  for (double sx : {-0.5, 0.5})
    for (double sy : {-0.5, 0.5}) pts.push_back(c + R * Eigen::Vector2d(sx * w, sy * h));
  for (int i = 0; i < 300; ++i) pts.push_back(c + R * Eigen::Vector2d(u(rng) * w, u(rng) * h));
  const Rect2 r = MinAreaRect(pts);
  const double big = std::max(r.size.x(), r.size.y()), small = std::min(r.size.x(), r.size.y());
  EXPECT_NEAR(big, w, 1e-9);
  EXPECT_NEAR(small, h, 1e-9);
  EXPECT_LT((r.center - c).norm(), 1e-9);
  EXPECT_NEAR(r.dir.norm(), 1.0, 1e-12);
  // The direction is along one of the rectangle's sides.
  const Eigen::Vector2d side = R * Eigen::Vector2d::UnitX();
  EXPECT_NEAR(std::abs(r.dir.dot(side)) * std::abs(r.dir.dot(Eigen::Vector2d(-side.y(), side.x()))),
              0.0, 1e-9);
}

TEST(CloudOpsRect, ConvexHullOfSquarePlusInteriorIsCorners) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0.01, 0.99);
  std::vector<Eigen::Vector2d> pts = {{0, 0}, {1, 0},   {1, 1},
                                      {0, 1}, {0.5, 0}, {1, 0.5}};  // + edge midpoints
  for (int i = 0; i < 200; ++i) pts.emplace_back(u(rng), u(rng));
  std::shuffle(pts.begin(), pts.end(), rng);
  const auto hull = ConvexHull2(pts);
  ASSERT_EQ(hull.size(), 4u);
  std::set<std::pair<double, double>> got;
  for (const auto& p : hull) got.insert({p.x(), p.y()});
  EXPECT_EQ(got, (std::set<std::pair<double, double>>{{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
  // Counter-clockwise order: positive signed area.
  double area = 0;
  for (size_t i = 0; i < hull.size(); ++i) {
    const auto& p = hull[i];
    const auto& q = hull[(i + 1) % hull.size()];
    area += 0.5 * (p.x() * q.y() - q.x() * p.y());
  }
  EXPECT_NEAR(area, 1.0, 1e-12);
}

TEST(CloudOpsDistance, SignedDistancePxMatchesBruteForce) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> coin(0, 99);
  for (int trial = 0; trial < 3; ++trial) {
    const int w = 23 + trial, h = 17 + 2 * trial;
    MaskImage m(w, h, 1, 0);
    // A few random blobs plus sprinkled pixels.
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const bool blob =
            std::hypot(x - 8.0, y - 8.0) < 5 + trial || (x > 14 && x < 20 && y > 3 && y < 12);
        m.at(x, y) = blob || coin(rng) < 4 ? 255 : 0;
      }
    const Image<float> sd = SignedDistancePx(m);
    ASSERT_EQ(sd.width, w);
    ASSERT_EQ(sd.height, h);
    double worst = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const bool in = m.at(x, y) != 0;
        double best = 1e30;
        for (int yy = 0; yy < h; ++yy)
          for (int xx = 0; xx < w; ++xx)
            if ((m.at(xx, yy) != 0) != in)
              best = std::min(best, std::hypot(double(xx - x), double(yy - y)));
        const double bf = in ? -best : best;
        worst = std::max(worst, std::abs(sd.at(x, y) - bf));
        ASSERT_NEAR(sd.at(x, y), bf, 1.0) << "trial " << trial << " at " << x << "," << y;
        ASSERT_EQ(sd.at(x, y) < 0, in) << "sign at " << x << "," << y;
      }
    std::cout << "[ measured ] trial " << trial << ": max |SD - brute force| = " << worst
              << " px\n";
  }
}

}  // namespace
}  // namespace hippo
