// pbpr.CameraKey and pbpr.CameraPath (libpbpr's camera paths: the format is
// docs/camera-paths.md) and Renderer.render_path: a path's frames, timed as
// pbpr-batch path times them (CameraPath::frameCount and frameTime), as
// numpy images one at a time or as files named as pbpr-batch names them.

#include <pbpr/camera_path.h>
#include <pbpr/error.h>
#include <pbpr/image_io.h>
#include <pbpr/style.h>
#include <pybind11/stl.h>

#include <climits>
#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include "arguments.h"
#include "bindings.h"
#include "common/sequence_names.h"
#include "gil.h"
#include "renderer.h"

namespace pbpr::python {
namespace {

namespace fs = std::filesystem;

/// A key from Python: its time may be left out (None), as in a path file,
/// for the path to spread (CameraPath::fillTimes).
struct PyCameraKey {
  CameraKey key;
  bool timed = false;
};

/// A path, and the file it was read from: a style it names by a relative
/// preset file is found beside that file, as pbpr-batch path finds it.
struct PyCameraPath {
  CameraPath path;
  std::string file;
};

// Degrees of a key's field of view, kept in double as a path file's are.
double keyFovArg(const py::handle& obj, const std::string& name) {
  const double fov = numberArg(obj, name.c_str());
  if (!(fov > 0.0 && fov < 180.0)) {
    raise(PyExc_ValueError,
          name + ": expected degrees in (0, 180), got " + std::string(py::repr(obj)));
  }
  return fov;
}

double timeArg(const py::handle& obj, const std::string& name) {
  const double t = numberArg(obj, name.c_str());
  if (!std::isfinite(t)) raise(PyExc_ValueError, name + ": expected a finite number of seconds");
  return t;
}

// The members of a key, named `prefix` + member in errors ("key 2: eye").
PyCameraKey keyOf(const py::handle& eye, const py::handle& target, const py::handle& up,
                  const py::handle& fov, const py::handle& time, const std::string& prefix) {
  PyCameraKey k;
  k.key.eye = vec3Arg(eye, prefix + "eye");
  k.key.target = vec3Arg(target, prefix + "target");
  if (!up.is_none()) k.key.up = vec3Arg(up, prefix + "up");
  if (!fov.is_none()) k.key.fovYDegrees = keyFovArg(fov, prefix + "fov");
  if (!time.is_none()) {
    k.key.time = timeArg(time, prefix + "time");
    k.timed = true;
  }
  return k;
}

PyCameraKey makeKey(const py::object& eye, const py::object& target, const py::object& up,
                    const py::object& fov, const py::object& time) {
  return keyOf(eye, target, up, fov, time, "");
}

// Key `i` of a list: a pbpr.CameraKey, or a dict with the members of a path
// file's key (time, eye, target, up, fov).
PyCameraKey keyFrom(const py::handle& item, std::size_t i) {
  const std::string where = "key " + std::to_string(i) + ": ";
  if (py::isinstance<PyCameraKey>(item)) return item.cast<PyCameraKey>();
  if (!PyDict_Check(item.ptr())) {
    raise(PyExc_TypeError, where + "expected a pbpr.CameraKey or a dict, got " + typeName(item));
  }
  const auto d = py::reinterpret_borrow<py::dict>(item);
  for (const auto& [name, value] : d) {
    const std::string member = PyUnicode_Check(name.ptr()) ? py::str(name) : py::repr(name);
    if (member != "time" && member != "eye" && member != "target" && member != "up" &&
        member != "fov") {
      raise(PyExc_ValueError,
            where + "unknown member '" + member + "' (known: eye, fov, target, time, up)");
    }
  }
  if (!d.contains("eye") || !d.contains("target"))
    raise(PyExc_ValueError, where + "needs an eye and a target");
  const auto member = [&d](const char* name) -> py::object {
    return d.contains(name) ? py::object(d[name]) : py::object(py::none());
  };
  return keyOf(d["eye"], d["target"], member("up"), member("fov"), member("time"), where);
}

// ease: None (the defaults), a number (in and out), or a pair (in, out).
void setEase(CameraPath& path, const py::object& ease) {
  if (ease.is_none()) return;
  if (path.speed != PathSpeed::Constant) {
    throw py::value_error(
        "ease applies to speed \"constant\" only (keys are reached at their times)");
  }
  if (py::isinstance<py::tuple>(ease) || py::isinstance<py::list>(ease)) {
    const auto pair = py::reinterpret_borrow<py::sequence>(ease);
    if (pair.size() != 2) throw py::value_error("ease: expected a number or a pair (in, out)");
    path.easeIn = numberArg(pair[0], "ease");
    path.easeOut = numberArg(pair[1], "ease");
    return;
  }
  path.easeIn = path.easeOut = numberArg(ease, "ease");
}

// style: None, a style's name or preset file, a style object (a dict as in
// a path file) or a pbpr.Style.
void setStyle(CameraPath& path, const py::object& style) {
  if (style.is_none()) return;
  if (PyUnicode_Check(style.ptr())) {
    path.styleName = stringArg(style, "style");
    if (path.styleName.empty()) throw py::value_error("style must not be empty");
    return;
  }
  if (py::isinstance<Style>(style)) {
    path.styleJson = toJson(style.cast<Style>());
    return;
  }
  if (!PyDict_Check(style.ptr())) {
    raise(PyExc_TypeError,
          "style: expected None, a style's name, a dict or a pbpr.Style, got " + typeName(style));
  }
  path.styleJson = py::str(py::module_::import("json").attr("dumps")(style));
  try {
    styleFromJson(path.styleJson, "style");  // refuses a bad style now
  } catch (const Error& bad) {
    raise(PyExc_ValueError, bad.what());
  }
}

PyCameraPath makePath(const py::object& keys, const py::object& interpolation,
                      const py::object& speed, const py::object& ease, const py::object& style) {
  if (!py::isinstance<py::list>(keys) && !py::isinstance<py::tuple>(keys)) {
    raise(PyExc_TypeError,
          "keys: expected a list of pbpr.CameraKey or dicts, got " + typeName(keys));
  }
  std::vector<CameraKey> list;
  std::vector<bool> timed;
  for (const py::handle item : keys) {
    const PyCameraKey k = keyFrom(item, list.size());
    list.push_back(k.key);
    timed.push_back(k.timed);
  }
  PyCameraPath p;
  CameraPath::fillTimes(list, timed);
  p.path.keys = std::move(list);
  const std::string how = stringArg(interpolation, "interpolation");
  if (how != "centripetal" && how != "linear")
    throw py::value_error("interpolation must be centripetal or linear, got '" + how + "'");
  p.path.interpolation =
      how == "linear" ? PathInterpolation::Linear : PathInterpolation::Centripetal;
  const std::string pace = stringArg(speed, "speed");
  if (pace != "keyed" && pace != "constant")
    throw py::value_error("speed must be keyed or constant, got '" + pace + "'");
  p.path.speed = pace == "constant" ? PathSpeed::Constant : PathSpeed::Keyed;
  setEase(p.path, ease);
  setStyle(p.path, style);
  p.path.validate();  // UsageError naming the key: ValueError
  return p;
}

PyCameraPath loadPath(const py::object& file) {
  const std::string f = pathArg(file, "path");
  try {
    return {CameraPath::load(f), f};
  } catch (const Error& e) {
    raiseIfFileProblem({f}, e);
    throw;
  }
}

// A path from JSON text or from a dict of the same members.
PyCameraPath pathFromJson(const py::object& json) {
  std::string text;
  if (PyUnicode_Check(json.ptr())) {
    text = stringArg(json, "json");
  } else if (PyDict_Check(json.ptr())) {
    text = py::str(py::module_::import("json").attr("dumps")(json, py::arg("allow_nan") = false));
  } else {
    raise(PyExc_TypeError, "json: expected a str of JSON or a dict, got " + typeName(json));
  }
  try {
    return {CameraPath::fromJson(text, "camera path"), ""};
  } catch (const Error& bad) {
    raise(PyExc_ValueError, bad.what());
  }
}

py::object pathStyleObject(const CameraPath& path) {
  if (!path.styleJson.empty()) return py::module_::import("json").attr("loads")(path.styleJson);
  if (!path.styleName.empty()) return py::str(path.styleName);
  return py::none();
}

std::optional<int> framesArg(const py::object& frames) {
  if (frames.is_none()) return std::nullopt;
  return intArg(frames, "frames");
}

std::optional<double> secondsArg(const py::object& duration) {
  if (duration.is_none()) return std::nullopt;
  return numberArg(duration, "duration");
}

double fpsArg(const py::object& fps) {
  const double v = numberArg(fps, "fps");
  if (!std::isfinite(v))
    raise(PyExc_ValueError, "fps must be above 0, got " + std::string(py::repr(fps)));
  return v;
}

// The cameras of `frames` frames spread over the path, as pbpr-batch path
// places them (frame f at frameTime(f, frames)).
std::vector<Camera> camerasOf(const CameraPath& path, int frames) {
  std::vector<Camera> out;
  out.reserve(static_cast<std::size_t>(frames));
  for (int f = 0; f < frames; ++f) out.push_back(path.cameraAt(path.frameTime(f, frames)));
  return out;
}

py::list keysOf(const PyCameraPath& p) {
  py::list keys;
  for (const CameraKey& k : p.path.keys) keys.append(PyCameraKey{k, true});
  return keys;
}

py::object toDict(const PyCameraPath& p) {
  return py::module_::import("json").attr("loads")(p.path.toJson());
}

std::string keyRepr(const PyCameraKey& k) {
  std::ostringstream s;
  s.precision(9);
  const CameraKey& c = k.key;
  s << "pbpr.CameraKey(eye=(" << c.eye.x << ", " << c.eye.y << ", " << c.eye.z << "), target=("
    << c.target.x << ", " << c.target.y << ", " << c.target.z << "), up=(" << c.up.x << ", "
    << c.up.y << ", " << c.up.z << "), fov=" << c.fovYDegrees << ", time=";
  if (k.timed) {
    s << c.time;
  } else {
    s << "None";
  }
  s << ")";
  return s.str();
}

std::string pathRepr(const PyCameraPath& p) {
  std::ostringstream s;
  s << "pbpr.CameraPath(" << p.path.keys.size() << " key" << (p.path.keys.size() == 1 ? "" : "s")
    << ", " << p.path.duration() << " s, " << toString(p.path.interpolation) << ", "
    << toString(p.path.speed) << ")";
  return s.str();
}

// The style a path render uses when render_path's style is None: the
// path's (a style object, or a name or preset file, found beside the path's
// file first), else "default"; as pbpr-batch path uses it without --style.
py::object renderStyle(const PyCameraPath& p, const py::object& style) {
  if (!style.is_none()) return style;
  const CameraPath& path = p.path;
  const std::string source = p.file.empty() ? std::string("camera path") : p.file;
  if (!path.styleJson.empty()) return py::cast(styleFromJson(path.styleJson, source + ": style"));
  if (path.styleName.empty()) return py::str("default");
  const fs::path beside = fs::path(p.file).parent_path() / path.styleName;
  std::error_code ec;
  const bool besideFile =
      !p.file.empty() && fs::path(path.styleName).is_relative() && fs::is_regular_file(beside, ec);
  try {
    return py::cast(loadStyle(besideFile ? beside.string() : path.styleName));
  } catch (const Error& bad) {
    throw Error(source + ": style: " + bad.what());
  }
}

// The frames of one render_path call: which of the path's frames, their
// cameras (each checked before the first frame is drawn) and the settings.
struct PathRender {
  py::object rendererObject;  // keeps the Renderer alive while frames are drawn
  PyRenderer* renderer = nullptr;
  RenderRequest request;
  int total = 0;            // frames of the whole path at this fps
  std::vector<int> frames;  // those drawn: frame_range of 0 .. total - 1
  std::vector<Camera> cameras;
  py::object progress;  // None, or called with (frame, total) after each frame
};

// frame_range: None (every frame), or (A, B): frames A up to, not including,
// B (clamped to the path's), as pbpr-batch's --frames-range A:B.
std::pair<int, int> frameRangeArg(const py::object& range, int total) {
  if (range.is_none()) return {0, total};
  if (!(py::isinstance<py::tuple>(range) || py::isinstance<py::list>(range)) ||
      py::len(range) != 2) {
    raise(PyExc_TypeError, "frame_range: expected None or a pair (A, B), got " + typeName(range));
  }
  const auto pair = py::reinterpret_borrow<py::sequence>(range);
  const int a = intArg(pair[0], "frame_range");
  const int b = intArg(pair[1], "frame_range");
  if (a < 0 || a >= b || a >= total) {
    raise(PyExc_ValueError, "frame_range (" + std::to_string(a) + ", " + std::to_string(b) +
                                ") holds no frame of 0.." + std::to_string(total - 1));
  }
  return {a, std::min(b, total)};
}

PathRender planPathRender(const py::object& rendererObject, const PyCameraPath& p,
                          const py::object& fps, const py::object& frames,
                          const py::object& duration, const py::object& frameRange,
                          const RenderRequest& request, const py::object& progress) {
  if (!progress.is_none() && !PyCallable_Check(progress.ptr())) {
    raise(PyExc_TypeError,
          "progress: expected a callable (frame, count) or None, got " + typeName(progress));
  }
  PathRender r{rendererObject, &rendererObject.cast<PyRenderer&>(), request, 0, {}, {}, progress};
  r.total = p.path.frameCount(fpsArg(fps), framesArg(frames), secondsArg(duration));
  const auto [first, end] = frameRangeArg(frameRange, r.total);
  const double radius = r.renderer->framingSphere().radius;
  for (int f = first; f < end; ++f) {
    const double t = p.path.frameTime(f, r.total);
    Camera camera = p.path.cameraAt(t);
    try {
      camera.validate(radius);
    } catch (const UsageError& bad) {
      throw UsageError("frame " + std::to_string(f) + " (" + std::to_string(t) +
                       " s): " + bad.what());
    }
    r.frames.push_back(f);
    r.cameras.push_back(camera);
  }
  // Sizes in first_frame units from the path's frame 0, whatever the range,
  // as pbpr-batch path resolves them.
  r.request.style.painterly = r.request.style.painterly.resolvedForFirstFrame(
      p.path.cameraAt(p.path.frameTime(0, r.total)), r.request.style.eibpr.height);
  return r;
}

/// Renderer.render_path's frames as numpy images, drawn one at a time as
/// the iteration asks for them (a long path never holds more than one).
class PathFrames {
 public:
  explicit PathFrames(PathRender render) : render_(std::move(render)) {}

