#pragma once
// pbpr.Renderer's C++ side (renderer.cpp binds it): the context, the
// library's renderer in it, and a render call's arguments resolved, for
// the parts that render through it (camera_path.cpp: Renderer.render_path).

#include <pybind11/pybind11.h>

#include <pbpr/camera.h>
#include <pbpr/context.h>
#include <pbpr/error.h>
#include <pbpr/renderer.h>
#include <pbpr/style.h>

#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "arguments.h"
#include "bindings.h"
#include "common/turntable_camera.h"
#include "gil.h"

namespace pbpr::python {

namespace py = pybind11;

/// An aspect ratio width / height the renderer can frame.
float aspectFrom(const py::handle& obj);

/// A frame's figures (Renderer.last_stats).
py::dict statsDict(const FrameStats& st);

/// A render call's arguments, checked and resolved (the style with the
/// size, the overrides and the seed applied) before any GL work.
struct RenderRequest {
  std::string effect;
  Style style;
};

/// As pbpr-batch resolves a frame's settings: the size, then the overrides
/// (--set), then the seed; checked.
RenderRequest renderRequest(const py::object& width, const py::object& height,
                            const std::string& effect, const py::object& style,
                            const py::object& seed, const py::object& overrides,
                            const py::kwargs& kwargs);

/// painterly, normal or points, else ValueError.
std::string effectFrom(const py::object& effect);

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

  std::string upAxis() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return std::string(toString(live().upAxis()));
  }

  void setUpAxis(const py::object& axis) {
    const std::string name = stringArg(axis, "up_axis");
    UpAxis up = UpAxis::Auto;
    try {
      up = parseUpAxis(name);
    } catch (const UsageError& e) {
      throw py::value_error(e.what());
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    live().setUpAxis(up);
  }

  Camera turntableCamera(const py::object& angle, const py::object& aspect, const py::object& axis,
                         const py::object& elevation, const py::object& distance,
                         const py::object& fov) {
    const float angleDegrees = finiteFloatArg(angle, "angle");
    const float a = aspectFrom(aspect);
    app::TurntableOrbit orbit;
    const std::string axisName = stringArg(axis, "axis");
    if (axisName != "up" && axisName != "x" && axisName != "y" && axisName != "z")
      throw py::value_error("axis must be x, y or z (or up: the up axis), got '" + axisName + "'");
    if (axisName == "up") {
      // The cloud's up axis (Renderer.up_axis), up on screen.
      const std::lock_guard<std::mutex> lock(mutex_);
      orbit = app::orbitAbout(live().upAxis());
    } else {
      orbit.axis = axisName.front();
    }
    orbit.elevationDegrees = finiteFloatArg(elevation, "elevation");
    if (!(orbit.elevationDegrees > -90.0f && orbit.elevationDegrees < 90.0f))
      throw py::value_error("elevation must be in (-90, 90) degrees");
    orbit.fovDegrees = fovArg(fov, "fov");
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
    return toNumpy(drawColor(camera, request));
  }

  // render() for a frame of a sequence (pbpr.turntable): the style's
  // settings resolved as pbpr-batch turntable resolves them.
  py::array renderSequenceFrame(const py::object& cameraObject, const py::object& width,
                                const py::object& height, const py::object& effect,
                                const py::object& style, const py::object& seed,
                                const py::object& overrides, const py::kwargs& kwargs) {
    const Camera camera = cameraArg(cameraObject, "camera");
    RenderRequest request =
        renderRequest(width, height, effectFrom(effect), style, seed, overrides, kwargs);
    request.style.painterly.post = request.style.painterly.post.resolvedForSequence();
    return toNumpy(drawColor(camera, request));
  }

  // A frame's colour as render() returns it, BGR(A) as the library draws
  // it. Releases the GIL.
  cv::Mat drawColor(const Camera& camera, const RenderRequest& request) {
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
      return r.renderPoints(camera, p);
    }
    Frame frame =
        request.effect == "painterly" ? r.renderPainterly(camera, s) : r.render(camera, s);
    lastStats_ = frame.stats;
    return std::move(frame.color);
  }

  // The sphere cameras are placed against (pbpr-batch's framing sphere).
  WorldSphere framingSphere() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return withCloud().framingSphere();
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

}  // namespace pbpr::python
