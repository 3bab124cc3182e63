#pragma once
// Object masks (DESIGN.md §1, `segment` stage): from the dataset (BOP
// mask_visib), from a mask image file, or from the weight-free tabletop
// segmenter; then cleaned (edge erosion, depth-outlier rejection) because
// depth at mask edges mixes object and background (paper §III-A).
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

struct TabletopResult {
  SegmentStatus status = SegmentStatus::kNoCluster;
  MaskImage mask;
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();  // n·x + d = 0, camera frame, n towards camera
  int num_clusters = 0;
};

// RANSAC support plane, remove it, cluster the rest (connected components of
// the depth image with a depth-jump criterion, i.e. Euclidean clustering of
// the organised cloud) and choose the cluster under the prompt.
TabletopResult SegmentTabletop(const RgbdFrame& frame, const Prompt& prompt,
                               const TabletopOptions& options = {});

struct MaskCleanupOptions {
  int erode_px = 2;                // erode the mask edge by this many pixels
  double outlier_mad = 4.0;        // drop depth further than this many MADs from the median
  double outlier_min_m = 0.03;     // ... but never closer than this [m]
  void Check() const;
};

// Erodes the mask and removes pixels without depth or with outlying depth.
MaskImage CleanMask(const RgbdFrame& frame, const MaskImage& mask,
                    const MaskCleanupOptions& options = {});

// Robust support-plane estimate from the depth in a ring around the mask
// (RANSAC), n towards the camera. nullopt when too few table points exist.
std::optional<Eigen::Vector4d> EstimateSupportPlane(const RgbdFrame& frame, const MaskImage& mask,
                                                    int ring_px = 40, double threshold_m = 0.006);

int CountMask(const MaskImage& mask);
bool MaskTouchesBorder(const MaskImage& mask);

}  // namespace hippo
