// Segmentation: the weight-free tabletop segmenter (what `--mask tabletop`
// and a live camera's first frame use).

#include <pybind11/stl.h>

#include "convert.h"
#include "hippo/segment/segment.h"

namespace hippo::py_bind {

void BindSegment(py::module_& m) {
  m.def(
      "segment_tabletop",
      [](const RgbdFrame& frame, const py::object& prompt) -> py::object {
        Prompt p;
        if (!prompt.is_none()) {
          const auto uv = prompt.cast<std::pair<int, int>>();
          p.pixel = Eigen::Vector2i(uv.first, uv.second);
        }
        const TabletopResult r = SegmentTabletop(frame, p);
        if (!r.ok()) return py::none();
        return MaskArray(r.mask);
      },
      py::arg("frame"), py::arg("prompt") = py::none(),
      "support plane removed, clusters of the rest; the one under prompt (u, v) or the most central: "
      "HxW uint8 mask, or None when no object stands on a plane");
}

}  // namespace hippo::py_bind
