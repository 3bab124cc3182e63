#pragma once
// Area-uniform surface sampling (DESIGN.md §4). Both the pose metrics (model points for ADD/ADD-S
// on low-poly meshes) and the mesh metrics (Chamfer / F-score) need points spread uniformly over
// the *surface*, not over the vertices: vertex density follows the modeller's tessellation, which
// would weight finely meshed regions more than coarse ones.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "hippo/types/mesh.h"

namespace hippo {

// Draws `n` points uniformly by area from the triangles of `mesh` (coordinates in the mesh frame).
// Deterministic per `seed` on every platform: only std::mt19937's raw output (fixed by the
// standard) is used, never std::uniform_real_distribution (implementation-defined).
// Throws InputError("mesh: ...") when the mesh has no vertices or triangles, a triangle indexes a
// missing vertex, the total area is zero or not finite, or `n` < 0. n == 0 gives an empty vector.
std::vector<Eigen::Vector3d> SampleSurfaceUniform(const Mesh& mesh, int n, uint32_t seed);

}  // namespace hippo
