// pbpr.render(): the front door (pbpr/render.h) from Python, a file or a
// PointCloud to a numpy image in one call, on the library's shared context.
// The GIL is released while it loads and renders.

#include <pbpr/error.h>
#include <pbpr/render.h>

#include <string>
#include <utility>
#include <vector>

#include "arguments.h"
#include "bindings.h"
#include "gil.h"

namespace pbpr::python {
namespace {

// The style with its keyword and dict overrides applied, as Renderer.render
// resolves them.
Style styleWithOverrides(const py::object& style, const py::object& overrides,
                         const py::kwargs& kwargs) {
  Style s = styleFrom(style);
  applyStyleKeywords(s, overrides, kwargs);
  return s;
}

py::array renderInput(const py::object& input, const py::object& style,
                      const py::object& widthObject, const py::object& heightObject,
                      const py::object& overrides, const py::kwargs& kwargs) {
  const bool named = PyUnicode_Check(input.ptr()) || PyBytes_Check(input.ptr()) ||
                     py::hasattr(input, "__fspath__");
  if (!named && !py::isinstance<PointCloud>(input)) {
    raise(PyExc_TypeError,
          "input: expected a file's path, \"builtin:NAME\" or a pbpr.PointCloud, got " +
              typeName(input));
  }
  const std::string path = named ? pathArg(input, "input") : std::string();
  const int width = intArg(widthObject, "width");
  const int height = intArg(heightObject, "height");
  const Style s = styleWithOverrides(style, overrides, kwargs);
  cv::Mat image;
  if (!named) {
    PointCloud cloud = *cloudArg(input, "input");  // a copy: the Python cloud stays as it was
    const GilRelease release;
    image = render(std::move(cloud), s, width, height);
  } else {
    try {
      const GilRelease release;
      image = render(path, s, width, height);
    } catch (const UsageError&) {
      throw;
    } catch (const Error& e) {
      raiseIfFileProblem({path}, e);
      throw;
    }
  }
  return toNumpy(image);
}

}  // namespace

void bindFrontDoor(py::module_& m) {
  m.def("render", &renderInput, py::arg("input"), py::arg("style") = "default",
        py::arg("width") = 512, py::arg("height") = 512, py::arg("overrides") = py::none(), R"doc(
Paints a file (a path or "builtin:NAME", as pbpr.load reads it) or a
PointCloud in one call: H x W x 3 uint8 RGB (x 4 RGBA when the style's
background is transparent), the image `pbpr-batch render INPUT --style STYLE
--width W --height H` writes, the camera framing the cloud. style: a name
(pbpr.Style.builtin_names()), a JSON file or a Style; its keys as
overrides={"painterly.layers": 3} or as keywords with __ for the dots.
The GL context is made at the first call and kept for the next ones;
pbpr.Renderer is the full API (cameras, AOVs, several frames of one cloud).)doc");
  m.def(
      "release_shared_renderer",
      [] {
        const GilRelease release;
        releaseSharedRenderer();
      },
      "Frees the GL context behind pbpr.render() now (the next call makes a new one)");
}

}  // namespace pbpr::python
