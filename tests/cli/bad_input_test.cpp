// The bad-input catalogue (docs/bad-input.md): every row is one CLI call on a
// broken input, with the exit code and the words its message must contain
// (the file or value it names). The test also checks that the document lists
// every row with the same exit code, so the two cannot drift apart.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <map>
#include <regex>

#include "../cli_runner.h"
#include "../test_data.h"
#include "hippo/io/image_io.h"
#include "hippo/util/files.h"

namespace hippo {
namespace {

namespace fs = std::filesystem;

struct Row {
  std::string id;
  // Builds the input under `dir` (a fresh folder; `scene` is a good scene)
  // and returns the CLI arguments.
  std::function<std::string(const fs::path& dir, const fs::path& scene)> args;
  int code;
  std::vector<std::string> needles;  // "{dir}" stands for the row's folder
};

// A good 6-frame 160x120 scene, made once.
const fs::path& GoodScene() {
  static const fs::path dir = [] {
    const fs::path d = test::TempDir("bad_input_scene") / "scene";
    const test::CliRun r =
        test::Hippo("synth --out " + d.string() + " --frames 6 --width 160 --height 120");
    EXPECT_EQ(r.code, 0) << r.out;
    return d;
  }();
  return dir;
}

fs::path CopyScene(const fs::path& dir, const fs::path& scene) {
  const fs::path s = dir / "scene";
  fs::copy(scene, s, fs::copy_options::recursive);
  return s;
}

std::string Dream(const fs::path& scene, const std::string& more = "") {
  return "dream --scene " + scene.string() + " --im-id 0 " + more;
}

void Truncate(const fs::path& file, size_t bytes) {
  const std::string s = ReadTextFile(file);
  WriteFileAtomic(file, s.substr(0, std::min(bytes, s.size())));
}

std::vector<Row> Catalogue() {
  auto o = [](const fs::path& dir) { return " --out " + (dir / "out").string(); };
  return {
      {"scene_missing", [&](auto d, auto) { return Dream("/nonexistent/scene") + o(d); }, 2,
       {"/nonexistent/scene", "not found"}},
      {"camera_json_missing",
       [&](auto d, auto s) {
         const fs::path c = CopyScene(d, s);
         fs::remove(c / "scene_camera.json");
         return Dream(c) + o(d);
       },
       2, {"{dir}/scene/scene_camera.json", "not found"}},
      {"camera_json_malformed",
       [&](auto d, auto s) {
         const fs::path c = CopyScene(d, s);
         WriteFileAtomic(c / "scene_camera.json", "{\"0\": {\"cam_K\": [1, 2");
         return Dream(c) + o(d);
       },
       2, {"scene_camera.json", "malformed JSON"}},
      {"focal_zero",
       [&](auto d, auto s) {
         const fs::path c = CopyScene(d, s);
         WriteFileAtomic(c / "scene_camera.json",
                         R"({"0": {"cam_K": [0, 0, 80, 0, 0, 60, 0, 0, 1], "depth_scale": 0.1}})");
         return Dream(c) + o(d);
       },
       2, {"{dir}/scene/scene_camera.json [0]", "focal length", "fx=0"}},
      {"depth_scale_negative",
       [&](auto d, auto s) {
         const fs::path c = CopyScene(d, s);
         std::string j = ReadTextFile(c / "scene_camera.json");
         j = std::regex_replace(j, std::regex("\"depth_scale\": 0.1"), "\"depth_scale\": -0.1");
         WriteFileAtomic(c / "scene_camera.json", j);
         return Dream(c) + o(d);
       },
       2, {"scene_camera.json", "depth_scale must be > 0"}},
      {"rgb_truncated",
       [&](auto d, auto s) {
         const fs::path c = CopyScene(d, s);
         Truncate(c / "rgb" / "000000.png", 200);
         return Dream(c) + o(d);
       },
       2, {"rgb/000000.png", "cannot decode"}},
      {"depth_truncated",
       [&](auto d, auto s) {
         const fs::path c = CopyScene(d, s);
         Truncate(c / "depth" / "000000.png", 200);
         return Dream(c) + o(d);
       },
       2, {"depth/000000.png", "cannot decode"}},
      {"depth_8bit",
       [&](auto d, auto s) {
         const fs::path c = CopyScene(d, s);
         fs::copy_file(c / "mask_visib" / "000000_000000.png", c / "depth" / "000000.png",
                       fs::copy_options::overwrite_existing);
         return Dream(c) + o(d);
       },
       2, {"depth/000000.png", "16-bit"}},
      {"depth_wrong_size",
       [&](auto d, auto s) {
         const fs::path c = CopyScene(d, s);
         WritePng16(c / "depth" / "000000.png", Image<uint16_t>(80, 60, 1, 5000));
         return Dream(c) + o(d);
       },
       2, {"depth/000000.png", "80x60", "160x120"}},
      {"frame_missing", [&](auto d, auto s) { return "dream --scene " + s.string() + " --im-id 99" + o(d); },
       2, {"scene_camera.json", "no entry for image 99"}},
      {"object_not_in_frame", [&](auto d, auto s) { return Dream(s, "--obj-id 7") + o(d); }, 2,
       {"scene_gt.json", "object 7"}},
      {"mask_empty",
       [&](auto d, auto s) {
         WritePng(d / "empty.png", MaskImage(160, 120, 1, 0));
         return Dream(s, "--mask " + (d / "empty.png").string()) + o(d);
       },
       3, {"empty_mask"}},
      {"mask_wrong_size",
       [&](auto d, auto s) {
         WritePng(d / "small.png", MaskImage(80, 60, 1, 255));
         return Dream(s, "--mask " + (d / "small.png").string()) + o(d);
       },
       2, {"{dir}/small.png", "80x60"}},
      {"mask_file_missing",
       [&](auto d, auto s) { return Dream(s, "--mask " + (d / "none.png").string()) + o(d); }, 2,
       {"{dir}/none.png", "not found"}},
      {"depth_all_zero",
       [&](auto d, auto s) {
         const fs::path c = CopyScene(d, s);
         WritePng16(c / "depth" / "000000.png", Image<uint16_t>(160, 120, 1, 0));
         return Dream(c) + o(d);
       },
       3, {"no_valid_depth_in_mask"}},
      {"prompt_not_a_pixel", [&](auto d, auto s) { return Dream(s, "--mask tabletop --prompt abc") + o(d); },
       2, {"--prompt", "u,v"}},
      {"prompt_off_the_image",
       [&](auto d, auto s) { return Dream(s, "--mask tabletop --prompt 900,900") + o(d); }, 2,
       {"tabletop segmentation", "no_object_cluster"}},
      {"csv_field_not_a_number",
       [&](auto d, auto s) {
         WriteFileAtomic(d / "bad.csv",
                         "scene_id,im_id,obj_id,score,R,t,time\n0,0,1,1,1 0 0 0 1 0 0 0 1,0 0 x,0\n");
         return "eval poses --scene " + s.string() + " --results " + (d / "bad.csv").string();
       },
       2, {"{dir}/bad.csv:2", "'t'", "not a number"}},
      {"csv_too_few_fields",
       [&](auto d, auto s) {
         WriteFileAtomic(d / "short.csv", "scene_id,im_id\n0,0\n");
         return "eval poses --scene " + s.string() + " --results " + (d / "short.csv").string();
       },
       2, {"{dir}/short.csv:2", "expected 7 fields"}},
      {"csv_missing",
       [&](auto d, auto s) {
         return "eval poses --scene " + s.string() + " --results " + (d / "nope.csv").string();
       },
       2, {"{dir}/nope.csv", "not found"}},
      {"ply_garbage",
       [&](auto d, auto s) {
         WriteFileAtomic(d / "garbage.ply", "garbage\n");
         return "eval mesh --pred " + (d / "garbage.ply").string() + " --gt " +
                (s / "models" / "obj_000001.ply").string();
       },
       2, {"{dir}/garbage.ply", "not a PLY file"}},
      {"ply_truncated_header",
       [&](auto d, auto s) {
         fs::copy_file(s / "models" / "obj_000001.ply", d / "trunc.ply");
         Truncate(d / "trunc.ply", 100);
         return "eval mesh --pred " + (d / "trunc.ply").string() + " --gt " +
                (s / "models" / "obj_000001.ply").string();
       },
       2, {"{dir}/trunc.ply", "not a PLY file"}},
      {"ply_face_out_of_range",
       [&](auto d, auto s) {
         WriteFileAtomic(d / "range.ply",
                         "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
                         "y\nproperty float z\nelement face 1\nproperty list uchar int "
                         "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
         return "eval mesh --pred " + (d / "range.ply").string() + " --gt " +
                (s / "models" / "obj_000001.ply").string();
       },
       2, {"{dir}/range.ply", "out of range"}},
      {"obj_face_out_of_range",
       [&](auto d, auto s) {
         WriteFileAtomic(d / "bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n");
         return "eval mesh --pred " + (d / "bad.obj").string() + " --gt " +
                (s / "models" / "obj_000001.ply").string();
       },
       2, {"{dir}/bad.obj:3", "face refers to element 9"}},
      {"synth_mesh_garbage",
       [&](auto d, auto) {
         WriteFileAtomic(d / "garbage.ply", "garbage\n");
         return "synth --mesh " + (d / "garbage.ply").string() + o(d);
       },
       2, {"{dir}/garbage.ply", "not a PLY file"}},
      {"synth_trajectory_unknown", [&](auto d, auto) { return "synth --trajectory spiral" + o(d); }, 2,
       {"trajectory", "'spiral'", "loop16, orbit, handheld"}},
      {"synth_size_negative", [&](auto d, auto) { return "synth --width -5" + o(d); }, 2,
       {"synth", "image size"}},
      {"out_unwritable", [&](auto, auto s) { return Dream(s, "--out /proc/hippo_no/out"); }, 2,
       {"/proc/hippo_no/out", "cannot create the folder"}},
      {"dreamer_config_unknown_key",
       [&](auto d, auto s) {
         WriteFileAtomic(d / "c.json", R"({"prior": {"hul": {}}})");
         return Dream(s, "--dreamer-config " + (d / "c.json").string()) + o(d);
       },
       2, {"{dir}/c.json", "unknown option 'prior.hul'"}},
      {"dreamer_config_malformed",
       [&](auto d, auto s) {
         WriteFileAtomic(d / "c.json", R"({"prior": )");
         return Dream(s, "--dreamer-config " + (d / "c.json").string()) + o(d);
       },
       2, {"{dir}/c.json", "malformed JSON"}},
      {"dreamer_config_wrong_type",
       [&](auto d, auto s) {
         WriteFileAtomic(d / "c.json", R"({"min_points": "many"})");
         return Dream(s, "--dreamer-config " + (d / "c.json").string()) + o(d);
       },
       2, {"{dir}/c.json", "type must be number"}},
      {"external_prior_without_command",
       [&](auto d, auto s) { return "track --quiet --prior external --scene " + s.string() + o(d); }, 2,
       {"--prior-cmd", "needed with --prior external"}},
      {"external_prior_fails",
       [&](auto d, auto s) { return Dream(s, "--prior external --prior-cmd /bin/false") + o(d); }, 3,
       {"prior_failed", "/bin/false"}},
      {"mask_folder_missing",
       [&](auto d, auto s) { return "track --quiet --mask /no/masks --scene " + s.string() + o(d); }, 2,
       {"/no/masks", "mask folder does not exist"}},
      {"object_never_seen",
       [&](auto d, auto s) { return "track --quiet --obj-id 5 --scene " + s.string() + o(d); }, 3,
       {"object_never_seen"}},
      {"viewpoints_zero",
       [&](auto d, auto s) { return "track --quiet --viewpoints 0 --scene " + s.string() + o(d); }, 2,
       {"viewpoints", "got 0"}},
      {"swap_after_negative",
       [&](auto d, auto s) { return "track --quiet --swap-after -3 --scene " + s.string() + o(d); },
       2, {"swap_after_frames must be >= -1"}},
      {"track_only_without_model",
       [&](auto d, auto s) { return "track-only --obj-id 4 --scene " + s.string() + o(d); }, 2,
       {"no model found", "--model"}},
      {"layout_unknown",
       [&](auto d, auto) {
         fs::create_directories(d / "frames" / "rgb");
         return "track --quiet --scene " + (d / "frames").string() + o(d);
       },
       2, {"{dir}/frames", "cam_K.txt", "rgb.txt", "scene_camera.json"}},
      {"cam_k_malformed",
       [&](auto d, auto s) {
         const fs::path fp = d / "fp";
         EXPECT_EQ(test::Hippo("convert --to foundationpose --scene " + s.string() + " --out " + fp.string()).code, 0);
         WriteFileAtomic(fp / "cam_K.txt", "600 0 320\n0 600\n");
         return "track --quiet --scene " + fp.string() + o(d);
       },
       2, {"{dir}/fp/cam_K.txt", "expected 9 numbers"}},
      {"tum_line_malformed",
       [&](auto d, auto) {
         fs::create_directories(d / "tum");
         WriteFileAtomic(d / "tum" / "rgb.txt", "# TUM\n1.0 rgb/1.png\n2.0\n");
         WriteFileAtomic(d / "tum" / "depth.txt", "1.0 depth/1.png\n");
         return "track --quiet --scene " + (d / "tum").string() + o(d);
       },
       2, {"{dir}/tum/rgb.txt", "line 3", "expected 'timestamp file'"}},
      {"camera_file_missing",
       [&](auto d, auto s) { return "track --quiet --camera /no/cam.json --scene " + s.string() + o(d); }, 2,
       {"/no/cam.json"}},
      {"prompt_malformed",
       [&](auto d, auto s) { return "track --quiet --mask first --prompt 3x4 --scene " + s.string() + o(d); }, 2,
       {"--prompt", "3x4"}},
  };
}

std::string Expand(std::string s, const fs::path& dir) {
  return std::regex_replace(s, std::regex("\\{dir\\}"), dir.string());
}

TEST(BadInput, EveryCatalogueRowExitsAsDocumented) {
  const fs::path root = test::TempDir("bad_input");
  std::map<std::string, int> codes;
  for (const Row& row : Catalogue()) {
    const fs::path dir = root / row.id;
    fs::create_directories(dir);
    const std::string args = row.args(dir, GoodScene());
    const test::CliRun r = test::Hippo(args);
    codes[row.id] = r.code;
    EXPECT_EQ(r.code, row.code) << row.id << ": hippo " << args << "\n" << r.out;
    for (const std::string& n : row.needles)
      EXPECT_NE(r.out.find(Expand(n, dir)), std::string::npos)
          << row.id << ": no '" << Expand(n, dir) << "' in\n" << r.out;
    EXPECT_EQ(r.out.find("internal error"), std::string::npos) << row.id << ": " << r.out;
    // Bad input leaves no output folder behind (exit 3 writes its status).
    if (row.code == 2) EXPECT_FALSE(fs::exists(dir / "out")) << row.id;
  }
  EXPECT_GE(codes.size(), 30u);
  // docs/bad-input.md: a row "| id | input | exit | message |" per case.
  const std::string doc = ReadTextFile(fs::path(HIPPO_SOURCE_DIR) / "docs" / "bad-input.md");
  for (const auto& [id, code] : codes) {
    const std::regex line("\\| `" + id + "` \\|[^\\n]*\\| " + std::to_string(code) + " \\|");
    EXPECT_TRUE(std::regex_search(doc, line)) << "docs/bad-input.md lacks the row of " << id
                                              << " with exit " << code;
  }
}

}  // namespace
}  // namespace hippo
