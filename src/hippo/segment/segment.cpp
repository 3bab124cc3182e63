#include "hippo/segment/segment.h"

#include <open3d/utility/Random.h>

#include <mutex>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>

#include "hippo/types/mesh.h"
#include "hippo/util/error.h"
#include "hippo/util/parallel.h"

namespace hippo {

const char* ToString(SegmentStatus s) {
  switch (s) {
    case SegmentStatus::kOk: return "ok";
    case SegmentStatus::kNoPlane: return "no_support_plane";
    case SegmentStatus::kNoCluster: return "no_object_cluster";
  }
  return "?";
}

void TabletopOptions::Check() const {
  Require(stride >= 1 && stride <= 16, "tabletop", "stride must be in [1, 16]");
  Require(plane_threshold_m > 0 && ransac_iterations > 0, "tabletop", "bad RANSAC settings");
  Require(max_depth_m > 0 && max_height_m > min_height_m && min_height_m >= 0, "tabletop",
          "bad depth/height limits");
  Require(jump_m > 0 && jump_rel >= 0 && min_cluster_px >= 1, "tabletop", "bad cluster settings");
}

void MaskCleanupOptions::Check() const {
  Require(erode_px >= 0 && erode_px <= 50, "mask cleanup", "erode_px must be in [0, 50]");
  Require(outlier_mad > 0 && outlier_min_m >= 0, "mask cleanup", "bad outlier settings");
}

int CountMask(const MaskImage& mask) {
  return int(std::count_if(mask.data.begin(), mask.data.end(), [](uint8_t v) { return v != 0; }));
}

bool MaskTouchesBorder(const MaskImage& m) {
  for (int x = 0; x < m.width; ++x)
    if (m.at(x, 0) || m.at(x, m.height - 1)) return true;
  for (int y = 0; y < m.height; ++y)
    if (m.at(0, y) || m.at(m.width - 1, y)) return true;
  return false;
}

namespace {

// Plane through Open3D's RANSAC, oriented so that the camera (origin) is on
// the positive side.
std::optional<Eigen::Vector4d> FitPlane(const std::vector<Eigen::Vector3d>& pts, double thr,
                                        int iters, std::vector<size_t>* inliers) {
  if (pts.size() < 50) return std::nullopt;
  PointCloud cloud;
  cloud.points_ = pts;
  // Open3D's RANSAC draws from one global generator: seed it for every fit
  // so that a run gives the same plane (and poses) every time.
  static std::mutex mutex;
  std::unique_lock<std::mutex> lock(mutex);
  open3d::utility::random::Seed(0);
  const SerialOpenMpScope serial;  // a seed alone does not fix the plane under OpenMP
  auto [plane, in] = cloud.SegmentPlane(thr, 3, iters);
  lock.unlock();
  if (in.size() < 30 || plane.head<3>().norm() < 1e-9) return std::nullopt;
  plane /= plane.head<3>().norm();
  if (plane[3] < 0) plane = -plane;  // n·0 + d > 0: camera on the positive side
  if (inliers) *inliers = std::move(in);
  return plane;
}

// One pass of a separable square erosion, along x or along y.
MaskImage ErodeAlong(const MaskImage& m, int r, bool along_x) {
  MaskImage out = m;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) {
      bool all = true;
      for (int k = -r; k <= r && all; ++k) {
        const int xx = along_x ? x + k : x, yy = along_x ? y : y + k;
        all = xx >= 0 && yy >= 0 && xx < m.width && yy < m.height && m.at(xx, yy);
      }
      out.at(x, y) = all ? 255 : 0;
    }
  return out;
}

MaskImage Erode(const MaskImage& m, int r) {
  if (r <= 0) return m;
  return ErodeAlong(ErodeAlong(m, r, true), r, false);  // rows, then columns
}

}  // namespace

std::optional<Eigen::Vector4d> EstimateSupportPlane(const RgbdFrame& f, const MaskImage& mask,
                                                    int ring_px, double threshold_m) {
  // Box around the mask grown by ring_px; table points are the non-mask pixels in it.
  int x0 = f.camera.width, y0 = f.camera.height, x1 = -1, y1 = -1;
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x)
      if (mask.at(x, y)) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  if (x1 < 0) return std::nullopt;
  x0 = std::max(0, x0 - ring_px), y0 = std::max(0, y0 - ring_px);
  x1 = std::min(f.camera.width - 1, x1 + ring_px), y1 = std::min(f.camera.height - 1, y1 + ring_px);
  std::vector<Eigen::Vector3d> pts;
  for (int y = y0; y <= y1; y += 2)
    for (int x = x0; x <= x1; x += 2) {
      const float z = f.depth.at(x, y);
      if (z > 0 && !mask.at(x, y)) pts.push_back(f.camera.Backproject(x, y, z));
    }
  return FitPlane(pts, threshold_m, 200, nullptr);
}

