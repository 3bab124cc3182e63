#pragma once
// One RGB-D sequence on disk, in any of the layouts users hold their data in
// (issue 21). `Scene::Open` detects which:
//  - BOP: scene_camera.json, rgb/ depth/ mask_visib/, scene_gt.json (bop.h);
//  - FoundationPose / BundleSDF / YCBInEOAT demo: rgb/*.png, depth/*.png
//    (uint16, mm), cam_K.txt (3×3), masks/*.png (often the first frame only),
//    optional annotated_poses/*.txt (4×4 cam_from_obj, metres) and mesh/*.obj;
//  - TUM RGB-D: rgb.txt and depth.txt ("timestamp file" lines), associated by
//    nearest timestamp, depth in 1/5000 m, intrinsics from a camera file or
//    the TUM documentation's default (fx = fy = 525, cx = 319.5, cy = 239.5).
// Images get ids 0, 1, 2, ... in time order except in BOP, whose ids are
// its own; FrameName() gives the file's own name back.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hippo/io/bop.h"
#include "hippo/types/frame.h"

namespace hippo {

enum class SceneLayout { kBop, kFoundationPose, kTum };
const char* ToString(SceneLayout layout);
SceneLayout SceneLayoutFromString(const std::string& name);

struct SceneOptions {
  // A JSON file of intrinsics, BOP camera.json keys: fx, fy, cx, cy and
  // optionally depth_scale [mm per depth count]. Needed for TUM sequences
  // not taken with the default camera; overrides cam_K.txt when given.
  std::string camera_file;
  // TUM: the largest rgb-to-depth timestamp gap that still pairs them [s]
  // (0.02: TUM's associate.py default; its cameras run at 30 Hz).
  double tum_max_dt_s = 0.02;
  void Check() const;
};

// What each layout needs, for the error on a folder that matches none.
std::string LayoutRequirements();

// The layout of `dir`; throws InputError naming the folder and listing what
// each layout needs when it holds none of them.
SceneLayout DetectLayout(const std::filesystem::path& dir);

class Scene {
 public:
  static Scene Open(const std::filesystem::path& dir, const SceneOptions& options = {});

  SceneLayout layout() const { return layout_; }
  const std::filesystem::path& dir() const { return dir_; }
  int scene_id() const { return scene_id_; }
  std::vector<int> ImageIds() const;
  const FrameMap& cameras() const { return cameras_; }
  const GtMap& gt() const { return gt_; }
  const GtInfoMap& gt_info() const { return gt_info_; }
  // The image's own name: "000012" (BOP), "1581120424100262102" (a
  // FoundationPose file stem), "1305031102.175304" (TUM rgb timestamp).
  std::string FrameName(int im_id) const;
  // The files LoadFrame reads.
  std::filesystem::path ColorFile(int im_id) const { return Files(im_id).rgb; }
  std::filesystem::path DepthFile(int im_id) const { return Files(im_id).depth; }

  // Colour and depth (metres); checks that sizes agree.
  RgbdFrame LoadFrame(int im_id) const;
  // BOP: mask_visib/ (visible = true) or mask/ of GT instance `gt_index`.
  MaskImage LoadMask(int im_id, int gt_index, bool visible = true) const;
  // The layout's own mask of the object in this image: BOP's mask_visib of
  // obj_id's GT instance; the FoundationPose layout's masks/<name>.png (one
  // object per sequence, so any obj_id). nullopt when there is none (TUM:
  // never).
  std::optional<MaskImage> ObjectMask(int im_id, int obj_id) const;
  // Index of obj_id in gt()[im_id], or nullopt when absent. Single-object
  // layouts (FoundationPose) answer for any obj_id.
  std::optional<int> GtIndex(int im_id, int obj_id) const;
  // (im_id, GT index) of every image whose GT lists obj_id, in image order;
  // throws InputError naming the scene when there is none.
  std::vector<std::pair<int, int>> FramesShowing(int obj_id) const;
  // BOP: models/obj_XXXXXX.ply beside the scene or in the dataset root above
  // it; FoundationPose: the first mesh/*.obj.
  std::optional<std::filesystem::path> FindModel(int obj_id) const;

  // Lists the folder again (a camera driver adding frames) and returns the
  // ids of the frames that are new since the last listing, in order. A frame
  // is listed once its colour and depth files both exist; they may still be
  // being written (LoadFrame then throws InputError; retry later).
  std::vector<int> Refresh();

 private:
  struct FrameFiles {
    std::filesystem::path rgb, depth, mask;  // mask: empty when the layout has none
    std::string name;
  };
  std::filesystem::path MaskPath(int im_id, int obj_id) const;
  FrameFiles Files(int im_id) const;
  void ListFoundationPose();
  void ListTum();
  void AddFrame(FrameFiles files);

  SceneLayout layout_ = SceneLayout::kBop;
  SceneOptions options_;
  std::filesystem::path dir_;
  int scene_id_ = 0;
  BopCamera camera_;  // FoundationPose and TUM: every frame's; BOP: the --camera file's, when given
  FrameMap cameras_;
  GtMap gt_;
  GtInfoMap gt_info_;
  std::map<int, FrameFiles> files_;  // FoundationPose and TUM
  std::map<std::string, int> id_of_name_;
};

// A scene folder of any layout itself, or a BOP dataset root holding
// test/<scene_id>/ (or <split>/<scene_id>/) scene folders. Throws when none
// is found.
std::vector<std::filesystem::path> FindScenes(const std::filesystem::path& path);

// Writes `scene` (the frames of `im_ids`, and the object's masks when the
// layout can hold them) as a new scene in `layout` under `dir` (created):
// depth is converted exactly when the source's depth unit is a whole
// multiple of the target's (BOP at 1 mm → all three). TUM has no masks:
// `mask_dir` (when given) receives <im_id:06d>.png for `hippo track --mask`.
void WriteSceneAs(const Scene& scene, const std::vector<int>& im_ids, int obj_id, SceneLayout layout,
                  const std::filesystem::path& dir, const std::filesystem::path& mask_dir = {});

}  // namespace hippo
