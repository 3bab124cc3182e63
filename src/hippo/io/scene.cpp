#include "hippo/io/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <future>
#include <sstream>

#include "hippo/io/image_io.h"
#include "hippo/util/enum_names.h"
#include "hippo/util/error.h"
#include "hippo/util/files.h"
#include "hippo/util/json_file.h"

namespace hippo {

namespace fs = std::filesystem;

HIPPO_ENUM_NAMES(SceneLayout, "scene layout", {SceneLayout::kBop, "bop"},
                 {SceneLayout::kFoundationPose, "foundationpose"}, {SceneLayout::kTum, "tum"})

namespace {

// TUM RGB-D's documented default ("ROS default") intrinsics, and its depth
// unit: 5000 counts per metre.
constexpr double kTumF = 525.0, kTumCx = 319.5, kTumCy = 239.5, kTumDepthScaleMm = 0.2;

bool IsImageFile(const fs::path& p) {
  const std::string e = p.extension().string();
  return e == ".png" || e == ".jpg" || e == ".jpeg";
}

// Numeric stems (timestamps, frame numbers) in numeric order, then the rest.
bool NameLess(const std::string& a, const std::string& b) {
  const bool da = !a.empty() && std::all_of(a.begin(), a.end(), ::isdigit);
  const bool db = !b.empty() && std::all_of(b.begin(), b.end(), ::isdigit);
  if (da && db && a.size() != b.size()) return a.size() < b.size();
  return a < b;
}

std::vector<fs::path> ImagesIn(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (IsImageFile(it->path()) && IsFile(it->path())) out.push_back(it->path());
  std::sort(out.begin(), out.end(),
            [](const fs::path& a, const fs::path& b) { return NameLess(a.stem().string(), b.stem().string()); });
  return out;
}

// `n` whitespace-separated finite numbers (cam_K.txt, annotated_poses/*.txt).
std::vector<double> ReadNumbers(const fs::path& path, size_t n) {
  std::istringstream in(ReadTextFile(path));
  std::vector<double> v;
  std::string tok;
  while (in >> tok && v.size() <= n) {
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    Require(end && *end == 0 && std::isfinite(x), path.string(), "'" + tok + "' is not a finite number");
    v.push_back(x);
  }
  Require(v.size() == n, path.string(),
          "expected " + std::to_string(n) + " numbers" + (v.size() > n ? ", found more" : ""));
  return v;
}

// A BOP camera.json object: fx, fy, cx, cy, optional depth_scale.
BopCamera ReadCameraFile(const fs::path& path, double default_depth_scale) {
  const nlohmann::json j = ReadJsonFile(path);
  return WithJsonContext(path.string(), [&] {
    Require(j.is_object(), path.string(), "expected an object with fx, fy, cx, cy");
    BopCamera c;
    const double fx = j.at("fx").get<double>(), fy = j.at("fy").get<double>();
    const double cx = j.at("cx").get<double>(), cy = j.at("cy").get<double>();
    for (double v : {fx, fy, cx, cy}) Require(std::isfinite(v), path.string(), "non-finite intrinsics");
    Require(fx > 0 && fy > 0, path.string(), "fx and fy must be > 0");
    c.K << fx, 0, cx, 0, fy, cy, 0, 0, 1;
    c.depth_scale = j.value("depth_scale", default_depth_scale);
    Require(std::isfinite(c.depth_scale) && c.depth_scale > 0, path.string(), "depth_scale must be > 0");
    return c;
  });
}

struct Stamped {
  double t;
  std::string stamp;
  fs::path file;
};

// A TUM list file: "# comment" lines, then "timestamp path" per line.
std::vector<Stamped> ReadTumList(const fs::path& dir, const char* name) {
  const fs::path path = dir / name;
  std::istringstream in(ReadTextFile(path));
  std::vector<Stamped> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ls(line);
    Stamped s;
    std::string file;
    ls >> s.stamp >> file;
    char* end = nullptr;
    s.t = std::strtod(s.stamp.c_str(), &end);
    Require(!s.stamp.empty() && end && *end == 0 && std::isfinite(s.t) && !file.empty(), path.string(),
            "line " + std::to_string(n) + ": expected 'timestamp file'");
    Require(fs::path(file).is_relative() && file.find("..") == std::string::npos, path.string(),
            "line " + std::to_string(n) + ": the file must be a path inside the sequence folder");
    s.file = dir / file;
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

void SceneOptions::Check() const {
  Require(std::isfinite(tum_max_dt_s) && tum_max_dt_s > 0 && tum_max_dt_s <= 1, "scene",
          "tum_max_dt_s must be in (0, 1] s");
}

std::string LayoutRequirements() {
  return "BOP needs scene_camera.json with rgb/ and depth/ (or a dataset root with test/<scene_id>/); "
         "FoundationPose/BundleSDF needs rgb/, depth/ (uint16 PNG, mm) and cam_K.txt (3x3), masks/ "
         "optional; TUM RGB-D needs rgb.txt and depth.txt (intrinsics: --camera FILE.json, default "
         "fx=fy=525 cx=319.5 cy=239.5)";
}

SceneLayout DetectLayout(const fs::path& dir) {
  Require(fs::is_directory(dir), dir.string(), "scene folder not found");
  if (IsFile(dir / "scene_camera.json")) return SceneLayout::kBop;
  if (IsFile(dir / "cam_K.txt") && fs::is_directory(dir / "rgb") && fs::is_directory(dir / "depth"))
    return SceneLayout::kFoundationPose;
  if (IsFile(dir / "rgb.txt") && IsFile(dir / "depth.txt")) return SceneLayout::kTum;
  throw InputError(dir.string() + ": not a scene folder of any layout hippo reads: " +
                   (dir / "scene_camera.json").string() + " not found (BOP), nor cam_K.txt with rgb/ and "
                   "depth/ (FoundationPose), nor rgb.txt and depth.txt (TUM). " + LayoutRequirements());
}

Scene Scene::Open(const fs::path& dir, const SceneOptions& options) {
  options.Check();
  Scene s;
  s.options_ = options;
  s.dir_ = dir;
  s.layout_ = DetectLayout(dir);
  const std::string name = fs::weakly_canonical(dir).filename().string();
  try {
    s.scene_id_ = std::stoi(name);
  } catch (const std::exception&) {
    s.scene_id_ = 0;  // a folder not named by its id (e.g. ycbv_real) is scene 0
  }
  if (s.layout_ == SceneLayout::kBop) {
    if (IsFile(dir / "scene_gt.json")) s.gt_ = ReadSceneGt(dir / "scene_gt.json");
    if (IsFile(dir / "scene_gt_info.json")) s.gt_info_ = ReadSceneGtInfo(dir / "scene_gt_info.json");
  } else if (s.layout_ == SceneLayout::kFoundationPose) {
    const std::vector<double> K = ReadNumbers(dir / "cam_K.txt", 9);
    for (int i = 0; i < 9; ++i) s.camera_.K(i / 3, i % 3) = K[i];
    s.camera_.depth_scale = 1.0;
  } else {
    s.camera_.K << kTumF, 0, kTumCx, 0, kTumF, kTumCy, 0, 0, 1;
    s.camera_.depth_scale = kTumDepthScaleMm;
  }
  // Read once: every frame listed now or later takes it (BOP's own per frame otherwise).
  if (!options.camera_file.empty()) s.camera_ = ReadCameraFile(options.camera_file, s.camera_.depth_scale);
  s.Refresh();
  return s;
}

std::vector<int> Scene::Refresh() {
  const std::vector<int> before = ImageIds();
  if (layout_ == SceneLayout::kBop) {
    // The driver rewrites scene_camera.json; a torn copy keeps the last list.
    try {
      for (const auto& [id, cam] : ReadSceneCamera(dir_ / "scene_camera.json"))
        if (!cameras_.count(id)) cameras_[id] = options_.camera_file.empty() ? cam : camera_;
    } catch (const InputError&) {
      if (before.empty()) throw;
    }
  } else if (layout_ == SceneLayout::kFoundationPose) {
    ListFoundationPose();
  } else {
    ListTum();
  }
  std::vector<int> fresh;
  for (int id : ImageIds())
    if (!std::binary_search(before.begin(), before.end(), id)) fresh.push_back(id);
  return fresh;
}

void Scene::AddFrame(FrameFiles f) {
  if (id_of_name_.count(f.name)) return;
  const int id = int(files_.size());
  id_of_name_[f.name] = id;
  cameras_[id] = camera_;
  files_[id] = std::move(f);
}

void Scene::ListFoundationPose() {
  for (const fs::path& rgb : ImagesIn(dir_ / "rgb")) {
    const std::string name = rgb.stem().string();
    if (id_of_name_.count(name)) continue;
    FrameFiles f;
    f.name = name;
    f.rgb = rgb;
    f.depth = dir_ / "depth" / (name + ".png");
    // A missing depth is the load's error (frame_unreadable, or retried when following).
    f.mask = dir_ / "masks" / (name + ".png");
    const int id = int(files_.size());
    const fs::path pose = dir_ / "annotated_poses" / (name + ".txt");
    AddFrame(f);
    if (IsFile(pose)) {
      const std::vector<double> v = ReadNumbers(pose, 16);
      BopGt g;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) g.cam_from_model.linear()(r, c) = v[4 * r + c];
        g.cam_from_model.translation()[r] = v[4 * r + 3];
      }
      gt_[id] = {g};
    }
  }
}

void Scene::ListTum() {
  const std::vector<Stamped> rgb = ReadTumList(dir_, "rgb.txt");
  std::vector<Stamped> depth = ReadTumList(dir_, "depth.txt");
  std::sort(depth.begin(), depth.end(), [](const Stamped& a, const Stamped& b) { return a.t < b.t; });
  // TUM's associate.py: candidate pairs within the tolerance, taken greedily
  // by time gap, each file used once.
  struct Pair {
    double dt;
    size_t r, d;
  };
  std::vector<Pair> pairs;
  const double tol = options_.tum_max_dt_s;
  for (size_t r = 0; r < rgb.size(); ++r) {
    auto it = std::lower_bound(depth.begin(), depth.end(), rgb[r].t - tol,
                               [](const Stamped& s, double t) { return s.t < t; });
    for (; it != depth.end() && it->t <= rgb[r].t + tol; ++it)
      pairs.push_back({std::abs(it->t - rgb[r].t), r, size_t(it - depth.begin())});
  }
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.dt < b.dt; });
  std::vector<long> depth_of(rgb.size(), -1);
  std::vector<bool> used(depth.size(), false);
  for (const Pair& p : pairs)
    if (depth_of[p.r] < 0 && !used[p.d]) depth_of[p.r] = long(p.d), used[p.d] = true;
  std::vector<size_t> order(rgb.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return rgb[a].t < rgb[b].t; });
  for (size_t r : order) {
    if (depth_of[r] < 0 || id_of_name_.count(rgb[r].stamp)) continue;
    FrameFiles f;
    f.name = rgb[r].stamp;
    f.rgb = rgb[r].file;
    f.depth = depth[size_t(depth_of[r])].file;
    AddFrame(f);
  }
}

