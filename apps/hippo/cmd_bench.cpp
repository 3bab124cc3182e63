// `hippo bench`: speed figures measured in one run (never in unit tests).
#include <algorithm>
#include <chrono>
#include <iostream>

#include "commands.h"
#include "hippo/util/error.h"
#include "hippo/util/stats.h"
#include "hippo/util/files.h"
#include <nlohmann/json.hpp>
#include "hippo/dreamer/dreamer.h"
#include "hippo/eval/sequence_eval.h"
#include "hippo/track/crop_render.h"
#include "hippo/testing/icp_baseline.h"
#include "hippo/track/sequence.h"
#include "hippo/io/scene.h"
#include "hippo/io/mesh_io.h"
#include "hippo/synth/procedural.h"
#include "hippo/geometry/rasterizer.h"
#include "hippo/synth/synth.h"
#include "hippo/synth/trajectory.h"

namespace hippo::cli {

void AddBench(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "benchmarks");
  bench->require_subcommand(1);
  AddBenchUpdate(bench);
  AddBenchRegister(bench);
  AddBenchSpin(bench);
  auto mesh_path = std::make_shared<std::string>();
  auto repeats = std::make_shared<int>(30);
  auto* synth = bench->add_subcommand("synth", "render time of one 640×480 frame, one thread");
  synth->add_option("--mesh", *mesh_path, "textured mesh; default: a 16k-vertex demo object");
  synth->add_option("--repeats", *repeats, "frames to time")->capture_default_str();
  synth->callback([mesh_path, repeats] {
    Mesh mesh = mesh_path->empty() ? MakeDemoObject(52) : ReadMesh(*mesh_path);
    if (!mesh.HasVertexNormals()) mesh.ComputeVertexNormals();
    const Mesh table = MakeTable();
    Intrinsics cam;
    cam.width = 640, cam.height = 480, cam.fx = cam.fy = 615, cam.cx = 319.5, cam.cy = 239.5;
    const double dist = 2.5 * BoundingRadius(mesh) / std::tan(std::atan(240.0 / 615));
    Rasterizer raster(cam);
    std::vector<double> raster_ms, full_ms;
    for (int k = 0; k < *repeats; ++k) {
      const double az = 2 * M_PI * k / *repeats;
      const Eigen::Vector3d c = 0.5 * (mesh.GetMinBound() + mesh.GetMaxBound());
      const Eigen::Isometry3d cam_from_world =
          LookAt(c + dist * Eigen::Vector3d(std::cos(az) * 0.87, std::sin(az) * 0.87, 0.5), c).inverse();
      const auto t0 = std::chrono::steady_clock::now();
      raster.Clear();
      raster.Add(mesh, cam_from_world);
      raster.Add(table, cam_from_world * Eigen::Translation3d(0, 0, mesh.GetMinBound().z()));
      const auto t1 = std::chrono::steady_clock::now();
      const RenderResult r = raster.Resolve();
      const auto t2 = std::chrono::steady_clock::now();
      raster_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      full_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t0).count());
    }
    const double full = Median(full_ms);
    nlohmann::json j = {{"mesh", mesh_path->empty() ? "demo object (subdiv 52)" : *mesh_path},
                        {"vertices", mesh.vertices_.size()},
                        {"triangles", mesh.triangles_.size()},
                        {"textured", HasTexture(mesh)},
                        {"image", "640x480"},
                        {"rasterise_ms_median", Median(raster_ms)},
                        {"render_ms_median", full},
                        {"budget_ms", 50.0},
                        {"budget_over_measured", 50.0 / full}};
    std::cout << j.dump(1) << "\n";
  });

  // Dreamer: first mesh from one frame, per step, against the same prior
  // cloud meshed by Open3D's Poisson (the paper's mesher) in the same run.
  struct DreamBench {
    std::string scene;
    int im_id = 0, obj_id = 1, repeats = 5;
  };
  auto db = std::make_shared<DreamBench>();
  auto* dream = bench->add_subcommand("dream", "time of the first mesh (builtin prior) vs Open3D Poisson");
  dream->add_option("--scene", db->scene, "BOP scene")->required();
  dream->add_option("--im-id", db->im_id, "image id")->capture_default_str();
  dream->add_option("--obj-id", db->obj_id, "object id (GT mask)")->capture_default_str();
  dream->add_option("--repeats", db->repeats, "runs")->capture_default_str();
  dream->callback([db] {
    const Scene scene = Scene::Open(db->scene);
    const RgbdFrame frame = scene.LoadFrame(db->im_id);
    const auto k = scene.GtIndex(db->im_id, db->obj_id);
    Require(k.has_value(), db->scene, "object not in this image");
    const MaskImage mask = scene.LoadMask(db->im_id, *k, true);
    DreamerOptions o;
    std::map<std::string, std::vector<double>> steps;
    std::vector<double> poisson_ms;
    DreamerResult r;
    for (int i = 0; i < db->repeats; ++i) {
      r = Dream(frame, mask, o);
      Require(r.ok(), db->scene, std::string("dream failed: ") + ToString(r.status));
      for (const auto& [name, ms] : r.timings_ms) steps[name].push_back(ms);
      MeshingOptions po;
      po.method = MeshMethod::kPoisson;
      po.poisson_depth = 8;
      const auto t0 = std::chrono::steady_clock::now();
      const Mesh pm = MeshFromPoints(r.prior, po);
      poisson_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    nlohmann::json j = {{"image", std::to_string(frame.camera.width) + "x" + std::to_string(frame.camera.height)},
                        {"measured_points", r.partial.points_.size()}, {"prior_points", r.prior.points_.size()}};
    for (auto& [name, v] : steps) j["median_ms"][name] = Median(v);
    const double ours = j["median_ms"]["shape_prior"].get<double>();
    j["baseline_open3d_poisson_depth8_ms"] = Median(poisson_ms);
    j["prior_plus_mesh_speedup_vs_poisson"] = Median(poisson_ms) / ours;
    std::cout << j.dump(1) << "\n";
  });

  // Tracking: hippo's render-and-compare tracker against Open3D 0.16's
  // point-to-plane ICP (masked depth, 3 mm voxels, from the previous pose),
  // same frames, same start, same run.
  struct TrackBench {
    std::string scene, model;
    int obj_id = 1;
    TrackerOptions tracker;
  };
  auto tb = std::make_shared<TrackBench>();
  auto* track = bench->add_subcommand("track", "tracking accuracy and speed vs Open3D ICP");
  track->add_option("--scene", tb->scene, "BOP scene")->required();
  track->add_option("--obj-id", tb->obj_id, "object id")->capture_default_str();
  track->add_option("--model", tb->model, "mesh; default: the scene's models/");
  AddTrackerFlags(track, &tb->tracker);  // hippo's side only
  track->callback([tb] {
    const Scene scene = Scene::Open(tb->scene);
    const auto path = tb->model.empty() ? scene.FindModel(tb->obj_id) : std::optional<fs::path>(tb->model);
    Require(path.has_value(), tb->scene, "no model; pass --model");
    const Mesh mesh = ReadMesh(*path);
    SequenceOptions so;
    so.obj_id = tb->obj_id;
    so.use_gt_mask = true;  // both trackers get the dataset mask
    so.tracker = tb->tracker;
    const SequenceResult ours = TrackSceneFromGt(scene, mesh, so);
    const SequenceResult icp = TrackSceneIcpBaseline(scene, mesh, tb->obj_id, IcpTarget::kModel);
    const SequenceResult icp2 = TrackSceneIcpBaseline(scene, mesh, tb->obj_id, IcpTarget::kObserved);
    PoseEvalOptions po;
    po.obj_id = tb->obj_id;
    const PoseEvalResult eo = EvaluatePoses(scene.gt(), ours.poses, mesh, po);
    const PoseEvalResult ei = EvaluatePoses(scene.gt(), icp.poses, mesh, po);
    const PoseEvalResult ei2 = EvaluatePoses(scene.gt(), icp2.poses, mesh, po);
    const double mo = Median(ours.ms), mi = Median(icp.ms), mi2 = Median(icp2.ms);
    nlohmann::json j = {
        {"frames", ours.poses.size()},
        {"hippo",
         {{"add_auc", eo.add_auc}, {"adds_auc", eo.adds_auc}, {"median_ms", mo}, {"fps", 1000 / mo},
          {"back_face_culling", CropRenderer(mesh, 512).culls_back_faces()}}},
        {"open3d_icp",
         {{"recipe", "observed -> model vertices with mesh normals"},
          {"add_auc", ei.add_auc}, {"adds_auc", ei.adds_auc}, {"median_ms", mi}, {"fps", 1000 / mi}}},
        {"open3d_icp_observed_target",
         {{"recipe", "model vertices -> observed with EstimateNormals per frame"},
          {"add_auc", ei2.add_auc}, {"adds_auc", ei2.adds_auc}, {"median_ms", mi2}, {"fps", 1000 / mi2}}},
        {"speedup", mi / mo},
        {"speedup_vs_observed_target", mi2 / mo}};
    std::cout << j.dump(1) << "\n";
  });
}

}  // namespace hippo::cli
