// End-to-end tests of the hippo CLI: good runs print JSON; bad input exits
// with code 2, names the offending file and leaves no output behind.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../cli_runner.h"
#include "../test_data.h"
#include "hippo/io/scene.h"
#include "hippo/io/image_io.h"
#include "hippo/io/results_csv.h"
#include "hippo/util/files.h"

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
  const Scene scene = Scene::Open(scene_dir);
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

// The README's main job: renders its own sequence and runs the whole pipeline.
TEST(Cli, DemoRunsThePipelineOnItsOwnSequence) {
  const fs::path dir = test::TempDir("cli_demo") / "demo";
  const CliRun r = test::Hippo("demo --frames 60 --out " + dir.string(), /*with_stderr=*/false);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_GT(j["add_auc"].get<double>(), 90.0);
  EXPECT_GT(j["mesh_updates"].get<int>(), 0);
  EXPECT_LT(j["cd_x1e3_final"].get<double>(), j["cd_x1e3_prior"].get<double>());
  for (const char* f : {"poses.csv", "mesh_final.ply", "meshes/prior.ply", "timings.json", "options.json",
                        "summary.json", "report/index.html", "report/score.svg", "report/accuracy.svg"})
    EXPECT_TRUE(fs::exists(dir / "track" / f)) << f;
  EXPECT_EQ(ReadResultsCsv(dir / "track" / "poses.csv").size(), 60u);
}

// A 40-frame noisy orbit of the demo object, rendered once per process.
const fs::path& TrackScene() {
  static const fs::path dir = [] {
    const fs::path d = test::TempDir("cli_track_scene") / "scene";
    const CliRun r = test::Hippo("synth --trajectory orbit --frames 40 --noise --out " + d.string());
    EXPECT_EQ(r.code, 0) << r.out;
    return d;
  }();
  return dir;
}

nlohmann::json Summary(const fs::path& out) { return nlohmann::json::parse(ReadTextFile(out / "summary.json")); }

TEST(CliTrack, ObjectNeverAppears) {
  const fs::path out = test::TempDir("cli_track_absent") / "out";
  const CliRun r = test::Hippo("track --quiet --obj-id 5 --scene " + TrackScene().string() + " --out " + out.string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_EQ(Summary(out)["status"], "object_never_seen");
  EXPECT_TRUE(ReadResultsCsv(out / "poses.csv").empty());
}

TEST(CliTrack, FailingExternalPrior) {
  const fs::path out = test::TempDir("cli_track_prior") / "out";
  const CliRun r = test::Hippo("track --quiet --prior external --prior-cmd /bin/false --scene " +
                               TrackScene().string() + " --out " + out.string());
  EXPECT_EQ(r.code, 3) << r.out;
  const auto s = Summary(out);
  EXPECT_EQ(s["status"], "prior_failed");
  EXPECT_NE(s["message"].get<std::string>().find("/bin/false"), std::string::npos) << s.dump();
}

// The object leaves the view at image 25: no mask, no depth there any more.
TEST(CliTrack, ObjectLeavesTheView) {
  const fs::path root = test::TempDir("cli_track_leave");
  const fs::path scene = root / "scene";
  fs::copy(TrackScene(), scene, fs::copy_options::recursive);
  GtMap gt = ReadSceneGt(scene / "scene_gt.json");
  for (int im = 25; im < 40; ++im) {
    const fs::path depth = scene / "depth" / BopImageName(im);
    Image<uint16_t> d = ReadPng16(depth);
    const MaskImage m = ReadMaskImage(scene / "mask_visib" / BopMaskName(im, 0));
    for (size_t i = 0; i < d.data.size(); ++i)
      if (m.data[i]) d.data[i] = 0;
    WritePng16(depth, d);
    gt.erase(im);
  }
  WriteSceneGt(scene / "scene_gt.json", gt);
  const fs::path out = root / "out";
  const CliRun r = test::Hippo("track --quiet --scene " + scene.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 4) << r.out;
  const auto s = Summary(out);
  EXPECT_EQ(s["status"], "partial");
  const auto poses = ReadResultsCsv(out / "poses.csv");
  EXPECT_GE(poses.size(), 25u);
  EXPECT_LE(poses.size(), 29u);  // at most bad_frames_to_lose frames past the exit
  for (const auto& p : poses) EXPECT_LT(p.im_id, 29);
  EXPECT_GT(s["eval_aligned"]["add_auc"].get<double>(), 50.0);
}

TEST(CliTrack, BadInputNamesIt) {
  const fs::path out = test::TempDir("cli_track_bad") / "out";
  CliRun r = test::Hippo("track --scene /nonexistent/scene --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("/nonexistent/scene"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  r = test::Hippo("track --mask /no/masks --scene " + TrackScene().string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("/no/masks"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  r = test::Hippo("track --viewpoints 0 --scene " + TrackScene().string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("viewpoints"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

// An output folder that cannot be made is bad input (exit 2) naming it.
TEST(CliTrack, UnwritableOutNamesIt) {
  for (const std::string cmd : {"track --quiet --scene " + TrackScene().string(),
                                "dream --im-id 0 --scene " + TrackScene().string()}) {
    const CliRun r = test::Hippo(cmd + " --out /proc/hippo_cannot_write/out");
    EXPECT_EQ(r.code, 2) << cmd << ": " << r.out;
    EXPECT_NE(r.out.find("/proc/hippo_cannot_write/out"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("internal error"), std::string::npos) << r.out;
  }
}

// A torn depth file mid-sequence is skipped with a status; --strict stops.
TEST(CliTrack, UnreadableFrameIsSkippedUnlessStrict) {
  const fs::path root = test::TempDir("cli_track_torn");
  const fs::path scene = root / "scene";
  fs::copy(TrackScene(), scene, fs::copy_options::recursive);
  const fs::path torn = scene / "depth" / BopImageName(12);
  const std::string bytes = ReadTextFile(torn);
  WriteFileAtomic(torn, bytes.substr(0, bytes.size() / 3));
  const fs::path out = root / "out";
  const CliRun r = test::Hippo("track --quiet --scene " + scene.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 4) << r.out;
  const auto s = Summary(out);
  EXPECT_EQ(s["status"], "partial");
  EXPECT_EQ(s["frames_unreadable"], 1);
  EXPECT_NE(s["message"].get<std::string>().find(torn.string()), std::string::npos) << s.dump();
  const auto poses = ReadResultsCsv(out / "poses.csv");
  EXPECT_GE(poses.size(), 30u);  // tracking went on past the torn frame
  for (const auto& p : poses) EXPECT_NE(p.im_id, 12);
  EXPECT_EQ(poses.back().im_id, 39);
  const auto frames = nlohmann::json::parse(ReadTextFile(out / "timings.json"))["frames"];
  EXPECT_EQ(frames[12]["status"], "frame_unreadable");
  EXPECT_NE(frames[12]["message"].get<std::string>().find(torn.string()), std::string::npos);
  EXPECT_NE(frames[13]["status"], "frame_unreadable");
  const fs::path strict = root / "strict";
  const CliRun rs = test::Hippo("track --quiet --strict --scene " + scene.string() + " --out " +
                                strict.string());
  EXPECT_EQ(rs.code, 2) << rs.out;
  EXPECT_NE(rs.out.find(torn.string()), std::string::npos) << rs.out;
  EXPECT_FALSE(fs::exists(strict));
}

}  // namespace
}  // namespace hippo
