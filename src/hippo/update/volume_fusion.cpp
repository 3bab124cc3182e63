#include "hippo/update/volume_fusion.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "hippo/geometry/mesher.h"
#include "hippo/geometry/vertex_confidence.h"
#include "hippo/util/error.h"
#include "hippo/util/kdtree.h"
#include "hippo/util/parallel.h"
#include "hippo/util/timer.h"

namespace hippo {

namespace {

Eigen::Vector3i Cell(const SdfGrid& g, const Eigen::Vector3d& p) {
  const Eigen::Vector3d c = (p - g.origin) / g.voxel;
  return {int(std::floor(c.x())), int(std::floor(c.y())), int(std::floor(c.z()))};
}

bool Inside(const SdfGrid& g, const Eigen::Vector3i& c) {
  return (c.array() >= 0).all() && (c.array() < g.res).all();
}

// A running max over +-r cells along one axis of a res^3 mask (Open3D's layout).
void DilateAxis(std::vector<uint8_t>* m, int res, int axis, int r) {
  const size_t s = axis == 0 ? size_t(res) * res : axis == 1 ? size_t(res) : 1;
  std::vector<uint8_t> line(res), out(res);
  for (int a = 0; a < res; ++a)
    for (int b = 0; b < res; ++b) {
      // The line's first voxel: the two other axes at (a, b).
      const size_t base = axis == 0   ? size_t(a) * res + b
                          : axis == 1 ? size_t(a) * res * res + b
                                      : (size_t(a) * res + b) * res;
      for (int i = 0; i < res; ++i) line[i] = (*m)[base + i * s];
      int last = -1000000;
      std::fill(out.begin(), out.end(), 0);
      for (int i = 0; i < res; ++i) {
        if (line[i]) last = i;
        if (i - last <= r) out[i] = 1;
      }
      last = 1000000;
      for (int i = res - 1; i >= 0; --i) {
        if (line[i]) last = i;
        if (last - i <= r) out[i] = 1;
      }
      for (int i = 0; i < res; ++i) (*m)[base + i * s] = out[i];
    }
}

}  // namespace

std::vector<uint8_t> VoxelsNear(const SdfGrid& g, const std::vector<const PointCloud*>& clouds,
                                int cells) {
  std::vector<uint8_t> m(g.size(), 0);
  for (const PointCloud* c : clouds)
    for (const auto& p : c->points_) {
      const Eigen::Vector3i v = Cell(g, p);
      if (Inside(g, v)) m[g.Index(v.x(), v.y(), v.z())] = 1;
    }
  for (int axis = 0; axis < 3; ++axis) DilateAxis(&m, g.res, axis, cells);
  return m;
}

Observations ObserveKeyframes(const std::vector<std::shared_ptr<const Keyframe>>& keyframes,
                              const SdfGrid& g, const std::vector<uint8_t>& active) {
  const int res = g.res;
  const float trunc = float(g.trunc);
  Observations o;
  o.sum.assign(g.size(), 0.f);
  o.weight.assign(g.size(), 0.f);
  o.surface.assign(g.size(), 0.f);
  o.other.assign(g.size(), 0);
  o.rgb.assign(g.size(), Eigen::Vector3f::Zero());
  for (const auto& kf : keyframes) {
    if (kf->depth.empty() || kf->pixel_class.empty()) continue;
    const Eigen::Matrix3d R = kf->cam_from_obj.linear();
    const Eigen::Vector3d t = kf->cam_from_obj.translation();
    const Intrinsics& K = kf->camera;
    const bool colors = !kf->color.empty();
    const Eigen::Vector3d step = R.col(2) * g.voxel;
    const int w = kf->depth.width, h = kf->depth.height;
    // One x-slab per task: each writes its own voxels only. Keyframes
    // outermost: one keyframe's images stay in cache.
    ParallelFor(res, [&](int x) {
      for (int y = 0; y < res; ++y) {
        const Eigen::Vector3d row = R * g.Centre(x, y, 0) + t;
        const size_t first = g.Index(x, y, 0);
        for (int z = 0; z < res; ++z) {
          const size_t vi = first + z;
          if (!active[vi]) continue;
          const Eigen::Vector3d p = row + double(z) * step;
          if (p.z() <= 1e-6) continue;
          const double iz = 1.0 / p.z();
          const double uf = K.fx * p.x() * iz + K.cx + 0.5, vf = K.fy * p.y() * iz + K.cy + 0.5;
          if (uf < 0 || vf < 0) continue;  // (then int() rounds to the nearest pixel)
          const int u = int(uf), v = int(vf);
          if (u >= w || v >= h) continue;
          const size_t px = size_t(v) * w + u;
          const float d = kf->depth.data[px];
          if (d <= 0) continue;
          const uint8_t cls = kf->pixel_class.data[px];
          if (cls == kPixelRejected) continue;  // its depth is no evidence
          const float sdf = d - float(p.z());
          if (sdf > trunc) {  // seen empty
            o.sum[vi] += 1.f, o.weight[vi] += 1.f;
          } else if (sdf < -trunc) {
            continue;                        // behind what the pixel saw
          } else if (cls == kPixelObject) {  // near the object's measured surface
            o.sum[vi] += sdf / trunc, o.weight[vi] += 1.f, o.surface[vi] += 1.f;
            if (colors)
              o.rgb[vi] += Eigen::Vector3f(kf->color.data[3 * px], kf->color.data[3 * px + 1],
                                           kf->color.data[3 * px + 2]) /
                           255.f;
          } else if (cls == kPixelOther) {  // on another surface
            o.sum[vi] += 1.f, o.weight[vi] += 1.f, o.other[vi] = 1;
          }
        }
      }
    });
  }
  return o;
}

PointCloud KeptPrior(const PointCloud& prior, const PointCloud& measured, const SdfGrid& g,
                     const Observations& seen, double reach_m, double near_m) {
  if (measured.points_.empty()) return prior;
  PointsAdaptor adaptor{&measured.points_};
  KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  auto voxel = [&](const Eigen::Vector3d& p) -> long {
    const Eigen::Vector3i c = Cell(g, p);
    return Inside(g, c) ? long(g.Index(c.x(), c.y(), c.z())) : -1;
  };
  const int kSteps = 8;
  std::vector<uint8_t> keep(prior.points_.size(), 1);
  ParallelFor(int(prior.points_.size()), [&](int i) {
    const long vi = voxel(prior.points_[i]);
    if (vi >= 0 && seen.other[vi]) {
      keep[i] = 0;
      return;
    }
    for (int s = 1; s <= kSteps; ++s) {
      const double t = reach_m * s / kSteps;
      const Eigen::Vector3d q = prior.points_[i] + t * prior.normals_[i];
      size_t idx = 0;
      double d2 = 0;
      tree.knnSearch(q.data(), 1, &idx, &d2);
      const double near = std::min(0.5 * t, near_m);
      if (d2 <= near * near) {
        keep[i] = 0;
        return;
      }
      const long qi = voxel(q);
      if (qi < 0 || seen.Empty(qi)) return;
    }
  });
  std::vector<size_t> kept;
  for (size_t i = 0; i < keep.size(); ++i)
    if (keep[i]) kept.push_back(i);
  return *prior.SelectByIndex(kept);
}

void Fuse(const Observations& seen, double prior_weight, SdfGrid* grid) {
  SdfGrid& g = *grid;
  for (size_t vi = 0; vi < g.size(); ++vi) {
    const float w = seen.weight[vi];
    if (w == 0) continue;
    const float wp = g.weight[vi] > 0 ? float(prior_weight) : 0.f;
    g.tsdf[vi] = (seen.sum[vi] + wp * g.tsdf[vi]) / (w + wp);
    g.weight[vi] = 1.f;
    if (seen.surface[vi] > 0) g.color[vi] = seen.rgb[vi] / seen.surface[vi];
  }
}

void FuseUpdate(const PointCloud& prior, const PointCloud& measured,
                const std::vector<std::shared_ptr<const Keyframe>>& keyframes,
                const UpdateOptions& o, UpdateResult* r) {
  for (const auto& kf : keyframes)
    Require(!kf->pixel_class.empty() || kf->points.points_.empty(), "update",
            "keyframe " + std::to_string(kf->frame_index) +
                " was made for another update mode (MakeKeyframe with mode fuse keeps its pixel "
                "classes)");
  auto t = std::chrono::steady_clock::now();
  // The grid spans the prior and every measurement.
  SdfGrid grid =
      GridAround(measured.GetMinBound().cwiseMin(prior.GetMinBound()),
                 measured.GetMaxBound().cwiseMax(prior.GetMaxBound()), o.meshing.resolution);
  const std::vector<uint8_t> active =
      VoxelsNear(grid, {&prior, &measured}, o.meshing.weak_band + 1);
  const Observations seen = ObserveKeyframes(keyframes, grid, active);
  r->timings_ms["observe"] = MsSince(t);
  t = std::chrono::steady_clock::now();
  // Reach: a quarter of the measured extent (a prior's depth can be off by
  // half the object's).
  const double reach = 0.25 * (measured.GetMaxBound() - measured.GetMinBound()).norm();
  const PointCloud kept = KeptPrior(prior, measured, grid, seen, reach, 2 * o.replace_radius_m);
  SplatPoints(kept, 0, o.meshing.weak_band, 1.0, &grid);
  Fuse(seen, o.fuse_prior_weight, &grid);
  r->timings_ms["fuse"] = MsSince(t);
  t = std::chrono::steady_clock::now();
  r->cloud = measured;
  r->cloud += kept;
  r->prior_kept = kept.points_.size();
  r->mesh = MeshFromGrid(grid);
  // UpdateOptions::fuse_min_piece, fuse_piece_support.
  // UpdateMesh computes the vertex confidence again on the cut mesh, whose
  // size sets its radius (10 ms at 30k points; reusing this support instead
  // turned the model-free tomato can's track, docs/recon-table.md).
  if (o.meshing.largest_component) {
    const std::vector<float> support =
        o.fuse_piece_support > 0
            ? SeenConfidence(r->mesh, measured.points_, ConfidenceRadius(r->mesh))
            : std::vector<float>();
    RemoveSmallComponents(&r->mesh, o.fuse_min_piece, support.empty() ? nullptr : &support,
                          o.fuse_piece_support);
  }
  r->mesh.ComputeVertexNormals();
  r->timings_ms["mesh"] = MsSince(t);
}

}  // namespace hippo