TabletopResult SegmentTabletop(const RgbdFrame& f, const Prompt& prompt, const TabletopOptions& o) {
  o.Check();
  f.Check();
  TabletopResult res;
  const int w = f.camera.width, h = f.camera.height;
  res.mask = MaskImage(w, h, 1, 0);
  std::vector<Eigen::Vector3d> pts;
  for (int y = 0; y < h; y += o.stride)
    for (int x = 0; x < w; x += o.stride) {
      const float z = f.depth.at(x, y);
      if (z > 0 && z < o.max_depth_m) pts.push_back(f.camera.Backproject(x, y, z));
    }
  const auto plane = FitPlane(pts, o.plane_threshold_m, o.ransac_iterations, nullptr);
  if (!plane) {
    res.status = SegmentStatus::kNoPlane;
    return res;
  }
  res.plane = *plane;
  // Candidate pixels: above the plane (camera side), within the height band.
  std::vector<uint8_t> cand(size_t(w) * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float z = f.depth.at(x, y);
      if (z <= 0 || z >= o.max_depth_m) continue;
      const double height = plane->head<3>().dot(f.camera.Backproject(x, y, z)) + (*plane)[3];
      cand[size_t(y) * w + x] = height > o.min_height_m && height < o.max_height_m;
    }
  // Connected components with a depth-jump criterion.
  std::vector<int> label(size_t(w) * h, -1);
  std::vector<std::vector<int>> clusters;
  for (int start = 0; start < w * h; ++start) {
    if (!cand[start] || label[start] >= 0) continue;
    const int id = int(clusters.size());
    clusters.emplace_back();
    std::queue<int> q;
    q.push(start);
    label[start] = id;
    while (!q.empty()) {
      const int p = q.front();
      q.pop();
      clusters[id].push_back(p);
      const int px = p % w, py = p / w;
      const float zp = f.depth.data[p];
      for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int nx = px + dx, ny = py + dy;
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const int n = ny * w + nx;
        if (!cand[n] || label[n] >= 0) continue;
        if (std::abs(f.depth.data[n] - zp) > o.jump_m + o.jump_rel * zp) continue;
        label[n] = id;
        q.push(n);
      }
    }
  }
  // Choose the cluster: under the pixel, most inside the box, or nearest the centre.
  int best = -1;
  double best_score = -1e30;
  for (size_t c = 0; c < clusters.size(); ++c) {
    const auto& px = clusters[c];
    if (int(px.size()) < o.min_cluster_px) continue;
    ++res.num_clusters;
    double score;
    if (prompt.pixel) {
      const auto& p = *prompt.pixel;
      const bool inside = p.x() >= 0 && p.y() >= 0 && p.x() < w && p.y() < h && label[p.y() * w + p.x()] == int(c);
      score = inside ? 1.0 : -1e20;
    } else if (prompt.box) {
      const auto& b = *prompt.box;
      int in = 0;
      for (int p : px) in += (p % w) >= b[0] && (p % w) < b[0] + b[2] && (p / w) >= b[1] && (p / w) < b[1] + b[3];
      score = in > 0 ? double(in) - 0.1 * (px.size() - in) : -1e20;
    } else {
      double cx = 0, cy = 0;
      for (int p : px) cx += p % w, cy += p / w;
      cx /= px.size(), cy /= px.size();
      score = -std::hypot(cx - 0.5 * (w - 1), cy - 0.5 * (h - 1));
    }
    if (score > best_score && score > -1e19) best_score = score, best = int(c);
  }
  if (best < 0) {
    res.status = SegmentStatus::kNoCluster;
    return res;
  }
  for (int p : clusters[best]) res.mask.data[p] = 255;
  res.status = SegmentStatus::kOk;
  return res;
}

MaskImage CleanMask(const RgbdFrame& f, const MaskImage& mask, const MaskCleanupOptions& o) {
  o.Check();
  Require(mask.SameSize(f.depth.width, f.depth.height), "mask",
          "mask is " + std::to_string(mask.width) + "x" + std::to_string(mask.height) + ", depth is " +
              std::to_string(f.depth.width) + "x" + std::to_string(f.depth.height));
  MaskImage out = Erode(mask, o.erode_px);
  std::vector<float> z;
  for (size_t i = 0; i < out.data.size(); ++i) {
    if (out.data[i] && f.depth.data[i] > 0) z.push_back(f.depth.data[i]);
  }
  if (z.empty()) {
    std::fill(out.data.begin(), out.data.end(), 0);
    return out;
  }
  auto mid = z.begin() + z.size() / 2;
  std::nth_element(z.begin(), mid, z.end());
  const double med = *mid;
  std::vector<float> dev(z.size());
  for (size_t i = 0; i < z.size(); ++i) dev[i] = std::abs(z[i] - med);
  std::nth_element(dev.begin(), dev.begin() + dev.size() / 2, dev.end());
  const double tol = std::max(o.outlier_min_m, o.outlier_mad * 1.4826 * dev[dev.size() / 2]);
  for (size_t i = 0; i < out.data.size(); ++i) {
    const float d = f.depth.data[i];
    if (out.data[i] && (d <= 0 || std::abs(d - med) > tol)) out.data[i] = 0;
  }
  return out;
}

}  // namespace hippo
