// The style fields' table (style_fields.h): the JSON codecs of each C++
// type (floats as the shortest decimal that reads back the same, integers
// range-checked, enums by name) and one row per key.
#include "painterly/style_fields.h"

#include <pbpr/error.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

namespace pbpr::style_detail {

std::string shortDump(const Json& j) {
  std::string s = j.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

namespace {

// The groups (JSON objects) of the format, parents before children.
const std::vector<std::string>& groupPaths() {
  static const std::vector<std::string> groups = {"camera", "eibpr", "painterly",
                                                  "painterly.palette", "painterly.post"};
  return groups;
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

glm::vec2 readVec2(const Json& j) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) {
    throw BadValue{"must be an array of 2 numbers, got " + shortDump(j)};
  }
  return {readFloat(j[0]), readFloat(j[1])};
}

Json vec3Json(const glm::vec3& v) {
  return Json::array({floatJson(v.x), floatJson(v.y), floatJson(v.z)});
}

// World positions (the camera's eye and target) keep double precision: a
// georeferenced scan sits millions of units from 0.
glm::dvec3 readDVec3(const Json& j) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() ||
      !j[2].is_number()) {
    throw BadValue{"must be an array of 3 numbers, got " + shortDump(j)};
  }
  glm::dvec3 v;
  for (int i = 0; i < 3; ++i) {
    v[i] = j[static_cast<std::size_t>(i)].get<double>();
    if (!std::isfinite(v[i])) throw BadValue{"must be finite numbers, got " + shortDump(j)};
  }
  return v;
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
struct Codec<glm::vec2> {
  static constexpr Kind kind = Kind::Vec2;
  static Json write(const glm::vec2& v) { return Json::array({floatJson(v.x), floatJson(v.y)}); }
  static glm::vec2 read(const Json& j) { return readVec2(j); }
};
template <>
struct Codec<glm::vec3> {
  static constexpr Kind kind = Kind::Vec3;
  static Json write(const glm::vec3& v) { return vec3Json(v); }
  static glm::vec3 read(const Json& j) { return readVec3(j); }
};
template <>
struct Codec<glm::dvec3> {
  static constexpr Kind kind = Kind::Vec3;
  static Json write(const glm::dvec3& v) { return Json::array({v.x, v.y, v.z}); }
  static glm::dvec3 read(const Json& j) { return readDVec3(j); }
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

/// A style's own keys (name, size) and its camera's, in that order.
void addStyleAndCameraFields(std::vector<Field>& t) {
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
  auto add = [&t](Field f) { t.push_back(std::move(f)); };
  add(makeField<Codec<std::string>>("name", Group::None, style, style, &Style::name, always));
  add(makeField<Codec<int>>("width", Group::Eibpr, eibpr, sized, &EibprSettings::width, hasSize));
  add(makeField<Codec<int>>("height", Group::Eibpr, eibpr, sized, &EibprSettings::height, hasSize));

  add(makeField<Codec<glm::dvec3>>("camera.eye", Group::Camera, camera, cameraW, &Camera::eye,
                                   hasCamera));
  add(makeField<Codec<glm::dvec3>>("camera.target", Group::Camera, camera, cameraW, &Camera::target,
                                   hasCamera));
  add(makeField<Codec<glm::vec3>>("camera.up", Group::Camera, camera, cameraW, &Camera::up,
                                  hasCamera));
  add(makeField<Codec<float>>("camera.fov_y_degrees", Group::Camera, camera, cameraW,
                              &Camera::fovYDegrees, hasCamera));
  add(makeField<Codec<float>>("camera.near", Group::Camera, camera, cameraW, &Camera::nearPlane,
                              hasCamera));
  add(makeField<Codec<float>>("camera.far", Group::Camera, camera, cameraW, &Camera::farPlane,
                              hasCamera));
}

/// eibpr.*: pass one's settings, colour by attribute among them.
void addEibprFields(std::vector<Field>& t) {
  auto eibpr = [](auto& s) -> auto& {
    return s.eibpr;
  };
  auto add = [&t](Field f) { t.push_back(std::move(f)); };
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
  eib("neighbourhood_points", &E::neighbourhoodPoints, Codec<float>{});
  eib("edge_tau", &E::edgeTau, Codec<float>{});
  eib("splat_scale", &E::splatScale, Codec<float>{});
  eib("normals", &E::normals, EnumCodec<NormalMode, parseNormalMode>{});
  eib("min_opacity", &E::minOpacity, Codec<float>{});
  eib("surface", &E::surface, EnumCodec<SurfaceMode, parseSurfaceMode>{});
  eib("point_path", &E::pointPath, EnumCodec<PointPath, parsePointPath>{});
  eib("lod_points_per_pixel", &E::lodPointsPerPixel, Codec<float>{});
  eib("point_budget", &E::pointBudget, Codec<std::int64_t>{});
  eib("background", &E::background, Codec<glm::vec3>{});
  eib("transparent_background", &E::transparentBackground, Codec<bool>{});
  eib("material_color", &E::materialColor, Codec<glm::vec3>{});
  eib("ambient", &E::ambient, Codec<float>{});
  eib("diffuse", &E::diffuse, Codec<float>{});
  eib("specular", &E::specular, Codec<float>{});
  eib("shininess", &E::shininess, Codec<float>{});
  eib("light", &E::light, EnumCodec<LightMode, parseLightMode>{});
  eib("key_light", &E::keyLight, Codec<glm::vec3>{});
  // Colour by attribute: EibprSettings::color's members, under eibpr.
  using CS = ColorSettings;
  auto color = [](auto& s) -> auto& {
    return s.eibpr.color;
  };
  auto col = [&](const char* key, auto member, auto codec) {
    using Co = decltype(codec);
    add(makeField<Co>(std::string("eibpr.") + key, Group::Eibpr, color, color, member, always));
  };
  col("color", &CS::mode, EnumCodec<ColorMode, parseColorMode>{});
  col("colormap", &CS::colormap, EnumCodec<Colormap, parseColormap>{});
  col("color_range", &CS::percentiles, Codec<glm::vec2>{});
  col("color_values", &CS::values, Codec<glm::vec2>{});
  col("elevation_axis", &CS::elevationAxis, EnumCodec<ElevationAxis, parseElevationAxis>{});
  eib("ssaa", &E::ssaa, Codec<int>{});
  eib("profile", &E::profile, Codec<bool>{});
}

/// painterly.* and painterly.post.*: the strokes' and the post's settings.
void addPainterlyFields(std::vector<Field>& t) {
  auto paint = [](auto& s) -> auto& {
    return s.painterly;
  };
  auto post = [](auto& s) -> auto& {
    return s.painterly.post;
  };
  auto add = [&t](Field f) { t.push_back(std::move(f)); };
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
  pnt("underpaint", &P::underpaint, Codec<float>{});
  pnt("canvas", &P::canvas, Codec<glm::vec3>{});
  pnt("depth_tolerance", &P::depthTolerance, Codec<float>{});
  pnt("fade", &P::fade, Codec<float>{});
  pnt("seed", &P::seed, Codec<std::uint32_t>{});

  auto palette = [](auto& s) -> auto& {
    return s.painterly.palette;
  };
  using L = PaletteSettings;
  auto pal = [&](const char* key, auto member, auto codec) {
    using C = decltype(codec);
    add(makeField<C>(std::string("painterly.palette.") + key, Group::Painterly, palette, palette,
                     member, always));
  };
  pal("image", &L::image, Codec<std::string>{});
  pal("colors", &L::colors, Codec<int>{});
  pal("strength", &L::strength, Codec<float>{});
  pal("keep_value", &L::keepValue, Codec<bool>{});

  using S = PostSettings;
  auto pst = [&](const char* key, auto member, auto codec) {
    using C = decltype(codec);
    add(makeField<C>(std::string("painterly.post.") + key, Group::Painterly, post, post, member,
                     always));
  };
  pst("canvas_grain", &S::canvasGrain, Codec<bool>{});
  pst("grain_strength", &S::grainStrength, Codec<float>{});
  pst("grain_scale", &S::grainScale, Codec<float>{});
  pst("grain_space", &S::grainSpace, EnumCodec<GrainSpace, parseGrainSpace>{});
  pst("edge_darkening", &S::edgeDarkening, Codec<bool>{});
  pst("edge_strength", &S::edgeStrength, Codec<float>{});
  pst("quantize_levels", &S::quantizeLevels, Codec<int>{});
  pst("saturation", &S::saturation, Codec<float>{});
}

}  // namespace

const std::vector<Field>& fields() {
  static const std::vector<Field> table = [] {
    std::vector<Field> t;
    addStyleAndCameraFields(t);
    addEibprFields(t);
    addPainterlyFields(t);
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

}  // namespace pbpr::style_detail
