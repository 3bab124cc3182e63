// `hippo bench spin`: the spin check's cost and answers with its screen
// (SpinCheckOptions::screen_keep, the default) against every turn refined in
// full (screen_keep 0), on the same frames in the same run. Each checked
// frame starts from the GT pose turned about the object's z axis and refined
// once, as a slipped track would be (tests/track/spin_check_test.cpp).
#include <iostream>

#include "commands.h"
#include "hippo/geometry/rotation.h"
#include "hippo/io/mesh_io.h"
#include "hippo/io/scene.h"
#include "hippo/track/spin_check.h"
#include "hippo/util/error.h"
#include "hippo/util/files.h"
#include "hippo/util/parallel.h"
#include "hippo/util/stats.h"
#include "hippo/util/timer.h"

namespace hippo::cli {

void AddBenchSpin(CLI::App* bench) {
  struct Args {
    std::string scene, model;
    int obj_id = 1, every = 5, threads = 1;
    std::vector<double> turns = {40, -35};
    SpinCheckOptions screened;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = bench->add_subcommand(
      "spin", "spin check time and answers, screened vs every turn refined, same frames");
  cmd->add_option("--scene", a->scene, "BOP scene with scene_gt.json")->required();
  cmd->add_option("--obj-id", a->obj_id, "object id")->capture_default_str();
  cmd->add_option("--model", a->model, "mesh; default: the scene's models/");
  cmd->add_option("--every", a->every, "check every n-th frame")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--turns", a->turns, "start turns about the object's z axis [deg]")
      ->capture_default_str();
  cmd->add_option("--screen-keep", a->screened.screen_keep,
                  "the screened side's turns refined in full")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  cmd->add_option("--screen-crop", a->screened.screen_crop_px, "the screen's crop side [px]")
      ->capture_default_str()
      ->check(CLI::Range(16, 512));
  cmd->add_option("--screen-apart", a->screened.screen_apart_deg,
                  "the screened side's kept turns at least this far apart [deg]")
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "threads of the check")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  cmd->callback([a] {
    a->screened.Check();
    const Scene scene = Scene::Open(a->scene);
    const auto path =
        a->model.empty() ? scene.FindModel(a->obj_id) : std::optional<fs::path>(fs::path(a->model));
    Require(path && fs::exists(*path), a->scene,
            "no model for object " + std::to_string(a->obj_id) + "; pass --model");
    const Mesh mesh = ReadMesh(*path);
    const Refiner refiner(mesh, RefineOptions());
    const TeamScope team(a->threads);
    const SpinCheckOptions screened = a->screened;
    SpinCheckOptions full = screened;
    full.screen_keep = 0;
    struct Side {
      std::vector<double> ms;
      int within_5deg = 0, turned = 0, ambiguous = 0;
    } s, f;
    int checks = 0, same_turn = 0, slipped = 0;
    for (int im : scene.ImageIds()) {
      if (im % a->every || !scene.gt().count(im)) continue;
      const auto& gts = scene.gt().at(im);
      auto g = std::find_if(gts.begin(), gts.end(),
                            [&](const BopGt& x) { return x.obj_id == a->obj_id; });
      if (g == gts.end()) continue;
      const RgbdFrame frame = scene.LoadFrame(im);
      const std::optional<MaskImage> mask = scene.ObjectMask(im, a->obj_id);
      const MaskImage* mk = mask ? &*mask : nullptr;
      for (double turn : a->turns) {
        const RefineResult r =
            refiner.Refine(frame, TurnedAboutZ(g->cam_from_model, refiner.center(), turn), mk);
        if (!r.has_pose()) continue;
        slipped += RotationErrorDeg(r.cam_from_obj, g->cam_from_model) > 10;
        SpinCheckResult rs, rf;
        // Alternate which goes first: neither is measured on a warmer cache.
        for (int pass = 0; pass < 2; ++pass) {
          const bool screen_first = (checks + pass) % 2 == 0;
          const auto t0 = SteadyClock::now();
          SpinCheckResult& out = screen_first ? rs : rf;
          out = CheckSpin(refiner, frame, mk, r.cam_from_obj, screen_first ? screened : full);
          (screen_first ? s : f).ms.push_back(MsSince(t0));
        }
        for (auto [side, res] : {std::pair{&s, &rs}, std::pair{&f, &rf}}) {
          side->within_5deg += RotationErrorDeg(res->cam_from_obj, g->cam_from_model) < 5;
          side->turned += res->turned, side->ambiguous += res->ambiguous;
        }
        same_turn += rs.turned == rf.turned && rs.turn_deg == rf.turn_deg;
        ++checks;
      }
    }
    Require(checks > 0, a->scene, "no frame with a pose of object " + std::to_string(a->obj_id));
    auto side_json = [](const Side& x, const SpinCheckOptions& o) {
      return nlohmann::json{{"screen_keep", o.screen_keep},
                            {"ms_median", Median(x.ms)},
                            {"ms_max", *std::max_element(x.ms.begin(), x.ms.end())},
                            {"within_5deg", x.within_5deg},
                            {"turned", x.turned},
                            {"ambiguous", x.ambiguous}};
    };
    const nlohmann::json j = {{"checks", checks},
                              {"slipped_over_10deg_before", slipped},
                              {"threads", a->threads},
                              {"screened", side_json(s, screened)},
                              {"every_turn_refined", side_json(f, full)},
                              {"same_answer", same_turn},
                              {"time_ratio_full_to_screened", Median(f.ms) / Median(s.ms)}};
    std::cout << j.dump(1) << "\n";
  });
}

}  // namespace hippo::cli
