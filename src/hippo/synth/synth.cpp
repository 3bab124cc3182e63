#include "hippo/synth/synth.h"

#include <Eigen/Eigenvalues>

#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "hippo/geometry/cloud_ops.h"
#include "hippo/io/bop.h"
#include "hippo/io/image_io.h"
#include "hippo/io/mesh_io.h"
#include "hippo/synth/procedural.h"
#include "hippo/util/error.h"
#include "hippo/util/files.h"

namespace hippo {

void OccluderOptions::Check() const {
  Require(start_frame >= -1, "synth occluder", "start_frame must be >= -1 (-1: none)");
  Require(frames >= 2, "synth occluder", "frames must be >= 2");
  Require(depth_ratio > 0.05 && depth_ratio < 0.95, "synth occluder", "depth_ratio must be in (0.05, 0.95)");
  Require(size_ratio > 1 && size_ratio < 100, "synth occluder", "size_ratio must be in (1, 100)");
}

bool OccluderOptions::OffsetAt(int k, double* offset_radii) const {
  if (!enabled() || k < start_frame || k >= start_frame + frames) return false;
  // From just left of the object (the board's right edge touching its
  // silhouette) to just right of it: +-(size_ratio + 1) radii.
  const double t = double(k - start_frame) / (frames - 1);
  *offset_radii = (2 * t - 1) * (size_ratio + 1);
  return true;
}

void SynthOptions::Check() const {
  trajectory.Check();
  occluder.Check();
  Require(width >= 0 && height >= 0 && width <= 8192 && height <= 8192, "synth",
          "image size must be in [0, 8192]");
  Require(std::isfinite(focal_px) && focal_px >= 0, "synth", "focal_px must be >= 0");
  Require(table_size_m > 0, "synth", "table_size_m must be > 0");
  Require(up_axis == "x" || up_axis == "y" || up_axis == "z" || up_axis == "-x" ||
              up_axis == "-y" || up_axis == "-z",
          "synth", "up_axis must be one of x y z -x -y -z");
  Require(pose == "upright" || pose == "side", "synth", "pose must be upright or side");
  Require(obj_id > 0, "synth", "obj_id must be > 0");
  Require(depth_scale > 0, "synth", "depth_scale must be > 0");
  Require(threads >= 1 && threads <= 64, "synth", "threads must be in [1, 64]");
  depth_noise.Check();
  color_noise.Check();
  shade.Check();
}

double BoundingRadius(const Mesh& mesh) {
  const Eigen::Vector3d c = 0.5 * (mesh.GetMinBound() + mesh.GetMaxBound());
  double r = 0;
  for (const auto& v : mesh.vertices_) r = std::max(r, (v - c).norm());
  return r;
}

namespace {

Eigen::Matrix3d UpRotation(const std::string& up) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  if (up == "y") return AngleAxisd(M_PI / 2, Vector3d::UnitX()).toRotationMatrix();
  if (up == "-y") return AngleAxisd(-M_PI / 2, Vector3d::UnitX()).toRotationMatrix();
  if (up == "x") return AngleAxisd(-M_PI / 2, Vector3d::UnitY()).toRotationMatrix();
  if (up == "-x") return AngleAxisd(M_PI / 2, Vector3d::UnitY()).toRotationMatrix();
  if (up == "-z") return AngleAxisd(M_PI, Vector3d::UnitX()).toRotationMatrix();
  return Eigen::Matrix3d::Identity();
}

std::array<int, 4> BoundingBox(const MaskImage& m, int* count) {
  int x0 = m.width, y0 = m.height, x1 = -1, y1 = -1;
  *count = 0;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      if (m.at(x, y)) {
        ++*count;
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
  if (x1 < 0) return {-1, -1, -1, -1};
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

ModelInfo ComputeModelInfo(const Mesh& m) {
  ModelInfo info;
  info.min = m.GetMinBound();
  info.size = m.GetMaxBound() - info.min;
  // Diameter = largest vertex distance; it is attained on the convex hull.
  // A flat mesh (a card, one triangle) has no 3-D hull (qhull refuses it):
  // then the 2-D hull in its plane, which holds the same extremes.
  std::vector<Eigen::Vector3d> pts;
  try {
    pts = std::get<0>(m.ComputeConvexHull())->vertices_;
  } catch (const std::exception&) {
    const Eigen::Vector3d c = m.GetCenter();
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& v : m.vertices_) cov += (v - c) * (v - c).transpose();
    const Eigen::Matrix3d axes = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors();
    std::vector<Eigen::Vector2d> flat;
    for (const auto& v : m.vertices_) flat.emplace_back((v - c).dot(axes.col(2)), (v - c).dot(axes.col(1)));
    for (const auto& q : ConvexHull2(flat)) pts.push_back(c + q.x() * axes.col(2) + q.y() * axes.col(1));
  }
  double d2 = 0;
  for (size_t i = 0; i < pts.size(); ++i)
    for (size_t j = i + 1; j < pts.size(); ++j) d2 = std::max(d2, (pts[i] - pts[j]).squaredNorm());
  info.diameter = std::sqrt(d2);
  return info;
}

}  // namespace

Eigen::Isometry3d WorldFromModel(const Mesh& model, const SynthOptions& o) {
  auto world_box = [&](const Eigen::Matrix3d& R, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
    *lo = Eigen::Vector3d::Constant(1e30), *hi = -*lo;
    for (const auto& v : model.vertices_) {
      const Eigen::Vector3d w = R * v;
      *lo = lo->cwiseMin(w), *hi = hi->cwiseMax(w);
    }
  };
  Eigen::Matrix3d R = UpRotation(o.up_axis);
  Eigen::Vector3d lo, hi;
  if (o.pose == "side") {
    // Lay the up axis down (the lower of the two turns): about the longer horizontal axis, so
    // that the shorter horizontal extent becomes the height (x longer: y goes
    // up and the up axis to -y; else x goes down and the up axis to +x).
    world_box(R, &lo, &hi);
    const Eigen::Vector3d size = hi - lo;
    const Eigen::Vector3d axis = size.x() >= size.y() ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    R = Eigen::AngleAxisd(M_PI / 2, axis).toRotationMatrix() * R;
  }
  world_box(R, &lo, &hi);
  Eigen::Isometry3d world_from_model = Eigen::Isometry3d::Identity();
  world_from_model.linear() = R;
  world_from_model.translation() = Eigen::Vector3d(-0.5 * (lo.x() + hi.x()), -0.5 * (lo.y() + hi.y()), -lo.z());
  return world_from_model;
}

SynthResult SynthesizeScene(const Mesh& model, const SynthOptions& in, const fs::path& out_dir) {
  Require(!model.vertices_.empty() && !model.triangles_.empty(), "synth",
          "the model mesh is empty (no vertices or no faces)");
  SynthOptions o = in;
  const bool loop = o.trajectory.kind == TrajectoryKind::kLoop16;
  if (o.width == 0) o.width = loop ? 512 : 640;
  if (o.height == 0) o.height = loop ? 512 : 480;
  if (o.focal_px == 0) o.focal_px = 0.96 * o.width;
  const double radius = BoundingRadius(model);
  if (o.trajectory.distance_m <= 0) {
    // The object's bounding sphere spans about 40 % of the shorter image side.
    const double half_fov = std::atan(0.5 * std::min(o.width, o.height) / o.focal_px);
    o.trajectory.distance_m = std::max(0.25, 2.5 * radius / std::tan(half_fov));
  }
  o.Check();
  const auto t_start = std::chrono::steady_clock::now();

  Intrinsics cam;
  cam.fx = cam.fy = o.focal_px;
  cam.cx = 0.5 * (o.width - 1);
  cam.cy = 0.5 * (o.height - 1);
  cam.width = o.width;
  cam.height = o.height;

  // Stand (or lay) the object on the table, base at z = 0.
  Mesh render_model = model;
  if (!render_model.HasVertexNormals()) render_model.ComputeVertexNormals();
  const Eigen::Isometry3d world_from_model = WorldFromModel(model, o);
  const Eigen::Vector3d target = world_from_model * (0.5 * (model.GetMinBound() + model.GetMaxBound()));
  const auto world_from_cams = MakeTrajectory(o.trajectory, target);
  const int n = int(world_from_cams.size());
  const Mesh table = MakeTable(o.table_size_m);
  // A wooden square like the table, sized to the object (see OccluderOptions).
  const Mesh board = MakeTable(2 * radius * o.occluder.depth_ratio * o.occluder.size_ratio);

  StagedDir staged(out_dir);
  const fs::path dir = staged.path();
  for (const char* sub : {"rgb", "depth", "mask", "mask_visib", "models"}) fs::create_directories(dir / sub);

  GtMap gt;
  GtInfoMap gt_info;
  FrameMap cameras;
  std::vector<BopGt> gt_frames(n);
  std::vector<BopGtInfo> info_frames(n);
  std::vector<double> render_ms(n, 0);
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&](int first) {
    try {
      Rasterizer raster(cam);
      for (int k = first; k < n; k += o.threads) {
        const Eigen::Isometry3d cam_from_world = world_from_cams[k].inverse();
        const Eigen::Isometry3d cam_from_model = cam_from_world * world_from_model;
        const auto t0 = std::chrono::steady_clock::now();
        raster.Clear();
        raster.Add(render_model, cam_from_model);
        const MaskImage mask = raster.Coverage(0);  // full silhouette, before occluders
        if (o.table) raster.Add(table, cam_from_world);
        double offset = 0;
        if (o.occluder.OffsetAt(k, &offset)) {
          // The board faces the camera (its normal turned to -z) on the line
          // of sight to the object's centre, shifted along the camera's x.
          const Eigen::Vector3d to_target = cam_from_world * target;
          const double r = radius * o.occluder.depth_ratio;  // apparent radius at the board
          Eigen::Isometry3d cam_from_board = Eigen::Isometry3d::Identity();
          cam_from_board.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
          cam_from_board.translation() = o.occluder.depth_ratio * to_target + Eigen::Vector3d(offset * r, 0, 0);
          raster.Add(board, cam_from_board);
        }
        RenderResult r = raster.Resolve(o.shade);
        render_ms[k] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        const uint64_t seed = (uint64_t(o.seed) << 32) ^ uint64_t(k) * 0x9E3779B97F4A7C15ull;
        AddDepthNoise(o.depth_noise, seed, &r.depth);
        AddColorNoise(o.color_noise, seed + 1, &r.color);
        MaskImage visib(o.width, o.height, 1, 0);
        Image<uint16_t> depth16(o.width, o.height, 1, 0);
        int valid = 0;
        const double counts_per_m = 1000.0 / o.depth_scale;
        for (size_t i = 0; i < visib.data.size(); ++i) {
          visib.data[i] = r.object_index.data[i] == 0 ? 255 : 0;
          depth16.data[i] = uint16_t(std::min(65535.0, std::round(r.depth.data[i] * counts_per_m)));
          valid += mask.data[i] && depth16.data[i] > 0;
        }
        BopGtInfo& info = info_frames[k];
        info.bbox_obj = BoundingBox(mask, &info.px_count_all);
        info.bbox_visib = BoundingBox(visib, &info.px_count_visib);
        info.px_count_valid = valid;
        info.visib_fract = info.px_count_all ? double(info.px_count_visib) / info.px_count_all : 0.0;
        gt_frames[k] = {o.obj_id, cam_from_model};
        WritePng(dir / "rgb" / BopImageName(k), r.color);
        WritePng16(dir / "depth" / BopImageName(k), depth16);
        WritePng(dir / "mask" / BopMaskName(k, 0), mask);
        WritePng(dir / "mask_visib" / BopMaskName(k, 0), visib);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < o.threads; ++t) pool.emplace_back(worker, t);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);

  for (int k = 0; k < n; ++k) {
    cameras[k] = {cam.K(), o.depth_scale};
    gt[k] = {gt_frames[k]};
    gt_info[k] = {info_frames[k]};
  }
  WriteSceneCamera(dir / "scene_camera.json", cameras);
  WriteSceneGt(dir / "scene_gt.json", gt);
  WriteSceneGtInfo(dir / "scene_gt_info.json", gt_info);
  WritePly(dir / "models" / BopModelName(o.obj_id), model);
  WriteModelsInfo(dir / "models" / "models_info.json", {{o.obj_id, ComputeModelInfo(model)}});
  staged.Commit();

  SynthResult result;
  result.num_frames = n;
  for (double ms : render_ms) result.render_ms_mean += ms / n;
  result.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return result;
}

}  // namespace hippo
