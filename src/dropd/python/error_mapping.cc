// Python sees DropD's error tiers as built-in exception types, with the CLI's messages unchanged:
// a missing file is FileNotFoundError, any other bad input or configuration ValueError, and a
// model that does not load (or a failure of the run itself) RuntimeError.

#include <pybind11/pybind11.h>

#include <exception>
#include <string>

#include "dropd/core/errors.h"
#include "dropd/python/bindings.h"

namespace dropd::python {
namespace {

// The project's "file not found" / "folder not found" / "... file does not exist" messages
// (core/regular_file.cc, io readers, map files, model loaders).
bool IsMissingFile(const std::string& message) {
  return message.find("not found") != std::string::npos ||
         message.find("does not exist") != std::string::npos;
}

void SetError(PyObject* type, const std::exception& e) { PyErr_SetString(type, e.what()); }

}  // namespace

void RegisterErrorMapping() {
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ModelError& e) {
      SetError(IsMissingFile(e.what()) ? PyExc_FileNotFoundError : PyExc_RuntimeError, e);
    } catch (const InputError& e) {
      SetError(IsMissingFile(e.what()) ? PyExc_FileNotFoundError : PyExc_ValueError, e);
    } catch (const Error& e) {
      SetError(PyExc_ValueError, e);  // ConfigError and any other bad input
    }
  });
}

}  // namespace dropd::python
