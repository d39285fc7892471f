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

namespace pbpr::python {
namespace {

// Three finite numbers: a TypeError for what is no sequence of numbers
// (None, a str), else a ValueError naming the argument.
glm::dvec3 vec3From(const py::handle& obj, const char* name) {
  if (obj.is_none() || PyUnicode_Check(obj.ptr()) || PyBytes_Check(obj.ptr()) ||
      !(PySequence_Check(obj.ptr()) || py::isinstance<py::array>(obj))) {
    raise(PyExc_TypeError,
          std::string(name) + ": expected three numbers (x, y, z), got " + typeName(obj));
  }
  const py::array a = py::array::ensure(obj);  // null when numpy cannot
  const std::string shown = py::repr(obj);
  if (!a || a.ndim() != 1 || a.shape(0) != 3 || !std::strchr("fiu", a.dtype().kind())) {
    raise(PyExc_ValueError, std::string(name) + ": expected three numbers (x, y, z), got " + shown);
  }
  const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  const glm::dvec3 v(d.at(0), d.at(1), d.at(2));
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
    raise(PyExc_ValueError, std::string(name) + ": expected finite numbers, got " + shown);
  }
  return v;
}

// A vertical field of view in degrees, in (0, 180).
float fovFrom(const py::handle& obj) {
  const float fov = finiteFloatArg(obj, "fov");
  if (!(fov > 0.0f && fov < 180.0f)) {
    raise(PyExc_ValueError, "fov: expected degrees in (0, 180), got " + std::string(py::repr(obj)));
  }
  return fov;
}

// An aspect ratio width / height the renderer can frame.
float aspectFrom(const py::handle& obj) {
  const float aspect = finiteFloatArg(obj, "aspect");
  if (!(aspect > 0.0f) || aspect > 1e4f) {
    raise(PyExc_ValueError,
          "aspect: expected width / height in (0, 10000], got " + std::string(py::repr(obj)));
  }
  return aspect;
}

py::tuple tupleOf(const glm::dvec3& v) {
  return py::make_tuple(v.x, v.y, v.z);
}

Camera makeCamera(const py::object& eye, const py::object& target, const py::object& up,
                  const py::object& fov) {
  Camera c;
  c.eye = vec3From(eye, "eye");
  c.target = vec3From(target, "target");
  c.up = glm::vec3(vec3From(up, "up"));
  c.fovYDegrees = fovFrom(fov);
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

// A render call's arguments, checked and resolved (the style with the size,
// the overrides and the seed applied) before any GL work.
struct RenderRequest {
  std::string effect;
  Style style;
};

// As pbpr-batch resolves a frame's settings: the size, then the overrides
// (--set), then the seed; checked.
RenderRequest renderRequest(const py::object& width, const py::object& height,
                            const std::string& effect, const py::object& style,
                            const py::object& seed, const py::object& overrides,
                            const py::kwargs& kwargs) {
  RenderRequest r{effect, styleFrom(style)};
  r.style.eibpr.width = intArg(width, "width");
  r.style.eibpr.height = intArg(height, "height");
  r.style.eibpr.validate();
  applyOverrides(r.style, overrideStrings(overrides, kwargs));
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

/// What Python's Renderer holds: the context, the renderer that draws in it
/// and the lock that serialises them.
class PyRenderer {
 public:
  explicit PyRenderer(const py::object& backendName) {
    std::optional<Backend> requested;
    if (!backendName.is_none()) requested = parseBackend(stringArg(backendName, "backend"));
    ContextOptions options;
    options.backend = resolveBackend(requested);  // None: PBPR_BACKEND, else auto
    const GilRelease release;
    context_ = createContext(options);
    const CurrentContext current(*context_);
    renderer_ = std::make_unique<Renderer>(*context_);
    backend_ = context_->info().backend;
  }

  // At shutdown, in another thread than the finalizing one, the context is
  // left to the process's exit (GilRelease would park the thread).
  ~PyRenderer() {
    if (!GilRelease::available()) return;
    try {
      close();
    } catch (const std::exception&) {
      // A destructor raises nothing; the context goes with the process.
    }
  }
  PyRenderer(const PyRenderer&) = delete;
  PyRenderer& operator=(const PyRenderer&) = delete;

  // GL objects are deleted in their own context, current first.
  void close() {
    const GilRelease release;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!context_) return;
    {
      const CurrentContext current(*context_);
      renderer_.reset();
    }
    context_.reset();
  }

  void setPointCloud(const py::object& cloudObject) {
    const std::shared_ptr<const PointCloud> cloud = cloudArg(cloudObject, "cloud");
    const GilRelease release;
    const std::lock_guard<std::mutex> lock(mutex_);
    Renderer& r = live();
    const CurrentContext current(*context_);
    r.setPointCloud(*cloud);  // a copy: the Python cloud stays as it was
    hasCloud_ = true;
  }

  Camera defaultCamera(const py::object& aspect) {
    const float a = aspectFrom(aspect);
    const std::lock_guard<std::mutex> lock(mutex_);
    return live().defaultCamera(a);
  }

  Camera turntableCamera(const py::object& angle, const py::object& aspect, const py::object& axis,
                         const py::object& elevation, const py::object& distance,
                         const py::object& fov) {
    const float angleDegrees = finiteFloatArg(angle, "angle");
    const float a = aspectFrom(aspect);
    app::TurntableOrbit orbit;
    const std::string axisName = stringArg(axis, "axis");
    if (axisName != "x" && axisName != "y" && axisName != "z")
      throw py::value_error("axis must be x, y or z, got '" + axisName + "'");
    orbit.axis = axisName.front();
    orbit.elevationDegrees = finiteFloatArg(elevation, "elevation");
    if (!(orbit.elevationDegrees > -90.0f && orbit.elevationDegrees < 90.0f))
      throw py::value_error("elevation must be in (-90, 90) degrees");
    orbit.fovDegrees = fovFrom(fov);
    if (!distance.is_none()) {
      orbit.distance = finiteFloatArg(distance, "distance");
      if (!(orbit.distance > 0.0f))
        throw py::value_error("distance must be None (frames the cloud) or a positive number");
    }
    Camera camera;
    double sceneRadius = 0.0;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      camera = app::turntableCamera(live().framingSphere(), a, orbit, angleDegrees);
      sceneRadius = live().boundingSphere().radius;
    }
    camera.validate(sceneRadius);  // a camera that render() would refuse is refused here
    return camera;
  }

  py::array render(const py::object& cameraObject, const py::object& width,
                   const py::object& height, const py::object& effect, const py::object& style,
                   const py::object& seed, const py::object& overrides, const py::kwargs& kwargs) {
    const Camera camera = cameraArg(cameraObject, "camera");
    const RenderRequest request =
        renderRequest(width, height, effectFrom(effect), style, seed, overrides, kwargs);
    cv::Mat image;
    {
      const GilRelease release;
      const std::lock_guard<std::mutex> lock(mutex_);
      Renderer& r = withCloud();
      const CurrentContext current(*context_);
      const Style& s = request.style;
      if (request.effect == "points") {
        PointsSettings p;
        p.width = s.eibpr.width;
        p.height = s.eibpr.height;
        p.color = s.eibpr.color;
        p.validate();
        image = r.renderPoints(camera, p);
      } else {
        Frame frame =
            request.effect == "painterly" ? r.renderPainterly(camera, s) : r.render(camera, s);
        lastStats_ = frame.stats;
        image = std::move(frame.color);
      }
    }
    return toNumpy(image);
  }

  // render()'s checks alone, no frame: for a generator that must raise at
  // its call (pbpr.turntable).
  void checkRender(const py::object& width, const py::object& height, const py::object& effect,
                   const py::object& style, const py::object& seed, const py::object& overrides,
                   const py::kwargs& kwargs) {
    renderRequest(width, height, effectFrom(effect), style, seed, overrides, kwargs);
    const std::lock_guard<std::mutex> lock(mutex_);
    withCloud();
  }

  py::array renderAov(const py::object& cameraObject, const py::object& name,
                      const py::object& width, const py::object& height, const py::object& style,
                      const py::object& overrides, const py::kwargs& kwargs) {
    const Camera camera = cameraArg(cameraObject, "camera");
    const Aov aov = parseAov(stringArg(name, "name"));
    const RenderRequest request =
        renderRequest(width, height, "normal", style, py::none(), overrides, kwargs);
    cv::Mat image;
    {
      const GilRelease release;
      const std::lock_guard<std::mutex> lock(mutex_);
      Renderer& r = withCloud();
      const CurrentContext current(*context_);
      Frame frame = r.render(camera, request.style);  // pass one: the AOVs are its
      lastStats_ = frame.stats;
      image = aov == Aov::Color ? frame.color : r.readAov(aov);
    }
    return toNumpy(image);
  }

  const std::string& backend() const { return backend_; }

  py::dict glInfo() {
    GlInfo info;
    {
      const GilRelease release;
      const std::lock_guard<std::mutex> lock(mutex_);
      live();
      const CurrentContext current(*context_);
      info = context_->info();
    }
    py::dict d;
    d["backend"] = info.backend;
    d["vendor"] = info.vendor;
    d["renderer"] = info.renderer;
    d["version"] = info.version;
    d["glsl_version"] = info.glslVersion;
    d["compute"] = info.hasCompute;
    return d;
  }

  py::object lastStats() const {
    if (!lastStats_) return py::none();
    return statsDict(*lastStats_);
  }

 private:
  Renderer& live() {
    if (!renderer_) throw Error("this Renderer is closed");
    return *renderer_;
  }
  Renderer& withCloud() {
    Renderer& r = live();
    if (!hasCloud_) throw Error("the Renderer has no point cloud: call set_point_cloud() first");
    return r;
  }

  std::unique_ptr<Context> context_;
  std::unique_ptr<Renderer> renderer_;
  std::mutex mutex_;
  bool hasCloud_ = false;
  std::string backend_;
  std::optional<FrameStats> lastStats_;
};

}  // namespace

