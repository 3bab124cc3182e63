#pragma once
// Reconstruction-quality metrics between a predicted and a GT mesh (DESIGN.md §4, paper Table II):
// Chamfer distance on area-uniform samples normalised by the GT bounding sphere, the mean
// symmetric surface distance in mm, and the F-score at 5 mm.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hippo/types/mesh.h"

namespace hippo {

struct MeshMetricsOptions {
  int n_samples = 30000;              // area-uniform samples per surface
  double fscore_threshold_m = 0.005;  // F-score distance threshold [m] (unnormalised frame)
  uint32_t seed = 0;                  // GT samples use `seed`, prediction samples `seed + 1`

  // Throws InputError when n_samples <= 0 or the threshold is not finite and > 0.
  void Check() const;
};

struct MeshMetrics {
  double chamfer_x1e3 = 0;      // CD on bounding-sphere-normalised samples, x 10^3
  double mean_sym_dist_m = 0;  // (mean pred->GT + mean GT->pred nearest distance) / 2 [m]
  double fscore = 0;            // 2PR / (P + R), 0 when P = R = 0
  double precision = 0;         // fraction of pred samples closer than the threshold to GT samples
  double recall = 0;            // fraction of GT samples closer than the threshold to pred samples
};

// Normalisation of the Chamfer distance: centre = centre of the AABB of the GT vertices, radius =
// largest vertex distance from that centre (DESIGN.md §4).
struct BoundingSphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0;
};
// Throws InputError for a mesh without vertices or whose vertices all coincide (radius 0).
BoundingSphere GtBoundingSphere(const Mesh& gt);

// Samples both surfaces (SampleSurfaceUniform, seeds as in MeshMetricsOptions::seed; different
// seeds so that two identical meshes do not get identical samples, which would hide the sampling
// floor of the metric) and calls ComparePointSamples. `pred_in_gt_frame` must already be in the GT
// model frame (see GtFromPred / TransformedCopy). Throws InputError for an empty or degenerate
// mesh or bad options.
MeshMetrics CompareMeshes(const Mesh& pred_in_gt_frame, const Mesh& gt,
                          const MeshMetricsOptions& options = {});

// The metrics on given samples [m]. CD = mean_a min_b |a-b|^2 + mean_b min_a |a-b|^2 on the
// samples mapped by p -> (p - centre) / radius; the other fields use the metre frame.
// Throws InputError when a sample set is empty, sphere.radius is not > 0 or the threshold is bad.
MeshMetrics ComparePointSamples(const std::vector<Eigen::Vector3d>& pred_samples,
                                const std::vector<Eigen::Vector3d>& gt_samples,
                                const BoundingSphere& sphere, double fscore_threshold_m);

// Brings a prediction to the GT model frame from the frame-0 poses (both cam_from_model): a pred
// model point p is at pred_0 p in camera 0, i.e. at gt_0^-1 pred_0 p in the GT model frame.
Eigen::Isometry3d GtFromPred(const Eigen::Isometry3d& gt0_cam_from_model,
                             const Eigen::Isometry3d& pred0_cam_from_model);

// Colour fidelity of a predicted mesh (issue 18): mean absolute RGB error
// (0..255, averaged over the three channels) of the predicted vertex colours
// against the GT surface colour at the nearest GT vertex (the texture baked
// per vertex), split into the side seen in the first frame (vertices within
// seen_radius_m of a first-frame measured point) and the rest. -1 where a
// side has no vertex.
struct ColorError {
  double seen = -1, unseen = -1;
  int seen_vertices = 0, unseen_vertices = 0;
};
// Throws InputError when either mesh lacks colours (GT: texture or vertex
// colours) or vertices.
ColorError CompareVertexColors(const Mesh& pred_in_gt_frame, const Mesh& gt,
                               const std::vector<Eigen::Vector3d>& seen_in_gt_frame, double seen_radius_m);

// A copy of `mesh` with vertices (and normals) mapped by `gt_from_pred`.
Mesh TransformedCopy(const Mesh& mesh, const Eigen::Isometry3d& gt_from_pred);

}  // namespace hippo
