// pbpr.PointCloud and pbpr.load(): clouds from numpy arrays and from files.

#include <unistd.h>

#include <pbpr/denoise.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/world_points.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>

#include <pybind11/stl.h>

#include "arguments.h"
#include "bindings.h"
#include "gil.h"

namespace pbpr::python {
namespace {

std::string dtypeText(const py::array& a) {
  return py::str(a.dtype()).cast<std::string>();
}

// `obj` as a numpy array (lists too), else a TypeError naming `name`.
py::array asArray(const py::object& obj, const char* name) {
  const bool text = PyUnicode_Check(obj.ptr()) || PyBytes_Check(obj.ptr());
  if (!obj.is_none() && !text) {
    py::array a = py::array::ensure(obj);  // null when numpy cannot
    if (a && a.dtype().kind() != 'O') return a;
  }
  raise(PyExc_TypeError, std::string(name) + ": expected a numpy array, got " + typeName(obj));
}

bool isReal(const py::array& a) {
  const char kind = a.dtype().kind();
  return kind == 'f' || kind == 'i' || kind == 'u';
}

std::vector<glm::dvec3> readPoints(const py::object& obj) {
  const py::array a = asArray(obj, "points");
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw py::value_error("points: expected an N x 3 array, got shape " + shapeText(a));
  if (!isReal(a))
    throw py::value_error("points: expected float32 or float64 values, got " + dtypeText(a));
  if (a.shape(0) == 0) throw py::value_error("points: the array holds no point (shape (0, 3))");
  const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  std::vector<glm::dvec3> out(static_cast<std::size_t>(a.shape(0)));
  std::copy_n(d.data(), 3 * out.size(), &out[0].x);
  return out;
}

std::vector<glm::u8vec3> readColors(const py::object& obj, std::size_t n) {
  const py::array a = asArray(obj, "colors");
  if (a.ndim() != 2 || a.shape(1) != 3 || static_cast<std::size_t>(a.shape(0)) != n) {
    throw py::value_error("colors: expected an N x 3 array for " + std::to_string(n) +
                          " points, got shape " + shapeText(a));
  }
  if (a.dtype().kind() != 'u' || a.itemsize() != 1) {
    throw py::value_error("colors: expected uint8 RGB (0..255), got " + dtypeText(a) +
                          " (for floats in [0, 1]: (c * 255).round().astype(numpy.uint8))");
  }
  const auto c = py::array_t<std::uint8_t, py::array::c_style>::ensure(a);
  std::vector<glm::u8vec3> out(n);
  std::copy_n(c.data(), 3 * n, &out[0].x);
  return out;
}

std::vector<float> readIntensity(const py::object& obj, std::size_t n) {
  const py::array a = asArray(obj, "intensity");
  if (a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n) {
    throw py::value_error("intensity: expected " + std::to_string(n) +
                          " values (shape (N,)), got shape " + shapeText(a));
  }
  if (!isReal(a)) throw py::value_error("intensity: expected numbers, got " + dtypeText(a));
  const auto v = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
  return std::vector<float>(v.data(), v.data() + n);
}

// The caller's point `index` (at `p`) overflows its float position: said
// in the array's own coordinates.
std::string overflowText(const glm::dvec3& p, std::size_t index) {
  std::ostringstream m;
  m.precision(6);
  m << "points: point " << index << " (" << p.x << ", " << p.y << ", " << p.z
    << ") overflows 32-bit positions (a float holds at most " << std::numeric_limits<float>::max()
    << "; the cloud's positions are float32)";
  return m.str();
}

// A NaN intensity counts as none (the point takes the material colour when
// colouring by intensity): said once, as a Python warning, like a file's.
void warnNanIntensities(const std::vector<float>& intensities) {
  const auto nan =
      std::count_if(intensities.begin(), intensities.end(), [](float v) { return std::isnan(v); });
  if (nan == 0) return;
  const std::string text = "intensity: " + std::to_string(nan) + " of the " +
                           std::to_string(intensities.size()) +
                           " points have a NaN intensity, which counts as none: colour by "
                           "intensity leaves them out of the range and draws them in the "
                           "material colour";
  py::module_::import("warnings").attr("warn")(text, py::arg("stacklevel") = 2);
}

std::shared_ptr<PointCloud> cloudFromArrays(const py::object& points, const py::object& colors,
                                            const py::object& intensity) {
  const std::vector<glm::dvec3> world = readPoints(points);
  std::vector<glm::u8vec3> colorValues;
  std::vector<float> intensityValues;
  if (!colors.is_none()) colorValues = readColors(colors, world.size());
  if (!intensity.is_none()) intensityValues = readIntensity(intensity, world.size());
  auto cloud = std::make_shared<PointCloud>();
  std::optional<std::size_t> overflow;
  {
    const GilRelease release;
    try {
      // "points": what validate() names in its errors.
      *cloud = cloudFromWorld(world, "points");
    } catch (const PositionOverflowError& e) {
      overflow = e.index;
    }
    cloud->scans.push_back({"numpy array", world.size(), 0, 0, 0.0});
  }
  if (overflow) raise(PyExc_ValueError, overflowText(world[*overflow], *overflow));
  cloud->colors = std::move(colorValues);
  cloud->intensities = std::move(intensityValues);
  warnNanIntensities(cloud->intensities);
  try {
    cloud->validate();
  } catch (const Error& e) {
    raise(PyExc_ValueError, e.what());  // a value of the caller's array: not finite, too far
  }
  const GilRelease release;
  computeSamplingInterval(*cloud);  // as loadInputs does: pass one's gamma and s depend on it
  return cloud;
}

std::vector<std::string> inputList(const py::object& path) {
  std::vector<std::string> inputs;
  if (py::isinstance<py::list>(path) || py::isinstance<py::tuple>(path)) {
    for (const py::handle item : path) inputs.push_back(pathArg(item, "path"));
    if (inputs.empty()) throw py::value_error("path: an empty list of inputs");
  } else {
    inputs.push_back(pathArg(path, "path"));
  }
  return inputs;
}

std::shared_ptr<PointCloud> load(const py::object& path, const py::object& denoise, bool strict) {
  const std::vector<std::string> inputs = inputList(path);
  LoadOptions options;
  options.strict = strict;
  if (!denoise.is_none()) {
    options.denoise = DenoiseOptions::parse(stringArg(denoise, "denoise"));
    options.denoise.validate();
  }
  auto cloud = std::make_shared<PointCloud>();
  LoadReport report;
  try {
    const GilRelease release;
    *cloud = loadInputs(inputs, options, &report);
  } catch (const UsageError&) {
    throw;
  } catch (const Error& e) {
    raiseIfFileProblem(inputs, e);
    throw;
  }
  const py::object warn = py::module_::import("warnings").attr("warn");
  for (const std::string& w : report.warnings) warn(textOf(w), py::arg("stacklevel") = 2);
  return cloud;
}

// World coordinates of the points, N x 3 float64.
py::array_t<double> worldPoints(const PointCloud& c) {
  py::array_t<double> out({static_cast<py::ssize_t>(c.size()), py::ssize_t{3}});
  double* d = out.mutable_data();
  for (std::size_t i = 0; i < c.size(); ++i) {
    const glm::dvec3 p = c.world(i);
    d[3 * i] = p.x;
    d[3 * i + 1] = p.y;
    d[3 * i + 2] = p.z;
  }
  return out;
}

template <typename T, int N>
py::object vectorArray(const std::vector<glm::vec<N, T>>& v) {
  if (v.empty()) return py::none();
  py::array_t<T> out({static_cast<py::ssize_t>(v.size()), py::ssize_t{N}});
  std::copy_n(&v[0].x, N * v.size(), out.mutable_data());
  return std::move(out);
}

// The Gaussians' rotations as rows of w x y z.
py::object splatRotations(const PointCloud& c) {
  if (c.splatRotations.empty()) return py::none();
  py::array_t<float> out({static_cast<py::ssize_t>(c.size()), py::ssize_t{4}});
  float* p = out.mutable_data();
  for (const glm::quat& q : c.splatRotations) {
    *p++ = q.w;
    *p++ = q.x;
    *p++ = q.y;
    *p++ = q.z;
  }
  return std::move(out);
}

std::string cloudRepr(const PointCloud& c) {
  std::ostringstream s;
  s << "<pbpr.PointCloud " << c.name << ": " << c.size() << " points";
  if (c.hasColor()) s << ", colours";
  if (c.hasIntensity()) s << ", intensity";
  if (c.hasNormals()) s << ", normals";
  if (c.hasSplats()) s << ", Gaussian splats";
  s << ", sampling interval " << c.samplingInterval << ">";
  return s.str();
}

}  // namespace

void raiseIfFileProblem(const std::vector<std::string>& inputs, const std::exception& e) {
  namespace fs = std::filesystem;
  const std::string message = e.what();
  for (const std::string& input : inputs) {
    if (isBuiltinInput(input) || message.find(input) == std::string::npos) continue;
    std::error_code ec;
    const fs::file_status st = fs::status(input, ec);
    PyObject* type = nullptr;
    if (!fs::exists(st)) {
      type = PyExc_FileNotFoundError;
    } else if (fs::is_directory(st)) {
      type = PyExc_IsADirectoryError;
    } else if (::access(input.c_str(), R_OK) != 0) {
      type = PyExc_PermissionError;
    }
    if (type != nullptr) raise(type, message);
  }
}

namespace {

// pbpr.formats(): the format table, a dict a row.
py::list formatRows() {
  py::list rows;
  for (const FormatInfo& f : formats()) {
    py::dict row;
    row["name"] = f.name;
    row["description"] = f.description;
    row["extensions"] = f.extensions;
    row["signature"] = f.signature;
    row["yields"] = f.yields;
    row["readers"] = f.readers;
    row["reads"] = f.reads;
    row["writes"] = f.writes;
    rows.append(row);
  }
  return rows;
}

void bindLoading(py::module_& m) {
  m.def("load", &load, py::arg("path"), py::arg("denoise") = py::none(), py::arg("strict") = false,
        R"doc(
Loads a point file (PLY, PCD, LAS, PTX, E57, XYZ/TXT/PTS/CSV, OBJ vertices,
Stanford .conf), a list of them (merged, each a scan) or builtin:NAME
(e.g. "builtin:scene"), as pbpr-batch does. denoise: None, or a spec as
--denoise takes ("light", "strong", "sor,ror", ...).

A missing file raises FileNotFoundError (a folder IsADirectoryError, an
unreadable file PermissionError), a file the readers refuse RuntimeError,
an unknown builtin or denoise step ValueError; the messages name the file.
The reader's warnings are Python warnings; strict=True makes them errors.)doc");
  m.def("formats", &formatRows, R"doc(
The file formats load() knows, one dict per format (as `pbpr-batch formats`
prints them): name, description, extensions, signature (what the probe of
the first bytes looks for), yields, readers, reads, writes.)doc");
}

}  // namespace

void bindCloud(py::module_& m) {
  py::class_<PointCloud, std::shared_ptr<PointCloud>>(m, "PointCloud", R"doc(
A point set: positions (float64 world coordinates in and out; stored as
float32 relative to a float64 origin, as the library's readers store a
file), optional RGB colours and intensities.

PointCloud(points, colors=None, intensity=None): points N x 3 (float32 or
float64), colors N x 3 uint8 RGB, intensity N numbers. Bad shapes, types or
non-finite points raise ValueError naming the argument.)doc")
      .def(py::init(&cloudFromArrays), py::arg("points"), py::arg("colors") = py::none(),
           py::arg("intensity") = py::none())
      .def("__len__", &PointCloud::size)
      .def("__repr__", [](const PointCloud& c) { return textOf(cloudRepr(c)); })
      .def_property_readonly(
          "bounds",
          [](const PointCloud& c) {
            const Bounds b = c.bounds();
            py::array_t<double> out({py::ssize_t{2}, py::ssize_t{3}});
            auto r = out.mutable_unchecked<2>();
            for (int k = 0; k < 3; ++k) {
              r(0, k) = b.empty ? 0.0 : c.origin[k] + b.min[k];
              r(1, k) = b.empty ? 0.0 : c.origin[k] + b.max[k];
            }
            return out;
          },
          "2 x 3 float64: the minimum and maximum corner, world coordinates (lo, hi = "
          "cloud.bounds)")
      .def_property_readonly("points", &worldPoints, "N x 3 float64, world coordinates (a copy)")
      .def_property_readonly(
          "colors", [](const PointCloud& c) { return vectorArray(c.colors); },
          "N x 3 uint8 RGB, or None")
      .def_property_readonly(
          "intensity",
          [](const PointCloud& c) -> py::object {
            if (c.intensities.empty()) return py::none();
            return py::array_t<float>(static_cast<py::ssize_t>(c.size()), c.intensities.data());
          },
          "N float32, or None")
      .def_property_readonly(
          "normals", [](const PointCloud& c) { return vectorArray(c.normals); },
          "N x 3 float32, the file's own normals (a Gaussian splat's: its shortest axis), or None")
      .def_property_readonly(
          "opacities",
          [](const PointCloud& c) -> py::object {
            if (c.opacities.empty()) return py::none();
            return py::array_t<float>(static_cast<py::ssize_t>(c.size()), c.opacities.data());
          },
          "N float32 in [0, 1], a Gaussian splat capture's opacities, or None")
      .def_property_readonly(
          "splat_scales", [](const PointCloud& c) { return vectorArray(c.splatScales); },
          "N x 3 float32, a Gaussian's standard deviations along its own axes, or None")
      .def_property_readonly("splat_rotations", &splatRotations,
                             "N x 4 float32, a Gaussian's unit rotation as w x y z, or None")
      .def_property_readonly(
          "origin",
          [](const PointCloud& c) { return py::make_tuple(c.origin.x, c.origin.y, c.origin.z); },
          "The float64 origin the positions are stored relative to")
      .def_property_readonly(
          "sampling_interval", [](const PointCloud& c) { return c.samplingInterval; },
          "Median nearest-neighbour distance (world units)")
      .def_property_readonly(
          "name", [](const PointCloud& c) { return textOf(c.name); },
          "The file's name (bytes that are not UTF-8 as \\xNN), or \"points\" for arrays");
  bindLoading(m);
}

}  // namespace pbpr::python
