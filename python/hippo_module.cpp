// The Python module `hippo`: a thin layer over the same C++ pipeline the CLI
// drives. Option structs are bound field by field (Python's config *is* the
// C++ struct), one file per stage (bind_<stage>.cpp); frames and meshes cross
// as numpy arrays (convert.h).
#include "convert.h"
#include "hippo/util/error.h"

PYBIND11_MODULE(hippo, m) {
  namespace py = pybind11;
  using namespace hippo::py_bind;
  m.doc() =
      "hippo: model-free 6D object pose estimation and tracking (HIPPo), the C++ pipeline from "
      "Python";
  py::register_exception<hippo::InputError>(m, "InputError", PyExc_ValueError);
  BindTypes(m);
  BindGeometry(m);
  BindSegment(m);
  BindDreamer(m);
  BindTrack(m);
  BindUpdate(m);
  BindPipeline(m);
  BindEval(m);
}