std::vector<int> Scene::ImageIds() const {
  std::vector<int> ids;
  for (const auto& [id, cam] : cameras_) ids.push_back(id);
  return ids;
}

Scene::FrameFiles Scene::Files(int im_id) const {
  if (layout_ != SceneLayout::kBop) {
    auto it = files_.find(im_id);
    Require(it != files_.end(), dir_.string(), "no image " + std::to_string(im_id));
    return it->second;
  }
  FrameFiles f;
  f.name = BopImageName(im_id, "");
  f.rgb = dir_ / "rgb" / BopImageName(im_id, ".png");
  if (!IsFile(f.rgb)) f.rgb = dir_ / "rgb" / BopImageName(im_id, ".jpg");
  f.depth = dir_ / "depth" / BopImageName(im_id, ".png");
  return f;
}

std::string Scene::FrameName(int im_id) const { return Files(im_id).name; }

RgbdFrame Scene::LoadFrame(int im_id) const {
  auto cam = cameras_.find(im_id);
  const fs::path camera_file = layout_ == SceneLayout::kBop               ? dir_ / "scene_camera.json"
                               : !options_.camera_file.empty()            ? fs::path(options_.camera_file)
                               : layout_ == SceneLayout::kFoundationPose ? dir_ / "cam_K.txt"
                                                                          : fs::path("TUM default intrinsics");
  Require(cam != cameras_.end(), camera_file.string(), "no entry for image " + std::to_string(im_id));
  const FrameFiles files = Files(im_id);
  RgbdFrame f;
  f.im_id = im_id;
  // Colour and depth decode side by side: decoding is most of a frame's
  // latency behind a live camera (issue 21: ~9 of 17 ms each at 640×480).
  std::future<Image<uint16_t>> depth =
      std::async(std::launch::async, [&files] { return ReadPng16(files.depth); });
  std::exception_ptr color_error;
  try {
    f.color = ReadColorImage(files.rgb);
  } catch (...) {
    color_error = std::current_exception();
  }
  Image<uint16_t> raw;
  std::exception_ptr depth_error;
  try {
    raw = depth.get();
  } catch (...) {
    depth_error = std::current_exception();
  }
  if (color_error) std::rethrow_exception(color_error);  // the order of a serial read
  if (depth_error) std::rethrow_exception(depth_error);
  Require(raw.SameSize(f.color.width, f.color.height), files.depth.string(),
          "depth is " + std::to_string(raw.width) + "x" + std::to_string(raw.height) +
              " but the colour image " + files.rgb.string() + " is " + std::to_string(f.color.width) +
              "x" + std::to_string(f.color.height));
  f.camera = Intrinsics::FromK(cam->second.K, raw.width, raw.height);
  try {
    f.camera.Check();
  } catch (const InputError& e) {  // name the file the intrinsics came from
    throw InputError(camera_file.string() + " [" + std::to_string(im_id) + "]: " + e.what());
  }
  f.depth = DepthFromRaw(raw, cam->second.depth_scale);
  return f;
}

