// Styles as JSON (docs/styles.md). One table of fields drives all three
// directions: writing (toJson), reading (styleFromJson) and `key=value`
// overrides, so a key cannot be written under one name and read under
// another. Every field has a dotted key path ("painterly.post.saturation"),
// a kind (how its JSON value is read) and the settings group whose
// validate() covers it.
//
// Range errors name the key: fields are set one at a time and the group is
// validated after each, so the first failure belongs to the field just set
// (the defaults are valid and no range depends on another field).

#include <pbpr/error.h>
#include <pbpr/style.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace pbpr {

namespace {

// Ordered: a written style keeps the table's order (name, size, camera,
// eibpr, painterly, post), so it reads top to bottom like the pipeline.
using Json = nlohmann::ordered_json;

/// A value that does not fit its field; the caller adds the source and key.
struct BadValue {
  std::string message;
};

enum class Kind { Number, Integer, Unsigned, Bool, String, Enum, Vec3 };
enum class Group { None, Eibpr, Painterly, Camera };

struct Field {
  std::string path;  // dotted key path
  Kind kind;
  Group group;
  std::function<bool(const Style&)> present;  // written by toJson?
  std::function<Json(const Style&)> get;
  std::function<void(Style&, const Json&)> set;  // throws BadValue
};

// The groups (JSON objects) of the format, parents before children.
const std::vector<std::string>& groupPaths() {
  static const std::vector<std::string> groups = {"camera", "eibpr", "painterly", "painterly.post"};
  return groups;
}

std::string shortDump(const Json& j) {
  std::string s = j.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

// Floats are written as the shortest decimal that reads back as the same
// float (0.06, not 0.059999998658895493), so that presets stay readable and
// the round trip is exact.
Json floatJson(float v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return Json(std::strtod(std::string(buf, r.ptr).c_str(), nullptr));
}

float readFloat(const Json& j) {
  if (!j.is_number()) throw BadValue{"must be a number, got " + shortDump(j)};
  const double d = j.get<double>();
  if (!std::isfinite(d) || std::abs(d) > std::numeric_limits<float>::max()) {
    throw BadValue{"must be a finite number, got " + shortDump(j)};
  }
  return static_cast<float>(d);
}

// An integer in [lo, hi]; 3.0 counts as 3, 2.5 does not.
long long readInteger(const Json& j, long long lo, long long hi) {
  long long v = 0;
  if (j.is_number_unsigned()) {
    const auto u = j.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(hi)) throw BadValue{"is too large: " + shortDump(j)};
    v = static_cast<long long>(u);
  } else if (j.is_number_integer()) {
    v = j.get<long long>();
  } else if (j.is_number_float() && std::isfinite(j.get<double>()) &&
             std::floor(j.get<double>()) == j.get<double>() && std::abs(j.get<double>()) < 1e18) {
    v = static_cast<long long>(j.get<double>());
  } else {
    throw BadValue{"must be an integer, got " + shortDump(j)};
  }
  if (v < lo || v > hi) {
    throw BadValue{"must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi) +
                   ", got " + shortDump(j)};
  }
  return v;
}

glm::vec3 readVec3(const Json& j) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() ||
      !j[2].is_number()) {
    throw BadValue{"must be an array of 3 numbers, got " + shortDump(j)};
  }
  return {readFloat(j[0]), readFloat(j[1]), readFloat(j[2])};
}

Json vec3Json(const glm::vec3& v) {
  return Json::array({floatJson(v.x), floatJson(v.y), floatJson(v.z)});
}