void bindRenderer(py::module_& m) {
  py::class_<Camera>(m, "Camera", R"doc(
A camera in world coordinates: eye, target, up and the vertical field of
view in degrees; eye space looks down -z (OpenGL's convention).)doc")
      .def(py::init(&makeCamera), py::arg("eye"), py::arg("target"),
           py::arg("up") = py::make_tuple(0.0, 1.0, 0.0), py::arg("fov") = 40.0)
      .def_property(
          "eye", [](const Camera& c) { return tupleOf(c.eye); },
          [](Camera& c, const py::object& v) { c.eye = vec3From(v, "eye"); })
      .def_property(
          "target", [](const Camera& c) { return tupleOf(c.target); },
          [](Camera& c, const py::object& v) { c.target = vec3From(v, "target"); })
      .def_property(
          "up", [](const Camera& c) { return tupleOf(glm::dvec3(c.up)); },
          [](Camera& c, const py::object& v) { c.up = glm::vec3(vec3From(v, "up")); })
      .def_property(
          "fov", [](const Camera& c) { return c.fovYDegrees; },
          [](Camera& c, const py::object& v) { c.fovYDegrees = fovFrom(v); })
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
      .def("turntable_camera", &PyRenderer::turntableCamera, py::arg("angle"),
           py::arg("aspect") = 1.0, py::arg("axis") = "y", py::arg("elevation") = 15.0,
           py::arg("distance") = py::none(), py::arg("fov") = 40.0,
           "The camera of pbpr-batch turntable at `angle` degrees round the orbit")
      .def("render", &PyRenderer::render, py::arg("camera"), py::arg("width"), py::arg("height"),
           py::arg("effect") = "painterly", py::arg("style") = "default", py::arg("seed") = 1,
           py::arg("overrides") = py::none(), R"doc(
Renders a frame: H x W x 3 uint8 RGB. effect: painterly, normal (pass one,
shaded) or points. style: a name, a JSON file or a Style. seed: the
strokes' seed (None: the style's). Style keys as overrides={"painterly.layers": 3}
or as keywords with __ for the dots: painterly__layers=3.)doc")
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
