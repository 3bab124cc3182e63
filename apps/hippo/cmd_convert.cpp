// `hippo convert`: a scene rewritten in another layout (BOP, FoundationPose,
// TUM), e.g. to feed FoundationPose's demo scripts hippo's synthetic scenes,
// or to replay a folder as a camera driver would write it.
#include <iostream>

#include "commands.h"
#include "hippo/io/scene.h"
#include "hippo/util/error.h"
#include "hippo/util/files.h"

namespace hippo::cli {

void AddConvert(CLI::App& app) {
  auto* cmd = app.add_subcommand("convert", "write a scene in another layout (bop | foundationpose | tum)");
  struct Args {
    std::string scene, to, out, mask_dir;
    SceneOptions scene_options;
    int obj_id = 1;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--scene", a->scene, "scene folder (any layout)")->required();
  AddSceneOptions(cmd, &a->scene_options);
  cmd->add_option("--to", a->to, "bop | foundationpose | tum")
      ->required()
      ->check(CLI::IsMember({"bop", "foundationpose", "tum"}));
  cmd->add_option("--obj-id", a->obj_id, "object whose masks and GT poses are written")->capture_default_str();
  cmd->add_option("--mask-dir", a->mask_dir, "also write the masks as <im_id:06d>.png here (TUM holds none)");
  cmd->add_option("--out", a->out, "output folder (must not exist)")->required();
  cmd->callback([a] {
    const Scene scene = Scene::Open(a->scene, a->scene_options);
    Require(!std::filesystem::exists(a->out), a->out, "exists already; give a new folder");
    StagedDir out(a->out);
    WriteSceneAs(scene, scene.ImageIds(), a->obj_id, SceneLayoutFromString(a->to), out.path(), a->mask_dir);
    out.Commit();
    std::cout << nlohmann::json({{"frames", scene.ImageIds().size()},
                                 {"from", ToString(scene.layout())},
                                 {"to", a->to},
                                 {"out", a->out}})
                     .dump(1)
              << "\n";
  });
}

}  // namespace hippo::cli
