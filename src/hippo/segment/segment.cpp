#include "hippo/segment/segment.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>

#include "hippo/geometry/plane.h"
#include "hippo/types/mesh.h"
#include "hippo/util/enum_names.h"
#include "hippo/util/error.h"
#include "hippo/util/parallel.h"

namespace hippo {

HIPPO_ENUM_NAMES(SegmentStatus, "segment status", {SegmentStatus::kOk, "ok"},
                 {SegmentStatus::kNoPlane, "no_support_plane"},
                 {SegmentStatus::kNoCluster, "no_object_cluster"})

void TabletopOptions::Check() const {
  Require(stride >= 1 && stride <= 16, "tabletop", "stride must be in [1, 16]");
  Require(plane_threshold_m > 0 && ransac_iterations > 0, "tabletop", "bad RANSAC settings");
  Require(max_depth_m > 0 && max_height_m > min_height_m && min_height_m >= 0, "tabletop",
          "bad depth/height limits");
  Require(jump_m > 0 && jump_rel >= 0 && min_cluster_px >= 1, "tabletop", "bad cluster settings");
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
  const auto plane = FitPlaneRansac(pts, o.plane_threshold_m, o.ransac_iterations, nullptr);
  if (!plane) {
    res.status = SegmentStatus::kNoPlane;
    res.message = std::to_string(pts.size()) + " depth points, no RANSAC plane";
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
    res.message = std::to_string(clusters.size()) + " clusters off the plane, none under the prompt";
    return res;
  }
  for (int p : clusters[best]) res.mask.data[p] = 255;
  res.status = SegmentStatus::kOk;
  return res;
}

}  // namespace hippo
