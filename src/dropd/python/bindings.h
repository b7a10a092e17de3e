#pragma once

// The parts of the `dropd` Python module (module.cc), each registered by its own file: the
// exception mapping, dropd.System, the evaluator and the perception networks. docs/python.md.

#include <pybind11/pybind11.h>

namespace dropd::python {

// dropd::Error subclasses -> ValueError / FileNotFoundError / RuntimeError (error_mapping.cc).
void RegisterErrorMapping();
void RegisterSystem(pybind11::module_& m);
void RegisterEval(pybind11::module_& m);
void RegisterPerception(pybind11::module_& m);

}  // namespace dropd::python
