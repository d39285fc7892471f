// pbpr._pbpr: libpbpr for Python (docs/python.md). The pure-Python part,
// python/pbpr/__init__.py, re-exports these names and adds turntable().
//
// Exceptions keep the library's messages (arguments.cpp): pbpr::UsageError
// (a value the caller chose: an unknown style key, a bad size) is
// ValueError, ContextError and GlError are pbpr.ContextError and
// pbpr.GlError, every other exception pbpr.Error (a RuntimeError: input
// data, a runtime failure). Arguments are checked at the call (TypeError,
// ValueError, OverflowError naming the parameter). The library has no type
// of its own for file problems; pbpr.load(), render() and read_image()
// raise FileNotFoundError, IsADirectoryError or PermissionError (OSError)
// where the file is missing, a folder or unreadable (cloud.cpp).

#include <pbpr/version.h>

#include "arguments.h"
#include "bindings.h"
#include "gil.h"

PYBIND11_MODULE(_pbpr, m) {
  m.doc() = "libpbpr: point-based painterly rendering (the compiled part of the package pbpr)";
  m.attr("__version__") = pbpr::runtimeVersion();
  pbpr::python::registerErrors(m);
  pbpr::python::registerShutdownWait();
  pbpr::python::bindCloud(m);
  pbpr::python::bindStyle(m);
  pbpr::python::bindRenderer(m);
  pbpr::python::bindCameraPath(m);  // after Renderer: adds Renderer.render_path
  pbpr::python::bindImages(m);
  pbpr::python::bindFrontDoor(m);
}
