// pbpr._pbpr: libpbpr for Python (docs/python.md). The pure-Python part,
// python/pbpr/__init__.py, re-exports these names and adds turntable().
//
// Exceptions keep the library's messages: pbpr::UsageError (a value the
// caller chose: an unknown style key, a bad size) is ValueError, every other
// pbpr::Error (input data, GL, no context) RuntimeError. The library has no
// type of its own for file problems; pbpr.load() and read_image() raise FileNotFoundError,
// IsADirectoryError or PermissionError (OSError) where the file is missing,
// a folder or unreadable (cloud.cpp).

#include <pbpr/error.h>
#include <pbpr/version.h>

#include "bindings.h"

PYBIND11_MODULE(_pbpr, m) {
  namespace py = pybind11;
  m.doc() = "libpbpr: point-based painterly rendering (the compiled part of the package pbpr)";
  m.attr("__version__") = pbpr::runtimeVersion();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const pbpr::UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const pbpr::Error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  pbpr::python::bindCloud(m);
  pbpr::python::bindStyle(m);
  pbpr::python::bindRenderer(m);
  pbpr::python::bindImages(m);
  pbpr::python::bindFrontDoor(m);
}