  py::array next() {
    if (next_ >= render_.frames.size()) throw py::stop_iteration();
    const std::size_t i = next_++;
    const cv::Mat image = render_.renderer->drawColor(render_.cameras[i], render_.request);
    if (!render_.progress.is_none()) render_.progress(render_.frames[i], render_.total);
    return toNumpy(image);
  }

  std::size_t size() const { return render_.frames.size(); }
  const std::vector<int>& frames() const { return render_.frames; }
  int total() const { return render_.total; }

 private:
  PathRender render_;
  std::size_t next_ = 0;
};

// The frames written into `dir` as pbpr-batch path names them
// (frame_0000.png), each whole or not at all; returns their paths. A
// progress callback that raises, or Ctrl-C, stops after the frame in hand.
py::list writePathFrames(const PathRender& render, const std::string& dir) {
  {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
      throw Error(dir + ": cannot create the output folder: " + ec.message());
  }
  const py::object fsdecode = py::module_::import("os").attr("fsdecode");
  py::list written;
  for (std::size_t i = 0; i < render.frames.size(); ++i) {
    const cv::Mat image = render.renderer->drawColor(render.cameras[i], render.request);
    const std::string file = (fs::path(dir) / app::sequenceFrameName(render.frames[i])).string();
    {
      const GilRelease release;
      writeImage(file, image);  // through a temporary file renamed into place
    }
    written.append(fsdecode(py::bytes(file)));
    if (!render.progress.is_none()) render.progress(render.frames[i], render.total);
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  return written;
}

py::object renderPath(const py::object& rendererObject, const py::object& pathObject,
                      const py::object& fps, const py::object& frames, const py::object& duration,
                      const py::object& width, const py::object& height, const py::object& effect,
                      const py::object& style, const py::object& seed, const py::object& overrides,
                      const py::object& frameRange, const py::object& outputDir,
                      const py::object& progress, const py::kwargs& kwargs) {
  if (!py::isinstance<PyCameraPath>(pathObject))
    raise(PyExc_TypeError, "path: expected a pbpr.CameraPath, got " + typeName(pathObject));
  const PyCameraPath& p = pathObject.cast<const PyCameraPath&>();
  RenderRequest request = renderRequest(width, height, effectFrom(effect), renderStyle(p, style),
                                        seed, overrides, kwargs);
  // The frames of a path, as pbpr-batch path resolves them.
  request.style.painterly.post = request.style.painterly.post.resolvedForSequence();
  std::optional<std::string> dir;
  if (!outputDir.is_none()) dir = pathArg(outputDir, "output_dir");
  PathRender render =
      planPathRender(rendererObject, p, fps, frames, duration, frameRange, request, progress);
  if (dir) return writePathFrames(render, *dir);
  return py::cast(PathFrames(std::move(render)));
}

}  // namespace

namespace {

void bindCameraKey(py::module_& m) {
  py::class_<PyCameraKey>(m, "CameraKey", R"doc(
A key of a camera path: eye, target, up and the vertical field of view in
degrees, at `time` seconds (None: left to the path, which spreads untimed
keys as a path file does: the first at 0, evenly between timed ones, 1 s
apart after the last).)doc")
      .def(py::init(&makeKey), py::arg("eye"), py::arg("target"),
           py::arg("up") = py::make_tuple(0.0, 1.0, 0.0), py::arg("fov") = 40.0,
           py::arg("time") = py::none())
      .def_property_readonly("eye", [](const PyCameraKey& k) { return tupleOf(k.key.eye); })
      .def_property_readonly("target", [](const PyCameraKey& k) { return tupleOf(k.key.target); })
      .def_property_readonly("up", [](const PyCameraKey& k) { return tupleOf(k.key.up); })
      .def_property_readonly("fov", [](const PyCameraKey& k) { return k.key.fovYDegrees; })
      .def_property_readonly("time",
                             [](const PyCameraKey& k) -> py::object {
                               return k.timed ? py::object(py::float_(k.key.time)) : py::none();
                             })
      .def("__repr__", &keyRepr);
}

void bindCameraPathClass(py::module_& m) {
  py::class_<PyCameraPath>(m, "CameraPath", R"doc(
A camera path (docs/camera-paths.md): keys (pbpr.CameraKey or dicts of a
path file's key members: time, eye, target, up, fov), interpolation
("centripetal" Catmull-Rom or "linear"), speed ("keyed": each key reached
at its time, or "constant" along the eye's arc, easing in and out over the
shares `ease` of the duration: a number or (in, out)), and the style in
force (None, a name or preset file, a style dict or a pbpr.Style). A bad
key is a ValueError naming its index.)doc")
      .def(py::init(&makePath), py::arg("keys"), py::arg("interpolation") = "centripetal",
           py::arg("speed") = "keyed", py::arg("ease") = py::none(), py::arg("style") = py::none())
      .def_static("load", &loadPath, py::arg("path"),
                  "Reads a path file (pbpr.Error naming the file for one that is not a path)")
      .def_static("from_json", &pathFromJson, py::arg("json"),
                  "A path from JSON text or a dict of the file's members")
      .def(
          "to_json", [](const PyCameraPath& p) { return p.path.toJson(); },
          "The path as a path file's JSON text (the times resolved)")
      .def("to_dict", &toDict, "The path as a dict of a path file's members")
      .def(
          "save",
          [](const PyCameraPath& p, const py::object& file) { p.path.save(pathArg(file, "path")); },
          py::arg("path"), "Writes the path file")
      .def_property_readonly("keys", &keysOf)
      .def_property_readonly("interpolation",
                             [](const PyCameraPath& p) { return toString(p.path.interpolation); })
      .def_property_readonly("speed", [](const PyCameraPath& p) { return toString(p.path.speed); })
      .def_property_readonly(
          "ease",
          [](const PyCameraPath& p) { return py::make_tuple(p.path.easeIn, p.path.easeOut); })
      .def_property_readonly("style", [](const PyCameraPath& p) { return pathStyleObject(p.path); })
      .def_property_readonly(
          "duration", [](const PyCameraPath& p) { return p.path.duration(); },
          "Seconds from the first key to the last (0 for a still)")
      .def(
          "camera_at",
          [](const PyCameraPath& p, const py::object& t) {
            return p.path.cameraAt(timeArg(t, "t"));
          },
          py::arg("t"), "The camera at `t` seconds (clamped to the keys' times)")
      .def(
          "frame_count",
          [](const PyCameraPath& p, const py::object& fps, const py::object& frames,
             const py::object& duration) {
            return p.path.frameCount(fpsArg(fps), framesArg(frames), secondsArg(duration));
          },
          py::arg("fps"), py::arg("frames") = py::none(), py::arg("duration") = py::none(), R"doc(
Frames of a render at `fps`, as pbpr-batch path counts them: `frames` when
given, else round(duration x fps) for `duration` seconds of film (the path
spread over them), else round(path's duration x fps); at least 1.)doc")
      .def(
          "frame_time",
          [](const PyCameraPath& p, const py::object& frame, const py::object& frames) {
            const int n = static_cast<int>(integerArg(frames, "frames", 1, INT_MAX));
            const int f = static_cast<int>(integerArg(frame, "frame", 0, n - 1));
            return p.path.frameTime(f, n);
          },
          py::arg("frame"), py::arg("frames"),
          "The time of frame `frame` of `frames`: the first at the first key, the last at the last")
      .def(
          "cameras",
          [](const PyCameraPath& p, const py::object& fps, const py::object& frames,
             const py::object& duration) {
            return camerasOf(
                p.path, p.path.frameCount(fpsArg(fps), framesArg(frames), secondsArg(duration)));
          },
          py::arg("fps"), py::arg("frames") = py::none(), py::arg("duration") = py::none(),
          "The camera of each frame (frame_count and frame_time), as pbpr-batch path places them")
      .def("__len__", [](const PyCameraPath& p) { return p.path.keys.size(); })
      .def("__repr__", &pathRepr);
}

}  // namespace

void bindCameraPath(py::module_& m) {
  bindCameraKey(m);
  bindCameraPathClass(m);
  py::class_<PathFrames>(m, "PathFrames", R"doc(
The frames of Renderer.render_path as an iterator of numpy images (H x W x 3
uint8 RGB), each drawn when next() asks for it. len() is the number of
frames it yields; `frames` their numbers in the path, `total` the path's
frame count.)doc")
      .def("__iter__", [](PathFrames& f) -> PathFrames& { return f; })
      .def("__next__", &PathFrames::next)
      .def("__len__", &PathFrames::size)
      .def_property_readonly("frames", &PathFrames::frames)
      .def_property_readonly("total", &PathFrames::total);

  const py::object renderer = m.attr("Renderer");
  renderer.attr("render_path") = py::cpp_function(
      &renderPath, py::name("render_path"), py::is_method(renderer),
      py::sibling(py::getattr(renderer, "render_path", py::none())), py::arg("path"),
      py::arg("fps") = 12.0, py::arg("frames") = py::none(), py::arg("duration") = py::none(),
      py::arg("width") = 512, py::arg("height") = 512, py::arg("effect") = "painterly",
      py::arg("style") = py::none(), py::arg("seed") = 1, py::arg("overrides") = py::none(),
      py::arg("frame_range") = py::none(), py::arg("output_dir") = py::none(),
      py::arg("progress") = py::none(), R"doc(
Renders a camera path's frames, timed as pbpr-batch path times them (fps,
frames, duration: CameraPath.frame_count; frame f at frame_time(f, count)).
frame_range=(A, B): only frames A to B - 1. effect, seed, overrides and
keywords as render(); style None: the path's style, else "default". Every
camera is checked before the first frame (ValueError naming the frame).
Without output_dir: a PathFrames iterator of numpy images, drawn one at a
time. With output_dir: the frames written there as pbpr-batch path names
them (frame_0000.png, each whole or not at all), the list of their paths.
progress(frame, count) is called after each frame; what it raises stops the
render and propagates. The GIL is released while a frame is drawn.)doc");
}

}  // namespace pbpr::python
