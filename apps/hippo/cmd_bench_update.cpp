// `hippo bench update` (speed of one mesh update against Open3D 0.16's calls)
// and `hippo bench recon` (the paper's Table II protocol: Chamfer distance
// and time after 1, 4, 8, 12, 16 frames of a loop16 sequence).
#include <chrono>
#include <iostream>

#include <open3d/geometry/KDTreeFlann.h>
#include <open3d/geometry/TriangleMesh.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "hippo/dreamer/dreamer.h"
#include "hippo/eval/mesh_metrics.h"
#include "hippo/geometry/rotation.h"
#include "hippo/io/image_io.h"
#include "hippo/io/mesh_io.h"
#include "hippo/io/scene.h"
#include "hippo/report/report.h"
#include "hippo/synth/procedural.h"
#include "hippo/synth/synth.h"
#include "hippo/testing/gt_poses.h"
#include "hippo/testing/tsdf_baseline.h"
#include "hippo/track/refiner.h"
#include "hippo/update/mesh_update.h"
#include "hippo/update/update_gate.h"
#include "hippo/util/error.h"
#include "hippo/util/files.h"
#include "hippo/util/stats.h"
#include "hippo/util/timer.h"

namespace hippo::cli {
namespace {

using Clock = SteadyClock;

struct Loop16 {
  Scene scene;
  Mesh model;
  std::vector<int> ids;
};

// Renders loop16 (512², no noise) of the mesh into `dir`.
Loop16 MakeLoop16(const std::string& mesh_path, const fs::path& dir) {
  const Mesh model = mesh_path.empty() ? MakeDemoObject() : ReadMesh(mesh_path);
  SynthOptions so;
  so.trajectory.kind = TrajectoryKind::kLoop16;
  SynthesizeScene(model, so, dir);
  Loop16 l{Scene::Open(dir), model, {}};
  l.ids = l.scene.ImageIds();
  return l;
}

}  // namespace

void AddBenchUpdate(CLI::App* bench) {
  struct Args {
    std::string mesh;
    std::vector<size_t> points{5000, 10000, 20000, 30000, 40000};
    bool baseline = true;
    std::string mode = ToString(UpdateOptions().mode);
  };
  auto a = std::make_shared<Args>();
  auto* up = bench->add_subcommand(
      "update", "one mesh update (FPS, KD-tree replacement, re-mesh) vs Open3D's calls");
  up->add_option("--mesh", a->mesh, "mesh rendered as loop16; default: the demo object");
  up->add_option("--points", a->points, "FPS budgets")->capture_default_str();
  up->add_flag("!--no-baseline", a->baseline, "skip the Open3D baseline");
  up->add_option("--mode", a->mode, "nearest (paper) | carve | fuse")
      ->check(CLI::IsMember({"nearest", "carve", "fuse"}))
      ->capture_default_str();
  up->callback([a] {
    TempFolder tmp("bench_update");
    const Loop16 l = MakeLoop16(a->mesh, tmp.path() / "scene");
    DreamerOptions dop;
    const RgbdFrame f0 = l.scene.LoadFrame(0);
    const DreamerResult d = Dream(f0, l.scene.LoadMask(0, 0), dop);
    Require(d.ok(), "bench update", std::string("dream failed: ") + d.message);
    const PointCloud prior = PriorInObjectFrame(d);
    UpdateOptions uo;
    uo.stride = 1;  // every pixel: the largest clouds
    uo.mode = ReplaceModeFromString(a->mode);
    std::vector<std::shared_ptr<const Keyframe>> kfs;
    const auto tk = Clock::now();
    for (int id : l.ids)
      kfs.push_back(std::make_shared<const Keyframe>(
          MakeKeyframe(l.scene.LoadFrame(id), l.scene.LoadMask(id, 0),
                       GtRelative(l.scene, id, d.cam_from_obj), id, uo)));
    const double keyframe_ms = MsSince(tk) / kfs.size();
    PointCloud measured;
    for (const auto& k : kfs) measured += k->points;
    nlohmann::json j = {{"mode", a->mode},
                        {"measured_points", measured.points_.size()},
                        {"prior_points", prior.points_.size()},
                        {"keyframes", kfs.size()},
                        {"keyframe_prepare_ms_each", keyframe_ms}};
    // Warm-up (first-use allocations, e.g. the meshing volume pool), not timed.
    UpdateMesh(prior, kfs, uo);
    for (size_t n : a->points) {
      uo.max_points = n;
      const auto t0 = Clock::now();
      const UpdateResult r = UpdateMesh(prior, kfs, uo);
      const double ours = MsSince(t0);
      nlohmann::json row = {{"points", n},
                            {"hippo_ms", ours},
                            {"hippo_steps_ms", r.timings_ms},
                            {"hippo_ok", r.ok()}};
      if (a->baseline) {
        // Open3D 0.16: FarthestPointDownSample, KDTreeFlann nearest search, Poisson depth 8.
        auto t = Clock::now();
        auto sampled = measured.FarthestPointDownSample(n);
        const double fps_ms = MsSince(t);
        t = Clock::now();
        PointCloud out = prior;
        open3d::geometry::KDTreeFlann tree(prior);
        std::vector<int> idx(1);
        std::vector<double> d2(1);
        for (size_t i = 0; i < sampled->points_.size(); ++i)
          if (tree.SearchKNN(sampled->points_[i], 1, idx, d2) > 0) {
            out.points_[idx[0]] = sampled->points_[i];
            out.colors_[idx[0]] = sampled->colors_[i];
            out.normals_[idx[0]] = sampled->normals_[i];
          }
        const double kd_ms = MsSince(t);
        t = Clock::now();
        auto [pm, dens] = open3d::geometry::TriangleMesh::CreateFromPointCloudPoisson(out, 8);
        const double poisson_ms = MsSince(t);
        const double base = fps_ms + kd_ms + poisson_ms;
        row["open3d_ms"] = base;
        row["open3d_steps_ms"] = {
            {"fps", fps_ms}, {"kdtree_replace", kd_ms}, {"poisson_depth8", poisson_ms}};
        row["speedup"] = base / ours;
      }
      j["runs"].push_back(row);
      std::cerr << "bench update: " << n << " points done\n";
    }
    std::cout << j.dump(1) << "\n";
  });

  struct Recon {
    std::string mesh, poses = "gt", mode = ToString(UpdateOptions().mode), save;
    std::vector<int> counts{1, 4, 8, 12, 16};
    double support = 0.02, radius = 0.003, tsdf_voxel = 0.002;
    int resolution = 96, weak_band = 4, far_carve_views = UpdateOptions().far_carve_views;
    double min_piece = UpdateOptions().fuse_min_piece,
           piece_support = UpdateOptions().fuse_piece_support;
    bool gate = GateOptions().enabled;
  };
  auto r = std::make_shared<Recon>();
  auto* rc = bench->add_subcommand(
      "recon", "Chamfer distance after 1/4/8/12/16 loop16 frames (paper Table II)");
  rc->add_option("--mesh", r->mesh, "GT mesh; default: the demo object");
  rc->add_option("--poses", r->poses,
                 "gt: GT relative poses | tracked: the refiner from the previous pose")
      ->check(CLI::IsMember({"gt", "tracked"}));
  rc->add_option("--mode", r->mode, "nearest (paper) | carve | fuse")
      ->check(CLI::IsMember({"nearest", "carve", "fuse"}));
  rc->add_option("--counts", r->counts, "frame counts")->capture_default_str();
  rc->add_option("--support", r->support, "carve: support radius [m] (0: no free-space carving)")
      ->capture_default_str();
  rc->add_option("--radius", r->radius, "carve: replace radius [m]")->capture_default_str();
  rc->add_option("--resolution", r->resolution, "re-meshing grid")->capture_default_str();
  rc->add_option("--weak-band", r->weak_band, "carve: prior splat reach [cells]")
      ->capture_default_str();
  rc->add_option("--far-carve-views", r->far_carve_views,
                 "carve: prior points far from measurements go when this many keyframes saw them "
                 "free (0: never)")
      ->capture_default_str();
  rc->add_option("--min-piece", r->min_piece,
                 "fuse: drop mesh pieces below this share of the largest piece's area")
      ->capture_default_str();
  rc->add_option("--piece-support", r->piece_support,
                 "fuse: drop pieces (but the largest) with less than this share of measured "
                 "vertices")
      ->capture_default_str();
  rc->add_flag("--gate,!--no-gate", r->gate,
               "quality gate: keep the previous mesh when an update explains the recent keyframes' "
               "depth worse");
  rc->add_option("--tsdf-voxel", r->tsdf_voxel,
                 "measurement-only baseline: the same masked views fused by Open3D TSDF, this "
                 "voxel [m] (0: off)")
      ->capture_default_str();
  rc->add_option("--save", r->save,
                 "write each mesh (PLY, mm; also in the GT frame, and the TSDF baseline's), two "
                 "views (PNG) and "
                 "the meshed cloud (measured blue, prior red) here");
  rc->callback([r] {
    TempFolder tmp("bench_recon");
    const Loop16 l = MakeLoop16(r->mesh, tmp.path() / "scene");
    const auto t0 = Clock::now();
    const RgbdFrame f0 = l.scene.LoadFrame(0);
    const DreamerResult d = Dream(f0, l.scene.LoadMask(0, 0), DreamerOptions());
    Require(d.ok(), "bench recon", std::string("dream failed: ") + d.message);
    const double dream_ms = MsSince(t0);
    const PointCloud prior = PriorInObjectFrame(d);
    UpdateOptions uo;
    uo.mode = ReplaceModeFromString(r->mode);
    uo.carve_support_m = r->support;
    uo.free_space = r->support > 0;
    uo.replace_radius_m = r->radius;
    uo.meshing.resolution = r->resolution;
    uo.meshing.weak_band = r->weak_band;
    uo.far_carve_views = r->far_carve_views;
    uo.fuse_min_piece = r->min_piece;
    uo.fuse_piece_support = r->piece_support;
    const Eigen::Isometry3d gt_from_pred =
        GtFromPred(l.scene.gt().at(0)[0].cam_from_model, d.cam_from_obj);
    auto cd = [&](const Mesh& m) {
      return CompareMeshes(TransformedCopy(m, gt_from_pred), l.model).chamfer_x1e3;
    };
    std::vector<std::shared_ptr<const Keyframe>> kfs;
    std::vector<Eigen::Isometry3d> poses{d.cam_from_obj};
    std::vector<RgbdFrame> views;  // for the TSDF baseline, with their masks and poses
    std::vector<MaskImage> view_masks;
    std::vector<Eigen::Isometry3d> view_poses;
    std::unique_ptr<Refiner> refiner;
    if (r->poses == "tracked")
      refiner = std::make_unique<Refiner>(d.mesh, RefineOptions(), d.vertex_confidence);
    double keyframe_ms = 0;
    nlohmann::json j = {{"mesh", r->mesh.empty() ? "demo object" : r->mesh},
                        {"poses", r->poses},
                        {"mode", r->mode},
                        {"dream_ms", dream_ms}};
    double rot_err_max = 0;
    Mesh last;
    for (int count : r->counts) {
      while (int(kfs.size()) < count && kfs.size() < l.ids.size()) {
        const int id = l.ids[kfs.size()];
        const RgbdFrame f = l.scene.LoadFrame(id);
        const MaskImage mask = l.scene.LoadMask(id, 0);
        Eigen::Isometry3d pose =
            kfs.empty() ? d.cam_from_obj : GtRelative(l.scene, id, d.cam_from_obj);
        if (refiner && !kfs.empty()) {
          RefineOptions ro;
          ro.iterations = 10;
          const RefineResult rr = refiner->Refine(f, poses.back(), &mask, ro);
          if (rr.has_pose()) pose = rr.cam_from_obj;
          const double err = RotationErrorDeg(pose, GtRelative(l.scene, id, d.cam_from_obj));
          rot_err_max = std::max(rot_err_max, err);
          j["tracked_rotation_error_deg"].push_back(err);
        }
        poses.push_back(pose);
        if (r->tsdf_voxel > 0)
          views.push_back(f), view_masks.push_back(mask), view_poses.push_back(pose);
        const auto tk = Clock::now();
        kfs.push_back(std::make_shared<const Keyframe>(MakeKeyframe(f, mask, pose, id, uo)));
        keyframe_ms += MsSince(tk);
      }
      double ms = dream_ms, value = cd(d.mesh);
      nlohmann::json row = {{"frames", count}};
      if (count > 1) {
        const auto tu = Clock::now();
        const UpdateResult u = UpdateMesh(prior, kfs, uo);
        row["update_ms"] = MsSince(tu);
        ms += keyframe_ms + MsSince(tu);
        GateOptions go;
        go.enabled = r->gate;
        const Mesh& current = last.triangles_.empty() ? d.mesh : last;
        const auto tg = Clock::now();
        const GateResult g = u.ok() ? GateUpdate(current, u.mesh, kfs, go) : GateResult();
        row["gate_ms"] = MsSince(tg);
        row["gate"] = {
            {"current", g.current}, {"candidate", g.candidate}, {"accepted", g.accepted}};
        const bool take = u.ok() && g.accepted;
        value = cd(take ? u.mesh : current);
        if (take) last = u.mesh;
        row["ok"] = u.ok();
        row["measured_points"] = u.measured_points;
        row["prior_kept"] = u.prior_kept;
        for (const auto& [stage, ms] : u.timings_ms) row["update_stage_ms"][stage] = ms;
        // As the pipeline does: the refiner weighs colours by their confidence.
        if (refiner && take)
          refiner = std::make_unique<Refiner>(u.mesh, RefineOptions(), u.vertex_confidence);
        if (!r->save.empty() && u.ok()) {
          // The cloud that was meshed: measured points blue, the prior's kept points red.
          PointCloud c = u.cloud;
          for (size_t i = 0; i < c.points_.size(); ++i)
            c.colors_[i] =
                i < u.sampled_points ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(1, 0, 0);
          fs::create_directories(r->save);
          WritePointCloud(fs::path(r->save) / ("cloud_" + std::to_string(count) + ".ply"), c);
        }
      }
      row["cd_x1e3"] = value;
      if (r->tsdf_voxel > 0) {
        // The same views and poses, measurements only (no prior, nothing
        // where no view looked).
        const auto tt = Clock::now();
        const Mesh fused = FuseViewsTsdf(views, view_masks, view_poses, r->tsdf_voxel);
        row["tsdf_ms"] = MsSince(tt);
        if (!fused.triangles_.empty()) {
          const double base = cd(fused);
          row["tsdf_cd_x1e3"] = base;
          row["ratio_to_tsdf"] = value / base;
          if (!r->save.empty()) {
            fs::create_directories(r->save);
            WritePly(fs::path(r->save) / ("tsdf_" + std::to_string(count) + "_gt_frame.ply"),
                     TransformedCopy(fused, gt_from_pred));
          }
        }
      }
      if (!r->save.empty()) {
        const Mesh& m = count > 1 && !last.triangles_.empty() ? last : d.mesh;
        fs::create_directories(r->save);
        const std::string stem = (fs::path(r->save) / ("frames_" + std::to_string(count))).string();
        WritePly(stem + ".ply", m);
        WritePly(stem + "_gt_frame.ply", TransformedCopy(m, gt_from_pred));
        Eigen::Isometry3d view = Eigen::Isometry3d::Identity();
        view.linear() = d.cam_from_obj.linear();
        WritePng(stem + "_front.png", MeshThumbnail(m, view, 256));
        view.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                        d.cam_from_obj.linear();
        WritePng(stem + "_back.png", MeshThumbnail(m, view, 256));
      }
      row["time_ms"] = ms;
      j["rows"].push_back(row);
    }
    if (r->poses == "tracked") j["tracked_rotation_error_max_deg"] = rot_err_max;
    std::cout << j.dump(1) << "\n";
  });
}

}  // namespace hippo::cli
