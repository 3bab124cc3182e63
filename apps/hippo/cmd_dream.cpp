// `hippo dream`: the HIPPo Dreamer on one frame of a BOP scene.
// Exit codes: 0 mesh written, 2 bad input, 3 no mesh (status in the JSON).
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "hippo/dreamer/dreamer.h"
#include "hippo/eval/mesh_metrics.h"
#include "hippo/io/image_io.h"
#include "hippo/io/mesh_io.h"
#include "hippo/io/results_csv.h"
#include "hippo/io/scene.h"
#include "hippo/segment/segment.h"
#include "hippo/util/error.h"
#include "hippo/util/files.h"
#include "hippo/util/json_file.h"

namespace hippo::cli {

namespace {

struct DreamArgs {
  std::string scene, mask = "gt", prior = "builtin", prior_cmd, variant = "hull";
  std::string mesher = "sdf", out, model, prompt, axis = "best", hull_back = "auto", config;
  int im_id = 0, obj_id = 1;
  bool no_sor = false, eval = false, sor_mean = false;
  DreamerOptions o;
  SceneOptions scene_options;
};

std::vector<std::string> SplitWords(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  for (std::string t; in >> t;) w.push_back(t);
  return w;
}

}  // namespace

// Returns the mask for `im_id` per --mask: gt (mask_visib), tabletop, or a file.
MaskImage ChooseMask(const Scene& scene, const RgbdFrame& frame, const std::string& how, int obj_id,
                     const std::string& prompt) {
  if (how == "gt") {
    std::optional<MaskImage> m = scene.ObjectMask(frame.im_id, obj_id);
    Require(m.has_value() || scene.layout() == SceneLayout::kBop, scene.dir().string(),
            "no mask of object " + std::to_string(obj_id) + " in image " +
                std::to_string(frame.im_id) + " (" + scene.FrameName(frame.im_id) +
                "); use --mask tabletop or a mask PNG");
    Require(m.has_value(), (scene.dir() / "scene_gt.json").string(),
            "object " + std::to_string(obj_id) + " is not in image " + std::to_string(frame.im_id));
    return *m;
  }
  if (how == "tabletop") {
    Prompt p;
    if (!prompt.empty()) {
      const Eigen::Vector2d px = ParsePixel(prompt, "--prompt");
      p.pixel = Eigen::Vector2i(int(std::lround(px.x())), int(std::lround(px.y())));
    }
    const TabletopResult t = SegmentTabletop(frame, p);
    Require(t.ok(), "tabletop segmentation", ToString(t.status));
    return t.mask;
  }
  MaskImage m = ReadMaskImage(how);
  Require(m.SameSize(frame.camera.width, frame.camera.height), how,
          "mask is " + std::to_string(m.width) + "x" + std::to_string(m.height) + ", frame is " +
              std::to_string(frame.camera.width) + "x" + std::to_string(frame.camera.height));
  return m;
}

void AddDream(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("dream", "complete metric mesh from one RGB-D frame (HIPPo Dreamer)");
  auto a = std::make_shared<DreamArgs>();
  cmd->add_option("--scene", a->scene, "scene folder (BOP, FoundationPose or TUM layout)")
      ->required();
  AddSceneOptions(cmd, &a->scene_options);
  cmd->add_option("--im-id", a->im_id, "image id")->required();
  cmd->add_option("--obj-id", a->obj_id, "object id (for gt masks and --eval)")
      ->capture_default_str();
  cmd->add_option("--mask", a->mask, "gt | tabletop | a mask PNG")->capture_default_str();
  cmd->add_option("--prompt", a->prompt, "tabletop: pixel u,v on the object");
  cmd->add_option("--prior", a->prior, "builtin | external")
      ->check(CLI::IsMember({"builtin", "external"}));
  cmd->add_option("--prior-cmd", a->prior_cmd,
                  "external prior command (words split on spaces, no shell)");
  cmd->add_option("--prior-timeout", a->o.external.timeout_s, "external prior time limit [s]");
  cmd->add_option("--variant", a->variant, "builtin prior: hull | mirror-auto | mirror-rect | raw")
      ->capture_default_str();
  cmd->add_option("--mesher", a->mesher, "sdf | poisson")->check(CLI::IsMember({"sdf", "poisson"}));
  cmd->add_option("--resolution", a->o.meshing.resolution, "sdf grid cells")->capture_default_str();
  cmd->add_option("--axis", a->axis, "symmetry axis: best | contour | fit")
      ->check(CLI::IsMember({"best", "contour", "fit"}));
  cmd->add_option(
         "--hull-back", a->hull_back,
         "hull's unseen back: auto | half-turn | mirror | inversion | lying | columns | tube")
      ->check(
          CLI::IsMember({"auto", "half-turn", "mirror", "inversion", "lying", "columns", "tube"}));
  cmd->add_option("--axis-push-ratio", a->o.prior.hull.axis_push_ratio,
                  "hull: push the axis back up to this x footprint width (0: off)")
      ->capture_default_str();
  cmd->add_option("--connect-step", a->o.cleanup.connect_step_m,
                  "mask cleanup: keep far depth joined by steps up to this [m] (0: off)")
      ->capture_default_str();
  cmd->add_option("--circle-width-tol", a->o.prior.circle_width_tol,
                  "circle footprint only when its radius is half the seen width within this share")
      ->capture_default_str();
  cmd->add_flag("--no-sor", a->no_sor, "skip the SOR filter (Eq. 2)");
  cmd->add_option("--sor-k", a->o.sor.k, "SOR threshold k (Eq. 2)")->capture_default_str();
  cmd->add_flag("--sor-robust-sigma", a->o.sor.robust_sigma, "SOR with a MAD-based sigma");
  cmd->add_flag("--sor-mean-distance", a->sor_mean,
                "classic SOR (mean neighbour distance) instead of Eq. 2");
  cmd->add_flag("--eval", a->eval, "report Chamfer against the GT model (needs GT pose)");
  cmd->add_option("--model", a->model, "GT model for --eval (default: the scene's models/)");
  AddDreamerConfig(cmd, &a->config);
  cmd->add_option("--out", a->out, "output folder")->required();
  cmd->callback([a] {
    DreamerOptions o = a->o;
    o.backend = PriorBackendFromString(a->prior);
    o.sor.enabled = !a->no_sor;
    if (a->sor_mean) o.sor.mode = SorMode::kMeanDistance;
    o.prior.variant = PriorVariantFromString(a->variant);
    o.prior.axis = AxisMethodFromString(a->axis);
    o.prior.hull.back = HullBackFromString(a->hull_back);
    o.meshing.method = MeshMethodFromString(a->mesher);
    o.external.command = SplitWords(a->prior_cmd);
    o = WithDreamerConfig(o, a->config);
    o.Check();
    const Scene scene = Scene::Open(a->scene, a->scene_options);
    const RgbdFrame frame = scene.LoadFrame(a->im_id);
    const MaskImage mask = ChooseMask(scene, frame, a->mask, a->obj_id, a->prompt);
    const DreamerResult r = Dream(frame, mask, o);
    nlohmann::json j = {{"status", ToString(r.status)},
                        {"message", r.message},
                        {"warnings", r.warnings},
                        {"timings_ms", r.timings_ms},
                        {"measured_points", r.partial.points_.size()},
                        {"prior_points", r.prior.points_.size()},
                        {"hull_back", ToString(r.hull_back)},
                        {"footprint", ToString(r.footprint)},
                        {"axis_push_mm", r.axis_push_m * 1e3},
                        {"depth_assumed", r.depth_assumed},
                        {"depth_from_top", r.depth_from_top},
                        {"flat_top", r.flat_top},
                        {"raised_base", r.raised_base},
                        {"back_contradicted", r.back_contradicted},
                        {"scale_s", r.scale}};
    if (!r.ok()) {
      std::cout << j.dump(1) << "\n";
      throw ExitCode{3};
    }
    const Eigen::Vector3d ext = r.mesh.GetMaxBound() - r.mesh.GetMinBound();
    Eigen::Vector3d obb = ComputeObb(r.mesh.vertices_).extent * 1e3;
    std::sort(obb.data(), obb.data() + 3);
    j["mesh"] = {{"obb_extent_mm_sorted", {obb[0], obb[1], obb[2]}},
                 {"vertices", r.mesh.vertices_.size()},
                 {"triangles", r.mesh.triangles_.size()},
                 {"closed_manifold", r.mesh.IsEdgeManifold(false) && r.mesh.IsVertexManifold()},
                 {"extent_mm", {ext.x() * 1e3, ext.y() * 1e3, ext.z() * 1e3}}};
    if (a->eval) {
      const auto k = scene.GtIndex(a->im_id, a->obj_id);
      Require(k.has_value(), a->scene, "--eval needs a GT pose of the object in this image");
      const auto model_path =
          a->model.empty() ? scene.FindModel(a->obj_id) : std::optional<fs::path>(a->model);
      Require(model_path.has_value(), a->scene, "--eval: no GT model found; pass --model");
      const Mesh gt = ReadMesh(*model_path);
      const Eigen::Isometry3d gt0 = scene.gt().at(a->im_id)[*k].cam_from_model;
      const Mesh in_gt = TransformedCopy(r.mesh, GtFromPred(gt0, r.cam_from_obj));
      const MeshMetrics m = CompareMeshes(in_gt, gt);
      // Extents along the GT model's own axes: the AABB of the mesh brought into the
      // model frame with this frame's GT pose, against the model's AABB (models_info sizes).
      const Eigen::Vector3d ext_m = (in_gt.GetMaxBound() - in_gt.GetMinBound()) * 1e3;
      const Eigen::Vector3d ext_gt = (gt.GetMaxBound() - gt.GetMinBound()) * 1e3;
      const Eigen::Vector3d ext_err =
          ((ext_m - ext_gt).cwiseAbs().array() / ext_gt.array()).matrix();
      // The GT model's own OBB by the same method: models_info sizes are
      // axis-aligned in the model frame, which for some models (the YCB-V
      // gelatin box) is turned against the object's faces.
      Eigen::Vector3d gt_obb = ComputeObb(gt.vertices_).extent * 1e3;
      std::sort(gt_obb.data(), gt_obb.data() + 3);
      j["eval"] = {{"chamfer_x1e3", m.chamfer_x1e3},
                   {"mean_sym_dist_mm", m.mean_sym_dist_m * 1e3},
                   {"fscore_5mm", m.fscore},
                   {"precision_5mm", m.precision},
                   {"recall_5mm", m.recall},
                   {"extent_model_axes_mm", {ext_m.x(), ext_m.y(), ext_m.z()}},
                   {"gt_extent_model_axes_mm", {ext_gt.x(), ext_gt.y(), ext_gt.z()}},
                   {"extent_rel_err_model_axes", {ext_err.x(), ext_err.y(), ext_err.z()}},
                   {"gt_obb_extent_mm_sorted", {gt_obb[0], gt_obb[1], gt_obb[2]}}};
    }
    StagedDir out(a->out);
    WritePly(out.path() / "mesh.ply", r.mesh);
    PoseResult pose{scene.scene_id(), a->im_id,
                    a->obj_id,        1.0,
                    r.cam_from_obj,   r.timings_ms.at("total") * 1e-3};
    WriteResultsCsv(out.path() / "pose.csv", {pose});
    // The clouds behind the mesh, in the object frame (mm), for inspection.
    for (auto [name, cloud] :
         {std::pair{"partial.ply", &r.partial}, std::pair{"prior.ply", &r.prior}}) {
      PointCloud c = *cloud;
      c.Transform(r.cam_from_obj.inverse().matrix());
      for (auto& p : c.points_) p *= 1e3;
      WritePointCloud(out.path() / name, c);
    }
    WriteJsonFile(out.path() / "options.json", o.ToJson());
    WriteJsonFile(out.path() / "timings.json", r.timings_ms);
    WriteJsonFile(out.path() / "result.json", j);
    out.Commit();
    std::cout << j.dump(1) << "\n";
  });
}

}  // namespace hippo::cli
