#include "hippo/geometry/distance_transform.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hippo/util/parallel.h"

namespace hippo {

namespace {

// 1-D squared distance transform of f (Felzenszwalb & Huttenlocher 2012):
// the lower envelope of the parabolas (q - p)² + f[p].
void Edt1d(const std::vector<double>& f, std::vector<double>* d, std::vector<int>* v,
           std::vector<double>* z) {
  const int n = int(f.size());
  const double inf = std::numeric_limits<double>::infinity();
  auto cross = [&](int q, int p) {
    return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
  };
  int k = 0;
  (*v)[0] = 0;
  (*z)[0] = -inf;
  (*z)[1] = inf;
  for (int q = 1; q < n; ++q) {
    double s = cross(q, (*v)[k]);
    while (s <= (*z)[k]) {
      --k;
      s = cross(q, (*v)[k]);
    }
    ++k;
    (*v)[k] = q;
    (*z)[k] = s;
    (*z)[k + 1] = inf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while ((*z)[k + 1] < q) ++k;
    const int p = (*v)[k];
    (*d)[q] = double(q - p) * (q - p) + f[p];
  }
}

// Squared distance of every pixel to the nearest pixel where (mask != 0) == target.
Image<float> SquaredDistanceTo(const MaskImage& m, bool target) {
  const int w = m.width, h = m.height;
  const double far = 1e10;  // larger than any squared image distance, exact in double
  Image<float> out(w, h, 1, 0.f);
  const int n = std::max(w, h);
  std::vector<double> f(n), d(n), z(n + 1);
  std::vector<int> v(n);
  // Columns: on a binary image the 1-D transform is the distance to the
  // nearest target pixel above or below, found by two sweeps.
  std::vector<int> up(h);
  for (int x = 0; x < w; ++x) {
    int last = -1;
    for (int y = 0; y < h; ++y) {
      if ((m.at(x, y) != 0) == target) last = y;
      up[y] = last;
    }
    last = -1;
    for (int y = h - 1; y >= 0; --y) {
      if ((m.at(x, y) != 0) == target) last = y;
      int dist = -1;
      if (up[y] >= 0) dist = y - up[y];
      if (last >= 0 && (dist < 0 || last - y < dist)) dist = last - y;
      out.at(x, y) = dist < 0 ? float(far) : float(dist) * float(dist);
    }
  }
  for (int y = 0; y < h; ++y) {
    f.resize(w), d.resize(w);
    for (int x = 0; x < w; ++x) f[x] = out.at(x, y);
    Edt1d(f, &d, &v, &z);
    for (int x = 0; x < w; ++x) out.at(x, y) = float(std::min(d[x], far));
  }
  return out;
}


}  // namespace

Image<float> SignedDistancePx(const MaskImage& mask) {
  Image<float> to_in, to_out;  // independent: one per thread
  ParallelFor(2, [&](int i) { (i == 0 ? to_in : to_out) = SquaredDistanceTo(mask, i == 0); });
  Image<float> sd(mask.width, mask.height, 1, 0.f);
  for (size_t i = 0; i < sd.data.size(); ++i)
    sd.data[i] = mask.data[i] ? -std::sqrt(to_out.data[i]) + 0.5f : std::sqrt(to_in.data[i]) - 0.5f;
  return sd;
}

}  // namespace hippo
