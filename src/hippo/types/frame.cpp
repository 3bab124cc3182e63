#include "hippo/types/frame.h"

#include <vector>

#include <string>

#include "hippo/util/error.h"

namespace hippo {

void RgbdFrame::Check() const {
  camera.Check();
  const std::string where = "frame " + std::to_string(im_id);
  auto size_str = [](int w, int h) { return std::to_string(w) + "x" + std::to_string(h); };
  const std::string cam = size_str(camera.width, camera.height);
  Require(color.empty() || (color.SameSize(camera.width, camera.height) && color.channels == 3),
          where, "colour image is " + size_str(color.width, color.height) + ", camera is " + cam);
  Require(depth.SameSize(camera.width, camera.height), where,
          "depth image is " + size_str(depth.width, depth.height) + ", camera is " + cam);
  Require(mask.empty() || mask.SameSize(camera.width, camera.height), where,
          "mask is " + size_str(mask.width, mask.height) + ", camera is " + cam);
}

DepthImage DepthFromRaw(const Image<uint16_t>& raw, double depth_scale_mm) {
  // counts / (counts per metre), correctly rounded: the same depth in two
  // units whose ratio is whole (1 mm PNGs and TUM's 1/5000 m) gives the same
  // floats, so one sequence in two layouts tracks identically. A table, as a
  // division per pixel costs more than the lookup.
  const double counts_per_m = 1000.0 / depth_scale_mm;
  std::vector<float> to_m(65536);
  for (size_t v = 0; v < to_m.size(); ++v) to_m[v] = float(double(v) / counts_per_m);
  DepthImage d(raw.width, raw.height, 1);
  for (size_t i = 0; i < raw.data.size(); ++i) d.data[i] = to_m[raw.data[i]];
  return d;
}

}  // namespace hippo
