#pragma once
// HIPPo Dreamer (paper §III-A, DESIGN.md §1): from the first RGB-D frame and
// a mask, a complete, watertight, coloured mesh in metres in an object frame,
// with cam_from_obj for that frame.
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hippo/dreamer/external_prior.h"
#include "hippo/dreamer/scale.h"
#include "hippo/dreamer/shape_prior.h"
#include "hippo/geometry/cloud_ops.h"
#include "hippo/geometry/masks.h"
#include "hippo/geometry/mesher.h"

namespace hippo {

// An in-process image-to-3D model (e.g. from Python): the same contract as
// the external command (DESIGN.md §3): the complete object and the input
// view's points, camera frame, any scale. Throw InputError on failure.
using PriorCallback = std::function<ExternalPrior(const RgbdFrame& frame, const MaskImage& mask)>;

// Where the complete object comes from.
enum class PriorBackend {
  kBuiltin,   // the weight-free shape prior (shape_prior.h)
  kExternal,  // an image-to-3D command through the job protocol (DESIGN.md §3)
  kCallback,  // an in-process model (PriorCallback, e.g. from Python)
};
const char* ToString(PriorBackend b);  // "builtin", "external", "callback"
PriorBackend PriorBackendFromString(const std::string& s);

struct DreamerOptions {
  PriorBackend backend = PriorBackend::kBuiltin;
  MaskCleanupOptions cleanup;
  SorOptions sor;
  ShapePriorOptions prior;        // builtin backend
  ExternalPriorOptions external;  // external backend
  PriorCallback prior_callback;   // callback backend
  ScaleOptions scale;             // external backend
  MeshingOptions meshing;
  int min_points = 100;  // fewer measured points: status kTooFewPoints
  void Check() const;
  // Every field but prior_callback, by its C++ name (options.json's "dreamer").
  nlohmann::json ToJson() const;
  // These options with the keys of `patch` (a subset of ToJson()'s, at any
  // depth) replaced; throws InputError naming `where` and the key on an
  // unknown key, a wrong type or a bad value.
  DreamerOptions Patched(const nlohmann::json& patch, const std::string& where) const;
};

enum class DreamStatus { kOk, kEmptyMask, kNoDepth, kTooFewPoints, kPriorFailed, kMeshingFailed };
const char* ToString(DreamStatus s);
DreamStatus DreamStatusFromString(const std::string& s);

struct DreamerResult {
  DreamStatus status = DreamStatus::kOk;
  std::string message;                // why, when status != kOk
  std::vector<std::string> warnings;  // e.g. the mask touches the image border
  Mesh mesh;                          // object frame, metres (empty unless kOk)
  // Per mesh vertex: 1 where its colour was measured (the seen side), 0
  // where the prior invented it (geometry/vertex_confidence.h).
  std::vector<float> vertex_confidence;
  Eigen::Isometry3d cam_from_obj = Eigen::Isometry3d::Identity();
  PointCloud partial;  // measured, SOR-filtered, camera frame
  PointCloud prior;    // complete cloud, camera frame
  Obb partial_obb;
  double scale = 1.0;                      // external: s of Eq. 1 (g_max / r_max)
  BuiltBack hull_back = BuiltBack::kNone;  // builtin hull: the back that was built
  Footprint footprint = Footprint::kNone;  // builtin: how the axis was placed
  double axis_push_m = 0;  // builtin hull: how far the symmetry axis was pushed back [m]
  // builtin: the depth along the line of sight was assumed, not seen
  // (ShapePriorResult::depth_assumed; result.json's depth_assumed).
  bool depth_assumed = false;
  // builtin: ... or seen, from a flat top across the width (depth_from_top).
  bool depth_from_top = false;
  // builtin: the seen top is flat (ShapePriorResult::flat_top).
  bool flat_top = false;
  // builtin: the base is the lowest seen point, not the support plane: a
  // support was seen beside it (ShapePriorResult::raised_base).
  bool raised_base = false;
  // builtin hull: the share of contradicting images of each back tried
  // (ShapePriorResult::back_contradicted; result.json's back_contradicted).
  std::map<std::string, double> back_contradicted;
  std::map<std::string, double> timings_ms;
  bool ok() const { return status == DreamStatus::kOk; }
};

// Bad input (sizes disagree, bad intrinsics, bad options) throws InputError;
// an unusable mask or depth is a status.
DreamerResult Dream(const RgbdFrame& frame, const MaskImage& mask, const DreamerOptions& options);

}  // namespace hippo
