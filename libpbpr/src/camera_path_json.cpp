// The JSON form of a camera path (docs/camera-paths.md): reading, with every
// member checked and errors naming the key or member, and writing.

#include <pbpr/camera_path.h>
#include <pbpr/error.h>
#include <pbpr/style.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace pbpr {
namespace {

using Json = nlohmann::json;

constexpr int kPathVersion = 1;

void refuseUnknownMembers(const Json& object, const std::set<std::string>& known,
                          const std::string& where) {
  for (const auto& [name, value] : object.items()) {
    if (known.count(name) == 0) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw UsageError(where + "unknown member '" + name + "' (known: " + list + ")");
    }
  }
}

double number(const Json& value, const std::string& what) {
  if (!value.is_number()) throw UsageError(what + " must be a number, got " + value.dump());
  return value.get<double>();
}

glm::dvec3 vec3(const Json& value, const std::string& what) {
  if (!value.is_array() || value.size() != 3) {
    throw UsageError(what + " must be an array of 3 numbers [x, y, z], got " + value.dump());
  }
  return {number(value[0], what), number(value[1], what), number(value[2], what)};
}

// The keys; times left out as CameraPath::fillTimes gives them.
std::vector<CameraKey> readKeys(const Json& keys, const Json& root) {
  if (!keys.is_array()) throw UsageError("keys must be an array of key objects");
  if (keys.empty()) throw UsageError("keys: a camera path needs at least one key");
  std::vector<CameraKey> out(keys.size());
  std::vector<bool> timed(keys.size(), false);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string where = "key " + std::to_string(i) + ": ";
    const Json& k = keys[i];
    if (!k.is_object()) throw UsageError(where + "must be an object, got " + k.dump());
    refuseUnknownMembers(k, {"time", "eye", "target", "up", "fov"}, where);
    if (!k.contains("eye") || !k.contains("target")) {
      throw UsageError(where + "needs an eye and a target");
    }
    out[i].eye = vec3(k["eye"], where + "eye");
    out[i].target = vec3(k["target"], where + "target");
    if (k.contains("up")) out[i].up = vec3(k["up"], where + "up");
    if (k.contains("fov")) out[i].fovYDegrees = number(k["fov"], where + "fov");
    if (k.contains("time")) {
      out[i].time = number(k["time"], where + "time");
      timed[i] = true;
    }
  }
  CameraPath::fillTimes(out, timed,
                        root.contains("duration") ? number(root["duration"], "duration") : 0.0);
  return out;
}

void readEase(CameraPath& path, const Json& ease) {
  if (path.speed != PathSpeed::Constant) {
    throw UsageError("ease applies to speed \"constant\" only (keys are reached at their times)");
  }
  if (ease.is_number()) {
    path.easeIn = path.easeOut = number(ease, "ease");
    return;
  }
  if (!ease.is_object()) {
    throw UsageError("ease must be a number or {\"in\": S, \"out\": S}, got " + ease.dump());
  }
  refuseUnknownMembers(ease, {"in", "out"}, "ease: ");
  if (ease.contains("in")) path.easeIn = number(ease["in"], "ease.in");
  if (ease.contains("out")) path.easeOut = number(ease["out"], "ease.out");
}

void readStyle(CameraPath& path, const Json& style, const std::string& source) {
  if (style.is_string()) {
    path.styleName = style.get<std::string>();
    if (path.styleName.empty()) throw UsageError("style must not be empty");
  } else if (style.is_object()) {
    path.styleJson = style.dump();
    styleFromJson(path.styleJson, source + ": style");  // refuses a bad style now
  } else {
    throw UsageError("style must be a style's name, a preset file or a style object");
  }
}

template <typename Enum>
Enum choice(const Json& value, const std::string& what,
            const std::vector<std::pair<const char*, Enum>>& names) {
  std::string list;
  for (const auto& [name, e] : names) {
    if (value.is_string() && value.get<std::string>() == name) return e;
    list += (list.empty() ? "" : ", ") + std::string(name);
  }
  throw UsageError(what + " must be one of " + list + ", got " + value.dump());
}

