// Tests of the report's 3D view (src/hippo/report/view3d.h): the data file, the copied
// three.js, the confidence toggle, the fallbacks without three.js or anything to show, and
// scripts/check_report_3d.sh on headless Chromium, which has to pass on a drawn view and fail
// on broken data. Suite: View3d.
#include "hippo/report/view3d.h"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../cli_runner.h"
#include "../test_data.h"
#include "hippo/report/report.h"
#include "hippo/synth/procedural.h"
#include "hippo/synth/trajectory.h"
#include "hippo/util/files.h"

namespace hippo {
namespace {

namespace fs = std::filesystem;

bool Contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

constexpr int kFrames = 36, kNoPose = 20;  // frame kNoPose has no pose: a gap in the trajectory

// A painted sphere and a ring of cameras around it at 0.4 m, 27° up, every 6th a keyframe.
struct Fixture {
  Mesh mesh = *Mesh::CreateSphere(0.05, 40);
  ReportInput in;
  std::vector<Eigen::Vector3d> eyes;
  Fixture() {
    PaintProcedural(&mesh, 3);
    in.title = "view3d test";
    in.summary = {{"status", "ok"}};
    in.meshes.push_back({0, "prior", &mesh});
    in.meshes.push_back({1, "keyframe_000030", &mesh});
    for (int i = 0; i < kFrames; ++i) {
      const double a = 2 * M_PI * i / kFrames;
      const Eigen::Vector3d eye(0.36 * std::cos(a), 0.36 * std::sin(a), 0.18);
      ReportFrame f;
      f.im_id = 100 + i;
      f.status = "tracked";
      f.score = 0.9;
      f.keyframe = i % 6 == 0;
      f.has_pose = i != kNoPose;
      f.cam_from_obj =
          LookAt(eye, Eigen::Vector3d::Zero()).inverse();  // object frame = world frame
      if (f.has_pose) eyes.push_back(eye);
      in.frames.push_back(f);
    }
  }
};

bool HaveThreeJs() { return IsFile(kThreeJsDir / "three.min.js"); }

#define REQUIRE_THREE_JS()                                                      \
  do {                                                                          \
    if (!HaveThreeJs())                                                         \
      GTEST_SKIP() << "Debian's libjs-three is not installed (" << kThreeJsDir  \
                   << "): apt-get install libjs-three (scripts/setup.sh does)"; \
  } while (0)

// The JSON that view3d_data.js assigns to its global.
nlohmann::json ReadData(const fs::path& report) {
  const std::string text = ReadTextFile(report / "view3d_data.js");
  const std::string head = "window.HIPPO_VIEW3D = ";
  EXPECT_EQ(text.compare(0, head.size(), head), 0) << text.substr(0, 80);
  return nlohmann::json::parse(text.substr(head.size(), text.rfind(';') - head.size()));
}

TEST(View3d, WritesDataAndCopiesThreeJs) {
  REQUIRE_THREE_JS();
  Fixture f;
  const fs::path dir = test::TempDir("view3d_files");
  WriteReport(dir, f.in);
  for (const char* name :
       {"view3d.html", "view3d_data.js", "js/three.min.js", "js/OrbitControls.js"})
    EXPECT_TRUE(IsFile(dir / name)) << name;
  EXPECT_EQ(fs::file_size(dir / "js/three.min.js"), fs::file_size(kThreeJsDir / "three.min.js"));
  EXPECT_TRUE(Contains(ReadTextFile(dir / "index.html"), "<iframe src='view3d.html'"));

  const std::string page = ReadTextFile(dir / "view3d.html");
  for (const char* script : {"js/three.min.js", "js/OrbitControls.js", "view3d_data.js"})
    EXPECT_TRUE(Contains(page, std::string("<script src='") + script + "'>")) << script;
  EXPECT_TRUE(Contains(page, "Final mesh v1 (keyframe_000030, 3,122 vertices)"))
      << page.substr(0, 2000);
  EXPECT_FALSE(Contains(page, "id='confidence'"));

  const nlohmann::json d = ReadData(dir);
  EXPECT_EQ(d["format"], 1);
  EXPECT_EQ(d["mesh"]["vertices"], f.mesh.vertices_.size());
  EXPECT_EQ(d["mesh"]["position"]["type"], "i16");
  EXPECT_EQ(d["mesh"]["position"]["count"], 3 * f.mesh.vertices_.size());
  EXPECT_EQ(d["mesh"]["index"]["type"], "u16");
  EXPECT_EQ(d["mesh"]["index"]["count"], 3 * f.mesh.triangles_.size());
  EXPECT_EQ(d["mesh"]["color"]["count"], 3 * f.mesh.vertices_.size());
  EXPECT_FALSE(d["mesh"].contains("confidence"));

  // The trajectory holds each posed camera's centre in the object frame, in 0.1 mm.
  const auto& t = d["trajectory"];
  ASSERT_EQ(t["centre"].size(), 3 * f.eyes.size());
  for (size_t i = 0; i < f.eyes.size(); ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(t["centre"][3 * i + k].get<double>() * 1e-4, f.eyes[i][k], 1e-4);
  EXPECT_EQ(t["gap_before"], nlohmann::json::array({kNoPose}));
  ASSERT_EQ(t["marks"].size(), 6u);  // frames 0 (start), 6, 12, 18, 24, 30
  EXPECT_EQ(t["marks"][0]["kind"], "start");
  EXPECT_EQ(t["marks"][1]["kind"], "keyframe");
  EXPECT_EQ(t["marks"][1]["im_id"], 106);
  EXPECT_EQ(t["marks"][4]["index"], 23);             // frame 24, after the gap
  EXPECT_NEAR(d["up"][2].get<double>(), 1.0, 1e-3);  // the cameras are upright about world z
}

TEST(View3d, ConfidenceToggleOnlyWithConfidence) {
  REQUIRE_THREE_JS();
  Fixture f;
  f.in.confidence.resize(f.mesh.vertices_.size());
  for (size_t i = 0; i < f.in.confidence.size(); ++i) f.in.confidence[i] = float(i % 100) / 99;
  const fs::path with = test::TempDir("view3d_confidence");
  WriteReport(with, f.in);
  EXPECT_TRUE(Contains(ReadTextFile(with / "view3d.html"), "id='confidence'"));
  const nlohmann::json d = ReadData(with);
  EXPECT_EQ(d["mesh"]["confidence"]["type"], "u8");
  EXPECT_EQ(d["mesh"]["confidence"]["count"], f.mesh.vertices_.size());

  // One value short: not this mesh's confidence, so no toggle, and the page says why.
  f.in.confidence.pop_back();
  const fs::path wrong = test::TempDir("view3d_confidence_wrong");
  WriteReport(wrong, f.in);
  const std::string page = ReadTextFile(wrong / "view3d.html");
  EXPECT_FALSE(Contains(page, "id='confidence'"));
  EXPECT_TRUE(Contains(page, "colour confidence left out: 3121 values for 3122 vertices"));
  EXPECT_FALSE(ReadData(wrong)["mesh"].contains("confidence"));
}

TEST(View3d, WithoutThreeJsTheReportSaysWhatToInstall) {
  Fixture f;
  const fs::path dir = test::TempDir("view3d_no_three");
  const std::string section = WriteView3d(dir, f.in, dir / "no_libjs_three_here");
  EXPECT_TRUE(Contains(section, "apt-get install libjs-three")) << section;
  EXPECT_FALSE(IsFile(dir / "view3d.html"));
  EXPECT_FALSE(IsFile(dir / "view3d_data.js"));
  EXPECT_FALSE(fs::exists(dir / "js"));
}

TEST(View3d, NothingToShowWritesNoView) {
  ReportInput in;
  const Mesh empty;
  in.meshes.push_back({0, "prior", &empty});
  in.frames.push_back(ReportFrame{});  // no pose
  const fs::path dir = test::TempDir("view3d_nothing");
  const std::string section = WriteView3d(dir, in);
  EXPECT_TRUE(Contains(section, "No mesh and no camera pose")) << section;
  EXPECT_FALSE(IsFile(dir / "view3d.html"));
}

using ShellRun = test::CliRun;

ShellRun Shell(const std::string& cmd) { return test::RunShell(cmd + " 2>&1"); }

ShellRun Check(const fs::path& report) {
  return Shell("bash " + std::string(HIPPO_SOURCE_DIR) + "/scripts/check_report_3d.sh " +
               report.string() + " " + (report / "check.png").string() + " --header " +
               std::to_string(kView3dHeaderPx));
}

TEST(View3d, ChromiumDrawsTheViewAndTheCheckFailsOnBrokenData) {
  REQUIRE_THREE_JS();
  const char* browser = std::getenv("CHROMIUM");
  if (Shell(std::string("command -v ") + (browser ? browser : "chromium")).code != 0)
    GTEST_SKIP() << "chromium is not installed (apt-get install chromium; .ci/run does): "
                    "scripts/check_report_3d.sh needs it";
  Fixture f;
  f.in.confidence.assign(f.mesh.vertices_.size(), 0.5f);
  const fs::path dir = test::TempDir("view3d_chromium");
  WriteReport(dir, f.in);
  const ShellRun good = Check(dir);
  if (good.code == 2 && Contains(good.out, "draws no WebGL"))
    GTEST_SKIP() << "this machine's chromium gives no WebGL, so no 3D view can be checked: " << good.out;
  EXPECT_EQ(good.code, 0) << good.out;
  EXPECT_TRUE(Contains(good.out, "check_report_3d: ok")) << good.out;

  // No pose; a mesh past 65,536 vertices (32-bit indices), 4 m from the origin (32-bit positions).
  Mesh big = *Mesh::CreateSphere(0.08, 190);
  PaintProcedural(&big, 5);
  big.Translate(Eigen::Vector3d(4, 0, 0));
  ReportInput lone;
  lone.meshes.push_back({0, "prior", &big});
  const fs::path big_dir = test::TempDir("view3d_chromium_big");
  WriteView3d(big_dir, lone);
  const nlohmann::json big_data = ReadData(big_dir);
  EXPECT_EQ(big_data["mesh"]["index"]["type"], "u32");
  EXPECT_EQ(big_data["mesh"]["position"]["type"], "i32");
  const ShellRun big_run = Check(big_dir);
  EXPECT_EQ(big_run.code, 0) << big_run.out;

  // A data file cut short (as by a full disk): the page cannot parse it, nothing is drawn.
  const std::string data = ReadTextFile(dir / "view3d_data.js");
  WriteFileAtomic(dir / "view3d_data.js", data.substr(0, data.size() / 2));
  const ShellRun cut = Check(dir);
  EXPECT_EQ(cut.code, 1) << cut.out;
  EXPECT_TRUE(Contains(cut.out, "blank canvas")) << cut.out;

  // Well-formed JSON whose mesh arrays do not decode to their counts.
  nlohmann::json d =
      nlohmann::json::parse(data.substr(data.find('{'), data.rfind(';') - data.find('{')));
  d["mesh"]["position"]["count"] = 7;
  WriteFileAtomic(dir / "view3d_data.js", "window.HIPPO_VIEW3D = " + d.dump() + ";\n");
  const ShellRun bad = Check(dir);
  EXPECT_EQ(bad.code, 1) << bad.out;
  EXPECT_TRUE(Contains(bad.out, "blank canvas")) << bad.out;

  // A report without a 3D view.
  fs::remove(dir / "view3d.html");
  const ShellRun none = Check(dir);
  EXPECT_EQ(none.code, 1) << none.out;
  EXPECT_TRUE(Contains(none.out, "has no 3D view")) << none.out;
}

}  // namespace
}  // namespace hippo
