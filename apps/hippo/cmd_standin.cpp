// `hippo standin-prior`: the weight-free stand-in for an external learned
// prior (DESIGN.md §3), used as --prior-cmd in tests and benchmarks.
#include "commands.h"
#include "hippo/testing/standin_prior.h"
#include "hippo/io/scene.h"
#include "hippo/io/mesh_io.h"
#include "hippo/util/error.h"

namespace hippo::cli {

void AddStandinPrior(CLI::App& app) {
  auto* cmd = app.add_subcommand("standin-prior", "answer an external-prior job with a known, scaled mesh");
  struct Args {
    std::string scene, model, job;
    int im_id = 0, obj_id = 1;
    StandinOptions o;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--scene", a->scene, "scene with the GT pose")->required();
  cmd->add_option("--im-id", a->im_id, "image id")->required();
  cmd->add_option("--obj-id", a->obj_id, "object id")->capture_default_str();
  cmd->add_option("--model", a->model, "model mesh (default: the scene's models/)");
  cmd->add_option("--scale", a->o.scale, "unknown scale to apply")->capture_default_str();
  cmd->add_option("--noise", a->o.noise, "noise, fraction of the diameter")->capture_default_str();
  cmd->add_option("--outliers", a->o.outliers, "outlier fraction")->capture_default_str();
  cmd->add_option("--seed", a->o.seed, "seed")->capture_default_str();
  cmd->add_option("job", a->job, "job folder (appended by hippo)")->required();
  cmd->callback([a] {
    const Scene scene = Scene::Open(a->scene);
    const auto k = scene.GtIndex(a->im_id, a->obj_id);
    Require(k.has_value(), a->scene, "no GT pose of object " + std::to_string(a->obj_id));
    const auto model = a->model.empty() ? scene.FindModel(a->obj_id) : std::optional<std::filesystem::path>(a->model);
    Require(model.has_value(), a->scene, "no model found; pass --model");
    GenerateStandinPrior(ReadMesh(*model), scene.gt().at(a->im_id)[*k].cam_from_model, a->job, a->o);
  });
}

}  // namespace hippo::cli
