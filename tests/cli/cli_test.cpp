// End-to-end tests of the hippo CLI: good runs print JSON; bad input exits
// with code 2, names the offending file and leaves no output behind.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../cli_runner.h"
#include "../test_data.h"
#include "hippo/io/bop.h"
#include "hippo/io/results_csv.h"

namespace hippo {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::Hippo;

// A small synthetic scene shared by the tests (rendered once).
const fs::path& SmallScene() {
  static const fs::path dir = [] {
    const fs::path d = test::TempDir("cli_scene") / "scene";
    const CliRun r = Hippo("synth --out " + d.string() + " --frames 6 --width 160 --height 120");
    EXPECT_EQ(r.code, 0) << r.out;
    return d;
  }();
  return dir;
}

std::vector<PoseResult> GtResults(const fs::path& scene_dir) {
  const BopScene scene = BopScene::Open(scene_dir);
  std::vector<PoseResult> out;
  for (const auto& [im_id, list] : scene.gt()) out.push_back({0, im_id, 1, 1.0, list[0].cam_from_model, 0.0});
  return out;
}

TEST(Cli, SynthThenEvalGtPosesGivesFullAuc) {
  const fs::path dir = test::TempDir("cli_eval");
  WriteResultsCsv(dir / "gt.csv", GtResults(SmallScene()));
  const CliRun r = Hippo("eval poses --scene " + SmallScene().string() + " --results " + (dir / "gt.csv").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["n_frames"], 6);
  EXPECT_DOUBLE_EQ(j["add_auc"].get<double>(), 100.0);
  EXPECT_DOUBLE_EQ(j["adds_auc"].get<double>(), 100.0);
}

TEST(Cli, EvalMeshOfModelAgainstItselfIsNearZero) {
  const fs::path model = SmallScene() / "models" / "obj_000001.ply";
  const CliRun r = Hippo("eval mesh --pred " + model.string() + " --gt " + model.string() + " --samples 5000");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["chamfer_x1e3"].get<double>(), 1.0);
  EXPECT_GT(j["fscore_5mm"].get<double>(), 0.99);  // 5k samples: ~3 mm spacing
}

TEST(Cli, MissingSceneNamesIt) {
  const CliRun r = Hippo("eval poses --scene /nonexistent/scene --results /nonexistent/r.csv");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("/nonexistent/scene"), std::string::npos) << r.out;
}

TEST(Cli, MalformedJsonNamesFile) {
  const fs::path dir = test::TempDir("cli_badjson");
  fs::create_directories(dir / "scene");
  std::ofstream(dir / "scene" / "scene_camera.json") << "{\"0\": {\"cam_K\": [1, 0, ";
  std::ofstream(dir / "r.csv") << "scene_id,im_id,obj_id,score,R,t,time\n";
  const CliRun r = Hippo("eval poses --scene " + (dir / "scene").string() + " --results " + (dir / "r.csv").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("scene_camera.json"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("malformed JSON"), std::string::npos) << r.out;
}

TEST(Cli, NonNumericCsvFieldNamesFileAndLine) {
  const fs::path dir = test::TempDir("cli_badcsv");
  std::ofstream(dir / "bad.csv") << "scene_id,im_id,obj_id,score,R,t,time\n"
                                 << "0,0,1,1,1 0 0 0 1 0 0 0 1,0 0 x,0\n";
  const CliRun r = Hippo("eval poses --scene " + SmallScene().string() + " --results " + (dir / "bad.csv").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("bad.csv:2"), std::string::npos) << r.out;
}

TEST(Cli, EmptyMeshLeavesNoOutput) {
  const fs::path dir = test::TempDir("cli_emptymesh");
  std::ofstream(dir / "empty.ply") << "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n"
                                      "property float y\nproperty float z\nelement face 0\n"
                                      "property list uchar int vertex_indices\nend_header\n";
  const CliRun r = Hippo("synth --mesh " + (dir / "empty.ply").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("empty.ply"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "out"));
  // Nothing else appeared beside the input either (no staging folder left).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(Cli, BadOptionLeavesNoOutput) {
  const fs::path dir = test::TempDir("cli_badopt");
  const CliRun r = Hippo("synth --out " + (dir / "out").string() + " --trajectory spiral");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("spiral"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Cli, MissingMeshFileNamesIt) {
  const CliRun r = Hippo("eval mesh --pred /nonexistent/pred.ply --gt /nonexistent/gt.ply");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("/nonexistent/"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace hippo

namespace hippo {
namespace {

// The README's main job: renders, tracks and evaluates its own sequence.
TEST(Cli, DemoTracksItsOwnSequence) {
  const fs::path dir = test::TempDir("cli_demo") / "demo";
  const CliRun r = test::Hippo("demo --frames 40 --out " + dir.string(), /*with_stderr=*/false);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["tracked_poses"]["add_auc"].get<double>(), 90.0);
  EXPECT_DOUBLE_EQ(j["gt_poses"]["add_auc"].get<double>(), 100.0);
  EXPECT_LT(j["perturbed_poses_1cm_2deg"]["add_auc"].get<double>(), 100.0);
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "scene" / "scene_gt.json"));
}

}  // namespace
}  // namespace hippo