MaskImage Scene::LoadMask(int im_id, int gt_index, bool visible) const {
  Require(layout_ == SceneLayout::kBop, dir_.string(), "GT instance masks exist in BOP scenes only");
  return ReadMaskImage(dir_ / (visible ? "mask_visib" : "mask") / BopMaskName(im_id, gt_index));
}

fs::path Scene::MaskPath(int im_id, int obj_id) const {
  if (layout_ == SceneLayout::kBop) {
    const auto k = GtIndex(im_id, obj_id);
    return k ? dir_ / "mask_visib" / BopMaskName(im_id, *k) : fs::path();
  }
  auto it = files_.find(im_id);
  return it == files_.end() ? fs::path() : it->second.mask;
}

std::optional<MaskImage> Scene::ObjectMask(int im_id, int obj_id) const {
  const fs::path p = MaskPath(im_id, obj_id);
  if (p.empty()) return std::nullopt;
  // BOP lists the instance, so its mask must be there; the other layouts
  // often hold the first frame's only.
  if (layout_ != SceneLayout::kBop && !IsFile(p)) return std::nullopt;
  return ReadMaskImage(p);
}

std::optional<int> Scene::GtIndex(int im_id, int obj_id) const {
  auto it = gt_.find(im_id);
  if (it == gt_.end()) return std::nullopt;
  if (layout_ != SceneLayout::kBop) return it->second.empty() ? std::nullopt : std::optional<int>(0);
  for (size_t i = 0; i < it->second.size(); ++i)
    if (it->second[i].obj_id == obj_id) return int(i);
  return std::nullopt;
}

