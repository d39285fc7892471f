// Styles as JSON (docs/styles.md): reading (styleFromJson, loadStyle),
// writing (toJson) and `key=value` overrides, all through one table of
// fields (style_fields.h), so a key cannot be written under one name and
// read under another. The built-in styles are JSON files too, in
// assets/styles/, embedded at build time (assets.h).
//
// Range errors name the key: fields are set one at a time and the group is
// validated after each, so the first failure belongs to the field just set
// (the defaults are valid and no range depends on another field).

#include <pbpr/error.h>
#include <pbpr/style.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "assets.h"
#include "painterly/style_fields.h"

namespace pbpr {

namespace {

using namespace style_detail;

// "source: key: message", without repeating the key when the message (a
// validate() message) starts with it already.
std::string located(const std::string& where, const std::string& path, const std::string& message) {
  std::string out = where.empty() ? "" : where + ": ";
  if (path.empty() || message.compare(0, path.size(), path) == 0) return out + message;
  return out + path + ": " + message;
}

// The limits of a style (docs/styles.md): far above any real one (the
// built-in styles are under 2 KB, 3 levels deep, 20 keys an object), and
// below what hurts: 100,000 nested arrays overflow the stack of the code
// that walks the parsed value, and an ordered object's keys are found one
// by one (300,000 keys take minutes).
constexpr std::size_t kMaxStyleBytes = std::size_t(1) << 20;
constexpr int kMaxStyleDepth = 16;
constexpr std::size_t kMaxStyleKeys = 1000;

// JSON with the limits above, comments allowed (presets may explain
// themselves). Throws E naming `source`; a Json::exception for bad syntax
// (parse_error) or a number beyond double's range (out_of_range 406).
template <typename E>
Json parseStyleJson(const std::string& text, const std::string& source) {
  if (text.size() > kMaxStyleBytes) {
    throw E(source + ": " + std::to_string(text.size()) +
            " bytes; a style is at most 1 MiB (is this a style file?)");
  }
  std::vector<std::size_t> keys;  // per open object
  const auto limit = [&](int depth, Json::parse_event_t event, Json&) {
    if (depth > kMaxStyleDepth)
      throw E(source + ": nested more than " + std::to_string(kMaxStyleDepth) +
              " levels deep; a style is at most that");
    if (event == Json::parse_event_t::object_start) keys.push_back(0);
    if (event == Json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
    if (event == Json::parse_event_t::key && !keys.empty() && ++keys.back() > kMaxStyleKeys)
      throw E(source + ": an object with more than " + std::to_string(kMaxStyleKeys) +
              " keys; a style has at most that many");
    return true;
  };
  return Json::parse(text, limit, /*allow_exceptions=*/true, /*ignore_comments=*/true);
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
// assets/styles/NAME.json, embedded; builtinStyleNames() lists them in the
// order of libpbpr/CMakeLists.txt.

constexpr std::string_view kStylesDir = "styles/";
constexpr std::string_view kStyleExtension = ".json";

std::string builtinStyleList() {
  std::string list;
  for (const std::string& name : builtinStyleNames()) list += (list.empty() ? "" : ", ") + name;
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
  for (const std::string_view file : assets::names()) {
    if (file.size() <= kStylesDir.size() + kStyleExtension.size() ||
        file.substr(0, kStylesDir.size()) != kStylesDir ||
        file.substr(file.size() - kStyleExtension.size()) != kStyleExtension) {
      continue;
    }
    const std::string_view name =
        file.substr(kStylesDir.size(), file.size() - kStylesDir.size() - kStyleExtension.size());
    if (name.find('/') == std::string_view::npos) names.emplace_back(name);
  }
  return names;
}

Style loadStyle(const std::string& nameOrPath) {
  const std::vector<std::string> builtins = builtinStyleNames();
  if (std::find(builtins.begin(), builtins.end(), nameOrPath) != builtins.end()) {
    // A preset's errors name it by its path in the source tree.
    const std::string file = std::string(kStylesDir) + nameOrPath + std::string(kStyleExtension);
    return styleFromJson(std::string(assets::find(file)), "assets/" + file);
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(nameOrPath, ec)) {
    throw UsageError("unknown style '" + nameOrPath + "': neither a built-in style (" +
                     builtinStyleList() + ") nor a file");
  }
  std::ifstream in(nameOrPath, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw Error(nameOrPath + ": cannot read the style file");
  return styleFromJson(text.str(), nameOrPath);
}

void applyOverrides(Style& style, const std::vector<std::string>& overrides) {
  if (overrides.empty()) return;  // nothing of --set's to check
  Style s = style;                // all or nothing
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
    // Text that is not UTF-8 can be no JSON string: the messages and toJson
    // below would throw nlohmann's type_error on it, so it is refused here.
    try {
      (void)Json(text).dump();
    } catch (const Json::type_error&) {
      throw UsageError("--set " + key + ": the value is not valid UTF-8 text");
    }
    // The value as JSON when it is JSON (numbers, true/false, [1,0,0],
    // {...}), else the plain text: painterly.brush=dry. A string field takes
    // the text as written (name=2024 is the name "2024").
    Json value;
    bool isJson = true;
    try {
      value = parseStyleJson<UsageError>(text, "--set " + key);
    } catch (const Json::exception&) {  // bad syntax, or 1e400 (out_of_range)
      isJson = false;
    }
    if (f && (f->kind == Kind::String || f->kind == Kind::Enum)) {
      if (!isJson || !value.is_string()) value = Json(text);
    } else if (!isJson) {
      value = Json(text);
      if (f && (f->kind == Kind::Vec2 || f->kind == Kind::Vec3)) {  // also x,y,z without brackets
        try {
          // Through the limits too: "1,[[[...]]]" is no JSON, but bracketed it
          // can be 100,000 levels that an error message's dump() would recurse
          // into until the stack overflows.
          value = parseStyleJson<UsageError>("[" + text + "]", "--set " + key);
        } catch (const Json::exception&) {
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
    root = parseStyleJson<Error>(text, source);
  } catch (const Json::exception& e) {
    // Every Json::exception, not only parse_error: 1e400 is out_of_range,
    // and the message must name the file either way.
    throw Error(source + ": not valid JSON: " + e.what());
  }
  Style s;
  readObject<Error>(s, root, "", source);
  validateAll<Error>(s, source);
  return s;
}

}  // namespace pbpr
