#pragma once
// The table of style fields (style_fields.cpp): every key of the JSON format
// with its dotted path, its kind and the settings group whose validate()
// covers it, and how to read and write it. Writing (toJson), reading
// (styleFromJson) and `key=value` overrides all go through it (style.cpp).

#include <pbpr/style.h>

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pbpr::style_detail {

// Ordered: a written style keeps the table's order (name, size, camera,
// eibpr, painterly, post), so it reads top to bottom like the pipeline.
using Json = nlohmann::ordered_json;

/// A value that does not fit its field; the caller adds the source and key.
struct BadValue {
  std::string message;
};

enum class Kind { Number, Integer, Unsigned, Bool, String, Enum, Vec2, Vec3 };
enum class Group { None, Eibpr, Painterly, Camera };

struct Field {
  std::string path;  // dotted key path
  Kind kind;
  Group group;
  std::function<bool(const Style&)> present;  // written by toJson?
  std::function<Json(const Style&)> get;
  std::function<void(Style&, const Json&)> set;  // throws BadValue
};

/// Every field, in the order toJson writes them.
const std::vector<Field>& fields();
/// The field at `path`, or null.
const Field* findField(const std::string& path);
/// Whether `path` is a group (a JSON object of the format): camera, eibpr,
/// painterly, painterly.post.
bool isGroup(const std::string& path);
/// The keys directly under `group` ("" for the top level), for messages.
std::string keysUnder(const std::string& group);
/// The JSON value, shortened to about 60 characters, for messages.
std::string shortDump(const Json& j);

}  // namespace pbpr::style_detail
