#pragma once
// The Python module pbpr._pbpr (pybind11): what its parts share. Each part
// registers its names on the module: cloud.cpp (PointCloud, load), style.cpp
// (Style), renderer.cpp (Camera, Renderer, the turntable camera),
// camera_path.cpp (CameraKey, CameraPath, Renderer.render_path),
// front_door.cpp (render, the one-call front door); arrays.cpp converts
// images between cv::Mat and numpy; arguments.h checks the arguments and
// maps the library's exceptions to Python's; gil.h releases the GIL.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <pbpr/point_cloud.h>
#include <pbpr/style.h>

#include <glm/vec3.hpp>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace pbpr::python {

namespace py = pybind11;

void bindCloud(py::module_& m);
void bindStyle(py::module_& m);
void bindRenderer(py::module_& m);
void bindCameraPath(py::module_& m);
void bindImages(py::module_& m);
void bindFrontDoor(py::module_& m);

/// The cloud a Python PointCloud holds. Shared, so that a Renderer given it
/// copies it while the GIL is released without the Python object going away.
using CloudPtr = std::shared_ptr<const PointCloud>;

/// A numpy array of an image: 8- and 16-bit BGR(A) -> H x W x 3 (4) RGB(A),
/// one channel -> H x W; float32 channels as stored (an AOV's x, y, z).
/// Needs the GIL.
py::array toNumpy(const cv::Mat& image);

/// A numpy array's shape as Python writes a tuple: "(3,)", "(10, 3)".
std::string shapeText(const py::array& a);

/// A vector as a Python tuple (x, y, z).
py::tuple tupleOf(const glm::dvec3& v);

/// The library reports a missing or unreadable file as pbpr::Error; Python
/// code expects OSError. Raises FileNotFoundError, IsADirectoryError or
/// PermissionError with the library's message when one of `paths` that the
/// message names is such a file; returns otherwise. Needs the GIL.
void raiseIfFileProblem(const std::vector<std::string>& paths, const std::exception& e);

/// Style overrides from Python: `overrides` (a dict, or None) and the
/// keyword arguments (`painterly__layers=2` is "painterly.layers"), as
/// applyOverrides' "key=value" strings; values that are not strings are
/// written as JSON (True -> true, [1, 0, 0] -> [1, 0, 0]). A key given in
/// both is a ValueError. Needs the GIL.
std::vector<std::string> overrideStrings(const py::object& overrides, const py::kwargs& kwargs);

/// Applies the keyword `palette_from=IMAGE` (pbpr-batch's --palette-from:
/// painterly.palette.image, and kPaletteFromStrength when the style's
/// palette is off), then `overrides` and the other keywords
/// (overrideStrings), to `style`: all or nothing. Reads the palette's image,
/// so that a missing or unreadable one fails here. Needs the GIL.
void applyStyleKeywords(Style& style, const py::object& overrides, const py::kwargs& kwargs);

/// A style from Python: a Style object (copied), or a built-in name or a
/// JSON file's path, loaded with loadStyle(). Needs the GIL.
Style styleFrom(const py::object& style);

}  // namespace pbpr::python
