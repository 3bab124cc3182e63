#include "hippo/testing/tsdf_baseline.h"

#include <open3d/camera/PinholeCameraIntrinsic.h>
#include <open3d/geometry/Image.h>
#include <open3d/geometry/RGBDImage.h>
#include <open3d/pipelines/integration/ScalableTSDFVolume.h>

#include "hippo/util/error.h"

namespace hippo {

Mesh FuseViewsTsdf(const std::vector<RgbdFrame>& frames, const std::vector<MaskImage>& masks,
                   const std::vector<Eigen::Isometry3d>& cam_from_obj, double voxel_m) {
  Require(frames.size() == masks.size() && frames.size() == cam_from_obj.size(), "tsdf baseline",
          "one mask and one pose per frame needed");
  Require(voxel_m > 0, "tsdf baseline", "voxel must be > 0");
  using open3d::pipelines::integration::ScalableTSDFVolume;
  using open3d::pipelines::integration::TSDFVolumeColorType;
  ScalableTSDFVolume volume(voxel_m, 4 * voxel_m, TSDFVolumeColorType::RGB8);
  for (size_t k = 0; k < frames.size(); ++k) {
    const RgbdFrame& f = frames[k];
    const int w = f.camera.width, h = f.camera.height;
    Require(masks[k].SameSize(w, h), "tsdf baseline", "mask size differs from the frame");
    open3d::geometry::Image color, depth;
    color.Prepare(w, h, 3, 1);
    depth.Prepare(w, h, 1, 4);
    std::copy(f.color.data.begin(), f.color.data.end(), color.data_.begin());
    auto* d = reinterpret_cast<float*>(depth.data_.data());
    for (size_t i = 0; i < f.depth.data.size(); ++i) d[i] = masks[k].data[i] ? f.depth.data[i] : 0.f;
    const auto rgbd = open3d::geometry::RGBDImage::CreateFromColorAndDepth(color, depth, 1.0, 10.0, false);
    const open3d::camera::PinholeCameraIntrinsic K(w, h, f.camera.fx, f.camera.fy, f.camera.cx, f.camera.cy);
    volume.Integrate(*rgbd, K, cam_from_obj[k].matrix());
  }
  return *volume.ExtractTriangleMesh();
}

}  // namespace hippo
