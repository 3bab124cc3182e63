#pragma once
// HIPPo Dreamer (paper §III-A, DESIGN.md §1): from the first RGB-D frame and
// a mask, a complete, watertight, coloured mesh in metres in an object frame,
// with cam_from_obj for that frame.
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hippo/dreamer/cloud_ops.h"
#include "hippo/dreamer/external_prior.h"
#include "hippo/dreamer/mesher.h"
#include "hippo/dreamer/scale.h"
#include "hippo/dreamer/shape_prior.h"
#include "hippo/segment/segment.h"

namespace hippo {

// An in-process image-to-3D model (e.g. from Python): the same contract as
// the external command (DESIGN.md §3): the complete object and the input
// view's points, camera frame, any scale. Throw InputError on failure.
using PriorCallback = std::function<ExternalPrior(const RgbdFrame& frame, const MaskImage& mask)>;

struct DreamerOptions {
  std::string backend = "builtin";  // builtin | external | callback
  MaskCleanupOptions cleanup;
  SorOptions sor;
  ShapePriorOptions prior;        // builtin backend
  ExternalPriorOptions external;  // external backend
  PriorCallback prior_callback;   // callback backend
  ScaleOptions scale;             // external backend
  MeshingOptions meshing;
  int min_points = 100;  // fewer measured points: status kTooFewPoints
  void Check() const;
  nlohmann::json ToJson() const;
};

enum class DreamStatus { kOk, kEmptyMask, kNoDepth, kTooFewPoints, kPriorFailed, kMeshingFailed };
const char* ToString(DreamStatus s);

struct DreamerResult {
  DreamStatus status = DreamStatus::kOk;
  std::string message;                // why, when status != kOk
  std::vector<std::string> warnings;  // e.g. the mask touches the image border
  Mesh mesh;                          // object frame, metres (empty unless kOk)
  Eigen::Isometry3d cam_from_obj = Eigen::Isometry3d::Identity();
  PointCloud partial;  // measured, SOR-filtered, camera frame
  PointCloud prior;    // complete cloud, camera frame
  Obb partial_obb;
  double scale = 1.0;  // external: s of Eq. 1 (g_max / r_max)
  std::string
      hull_back;  // builtin hull: "half_turn", "mirror", "inversion", "revolution", "columns"
  std::string footprint;   // builtin: how the axis was placed ("rect", "circle", "contour")
  double axis_push_m = 0;  // builtin hull: how far the symmetry axis was pushed back [m]
  std::map<std::string, double> timings_ms;
  bool ok() const { return status == DreamStatus::kOk; }
};

// Bad input (sizes disagree, bad intrinsics, bad options) throws InputError;
// an unusable mask or depth is a status.
DreamerResult Dream(const RgbdFrame& frame, const MaskImage& mask, const DreamerOptions& options);

}  // namespace hippo