// Typed access to one member of a settings struct. `owner(s)` gives the
// struct for reading (const Style&) and writing (Style&); `writeOwner` may
// do more (create the optional camera, mark the size as set).
template <typename T>
struct Codec;
template <>
struct Codec<float> {
  static constexpr Kind kind = Kind::Number;
  static Json write(float v) { return floatJson(v); }
  static float read(const Json& j) { return readFloat(j); }
};
template <>
struct Codec<int> {
  static constexpr Kind kind = Kind::Integer;
  static Json write(int v) { return Json(v); }
  static int read(const Json& j) {
    return static_cast<int>(
        readInteger(j, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
  }
};
template <>
struct Codec<std::uint32_t> {
  static constexpr Kind kind = Kind::Unsigned;
  static Json write(std::uint32_t v) { return Json(v); }
  static std::uint32_t read(const Json& j) {
    return static_cast<std::uint32_t>(readInteger(j, 0, std::numeric_limits<std::uint32_t>::max()));
  }
};
template <>
struct Codec<std::int64_t> {
  static constexpr Kind kind = Kind::Integer;
  static Json write(std::int64_t v) { return Json(v); }
  static std::int64_t read(const Json& j) {
    return static_cast<std::int64_t>(readInteger(j, std::numeric_limits<std::int64_t>::min(),
                                                 std::numeric_limits<std::int64_t>::max()));
  }
};
template <>
struct Codec<bool> {
  static constexpr Kind kind = Kind::Bool;
  static Json write(bool v) { return Json(v); }
  static bool read(const Json& j) {
    if (!j.is_boolean()) throw BadValue{"must be true or false, got " + shortDump(j)};
    return j.get<bool>();
  }
};
template <>
struct Codec<std::string> {
  static constexpr Kind kind = Kind::String;
  static Json write(const std::string& v) { return Json(v); }
  static std::string read(const Json& j) {
    if (!j.is_string()) throw BadValue{"must be a string, got " + shortDump(j)};
    return j.get<std::string>();
  }
};
template <>
struct Codec<glm::vec3> {
  static constexpr Kind kind = Kind::Vec3;
  static Json write(const glm::vec3& v) { return vec3Json(v); }
  static glm::vec3 read(const Json& j) { return readVec3(j); }
};

// An enum as its name, through the library's toString/parse pair.
template <typename E, E (*Parse)(std::string_view)>
struct EnumCodec {
  static constexpr Kind kind = Kind::Enum;
  static Json write(E v) { return Json(std::string(toString(v))); }
  static E read(const Json& j) {
    if (!j.is_string()) throw BadValue{"must be a string, got " + shortDump(j)};
    try {
      return Parse(j.get<std::string>());
    } catch (const UsageError& e) {
      throw BadValue{e.what()};
    }
  }
};

template <typename C, typename Owner, typename T, typename ReadOwner, typename WriteOwner>
Field makeField(std::string path, Group group, ReadOwner readOwner, WriteOwner writeOwner,
                T Owner::*member, std::function<bool(const Style&)> present) {
  Field f;
  f.path = std::move(path);
  f.kind = C::kind;
  f.group = group;
  f.present = std::move(present);
  f.get = [readOwner, member](const Style& s) { return C::write(readOwner(s).*member); };
  f.set = [writeOwner, member](Style& s, const Json& j) {
    const T v = C::read(j);  // read first: a bad value changes nothing
    writeOwner(s).*member = v;
  };
  return f;
}

bool always(const Style&) {
  return true;
}

const std::vector<Field>& fields() {
  static const std::vector<Field> table = [] {
    std::vector<Field> t;
    auto style = [](auto& s) -> auto& {
      return s;
    };
    auto eibpr = [](auto& s) -> auto& {
      return s.eibpr;
    };
    auto sized = [](Style& s) -> EibprSettings& {
      s.hasSize = true;
      return s.eibpr;
    };
    auto hasSize = [](const Style& s) { return s.hasSize; };
    auto camera = [](const Style& s) -> const Camera& { return *s.camera; };
    auto cameraW = [](Style& s) -> Camera& {
      if (!s.camera) s.camera.emplace();
      return *s.camera;
    };
    auto hasCamera = [](const Style& s) { return s.camera.has_value(); };
    auto paint = [](auto& s) -> auto& {
      return s.painterly;
    };
    auto post = [](auto& s) -> auto& {
      return s.painterly.post;
    };

    auto add = [&t](Field f) { t.push_back(std::move(f)); };
    add(makeField<Codec<std::string>>("name", Group::None, style, style, &Style::name, always));
    add(makeField<Codec<int>>("width", Group::Eibpr, eibpr, sized, &EibprSettings::width, hasSize));
    add(makeField<Codec<int>>("height", Group::Eibpr, eibpr, sized, &EibprSettings::height,
                              hasSize));

    add(makeField<Codec<glm::vec3>>("camera.eye", Group::Camera, camera, cameraW, &Camera::eye,
                                    hasCamera));
    add(makeField<Codec<glm::vec3>>("camera.target", Group::Camera, camera, cameraW,
                                    &Camera::target, hasCamera));
    add(makeField<Codec<glm::vec3>>("camera.up", Group::Camera, camera, cameraW, &Camera::up,
                                    hasCamera));
    add(makeField<Codec<float>>("camera.fov_y_degrees", Group::Camera, camera, cameraW,
                                &Camera::fovYDegrees, hasCamera));
    add(makeField<Codec<float>>("camera.near", Group::Camera, camera, cameraW, &Camera::nearPlane,
                                hasCamera));
    add(makeField<Codec<float>>("camera.far", Group::Camera, camera, cameraW, &Camera::farPlane,
                                hasCamera));

    using E = EibprSettings;
    auto eib = [&](const char* key, auto member, auto codec) {
      using C = decltype(codec);
      add(makeField<C>(std::string("eibpr.") + key, Group::Eibpr, eibpr, eibpr, member, always));
    };
    eib("buffer_ratio", &E::bufferRatio, Codec<float>{});
    eib("auto_samples", &E::autoSamples, Codec<float>{});
    eib("gamma", &E::gamma, Codec<float>{});
    eib("gamma_factor", &E::gammaFactor, Codec<float>{});
    eib("neighbourhood", &E::neighbourhood, Codec<int>{});
    eib("edge_tau", &E::edgeTau, Codec<float>{});
    eib("splat_scale", &E::splatScale, Codec<float>{});
    eib("normals", &E::normals, EnumCodec<NormalMode, parseNormalMode>{});
    eib("surface", &E::surface, EnumCodec<SurfaceMode, parseSurfaceMode>{});
    eib("point_path", &E::pointPath, EnumCodec<PointPath, parsePointPath>{});
    eib("lod_points_per_pixel", &E::lodPointsPerPixel, Codec<float>{});
    eib("point_budget", &E::pointBudget, Codec<std::int64_t>{});
    eib("background", &E::background, Codec<glm::vec3>{});
    eib("material_color", &E::materialColor, Codec<glm::vec3>{});
    eib("ambient", &E::ambient, Codec<float>{});
    eib("diffuse", &E::diffuse, Codec<float>{});
    eib("specular", &E::specular, Codec<float>{});
    eib("shininess", &E::shininess, Codec<float>{});
    eib("profile", &E::profile, Codec<bool>{});

    using P = PainterlySettings;
    auto pnt = [&](const char* key, auto member, auto codec) {
      using C = decltype(codec);
      add(makeField<C>(std::string("painterly.") + key, Group::Painterly, paint, paint, member,
                       always));
    };
    pnt("placement", &P::placement, EnumCodec<StrokePlacement, parseStrokePlacement>{});
    pnt("layers", &P::layers, Codec<int>{});
    pnt("stroke_size", &P::strokeSize, Codec<float>{});
    pnt("size_unit", &P::sizeUnit, EnumCodec<SizeUnit, parseSizeUnit>{});
    pnt("aspect", &P::aspect, Codec<float>{});
    pnt("anisotropic", &P::anisotropic, Codec<bool>{});
    pnt("spacing", &P::spacing, Codec<float>{});
    pnt("opacity", &P::opacity, Codec<float>{});
    pnt("size_jitter", &P::sizeJitter, Codec<float>{});
    pnt("angle_jitter", &P::angleJitter, Codec<float>{});
    pnt("hue_jitter", &P::hueJitter, Codec<float>{});
    pnt("saturation_jitter", &P::saturationJitter, Codec<float>{});
    pnt("value_jitter", &P::valueJitter, Codec<float>{});
    pnt("detail_threshold", &P::detailThreshold, Codec<float>{});
    pnt("brush", &P::brush, Codec<std::string>{});
    pnt("over_pass_one", &P::overPassOne, Codec<bool>{});
    pnt("canvas", &P::canvas, Codec<glm::vec3>{});
    pnt("depth_tolerance", &P::depthTolerance, Codec<float>{});
    pnt("seed", &P::seed, Codec<std::uint32_t>{});

    using S = PostSettings;
    auto pst = [&](const char* key, auto member, auto codec) {
      using C = decltype(codec);
      add(makeField<C>(std::string("painterly.post.") + key, Group::Painterly, post, post, member,
                       always));
    };
    pst("canvas_grain", &S::canvasGrain, Codec<bool>{});
    pst("grain_strength", &S::grainStrength, Codec<float>{});
    pst("grain_scale", &S::grainScale, Codec<float>{});
    pst("edge_darkening", &S::edgeDarkening, Codec<bool>{});
    pst("edge_strength", &S::edgeStrength, Codec<float>{});
    pst("quantize_levels", &S::quantizeLevels, Codec<int>{});
    pst("saturation", &S::saturation, Codec<float>{});
    return t;
  }();
  return table;
}

const Field* findField(const std::string& path) {
  for (const Field& f : fields())
    if (f.path == path) return &f;
  return nullptr;
}

bool isGroup(const std::string& path) {
  const auto& g = groupPaths();
  return std::find(g.begin(), g.end(), path) != g.end();
}

// The keys directly under `group` ("" for the top level), for messages.
std::string keysUnder(const std::string& group) {
  const std::string prefix = group.empty() ? "" : group + ".";
  std::vector<std::string> keys;
  auto consider = [&](const std::string& path) {
    if (path.compare(0, prefix.size(), prefix) != 0) return;
    const std::string rest = path.substr(prefix.size());
    const std::string key = rest.substr(0, rest.find('.'));
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  };
  for (const Field& f : fields()) consider(f.path);
  std::string list;
  for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
  return list;
}

// "source: key: message", without repeating the key when the message (a
// validate() message) starts with it already.
std::string located(const std::string& where, const std::string& path, const std::string& message) {
  std::string out = where.empty() ? "" : where + ": ";
  if (path.empty() || message.compare(0, path.size(), path) == 0) return out + message;
  return out + path + ": " + message;
}

void validateGroup(const Style& s, Group group) {
  switch (group) {
    case Group::None: break;
    case Group::Eibpr: s.eibpr.validate(); break;
    case Group::Painterly: s.painterly.validate(); break;
    case Group::Camera: break;  // at the end: its fields depend on each other
  }
}

void validateCamera(const Camera& c) {
  c.validate();
  if (!std::isfinite(c.nearPlane) || !std::isfinite(c.farPlane)) {
    throw UsageError("camera: near and far must be finite numbers (<= 0: from the scene bounds)");
  }
  if (c.nearPlane > 0.0f && c.farPlane > 0.0f && c.farPlane <= c.nearPlane) {
    throw UsageError("camera: far must be greater than near");
  }
}

// Sets one field and checks its group; every failure names `where` and the
// key, as an exception of type `Err`.
template <typename Err>
void setField(Style& s, const Field& f, const Json& value, const std::string& where) {
  try {
    f.set(s, value);
    validateGroup(s, f.group);
  } catch (const BadValue& e) {
    throw Err(located(where, f.path, e.message));
  } catch (const UsageError& e) {
    throw Err(located(where, f.path, e.what()));
  }
}

// Reads the object `obj` found at `path` ("" for the top level).
template <typename Err>
void readObject(Style& s, const Json& obj, const std::string& path, const std::string& where) {
  if (!obj.is_object()) {
    throw Err(located(where, path.empty() ? "" : path,
                      std::string(path.empty() ? "a style " : "") +
                          "must be a JSON object {...}, got " + shortDump(obj)));
  }
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const std::string key = path.empty() ? it.key() : path + "." + it.key();
    if (isGroup(key)) {
      // "camera": {} is a camera with the defaults (Camera's, not framing).
      if (key == "camera" && it.value().is_object() && !s.camera) s.camera.emplace();
      readObject<Err>(s, it.value(), key, where);
    } else if (const Field* f = findField(key)) {
      setField<Err>(s, *f, it.value(), where);
    } else {
      throw Err(located(where, key,
                        "unknown key (valid keys" + std::string(path.empty() ? "" : " in ") + path +
                            ": " + keysUnder(path) + ")"));
    }
  }
}

template <typename Err>
void validateAll(const Style& s, const std::string& where) {
  try {
    s.eibpr.validate();
    s.painterly.validate();
  } catch (const UsageError& e) {
    throw Err(located(where, "", e.what()));
  }
  if (s.camera) {
    try {
      validateCamera(*s.camera);
    } catch (const UsageError& e) {
      throw Err(located(where, "camera", e.what()));
    }
  }
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// ---- the built-in styles ---------------------------------------------------
// Stroke sizes are in pixels for a 512 x 512 frame of one object; each finer
// layer halves the size (painterly.h).

Style impasto() {
  Style s;
  s.name = "impasto";
  PainterlySettings& p = s.painterly;
  p.layers = 3;  // 26, 13, 6.5 px
  p.strokeSize = 26.0f;
  p.aspect = 2.6f;
  p.spacing = 0.45f;  // overlapping: a thick, closed paint layer
  p.opacity = 0.98f;
  p.sizeJitter = 0.3f;
  p.angleJitter = 15.0f;
  p.hueJitter = 0.02f;
  p.saturationJitter = 0.08f;
  p.valueJitter = 0.1f;
  p.detailThreshold = 0.08f;
  p.brush = "flat";
  p.overPassOne = false;
  p.canvas = {0.93f, 0.90f, 0.83f};
  p.post.canvasGrain = true;
  p.post.grainStrength = 0.08f;
  p.post.grainScale = 1.5f;
  p.post.edgeDarkening = true;
  p.post.edgeStrength = 0.8f;
  p.post.quantizeLevels = 0;
  p.post.saturation = 1.15f;
  return s;
}

Style watercolour() {
  Style s;
  s.name = "watercolour";
  PainterlySettings& p = s.painterly;
  p.layers = 2;  // 30, 15 px
  p.strokeSize = 30.0f;
  p.aspect = 1.4f;
  p.spacing = 0.6f;
  p.opacity = 0.4f;  // washes: layers glaze over each other
  p.sizeJitter = 0.35f;
  p.angleJitter = 35.0f;
  p.hueJitter = 0.01f;
  p.saturationJitter = 0.05f;
  p.valueJitter = 0.04f;
  p.detailThreshold = 0.2f;
  p.brush = "round";
  p.canvas = {0.98f, 0.97f, 0.94f};  // white paper
  p.post.canvasGrain = true;
  p.post.grainStrength = 0.2f;  // cold-pressed paper
  p.post.grainScale = 2.0f;
  p.post.edgeDarkening = true;  // pigment pooling at the rims
  p.post.edgeStrength = 0.3f;
  p.post.quantizeLevels = 0;
  p.post.saturation = 0.75f;
  return s;
}

Style pointillist() {
  Style s;
  s.name = "pointillist";
  PainterlySettings& p = s.painterly;
  p.layers = 1;
  p.strokeSize = 8.0f;
  p.aspect = 1.0f;  // dots
  p.spacing = 0.4f;
  p.opacity = 0.95f;
  p.sizeJitter = 0.15f;
  p.angleJitter = 180.0f;  // a dot has no direction
  p.hueJitter = 0.04f;     // neighbouring dots of slightly different hues
  p.saturationJitter = 0.12f;
  p.valueJitter = 0.08f;
  p.detailThreshold = 0.12f;
  p.brush = "round";
  p.canvas = {0.97f, 0.96f, 0.92f};
  p.post.canvasGrain = true;
  p.post.grainStrength = 0.04f;
  p.post.grainScale = 1.0f;
  p.post.edgeDarkening = false;  // no outlines: the dots make the forms
  p.post.edgeStrength = 0.2f;
  p.post.quantizeLevels = 0;
  p.post.saturation = 1.4f;
  return s;
}

Style sketch() {
  Style s;
  s.name = "sketch";
  PainterlySettings& p = s.painterly;
  p.layers = 2;  // 12, 6 px
  p.strokeSize = 12.0f;
  p.aspect = 4.0f;       // long hatching strokes
  p.anisotropic = true;  // longer along elongated surface features
  p.spacing = 0.8f;      // sparse: the paper shows through
  p.opacity = 0.8f;
  p.sizeJitter = 0.3f;
  p.angleJitter = 6.0f;  // follow the principal direction closely
  p.hueJitter = 0.0f;
  p.saturationJitter = 0.05f;
  p.valueJitter = 0.12f;
  p.detailThreshold = 0.1f;
  p.brush = "dry";
  p.canvas = {0.96f, 0.95f, 0.91f};
  p.post.canvasGrain = true;
  p.post.grainStrength = 0.12f;
  p.post.grainScale = 1.25f;
  p.post.edgeDarkening = true;
  p.post.edgeStrength = 0.9f;  // strong contour lines
  p.post.quantizeLevels = 0;
  p.post.saturation = 0.3f;  // nearly monochrome
  return s;
}

struct Builtin {
  const char* name;
  Style (*make)();
};
const Builtin kBuiltins[] = {
    {"default", [] { return Style{}; }}, {"impasto", impasto}, {"watercolour", watercolour},
    {"pointillist", pointillist},        {"sketch", sketch},
};

std::string builtinList() {
  std::string list;
  for (const Builtin& b : kBuiltins) list += (list.empty() ? "" : ", ") + std::string(b.name);
  return list;
}

// Like dump(2), but arrays (the colours and camera vectors) on one line:
// "background": [1.0, 1.0, 1.0].
void writePretty(const Json& j, int indent, std::string& out) {
  if (j.is_object() && !j.empty()) {
    out += "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!first) out += ",\n";
      first = false;
      out += std::string(indent + 2, ' ') + Json(it.key()).dump() + ": ";
      writePretty(it.value(), indent + 2, out);
    }
    out += "\n" + std::string(indent, ' ') + "}";
  } else if (j.is_array()) {
    out += "[";
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (i) out += ", ";
      writePretty(j[i], indent, out);
    }
    out += "]";
  } else {
    out += j.dump();
  }
}

}  // namespace

