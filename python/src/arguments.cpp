// Argument conversion, the module's exception types and their translator
// (arguments.h).

#include "arguments.h"

#include <pbpr/error.h>

#include <pybind11/numpy.h>

#include <climits>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>

namespace pbpr::python {
namespace {

ErrorTypes& mutableErrorTypes() {
  static ErrorTypes types;
  return types;
}

PyObject* newErrorType(py::module_& m, const char* name, PyObject* base, const char* doc) {
  const std::string qualified = std::string("pbpr.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base, nullptr);
  if (type == nullptr) throw py::error_already_set();
  m.add_object(name, py::handle(type));  // the module keeps a reference
  return type;
}

// Sets `type` with the message; for a translator, which must not throw.
void setError(PyObject* type, const char* message) {
  PyErr_SetObject(type, textOf(message).ptr());
}

void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const py::error_already_set&) {
    throw;  // pybind11's own translators
  } catch (const py::builtin_exception&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;  // MemoryError
  } catch (const UsageError& e) {
    setError(PyExc_ValueError, e.what());
  } catch (const ContextError& e) {
    setError(errorTypes().context, e.what());
  } catch (const GlError& e) {
    setError(errorTypes().gl, e.what());
  } catch (const std::exception& e) {
    // pbpr::Error, and what the libraries underneath throw (OpenCV, JSON).
    setError(errorTypes().error, e.what());
  }
}

[[noreturn]] void typeError(const char* name, const char* expected, const py::handle& got) {
  raise(PyExc_TypeError, std::string(name) + ": expected " + expected + ", got " + typeName(got));
}

// `obj` as a Python int (int, numpy integers: __index__), else TypeError.
py::int_ integerObject(const py::handle& obj, const char* name) {
  if (PyBool_Check(obj.ptr()) || !PyIndex_Check(obj.ptr())) typeError(name, "an integer", obj);
  return py::reinterpret_steal<py::int_>(PyNumber_Index(obj.ptr()));
}

}  // namespace

const ErrorTypes& errorTypes() {
  return mutableErrorTypes();
}

void registerErrors(py::module_& m) {
  ErrorTypes& t = mutableErrorTypes();
  t.error = newErrorType(m, "Error", PyExc_RuntimeError,
                         "A failure the library reports: input data, GL, no context.");
  t.context = newErrorType(m, "ContextError", t.error,
                           "No GL context could be made; the message lists the backends tried.");
  t.gl =
      newErrorType(m, "GlError", t.error, "A GL call or object failed (a shader, a framebuffer).");
  py::register_exception_translator(&translate);
}

