#pragma once
// HIPPo Dreamer (paper §III-A, DESIGN.md §1): from the first RGB-D frame and
// a mask, a complete, watertight, coloured mesh in metres in an object frame,
// with cam_from_obj for that frame.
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

struct DreamerOptions {
  std::string backend = "builtin";  // builtin | external
  MaskCleanupOptions cleanup;
  SorOptions sor;
  ShapePriorOptions prior;          // builtin backend
  ExternalPriorOptions external;    // external backend
  ScaleOptions scale;               // external backend
  MeshingOptions meshing;
  int min_points = 100;             // fewer measured points: status kTooFewPoints
  void Check() const;
  nlohmann::json ToJson() const;
};

enum class DreamStatus { kOk, kEmptyMask, kNoDepth, kTooFewPoints, kPriorFailed, kMeshingFailed };
const char* ToString(DreamStatus s);

struct DreamerResult {
  DreamStatus status = DreamStatus::kOk;
  std::string message;                 // why, when status != kOk
  std::vector<std::string> warnings;   // e.g. the mask touches the image border
  Mesh mesh;                           // object frame, metres (empty unless kOk)
  Eigen::Isometry3d cam_from_obj = Eigen::Isometry3d::Identity();
  PointCloud partial;                  // measured, SOR-filtered, camera frame
  PointCloud prior;                    // complete cloud, camera frame
  Obb partial_obb;
  double scale = 1.0;                  // external: s of Eq. 1 (g_max / r_max)
  std::map<std::string, double> timings_ms;
  bool ok() const { return status == DreamStatus::kOk; }
};

// Bad input (sizes disagree, bad intrinsics, bad options) throws InputError;
// an unusable mask or depth is a status.
DreamerResult Dream(const RgbdFrame& frame, const MaskImage& mask, const DreamerOptions& options);

}  // namespace hippo
