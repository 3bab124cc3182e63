#pragma once
// Object masks (DESIGN.md §1, `segment` stage): the weight-free tabletop
// segmenter. Dataset masks and mask files are read by the pipeline; the mask
// cleanup every stage applies is geometry/masks.h.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "hippo/types/frame.h"

namespace hippo {

// Where the user points at the object: a pixel, a box, or nothing (the
// cluster nearest the image centre).
struct Prompt {
  std::optional<Eigen::Vector2i> pixel;   // (u, v)
  std::optional<Eigen::Vector4i> box;     // x, y, w, h
};

struct TabletopOptions {
  int stride = 2;                     // back-project every stride-th pixel for RANSAC
  double plane_threshold_m = 0.008;   // RANSAC inlier distance [m]
  int ransac_iterations = 300;
  double max_depth_m = 3.0;           // ignore depth beyond [m]
  double max_height_m = 0.6;          // objects reach at most this far above the plane [m]
  double min_height_m = 0.01;         // points closer to the plane belong to it [m]
  double jump_m = 0.01;               // neighbours further apart in depth split clusters [m]
  double jump_rel = 0.01;             // ... plus this fraction of the depth
  int min_cluster_px = 200;           // smaller clusters are ignored [px]
  void Check() const;
};

enum class SegmentStatus { kOk, kNoPlane, kNoCluster };
const char* ToString(SegmentStatus s);
SegmentStatus SegmentStatusFromString(const std::string& s);

struct TabletopResult {
  SegmentStatus status = SegmentStatus::kNoCluster;
  std::string message;  // why, when status != kOk
  MaskImage mask;
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();  // n·x + d = 0, camera frame, n towards camera
  int num_clusters = 0;
  bool ok() const { return status == SegmentStatus::kOk; }
};

// RANSAC support plane, remove it, cluster the rest (connected components of
// the depth image with a depth-jump criterion, i.e. Euclidean clustering of
// the organised cloud) and choose the cluster under the prompt.
TabletopResult SegmentTabletop(const RgbdFrame& frame, const Prompt& prompt,
                               const TabletopOptions& options = {});

}  // namespace hippo