std::vector<std::pair<int, int>> Scene::FramesShowing(int obj_id) const {
  std::vector<std::pair<int, int>> out;
  for (int im : ImageIds())
    if (auto k = GtIndex(im, obj_id)) out.emplace_back(im, *k);
  Require(!out.empty(), dir_.string(), "object " + std::to_string(obj_id) + " is in no GT frame");
  return out;
}

std::optional<fs::path> Scene::FindModel(int obj_id) const {
  if (layout_ == SceneLayout::kFoundationPose) {
    std::vector<fs::path> objs;
    std::error_code ec;
    for (fs::directory_iterator it(dir_ / "mesh", ec), end; !ec && it != end; it.increment(ec))
      if (it->path().extension() == ".obj" || it->path().extension() == ".ply") objs.push_back(it->path());
    std::sort(objs.begin(), objs.end());
    if (!objs.empty()) return objs.front();
    return std::nullopt;
  }
  if (layout_ == SceneLayout::kTum) return std::nullopt;
  for (const fs::path& base : {dir_ / "models", dir_.parent_path() / "models",
                               dir_.parent_path().parent_path() / "models"}) {
    const fs::path p = base / BopModelName(obj_id);
    if (IsFile(p)) return p;
  }
  return std::nullopt;
}

std::vector<fs::path> FindScenes(const fs::path& path) {
  Require(fs::is_directory(path), path.string(), "folder not found");
  try {
    DetectLayout(path);
    return {path};
  } catch (const InputError&) {
  }
  std::vector<fs::path> scenes;
  for (const fs::path& base : {path / "test", path}) {
    if (!fs::is_directory(base)) continue;
    for (const auto& e : fs::directory_iterator(base))
      if (e.is_directory() && IsFile(e.path() / "scene_camera.json")) scenes.push_back(e.path());
    if (!scenes.empty()) break;
  }
  std::sort(scenes.begin(), scenes.end());
  Require(!scenes.empty(), path.string(),
          "no scene here (a BOP dataset root holds test/<scene_id>/scene_camera.json). " +
              LayoutRequirements());
  return scenes;
}

}  // namespace hippo
