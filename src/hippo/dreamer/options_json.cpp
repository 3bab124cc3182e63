// DreamerOptions <-> JSON: options.json's "dreamer" block and `--dreamer-config`
// (a patch of it). One list of fields per struct serves both directions.
#include <nlohmann/json.hpp>

#include "hippo/dreamer/dreamer.h"
#include "hippo/util/error.h"

namespace hippo {

// Enums by their ToString names; an unknown name throws InputError.
#define HIPPO_JSON_ENUM(E)                                  \
  void to_json(nlohmann::json& j, E e) { j = ToString(e); } \
  void from_json(const nlohmann::json& j, E& e) { e = E##FromString(j.get<std::string>()); }

HIPPO_JSON_ENUM(SorMode)
HIPPO_JSON_ENUM(ObbMethod)
HIPPO_JSON_ENUM(MeshMethod)
HIPPO_JSON_ENUM(AlignMethod)
HIPPO_JSON_ENUM(AxisMethod)
HIPPO_JSON_ENUM(PriorVariant)
HIPPO_JSON_ENUM(HullBack)
HIPPO_JSON_ENUM(PriorBackend)
#undef HIPPO_JSON_ENUM

// Missing keys keep the defaults.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(MaskCleanupOptions, erode_px, outlier_mad,
                                                outlier_min_m, connect_step_m)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(SorOptions, enabled, mode, neighbours, k,
                                                robust_sigma)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(
    HullOptions, resolution, silhouette_dilate_px, depth_tol_m, rim_extrapolate_px, rim_max_step_m,
    mirror_tol_m, filled_bound_spread_m, occlusion_aware, occluder_gap_m, min_component_fraction,
    max_out_of_round, back, min_columns_kept, axis_push_step_m, axis_push_trigger, axis_push_target,
    axis_push_max_outside, mirror_if_better, invert_boxes, invert_slack, axis_push_ratio,
    lying_if_better, lying_min_aspect, lying_min_height, lying_max_axis_cos, lying_tie_aspect,
    lying_flat_top_upright, lying_round_tol, lying_round_rest, tube_if_wrong)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(ShapePriorOptions, axis, variant, min_depth_ratio,
                                                circle_width_tol, circle_rim_slack_m,
                                                top_span_share, top_flat_tol_m, top_normal_cos,
                                                free_space_tol_m, bottom_spacing_m,
                                                normal_neighbours, base_gap_m, hull)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(ExternalPriorOptions, command, timeout_s, job_dir,
                                                keep_job)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(ScaleOptions, method, obb, trim, icp_max_dist_m,
                                                icp_iterations)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(MeshingOptions, method, resolution, poisson_depth,
                                                largest_component, weak_band, weak_weight)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(DreamerOptions, backend, cleanup, sor, prior,
                                                external, scale, meshing, min_points)

namespace {

// Every key of `patch` must be one of `known` (recursively into objects).
void RequireKnownKeys(const nlohmann::json& patch, const nlohmann::json& known,
                      const std::string& where, const std::string& path) {
  Require(patch.is_object(), where,
          (path.empty() ? "the file" : "'" + path + "'") + " must be a JSON object");
  for (const auto& [key, value] : patch.items()) {
    const std::string at = path.empty() ? key : path + "." + key;
    Require(known.contains(key), where, "unknown option '" + at + "'");
    Require(!value.is_null(), where, "'" + at + "' is null (leave a key out to keep its value)");
    if (known[key].is_object()) RequireKnownKeys(value, known[key], where, at);
  }
}

}  // namespace

nlohmann::json DreamerOptions::ToJson() const { return *this; }

DreamerOptions DreamerOptions::Patched(const nlohmann::json& patch,
                                       const std::string& where) const {
  nlohmann::json j = ToJson();
  RequireKnownKeys(patch, j, where, "");
  j.merge_patch(patch);
  DreamerOptions out;
  try {
    out = j.get<DreamerOptions>();
    out.prior_callback = prior_callback;
    out.Check();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where + ": " + e.what());
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  return out;
}

}  // namespace hippo