CameraPath readPath(const Json& root, const std::string& source) {
  if (!root.is_object()) throw UsageError("a camera path is a JSON object with \"keys\"");
  refuseUnknownMembers(
      root, {"version", "keys", "interpolation", "speed", "ease", "duration", "style"}, "");
  if (root.contains("version") && root["version"] != kPathVersion) {
    throw UsageError("version " + root["version"].dump() + " is not known (this reader reads " +
                     std::to_string(kPathVersion) + ")");
  }
  if (!root.contains("keys")) throw UsageError("no \"keys\": a camera path needs at least one key");
  CameraPath path;
  if (root.contains("duration") && !(number(root["duration"], "duration") > 0.0)) {
    throw UsageError("duration must be above 0 seconds");
  }
  path.keys = readKeys(root["keys"], root);
  if (root.contains("interpolation")) {
    path.interpolation = choice<PathInterpolation>(
        root["interpolation"], "interpolation",
        {{"centripetal", PathInterpolation::Centripetal}, {"linear", PathInterpolation::Linear}});
  }
  if (root.contains("speed")) {
    path.speed = choice<PathSpeed>(
        root["speed"], "speed", {{"keyed", PathSpeed::Keyed}, {"constant", PathSpeed::Constant}});
  }
  if (root.contains("ease")) readEase(path, root["ease"]);
  if (root.contains("style")) readStyle(path, root["style"], source);
  path.validate();
  return path;
}

}  // namespace

std::string CameraPath::toJson() const {
  // Members in the order of the doc, a key a line.
  using Ordered = nlohmann::ordered_json;
  const auto vec = [](const glm::dvec3& v) { return Ordered::array({v.x, v.y, v.z}); };
  std::ostringstream out;
  out << "{\n  \"version\": " << kPathVersion << ",\n  \"interpolation\": \""
      << toString(interpolation) << "\",\n  \"speed\": \"" << toString(speed) << "\",\n";
  if (speed == PathSpeed::Constant) {
    out << "  \"ease\": " << Ordered({{"in", easeIn}, {"out", easeOut}}).dump() << ",\n";
  }
  if (!styleName.empty()) out << "  \"style\": " << Json(styleName).dump() << ",\n";
  if (!styleJson.empty()) out << "  \"style\": " << Json::parse(styleJson).dump() << ",\n";
  out << "  \"keys\": [\n";
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const CameraKey& k = keys[i];
    const Ordered key = {{"time", k.time},
                         {"eye", vec(k.eye)},
                         {"target", vec(k.target)},
                         {"up", vec(k.up)},
                         {"fov", k.fovYDegrees}};
    out << "    " << key.dump() << (i + 1 < keys.size() ? ",\n" : "\n");
  }
  out << "  ]\n}\n";
  return out.str();
}

void CameraPath::fillTimes(std::vector<CameraKey>& keys, std::vector<bool> timed, double duration) {
  if (keys.empty()) return;
  timed.resize(keys.size(), false);
  if (!timed[0]) {
    keys[0].time = 0.0;
    timed[0] = true;
  }
  if (!timed.back() && keys.size() > 1 && duration > 0.0) {
    keys.back().time = keys.front().time + duration;
    timed.back() = true;
  }
  for (std::size_t i = 1; i < keys.size(); ++i) {
    if (timed[i]) continue;
    std::size_t next = i;
    while (next < keys.size() && !timed[next]) ++next;
    const std::size_t before = i - 1;
    const double step = next < keys.size() ? (keys[next].time - keys[before].time) /
                                                 static_cast<double>(next - before)
                                           : 1.0;
    for (std::size_t j = i; j < next; ++j) {
      keys[j].time = keys[before].time + step * static_cast<double>(j - before);
    }
    i = next;
  }
}

CameraPath CameraPath::fromJson(const std::string& text, const std::string& source) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::exception& e) {
    throw Error(source + ": not JSON (" + e.what() + ")");
  }
  try {
    return readPath(root, source);
  } catch (const UsageError& e) {
    throw Error(source + ": " + e.what());
  }
}

CameraPath CameraPath::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the camera path file");
  std::ostringstream text;
  text << in.rdbuf();
  return fromJson(text.str(), path);
}

void CameraPath::save(const std::string& path) const {
  const std::string text = toJson();
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.flush();
  if (!out) throw Error(path + ": cannot write the camera path file");
}

}  // namespace pbpr
