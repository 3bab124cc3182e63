#pragma once
// Small statistics shared by evaluation, benchmarks and the CLI.
#include <algorithm>
#include <limits>
#include <vector>

namespace hippo {

// The upper median (element size/2 in sorted order); NaN when empty.
inline double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The arithmetic mean; NaN when empty.
inline double Mean(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0;
  for (double x : v) s += x;
  return s / v.size();
}

}  // namespace hippo
