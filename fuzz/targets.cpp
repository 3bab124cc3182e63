#include "targets.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "hippo/dreamer/external_prior.h"
#include "hippo/io/bop.h"
#include "hippo/io/image_io.h"
#include "hippo/io/mesh_io.h"
#include "hippo/io/results_csv.h"
#include "hippo/util/error.h"

namespace hippo::fuzz {
namespace fs = std::filesystem;
namespace {

// One folder per process, in RAM where there is one: a fuzzer runs thousands
// of inputs a second and each one is a file.
const fs::path& Scratch() {
  static const fs::path dir = [] {
    const fs::path base = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    fs::path d = base / ("hippo_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d / "output");
    // A real 2x2 texture, so that a PLY's `comment TextureFile texture.png` and
    // an MTL's `map_Kd texture.png` reach the texture code.
    Image<uint8_t> tex(2, 2, 3);
    for (size_t i = 0; i < tex.data.size(); ++i) tex.data[i] = uint8_t(60 * i);
    WritePng(d / "texture.png", tex);
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(Scratch(), ec);
    });
    return d;
  }();
  return dir;
}

void Write(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

// The parts of `data` between separators (at most `n`; the last takes the rest).
std::vector<std::string> Split(const uint8_t* data, size_t size, const std::string& sep, size_t n) {
  const std::string all(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> parts;
  size_t begin = 0;
  while (parts.size() + 1 < n) {
    const size_t at = all.find(sep, begin);
    if (at == std::string::npos) break;
    parts.push_back(all.substr(begin, at - begin));
    begin = at + sep.size();
  }
  parts.push_back(all.substr(begin));
  parts.resize(n);
  return parts;
}

Outcome outcome;

// InputError is the documented answer to a bad file; anything else escapes.
template <typename F>
void Expect(F&& parse) {
  try {
    parse();
    ++outcome.accepted;
  } catch (const InputError&) {
    ++outcome.rejected;
  }
}

}  // namespace

int Ply(const uint8_t* data, size_t size) {
  const fs::path path = Scratch() / "in.ply";
  Write(path, std::string(reinterpret_cast<const char*>(data), size));
  Expect([&] {
    const Mesh mesh = ReadMesh(path);
    if (HasTexture(mesh)) BakeVertexColors(mesh);
  });
  Expect([&] { ReadPointCloud(path); });
  return 0;
}

int Obj(const uint8_t* data, size_t size) {
  const auto parts = Split(data, size, "\n@@MTL@@\n", 2);
  Write(Scratch() / "in.obj", parts[0]);
  Write(Scratch() / "m.mtl", parts[1]);
  Expect([&] {
    const Mesh mesh = ReadMesh(Scratch() / "in.obj");
    if (HasTexture(mesh)) BakeVertexColors(mesh);
  });
  return 0;
}

int BopJson(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const fs::path path = Scratch() / "in.json";
  Write(path, std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  Expect([&] {
    switch (data[0] % 4) {
      case 0:
        ReadSceneCamera(path);
        break;
      case 1:
        ReadSceneGt(path);
        break;
      case 2:
        ReadSceneGtInfo(path);
        break;
      default:
        ReadModelsInfo(path);
        break;
    }
  });
  return 0;
}

int ResultsCsv(const uint8_t* data, size_t size) {
  const fs::path path = Scratch() / "in.csv";
  Write(path, std::string(reinterpret_cast<const char*>(data), size));
  Expect([&] { ReadResultsCsv(path); });
  return 0;
}

int ImageFile(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const fs::path path = Scratch() / "in.png";  // stb_image decides by content, not name
  Write(path, std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  Expect([&] {
    switch (data[0] % 3) {
      case 0:
        ReadColorImage(path);
        break;
      case 1:
        ReadPng16(path);
        break;
      default:
        ReadMaskImage(path);
        break;
    }
  });
  return 0;
}

int PriorOutput(const uint8_t* data, size_t size) {
  const auto parts = Split(data, size, "\n@@FILE@@\n", 3);
  const fs::path out = Scratch() / "output";
  Write(out / "prior.ply", parts[0]);
  Write(out / "first_view.ply", parts[1]);
  std::error_code ec;
  if (parts[2].empty())
    fs::remove(out / "meta.json", ec);  // meta.json is optional
  else
    Write(out / "meta.json", parts[2]);
  ExternalPriorOptions options;
  options.command = {"unused"};
  Expect([&] { ReadExternalPriorOutput(out, options); });
  return 0;
}

Outcome TakeOutcome() {
  const Outcome o = outcome;
  outcome = {};
  return o;
}

const std::vector<NamedTarget>& AllTargets() {
  static const std::vector<NamedTarget> all = {
      {"ply", Ply},          {"obj", Obj},
      {"bop_json", BopJson}, {"results_csv", ResultsCsv},
      {"image", ImageFile},  {"prior_output", PriorOutput}};
  return all;
}

}  // namespace hippo::fuzz
