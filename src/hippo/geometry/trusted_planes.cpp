#include "hippo/geometry/trusted_planes.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "hippo/util/error.h"

namespace hippo {

TrustedPlanes::TrustedPlanes(const DepthImage& depth, const MaskImage& trusted, int u0, int v0,
                             int u1, int v1)
    : u0_(std::clamp(u0, 0, depth.width)),
      v0_(std::clamp(v0, 0, depth.height)),
      w_(std::max(u0_, std::min(u1, depth.width)) - u0_ + 1),
      h_(std::max(v0_, std::min(v1, depth.height)) - v0_ + 1),
      sums_(size_t(w_) * h_) {
  Require(trusted.SameSize(depth.width, depth.height), "hull prior",
          "trusted mask and depth differ in size");
  for (int y = 0; y + 1 < h_; ++y) {
    Moments row{};
    const int v = v0_ + y;
    for (int x = 0; x + 1 < w_; ++x) {
      const int u = u0_ + x;
      const double z = depth.at(u, v);
      if (trusted.at(u, v) && z > 0) {
        const std::array<double, 9> m = {
            1, double(u), double(v), double(u) * u, double(u) * v, double(v) * v, z, u * z, v * z};
        for (int k = 0; k < 9; ++k) row[k] += m[k];
      }
      const Moments& above = At(x + 1, y);
      Moments& here = sums_[size_t(y + 1) * w_ + x + 1];
      for (int k = 0; k < 9; ++k) here[k] = above[k] + row[k];
    }
  }
}

double TrustedPlanes::DepthAt(int u, int v, int r, double fallback, double max_step) const {
  // Table corners of the window (the table's row and column 0 are zeros).
  const int x0 = std::clamp(u - r - u0_, 0, w_ - 1), y0 = std::clamp(v - r - v0_, 0, h_ - 1);
  const int x1 = std::clamp(u + r + 1 - u0_, 0, w_ - 1),
            y1 = std::clamp(v + r + 1 - v0_, 0, h_ - 1);
  Moments m;
  for (int k = 0; k < 9; ++k) m[k] = At(x1, y1)[k] - At(x0, y1)[k] - At(x1, y0)[k] + At(x0, y0)[k];
  const double n = m[0];
  if (n < 6) return fallback;
  // Moments about (u, v): the intercept is the depth at the pixel.
  const double su = m[1] - u * n, sv = m[2] - v * n;
  const double suu = m[3] - 2 * u * m[1] + double(u) * u * n;
  const double suv = m[4] - u * m[2] - v * m[1] + double(u) * v * n;
  const double svv = m[5] - 2 * v * m[2] + double(v) * v * n;
  const double sz = m[6], suz = m[7] - u * m[6], svz = m[8] - v * m[6];
  Eigen::Matrix3d A;
  A << n, su, sv, su, suu, suv, sv, suv, svv;
  if (A.determinant() < 1e-6 * std::pow(A.trace(), 3)) return fallback;
  const double z = A.ldlt().solve(Eigen::Vector3d(sz, suz, svz))(0);
  return std::clamp(z, fallback - max_step, fallback + max_step);
}

}  // namespace hippo