std::vector<std::string> builtinStyleNames() {
  std::vector<std::string> names;
  for (const Builtin& b : kBuiltins) names.emplace_back(b.name);
  return names;
}

Style loadStyle(const std::string& nameOrPath) {
  for (const Builtin& b : kBuiltins) {
    if (nameOrPath == b.name) return b.make();
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(nameOrPath, ec)) {
    throw UsageError("unknown style '" + nameOrPath + "': neither a built-in style (" +
                     builtinList() + ") nor a file");
  }
  std::ifstream in(nameOrPath, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw Error(nameOrPath + ": cannot read the style file");
  return styleFromJson(text.str(), nameOrPath);
}

void applyOverrides(Style& style, const std::vector<std::string>& overrides) {
  Style s = style;  // all or nothing
  for (const std::string& item : overrides) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) {
      throw UsageError("--set '" + item + "': expected key=value (e.g. painterly.stroke_size=20)");
    }
    const std::string key = trim(item.substr(0, eq));
    const std::string text = trim(item.substr(eq + 1));
    const Field* f = findField(key);
    if (!f && !isGroup(key)) {
      const std::string parent =
          key.find('.') == std::string::npos ? std::string() : key.substr(0, key.rfind('.'));
      throw UsageError("--set: unknown key '" + key + "' (valid keys" +
                       std::string(isGroup(parent) ? " in " + parent : "") + ": " +
                       keysUnder(isGroup(parent) ? parent : "") + ")");
    }
    // The value as JSON when it is JSON (numbers, true/false, [1,0,0],
    // {...}), else the plain text: painterly.brush=dry. A string field takes
    // the text as written (name=2024 is the name "2024").
    Json value;
    bool isJson = true;
    try {
      value = Json::parse(text);
    } catch (const Json::parse_error&) {
      isJson = false;
    }
    if (f && (f->kind == Kind::String || f->kind == Kind::Enum)) {
      if (!isJson || !value.is_string()) value = Json(text);
    } else if (!isJson) {
      value = Json(text);
      if (f && f->kind == Kind::Vec3) {  // also x,y,z without brackets
        try {
          value = Json::parse("[" + text + "]");
        } catch (const Json::parse_error&) {
        }
      }
    }
    if (f) {
      setField<UsageError>(s, *f, value, "--set");
    } else {
      readObject<UsageError>(s, value, key, "--set");
    }
  }
  validateAll<UsageError>(s, "--set");
  style = std::move(s);
}

std::string toJson(const Style& style) {
  Json root = Json::object();
  for (const Field& f : fields()) {
    if (!f.present(style)) continue;
    Json* node = &root;
    std::string rest = f.path;
    for (auto dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
      node = &(*node)[rest.substr(0, dot)];
      rest = rest.substr(dot + 1);
    }
    (*node)[rest] = f.get(style);
  }
  std::string out;
  writePretty(root, 0, out);
  return out + "\n";
}

Style styleFromJson(const std::string& text, const std::string& source) {
  Json root;
  try {
    // Comments (// and /* */) are allowed: presets may explain themselves.
    root = Json::parse(text, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/true);
  } catch (const Json::parse_error& e) {
    throw Error(source + ": not valid JSON: " + e.what());
  }
  Style s;
  readObject<Error>(s, root, "", source);
  validateAll<Error>(s, source);
  return s;
}

}  // namespace pbpr
