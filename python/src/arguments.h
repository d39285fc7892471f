#pragma once
// Arguments from Python, checked at the call. Each converter takes the
// object as the caller passed it and the parameter's name, and raises
// TypeError for a wrong type, ValueError for a bad value and OverflowError
// for an integer no C++ type holds, the message naming the parameter; the
// bindings take py::object parameters and convert them here, so that no
// pybind11 cast message reaches a caller. Also the module's exception
// types (pbpr.Error and its subclasses) and raising with text that may
// hold bytes that are not UTF-8 (a file's name, a file's bytes). All need
// the GIL.

#include <pybind11/pybind11.h>

#include <pbpr/camera.h>
#include <pbpr/point_cloud.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace pbpr::python {

namespace py = pybind11;

/// The module's exception types: pbpr.Error (a RuntimeError: input data or
/// a runtime failure), pbpr.ContextError and pbpr.GlError (its subclasses).
/// Made once, by registerErrors() at import.
struct ErrorTypes {
  PyObject* error = nullptr;
  PyObject* context = nullptr;
  PyObject* gl = nullptr;
};
const ErrorTypes& errorTypes();

/// Makes the exception types, adds them to `m` and installs the translator
/// from the library's exceptions (docs/python.md, "Errors").
void registerErrors(py::module_& m);

/// `text` as a Python str: UTF-8, bytes that are not UTF-8 as \xNN escapes.
py::str textOf(const std::string& text);

/// Sets a Python exception of `type` with `message` (bytes that are not
/// UTF-8 escaped, see textOf) and throws py::error_already_set.
[[noreturn]] void raise(PyObject* type, const std::string& message);

/// "float", "NoneType", "numpy.ndarray": what the caller passed.
std::string typeName(const py::handle& obj);

/// A real number: int, float or a numpy scalar (not a bool, str or None).
double numberArg(const py::handle& obj, const char* name);

/// A finite number that a float holds.
float finiteFloatArg(const py::handle& obj, const char* name);

/// An integer (int or numpy integer; not a bool or float) in lo .. hi, else
/// ValueError naming the range.
long long integerArg(const py::handle& obj, const char* name, long long lo, long long hi);

/// An integer a C int holds (the value is the library's to check), else
/// OverflowError.
int intArg(const py::handle& obj, const char* name);

/// A str, as UTF-8.
std::string stringArg(const py::handle& obj, const char* name);

/// A file's path: str, bytes or os.PathLike, as the file system's bytes
/// (os.fsencode: a name that is not UTF-8 arrives whole); a NUL byte is a
/// ValueError.
std::string pathArg(const py::handle& obj, const char* name);

/// Three finite numbers (a sequence or a numpy array of 3): a TypeError for
/// what is no sequence of numbers (None, a str), else a ValueError naming
/// the argument.
glm::dvec3 vec3Arg(const py::handle& obj, const std::string& name);

/// A vertical field of view in degrees, in (0, 180).
float fovArg(const py::handle& obj, const std::string& name);

/// A pbpr.Camera (a copy).
Camera cameraArg(const py::handle& obj, const char* name);

/// A pbpr.PointCloud, shared with the Python object.
std::shared_ptr<const PointCloud> cloudArg(const py::handle& obj, const char* name);

}  // namespace pbpr::python
