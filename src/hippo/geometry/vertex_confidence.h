#pragma once
// Colour confidence per mesh vertex (issue 18): 1 where the mesh lies on
// measured surface, so its colour was seen; 0 where the dreamer or the kept
// prior invented it (the unseen side carries the seen side's colours,
// mirrored). The refiner weighs its photometric term by it, the PLY files
// carry it, the report shows it.
#include <Eigen/Core>
#include <vector>

#include "hippo/types/mesh.h"

namespace hippo {

// The distance within which a vertex counts as measured: 2 % of the mesh's
// bounding-box diagonal, clamped to [2, 6] mm (a few sensor pixels at
// tracking range, about the meshing voxel).
double ConfidenceRadius(const Mesh& mesh);

// 1 for vertices with a measured point (same frame) within radius_m, else 0.
std::vector<float> SeenConfidence(const Mesh& mesh, const std::vector<Eigen::Vector3d>& measured,
                                  double radius_m);

// For each point of `to`, the index of its nearest point in `from`.
std::vector<int> NearestIndices(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to);

// For each point of `to`, the value of its nearest point in `from` (the
// refiner's decimated mesh takes the full mesh's confidence this way).
std::vector<float> NearestValues(const std::vector<Eigen::Vector3d>& from, const std::vector<float>& values,
                                 const std::vector<Eigen::Vector3d>& to);

}  // namespace hippo
