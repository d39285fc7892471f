// pbpr.Camera and pbpr.Renderer: a GL context (EGL or OSMesa, headless) and
// libpbpr's renderer behind it. Every call that renders or uploads releases
// the GIL (other Python threads run meanwhile); a mutex keeps one call at a
// time on a renderer, and each call makes its GL context current on the
// calling thread and releases it after, so any thread may use it.

#include <pbpr/context.h>
#include <pbpr/error.h>
#include <pbpr/renderer.h>

#include <cmath>
#include <mutex>
#include <optional>
#include <sstream>

#include "bindings.h"
#include "common/turntable_camera.h"

namespace pbpr::python {
namespace {

// Three numbers, else a ValueError naming the argument.
glm::dvec3 vec3From(const py::handle& obj, const char* name) {
  try {
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
    if (a && a.ndim() == 1 && a.shape(0) == 3) return {a.at(0), a.at(1), a.at(2)};
  } catch (const py::error_already_set&) {
  }
  throw py::value_error(std::string(name) + ": expected three numbers (x, y, z), got " +
                        py::repr(obj).cast<std::string>());
}

py::tuple tupleOf(const glm::dvec3& v) {
  return py::make_tuple(v.x, v.y, v.z);
}

Camera makeCamera(const py::object& eye, const py::object& target, const py::object& up,
                  float fov) {
  Camera c;
  c.eye = vec3From(eye, "eye");
  c.target = vec3From(target, "target");
  c.up = glm::vec3(vec3From(up, "up"));
  c.fovYDegrees = fov;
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

/// What Python's Renderer holds: the context, the renderer that draws in it
/// and the lock that serialises them.
class PyRenderer {
 public:
  explicit PyRenderer(const py::object& backendName) {
    std::optional<Backend> requested;
    if (!backendName.is_none()) requested = parseBackend(backendName.cast<std::string>());
    ContextOptions options;
    options.backend = resolveBackend(requested);  // None: PBPR_BACKEND, else auto
    py::gil_scoped_release release;
    context_ = createContext(options);
    const CurrentContext current(*context_);
    renderer_ = std::make_unique<Renderer>(*context_);
    backend_ = context_->info().backend;
  }

  ~PyRenderer() { close(); }
  PyRenderer(const PyRenderer&) = delete;
  PyRenderer& operator=(const PyRenderer&) = delete;

  // GL objects are deleted in their own context, current first.
  void close() {
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!context_) return;
    {
      const CurrentContext current(*context_);
      renderer_.reset();
    }
    context_.reset();
  }

  void setPointCloud(const std::shared_ptr<PointCloud>& cloud) {
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(mutex_);
    Renderer& r = live();
    const CurrentContext current(*context_);
    r.setPointCloud(*cloud);  // a copy: the Python cloud stays as it was
    hasCloud_ = true;
  }

  Camera defaultCamera(float aspect) {
    if (!(aspect > 0.0f) || aspect > 1e4f) {
      throw py::value_error("aspect: expected width / height > 0, got " + std::to_string(aspect));
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    return live().defaultCamera(aspect);
  }

  Camera turntableCamera(float angle, float aspect, const std::string& axis, float elevation,
                         const py::object& distance, float fov) {
    if (axis != "x" && axis != "y" && axis != "z")
      throw py::value_error("axis must be x, y or z, got '" + axis + "'");
    if (!(elevation > -90.0f && elevation < 90.0f))
      throw py::value_error("elevation must be in (-90, 90) degrees");
    app::TurntableOrbit orbit;
    orbit.axis = axis.front();
    orbit.elevationDegrees = elevation;
    orbit.fovDegrees = fov;
    if (!distance.is_none()) {
      orbit.distance = distance.cast<float>();
      if (!(orbit.distance > 0.0f) || !std::isfinite(orbit.distance))
        throw py::value_error("distance must be None (frames the cloud) or a positive number");
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    return app::turntableCamera(live().framingSphere(), aspect, orbit, angle);
  }

  py::array render(const Camera& camera, int width, int height, const std::string& effect,
                   const py::object& style, const py::object& seed, const py::object& overrides,
                   const py::kwargs& kwargs) {
    if (effect != "painterly" && effect != "normal" && effect != "points") {
      throw py::value_error("unknown effect '" + effect + "': choose painterly, normal or points");
    }
    Style s = styleFrom(style);
    const std::vector<std::string> sets = overrideStrings(overrides, kwargs);
    const std::optional<std::uint32_t> seedValue = seedFrom(seed);
    cv::Mat image;
    {
      py::gil_scoped_release release;
      resolve(s, width, height, sets, seedValue);
      const std::lock_guard<std::mutex> lock(mutex_);
      Renderer& r = withCloud();
      const CurrentContext current(*context_);
      if (effect == "points") {
        PointsSettings p;
        p.width = width;
        p.height = height;
        p.color = s.eibpr.color;
        p.validate();
        image = r.renderPoints(camera, p);
      } else {
        Frame frame = effect == "painterly" ? r.renderPainterly(camera, s) : r.render(camera, s);
        lastStats_ = frame.stats;
        image = std::move(frame.color);
      }
    }
    return toNumpy(image);
  }

  py::array renderAov(const Camera& camera, const std::string& name, int width, int height,
                      const py::object& style, const py::object& overrides,
                      const py::kwargs& kwargs) {
    const Aov aov = parseAov(name);
    Style s = styleFrom(style);
    const std::vector<std::string> sets = overrideStrings(overrides, kwargs);
    cv::Mat image;
    {
      py::gil_scoped_release release;
      resolve(s, width, height, sets, std::nullopt);
      const std::lock_guard<std::mutex> lock(mutex_);
      Renderer& r = withCloud();
      const CurrentContext current(*context_);
      Frame frame = r.render(camera, s);  // pass one: the AOVs are its
      lastStats_ = frame.stats;
      image = aov == Aov::Color ? frame.color : r.readAov(aov);
    }
    return toNumpy(image);
  }

  const std::string& backend() const { return backend_; }

  py::dict glInfo() {
    GlInfo info;
    {
      py::gil_scoped_release release;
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
  static std::optional<std::uint32_t> seedFrom(const py::object& seed) {
    if (seed.is_none()) return std::nullopt;
    const long long v = seed.cast<long long>();
    if (v < 0 || v > 0xffffffffLL)
      throw py::value_error("seed must be in 0 .. 4294967295, got " + std::to_string(v));
    return static_cast<std::uint32_t>(v);
  }

  // As pbpr-batch resolves a frame's settings: the size, then the
  // overrides (--set), then the seed; checked.
  static void resolve(Style& s, int width, int height, const std::vector<std::string>& sets,
                      const std::optional<std::uint32_t>& seed) {
    s.eibpr.width = width;
    s.eibpr.height = height;
    s.eibpr.validate();
    applyOverrides(s, sets);
    if (seed) s.painterly.seed = *seed;
    s.eibpr.validate();
    s.painterly.validate();
  }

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
           py::arg("up") = py::make_tuple(0.0, 1.0, 0.0), py::arg("fov") = 40.0f)
      .def_property(
          "eye", [](const Camera& c) { return tupleOf(c.eye); },
          [](Camera& c, const py::object& v) { c.eye = vec3From(v, "eye"); })
      .def_property(
          "target", [](const Camera& c) { return tupleOf(c.target); },
          [](Camera& c, const py::object& v) { c.target = vec3From(v, "target"); })
      .def_property(
          "up", [](const Camera& c) { return tupleOf(glm::dvec3(c.up)); },
          [](Camera& c, const py::object& v) { c.up = glm::vec3(vec3From(v, "up")); })
      .def_readwrite("fov", &Camera::fovYDegrees)
      .def("__repr__", &cameraRepr);

  py::class_<PyRenderer>(m, "Renderer", R"doc(
A headless renderer: an OpenGL context (backend "auto" tries EGL, then
OSMesa; None: the PBPR_BACKEND environment variable, else auto) and
libpbpr's pipeline in it. Calls release the GIL while they render. Use a
renderer from one thread at a time (its GL context is bound to a thread).)doc")
      .def(py::init<const py::object&>(), py::arg("backend") = py::none())
      .def("set_point_cloud", &PyRenderer::setPointCloud, py::arg("cloud"),
           "Uploads a copy of the cloud (replacing the previous one)")
      .def("default_camera", &PyRenderer::defaultCamera, py::arg("aspect") = 1.0f,
           "A camera that frames the cloud at the aspect ratio width / height")
      .def("turntable_camera", &PyRenderer::turntableCamera, py::arg("angle"),
           py::arg("aspect") = 1.0f, py::arg("axis") = "y", py::arg("elevation") = 15.0f,
           py::arg("distance") = py::none(), py::arg("fov") = 40.0f,
           "The camera of pbpr-batch turntable at `angle` degrees round the orbit")
      .def("render", &PyRenderer::render, py::arg("camera"), py::arg("width"), py::arg("height"),
           py::arg("effect") = "painterly", py::arg("style") = "default", py::arg("seed") = 1,
           py::arg("overrides") = py::none(), R"doc(
Renders a frame: H x W x 3 uint8 RGB. effect: painterly, normal (pass one,
shaded) or points. style: a name, a JSON file or a Style. seed: the
strokes' seed (None: the style's). Style keys as overrides={"painterly.layers": 3}
or as keywords with __ for the dots: painterly__layers=3.)doc")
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