py::str textOf(const std::string& text) {
  PyObject* s =
      PyUnicode_DecodeUTF8(text.data(), static_cast<Py_ssize_t>(text.size()), "backslashreplace");
  if (s == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::str>(s);
}

void raise(PyObject* type, const std::string& message) {
  PyErr_SetObject(type, textOf(message).ptr());
  throw py::error_already_set();
}

std::string typeName(const py::handle& obj) {
  const py::handle type = py::type::handle_of(obj);
  const std::string name = py::str(type.attr("__qualname__"));
  const std::string module = py::str(type.attr("__module__"));
  return module == "builtins" ? name : module + "." + name;
}

double numberArg(const py::handle& obj, const char* name) {
  const bool number = PyFloat_Check(obj.ptr()) || PyLong_Check(obj.ptr()) ||
                      (!PyUnicode_Check(obj.ptr()) && !PyBytes_Check(obj.ptr()) &&
                       PyNumber_Check(obj.ptr()) && py::hasattr(obj, "__float__"));
  if (!number || PyBool_Check(obj.ptr())) typeError(name, "a number", obj);
  const double v = PyFloat_AsDouble(obj.ptr());
  if (v == -1.0 && PyErr_Occurred()) {  // an int beyond a double
    PyErr_Clear();
    raise(PyExc_OverflowError, std::string(name) + ": the integer is beyond a 64-bit float");
  }
  return v;
}

float finiteFloatArg(const py::handle& obj, const char* name) {
  const double v = numberArg(obj, name);
  if (!std::isfinite(v) || std::abs(v) > std::numeric_limits<float>::max()) {
    raise(PyExc_ValueError, std::string(name) + ": expected a finite number (at most 3.4e38 in " +
                                "magnitude), got " + std::string(py::repr(obj)));
  }
  return static_cast<float>(v);
}

long long integerArg(const py::handle& obj, const char* name, long long lo, long long hi) {
  const py::int_ value = integerObject(obj, name);
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
  if (overflow != 0 || v < lo || v > hi) {
    raise(PyExc_ValueError, std::string(name) + " must be in " + std::to_string(lo) + " .. " +
                                std::to_string(hi) + ", got " +
                                py::str(py::handle(value)).cast<std::string>());
  }
  return v;
}

int intArg(const py::handle& obj, const char* name) {
  const py::int_ value = integerObject(obj, name);
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
  if (overflow != 0 || v < INT_MIN || v > INT_MAX) {
    raise(PyExc_OverflowError, std::string(name) + ": " +
                                   py::str(py::handle(value)).cast<std::string>() +
                                   " does not fit a 32-bit integer");
  }
  return static_cast<int>(v);
}

std::string stringArg(const py::handle& obj, const char* name) {
  if (!PyUnicode_Check(obj.ptr())) typeError(name, "a str", obj);
  Py_ssize_t size = 0;
  const char* utf8 = PyUnicode_AsUTF8AndSize(obj.ptr(), &size);
  if (utf8 == nullptr) {
    PyErr_Clear();
    raise(PyExc_ValueError, std::string(name) + ": " + std::string(py::repr(obj)) +
                                " is not valid text (it holds a lone surrogate)");
  }
  return std::string(utf8, static_cast<std::size_t>(size));
}

std::string pathArg(const py::handle& obj, const char* name) {
  const bool pathLike =
      PyUnicode_Check(obj.ptr()) || PyBytes_Check(obj.ptr()) || py::hasattr(obj, "__fspath__");
  if (!pathLike) typeError(name, "a path (str, bytes or os.PathLike)", obj);
  const py::bytes encoded = py::module_::import("os").attr("fsencode")(obj);
  const std::string path = encoded;
  if (path.find('\0') != std::string::npos) {
    raise(PyExc_ValueError,
          std::string(name) + ": " + std::string(py::repr(obj)) + " contains a NUL byte");
  }
  if (path.empty()) raise(PyExc_ValueError, std::string(name) + ": the path is empty");
  return path;
}

glm::dvec3 vec3Arg(const py::handle& obj, const std::string& name) {
  if (obj.is_none() || PyUnicode_Check(obj.ptr()) || PyBytes_Check(obj.ptr()) ||
      !(PySequence_Check(obj.ptr()) || py::isinstance<py::array>(obj))) {
    raise(PyExc_TypeError, name + ": expected three numbers (x, y, z), got " + typeName(obj));
  }
  const py::array a = py::array::ensure(obj);  // null when numpy cannot
  const std::string shown = py::repr(obj);
  if (!a || a.ndim() != 1 || a.shape(0) != 3 || !std::strchr("fiu", a.dtype().kind())) {
    raise(PyExc_ValueError, name + ": expected three numbers (x, y, z), got " + shown);
  }
  const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  const glm::dvec3 v(d.at(0), d.at(1), d.at(2));
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
    raise(PyExc_ValueError, name + ": expected finite numbers, got " + shown);
  }
  return v;
}

float fovArg(const py::handle& obj, const std::string& name) {
  const float fov = finiteFloatArg(obj, name.c_str());
  if (!(fov > 0.0f && fov < 180.0f)) {
    raise(PyExc_ValueError,
          name + ": expected degrees in (0, 180), got " + std::string(py::repr(obj)));
  }
  return fov;
}

Camera cameraArg(const py::handle& obj, const char* name) {
  if (!py::isinstance<Camera>(obj)) typeError(name, "a pbpr.Camera", obj);
  return obj.cast<Camera>();
}

std::shared_ptr<const PointCloud> cloudArg(const py::handle& obj, const char* name) {
  if (!py::isinstance<PointCloud>(obj)) typeError(name, "a pbpr.PointCloud", obj);
  return obj.cast<std::shared_ptr<PointCloud>>();
}

}  // namespace pbpr::python
