#include "hippo/testing/standin_prior.h"

#include <open3d/geometry/KDTreeFlann.h>

#include <random>

#include "hippo/geometry/surface_sampling.h"
#include "hippo/io/image_io.h"
#include "hippo/io/mesh_io.h"
#include "hippo/geometry/rasterizer.h"
#include "hippo/util/error.h"
#include "hippo/util/json_file.h"

namespace hippo {

void StandinOptions::Check() const {
  Require(scale > 0 && std::isfinite(scale), "stand-in prior", "scale must be > 0");
  Require(noise >= 0 && outliers >= 0 && outliers < 1, "stand-in prior", "bad noise/outliers");
  Require(prior_points >= 10, "stand-in prior", "prior_points must be >= 10");
}

namespace {

void Corrupt(PointCloud* c, double sigma, double outlier_frac, std::mt19937* rng) {
  std::normal_distribution<double> g(0, sigma);
  std::uniform_real_distribution<double> u(0, 1);
  const Eigen::Vector3d lo = c->GetMinBound(), hi = c->GetMaxBound(), pad = 0.2 * (hi - lo);
  for (auto& p : c->points_) {
    if (u(*rng) < outlier_frac) {
      for (int k = 0; k < 3; ++k) p[k] = lo[k] - pad[k] + u(*rng) * (hi[k] - lo[k] + 2 * pad[k]);
    } else {
      p += Eigen::Vector3d(g(*rng), g(*rng), g(*rng));
    }
  }
}

}  // namespace

void GenerateStandinPrior(const Mesh& model, const Eigen::Isometry3d& cam_from_model,
                          const std::filesystem::path& job, const StandinOptions& o) {
  o.Check();
  const auto cam_json = ReadJsonFile(job / "input" / "camera.json");
  Intrinsics cam = WithJsonContext((job / "input" / "camera.json").string(), [&] {
    const auto K = cam_json.at("K");
    Intrinsics c;
    c.fx = K[0][0], c.fy = K[1][1], c.cx = K[0][2], c.cy = K[1][2];
    c.width = cam_json.at("width"), c.height = cam_json.at("height");
    return c;
  });
  cam.Check();
  const MaskImage mask = ReadMaskImage(job / "input" / "mask.png");
  std::mt19937 rng(o.seed);
  const double diameter = (model.GetMaxBound() - model.GetMinBound()).norm();
  const auto colors = model.HasVertexColors() ? model.vertex_colors_ : BakeVertexColors(model);
  PointCloud verts;
  verts.points_ = model.vertices_;
  open3d::geometry::KDTreeFlann tree(verts);

  PointCloud prior;
  for (const auto& p : SampleSurfaceUniform(model, o.prior_points, o.seed)) {
    std::vector<int> idx(1);
    std::vector<double> d2(1);
    tree.SearchKNN(p, 1, idx, d2);
    prior.points_.push_back(o.scale * (cam_from_model * p));
    prior.colors_.push_back(colors[idx[0]]);
  }
  Corrupt(&prior, o.noise * diameter * o.scale, o.outliers, &rng);

  // The original view: the visible surface inside the mask.
  Rasterizer raster(cam);
  raster.Add(model, cam_from_model);
  const RenderResult r = raster.Resolve();
  PointCloud first;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const float z = r.depth.at(x, y);
      if (z <= 0 || !mask.at(x, y)) continue;
      first.points_.push_back(o.scale * cam.Backproject(x, y, z));
      first.colors_.emplace_back(r.color.at(x, y, 0) / 255.0, r.color.at(x, y, 1) / 255.0,
                                 r.color.at(x, y, 2) / 255.0);
    }
  Require(first.points_.size() >= 10, "stand-in prior", "the model is not visible inside the mask");
  Corrupt(&first, o.noise * diameter * o.scale, o.outliers, &rng);
  WritePointCloud(job / "output" / "prior.ply", prior);
  WritePointCloud(job / "output" / "first_view.ply", first);
  WriteJsonFile(job / "output" / "meta.json",
                {{"model", "hippo stand-in"}, {"scale", o.scale}, {"noise", o.noise}, {"outliers", o.outliers}});
}

}  // namespace hippo
