// pbpr.Camera and pbpr.Renderer: a GL context (EGL or OSMesa, headless) and
// libpbpr's renderer behind it. Every call that renders or uploads releases
// the GIL (other Python threads run meanwhile); a mutex keeps one call at a
// time on a renderer, and each call makes its GL context current on the
// calling thread and releases it after, so any thread may use it.

#include <pbpr/context.h>
#include <pbpr/error.h>
#include <pbpr/renderer.h>

#include <cmath>
#include <cstring>
#include <mutex>
#include <optional>
#include <sstream>

#include "arguments.h"
#include "bindings.h"
#include "common/turntable_camera.h"
#include "gil.h"
#include "renderer.h"

namespace pbpr::python {
namespace {

Camera makeCamera(const py::object& eye, const py::object& target, const py::object& up,
                  const py::object& fov) {
  Camera c;
  c.eye = vec3Arg(eye, "eye");
  c.target = vec3Arg(target, "target");
  c.up = glm::vec3(vec3Arg(up, "up"));
  c.fovYDegrees = fovArg(fov, "fov");
  c.validate();
  return c;
}

std::string cameraRepr(const Camera& c) {
  std::ostringstream s;
  s.precision(9);
  s << "pbpr.Camera(eye=(" << c.eye.x << ", " << c.eye.y << ", " << c.eye.z << "), target=("
    << c.target.x << ", " << c.target.y << ", " << c.target.z << "), up=(" << c.up.x << ", "
    << c.up.y << ", " << c.up.z << "), fov=" << c.fovYDegrees << ")";
  return s.str();
}

}  // namespace

// An aspect ratio width / height the renderer can frame.
float aspectFrom(const py::handle& obj) {
  const float aspect = finiteFloatArg(obj, "aspect");
  if (!(aspect > 0.0f) || aspect > 1e4f) {
    raise(PyExc_ValueError,
          "aspect: expected width / height in (0, 10000], got " + std::string(py::repr(obj)));
  }
  return aspect;
}

py::dict statsDict(const FrameStats& st) {
  py::dict d;
  d["total_ms"] = st.totalMs;
  d["point_path"] = std::string(toString(st.pointPath));
  d["buffer_ratio"] = st.bufferRatio;
  d["gamma"] = st.gamma;
  d["buffer_size"] = py::make_tuple(st.bufferWidth, st.bufferHeight);
  d["points_selected"] = st.pointsSelected;
  d["points_in_view"] = st.pointsInView;
  d["ssaa"] = st.ssaa;
  d["gpu_bytes"] = st.gpuBytes;
  d["stroke_size_px"] = st.strokeSizePx;  // 0 for pass one alone
  d["tiles"] = st.tiles;
  return d;
}

RenderRequest renderRequest(const py::object& width, const py::object& height,
                            const std::string& effect, const py::object& style,
                            const py::object& seed, const py::object& overrides,
                            const py::kwargs& kwargs) {
  RenderRequest r{effect, styleFrom(style)};
  r.style.eibpr.width = intArg(width, "width");
  r.style.eibpr.height = intArg(height, "height");
  r.style.eibpr.validate();
  applyStyleKeywords(r.style, overrides, kwargs);
  if (!seed.is_none()) {
    r.style.painterly.seed = static_cast<std::uint32_t>(integerArg(seed, "seed", 0, 0xffffffffLL));
  }
  r.style.eibpr.validate();
  r.style.painterly.validate();
  return r;
}

std::string effectFrom(const py::object& effect) {
  const std::string e = stringArg(effect, "effect");
  if (e != "painterly" && e != "normal" && e != "points")
    throw py::value_error("unknown effect '" + e + "': choose painterly, normal or points");
  return e;
}

void bindRenderer(py::module_& m) {
  py::class_<Camera>(m, "Camera", R"doc(
A camera in world coordinates: eye, target, up and the vertical field of
view in degrees; eye space looks down -z (OpenGL's convention).)doc")
      .def(py::init(&makeCamera), py::arg("eye"), py::arg("target"),
           py::arg("up") = py::make_tuple(0.0, 1.0, 0.0), py::arg("fov") = 40.0)
      .def_property(
          "eye", [](const Camera& c) { return tupleOf(c.eye); },
          [](Camera& c, const py::object& v) { c.eye = vec3Arg(v, "eye"); })
      .def_property(
          "target", [](const Camera& c) { return tupleOf(c.target); },
          [](Camera& c, const py::object& v) { c.target = vec3Arg(v, "target"); })
      .def_property(
          "up", [](const Camera& c) { return tupleOf(glm::dvec3(c.up)); },
          [](Camera& c, const py::object& v) { c.up = glm::vec3(vec3Arg(v, "up")); })
      .def_property(
          "fov", [](const Camera& c) { return c.fovYDegrees; },
          [](Camera& c, const py::object& v) { c.fovYDegrees = fovArg(v, "fov"); })
      .def("__repr__", &cameraRepr);

  py::class_<PyRenderer>(m, "Renderer", R"doc(
A headless renderer: an OpenGL context (backend "auto" tries EGL, then
OSMesa; None: the PBPR_BACKEND environment variable, else auto) and
libpbpr's pipeline in it. Calls release the GIL while they render. Use a
renderer from one thread at a time (its GL context is bound to a thread).)doc")
      .def(py::init<const py::object&>(), py::arg("backend") = py::none())
      .def("set_point_cloud", &PyRenderer::setPointCloud, py::arg("cloud"),
           "Uploads a copy of the cloud (replacing the previous one)")
      .def("default_camera", &PyRenderer::defaultCamera, py::arg("aspect") = 1.0,
           "A camera that frames the cloud at the aspect ratio width / height")
      .def_property("up_axis", &PyRenderer::upAxis, &PyRenderer::setUpAxis,
                    "The world axis up on screen: '+y', or the one a Gaussian splat capture's "
                    "surfaces give ('-y' for most); set it to one of auto, +x, -x, +y, -y, +z, -z")
      .def("turntable_camera", &PyRenderer::turntableCamera, py::arg("angle"),
           py::arg("aspect") = 1.0, py::arg("axis") = "up", py::arg("elevation") = 15.0,
           py::arg("distance") = py::none(), py::arg("fov") = 40.0,
           "The camera of pbpr-batch turntable at `angle` degrees round the orbit")
      .def("render", &PyRenderer::render, py::arg("camera"), py::arg("width"), py::arg("height"),
           py::arg("effect") = "painterly", py::arg("style") = "default", py::arg("seed") = 1,
           py::arg("overrides") = py::none(), R"doc(
Renders a frame: H x W x 3 uint8 RGB. effect: painterly, normal (pass one,
shaded) or points. style: a name, a JSON file or a Style. seed: the
strokes' seed (None: the style's). Style keys as overrides={"painterly.layers": 3}
or as keywords with __ for the dots: painterly__layers=3.)doc")
      .def("_render_sequence_frame", &PyRenderer::renderSequenceFrame, py::arg("camera"),
           py::arg("width"), py::arg("height"), py::arg("effect") = "painterly",
           py::arg("style") = "default", py::arg("seed") = 1, py::arg("overrides") = py::none(),
           "render() for a frame of a sequence (pbpr.turntable): grain space auto is surface")
      .def("_check_render", &PyRenderer::checkRender, py::arg("width"), py::arg("height"),
           py::arg("effect") = "painterly", py::arg("style") = "default", py::arg("seed") = 1,
           py::arg("overrides") = py::none(),
           "render()'s argument checks without a frame (pbpr.turntable raises at its call)")
      .def("render_aov", &PyRenderer::renderAov, py::arg("camera"), py::arg("name"),
           py::arg("width"), py::arg("height"), py::arg("style") = "default",
           py::arg("overrides") = py::none(), R"doc(
Renders pass one and returns an AOV as float32: normal H x W x 3 (eye-space
unit normals, +z toward the camera, 0 where nothing is drawn), depth H x W
(linear eye depth, 0 background), e1 H x W x 3, count H x W; color gives
H x W x 3 uint8 RGB.)doc")
      .def("close", &PyRenderer::close, "Frees the GL context now (the renderer is unusable after)")
      .def_property_readonly("backend", &PyRenderer::backend,
                             "The context's backend: egl or osmesa")
      .def_property_readonly("gl_info", &PyRenderer::glInfo)
      .def_property_readonly("last_stats", &PyRenderer::lastStats,
                             "Figures of the last frame (total_ms: its time inside the library)");
}

}  // namespace pbpr::python
