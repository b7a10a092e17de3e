// The `dropd` Python extension module: DropD-SLAM from Python (docs/python.md).

#include <pybind11/pybind11.h>

#include "dropd/python/bindings.h"

PYBIND11_MODULE(dropd, m) {
  m.doc() =
      "DropD-SLAM: monocular SLAM with predicted metric depth, learned keypoints and "
      "dynamic-object "
      "masks. See docs/python.md.";
  dropd::python::RegisterErrorMapping();
  dropd::python::RegisterSystem(m);
  dropd::python::RegisterEval(m);
  dropd::python::RegisterPerception(m);
}
