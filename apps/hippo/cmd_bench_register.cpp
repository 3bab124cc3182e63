// `hippo bench register`: global registration on every object of a BOP scene
// (GT masks), hippo's Register against Open3D's FPFH + RANSAC + ICP recipe in
// the same run.
#include <iostream>

#include "commands.h"
#include "hippo/eval/pose_metrics.h"
#include "hippo/io/scene.h"
#include "hippo/io/mesh_io.h"
#include "hippo/track/register.h"
#include "hippo/testing/register_baseline.h"
#include "hippo/util/error.h"
#include "hippo/util/files.h"
#include "hippo/util/stats.h"
#include "hippo/util/timer.h"

namespace hippo::cli {

void AddBenchRegister(CLI::App* bench) {
  struct Args {
    std::string scene, models;
    int repeats = 3;
  };
  auto a = std::make_shared<Args>();
  auto* cmd =
      bench->add_subcommand("register", "global registration time and ADD-S vs Open3D FPFH+RANSAC");
  cmd->add_option("--scene", a->scene, "BOP scene with scene_gt.json and mask_visib/")->required();
  cmd->add_option("--models", a->models, "folder of obj_XXXXXX.ply; default: the scene's models/");
  cmd->add_option("--repeats", a->repeats, "runs per object (median time)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  cmd->callback([a] {
    const Scene scene = Scene::Open(a->scene);
    Require(!scene.gt().empty(), a->scene, "scene_gt.json is missing or empty");
    nlohmann::json objects = nlohmann::json::array();
    std::vector<double> ours_ms, base_ms;
    int ours_ok = 0, base_ok = 0;
    for (int im : scene.ImageIds()) {
      if (!scene.gt().count(im)) continue;
      const RgbdFrame frame = scene.LoadFrame(im);
      for (size_t k = 0; k < scene.gt().at(im).size(); ++k) {
        const BopGt& g = scene.gt().at(im)[k];
        const auto path =
            a->models.empty()
                ? scene.FindModel(g.obj_id)
                : std::optional<fs::path>(fs::path(a->models) / BopModelName(g.obj_id));
        Require(path && fs::exists(*path), a->scene,
                "no model for object " + std::to_string(g.obj_id) + "; pass --models");
        const Mesh mesh = ReadMesh(*path);
        const MaskImage mask = scene.LoadMask(im, int(k), true);
        const PoseErrorModel err(ModelPointsForMetrics(mesh));
        std::vector<double> build, reg, coarse, fine, base;
        RegisterResult r;
        FpfhRegisterResult b;
        for (int i = 0; i < a->repeats; ++i) {
          auto t0 = SteadyClock::now();
          const Refiner refiner(mesh, RefineOptions{});
          build.push_back(MsSince(t0));
          t0 = SteadyClock::now();
          r = Register(refiner, frame, mask);
          reg.push_back(MsSince(t0));
          coarse.push_back(r.coarse_ms), fine.push_back(r.fine_ms);
          t0 = SteadyClock::now();
          b = RegisterFpfhRansac(mesh, frame, mask);
          base.push_back(MsSince(t0));
        }
        const double adds = err.Adds(r.cam_from_obj, g.cam_from_model) * 1e3;
        const double adds_b = err.Adds(b.cam_from_obj, g.cam_from_model) * 1e3;
        ours_ms.push_back(Median(reg)), base_ms.push_back(Median(base));
        ours_ok += r.ok() && adds < 10, base_ok += b.ok() && adds_b < 10;
        objects.push_back({{"im_id", im},
                           {"obj_id", g.obj_id},
                           {"hippo",
                            {{"adds_mm", adds},
                             {"score", r.fit.score},
                             {"status", ToString(r.status)},
                             {"register_ms", Median(reg)},
                             {"coarse_ms", Median(coarse)},
                             {"fine_ms", Median(fine)},
                             {"refiner_build_ms", Median(build)}}},
                           {"open3d_fpfh_ransac_icp",
                            {{"adds_mm", adds_b}, {"fitness", b.fitness}, {"ms", Median(base)}}}});
      }
    }
    Require(!ours_ms.empty(), a->scene, "no image of scene_gt.json has a frame");
    nlohmann::json j = {
        {"objects", objects},
        {"hippo_adds_below_1cm", ours_ok},
        {"open3d_adds_below_1cm", base_ok},
        {"count", objects.size()},
        {"hippo_register_ms_median", Median(ours_ms)},
        {"hippo_register_ms_max", *std::max_element(ours_ms.begin(), ours_ms.end())},
        {"open3d_ms_median", Median(base_ms)},
        {"speedup", Median(base_ms) / Median(ours_ms)}};
    std::cout << j.dump(1) << "\n";
  });
}

}  // namespace hippo::cli
