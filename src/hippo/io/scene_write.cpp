// WriteSceneAs: one sequence written in another layout (tests that every
// layout tracks alike; users moving data to FoundationPose or TUM tools).
#include <cmath>
#include <cstdio>

#include "hippo/io/image_io.h"
#include "hippo/io/scene.h"
#include "hippo/util/error.h"
#include "hippo/util/files.h"
#include "hippo/util/json_file.h"

namespace hippo {

namespace fs = std::filesystem;

namespace {

// Counts in the target unit; exact when the ratio of units is whole.
Image<uint16_t> Rescaled(const Image<uint16_t>& raw, double from_mm, double to_mm, const fs::path& where) {
  Image<uint16_t> out = raw;
  const double ratio = from_mm / to_mm;
  for (uint16_t& v : out.data) {
    const double c = std::round(v * ratio);
    Require(c <= 65535, where.string(), "depth does not fit 16 bits in the target unit");
    v = uint16_t(c);
  }
  return out;
}

// Rows of full-precision numbers (cam_K.txt, annotated_poses/*.txt).
std::string MatrixText(const Eigen::MatrixXd& m) {
  std::string s;
  char buf[32];
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) {
      std::snprintf(buf, sizeof buf, "%.17g%s", m(r, c), c + 1 < m.cols() ? " " : "\n");
      s += buf;
    }
  }
  return s;
}

}  // namespace

void WriteSceneAs(const Scene& scene, const std::vector<int>& im_ids, int obj_id, SceneLayout layout,
                  const fs::path& dir, const fs::path& mask_dir) {
  Require(!im_ids.empty(), dir.string(), "no frames to write");
  for (const char* sub : {"rgb", "depth"}) fs::create_directories(dir / sub);
  const double to_mm = layout == SceneLayout::kTum ? 0.2 : layout == SceneLayout::kFoundationPose ? 1.0
                                                                                                  : scene.cameras().at(im_ids[0]).depth_scale;
  FrameMap cameras;
  GtMap gt;
  std::string rgb_list = "# color images\n# timestamp filename\n", depth_list = "# depth maps\n# timestamp filename\n";
  Eigen::Matrix3d K0 = scene.cameras().at(im_ids[0]).K;
  for (size_t n = 0; n < im_ids.size(); ++n) {
    const int im = im_ids[n];
    const BopCamera& cam = scene.cameras().at(im);
    Require(layout == SceneLayout::kBop || cam.K.isApprox(K0, 0), dir.string(),
            "the target layout holds one camera for all frames; image " + std::to_string(im) + " differs");
    char stamp[32];
    std::snprintf(stamp, sizeof stamp, "%.6f", 1.0 + double(n) / 30.0);  // a 30 Hz camera
    const std::string name = layout == SceneLayout::kBop ? BopImageName(im, "")
                             : layout == SceneLayout::kTum ? std::string(stamp)
                                                           : BopImageName(int(n), "");
    const fs::path rgb_src = scene.ColorFile(im);
    const std::string rgb_name = name + rgb_src.extension().string();
    fs::copy_file(rgb_src, dir / "rgb" / rgb_name, fs::copy_options::overwrite_existing);
    const fs::path depth_src = scene.DepthFile(im);
    WritePng16(dir / "depth" / (name + ".png"), Rescaled(ReadPng16(depth_src), cam.depth_scale, to_mm, depth_src));
    rgb_list += std::string(stamp) + " rgb/" + rgb_name + "\n";
    depth_list += std::string(stamp) + " depth/" + name + ".png\n";
    const std::optional<MaskImage> mask = scene.ObjectMask(im, obj_id);
    const auto k = scene.GtIndex(im, obj_id);
    if (layout == SceneLayout::kBop) {
      cameras[im] = {cam.K, to_mm};
      if (k) {
        gt[im] = {{obj_id, scene.gt().at(im)[size_t(*k)].cam_from_model}};
        if (mask) {
          fs::create_directories(dir / "mask_visib");
          WritePng(dir / "mask_visib" / BopMaskName(im, 0), *mask);
        }
      }
    } else if (layout == SceneLayout::kFoundationPose) {
      if (mask) {
        fs::create_directories(dir / "masks");
        WritePng(dir / "masks" / (name + ".png"), *mask);
      }
      if (k) {
        fs::create_directories(dir / "annotated_poses");
        WriteFileAtomic(dir / "annotated_poses" / (name + ".txt"),
                        MatrixText(scene.gt().at(im)[size_t(*k)].cam_from_model.matrix()));
      }
    }
    if (mask && !mask_dir.empty()) {
      fs::create_directories(mask_dir);
      WritePng(mask_dir / BopImageName(layout == SceneLayout::kBop ? im : int(n)), *mask);
    }
  }
  if (layout == SceneLayout::kBop) {
    WriteSceneCamera(dir / "scene_camera.json", cameras);
    if (!gt.empty()) WriteSceneGt(dir / "scene_gt.json", gt);
  } else if (layout == SceneLayout::kFoundationPose) {
    WriteFileAtomic(dir / "cam_K.txt", MatrixText(K0));
  } else {
    WriteFileAtomic(dir / "rgb.txt", rgb_list);
    WriteFileAtomic(dir / "depth.txt", depth_list);
    // Not part of TUM: the intrinsics for --camera (TUM's own default is 525/319.5).
    WriteJsonFile(dir / "camera.json",
                  {{"fx", K0(0, 0)}, {"fy", K0(1, 1)}, {"cx", K0(0, 2)}, {"cy", K0(1, 2)}, {"depth_scale", 0.2}});
  }
}

}  // namespace hippo
