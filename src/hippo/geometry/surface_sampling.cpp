#include "hippo/geometry/surface_sampling.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "hippo/util/error.h"

namespace hippo {
namespace {

// Uniform double in [0, 1) with 53 random bits from two raw mt19937 draws (the same construction
// as numpy's random_sample). Keeps SampleSurfaceUniform bit-identical across standard libraries.
double Uniform01(std::mt19937& rng) {
  const uint32_t a = rng() >> 5;  // 27 bits
  const uint32_t b = rng() >> 6;  // 26 bits
  return (a * 67108864.0 + b) / 9007199254740992.0;
}

}  // namespace

std::vector<Eigen::Vector3d> SampleSurfaceUniform(const Mesh& mesh, int n, uint32_t seed) {
  Require(n >= 0, "mesh", "sample count must be >= 0 (got " + std::to_string(n) + ")");
  Require(!mesh.vertices_.empty(), "mesh", "cannot sample the surface of a mesh with no vertices");
  Require(!mesh.triangles_.empty(), "mesh",
          "cannot sample the surface of a mesh with no triangles (" +
              std::to_string(mesh.vertices_.size()) + " vertices)");
  const auto& v = mesh.vertices_;
  const auto& tri = mesh.triangles_;

  // Cumulative area table: triangle k is chosen with probability area_k / total (DESIGN.md §4).
  std::vector<double> cumulative(tri.size());
  double total = 0.0;
  for (size_t k = 0; k < tri.size(); ++k) {
    const Eigen::Vector3i& t = tri[k];
    for (int c = 0; c < 3; ++c) {
      Require(t[c] >= 0 && static_cast<size_t>(t[c]) < v.size(), "mesh",
              "triangle " + std::to_string(k) + " references vertex " + std::to_string(t[c]) +
                  " but the mesh has " + std::to_string(v.size()) + " vertices");
    }
    total += 0.5 * (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).norm();
    cumulative[k] = total;
  }
  Require(std::isfinite(total) && total > 0.0, "mesh",
          "total surface area is zero or not finite (degenerate triangles or non-finite vertices)");

  std::mt19937 rng(seed);
  std::vector<Eigen::Vector3d> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double x = Uniform01(rng) * total;
    // upper_bound skips zero-area triangles (their cumulative value equals their predecessor's);
    // the clamp guards against x rounding up to `total`.
    size_t k = std::upper_bound(cumulative.begin(), cumulative.end(), x) - cumulative.begin();
    k = std::min(k, tri.size() - 1);
    const Eigen::Vector3i& t = tri[k];
    // sqrt-barycentric trick: s = sqrt(r1) makes the density uniform over the triangle instead of
    // concentrated at vertex a (Osada et al. 2002, "Shape distributions", eq. 1).
    const double s = std::sqrt(Uniform01(rng));
    const double r2 = Uniform01(rng);
    out.push_back((1.0 - s) * v[t[0]] + s * (1.0 - r2) * v[t[1]] + s * r2 * v[t[2]]);
  }
  return out;
}

}  // namespace hippo
