// pbpr.Style: a style preset (pbpr/style.h) with item access to its keys,
// and the overrides render() takes, both through the library's own parsing
// (toJson to read, applyOverrides to write: the rules of --set).

#include <pbpr/error.h>
#include <pbpr/palette.h>

#include <algorithm>
#include <sstream>

#include <pybind11/stl.h>

#include "arguments.h"
#include "bindings.h"

namespace pbpr::python {
namespace {

// A Python value as --set's VALUE: strings as written, the rest as JSON
// (numpy scalars and arrays through tolist()).
std::string valueText(const std::string& key, const py::handle& value) {
  if (py::isinstance<py::str>(value)) return stringArg(value, ("style key '" + key + "'").c_str());
  py::object plain = py::reinterpret_borrow<py::object>(value);
  if (py::hasattr(plain, "tolist")) plain = plain.attr("tolist")();
  const py::object dumps = py::module_::import("json").attr("dumps");
  try {
    return dumps(plain).cast<std::string>();
  } catch (const py::error_already_set&) {
    raise(PyExc_TypeError, "style key '" + key +
                               "': expected a str, a number, a bool or a list, got " +
                               typeName(value));
  }
}

// The style as Python objects (a dict of dicts), from the library's JSON.
py::object styleTree(const Style& style) {
  return py::module_::import("json").attr("loads")(toJson(style));
}

// The dotted keys of every leaf, in the JSON's order.
void leafKeys(const py::handle& node, const std::string& prefix, py::list& out) {
  for (const auto item : node.cast<py::dict>()) {
    const std::string key = prefix + item.first.cast<std::string>();
    if (py::isinstance<py::dict>(item.second)) {
      leafKeys(item.second, key + ".", out);
    } else {
      out.append(key);
    }
  }
}

// The value at a dotted key ("painterly.post.saturation"); a group gives
// its dict. Null when there is no such key.
py::object lookup(const Style& style, const std::string& key) {
  py::object node = styleTree(style);
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? dot : dot - start);
    if (!py::isinstance<py::dict>(node) || !node.cast<py::dict>().contains(part)) return {};
    node = node[py::str(part)];
    if (dot == std::string::npos) return node;
    start = dot + 1;
  }
}

py::object getItem(const Style& style, const py::object& keyObject) {
  const std::string key = stringArg(keyObject, "key");
  py::object value = lookup(style, key);
  if (!value) {
    // KeyError's text is its argument's repr: say it in the argument.
    throw py::key_error("unknown style key '" + key + "' (Style.keys() lists them)");
  }
  return value;
}

void setItem(Style& style, const py::object& key, const py::handle& value) {
  const std::string k = stringArg(key, "key");
  applyOverrides(style, {k + "=" + valueText(k, value)});
}

std::string styleRepr(const Style& style) {
  std::ostringstream s;
  s << "<pbpr.Style " << style.name << ": painterly.layers " << style.painterly.layers
    << ", painterly.stroke_size " << style.painterly.strokeSize << ">";
  return s.str();
}

}  // namespace

std::vector<std::string> overrideStrings(const py::object& overrides, const py::kwargs& kwargs) {
  std::vector<std::string> out;
  std::vector<std::string> keys;
  const auto add = [&](const std::string& key, const py::handle& value) {
    if (std::find(keys.begin(), keys.end(), key) != keys.end())
      throw py::value_error("style key '" + key + "' given twice");
    keys.push_back(key);
    out.push_back(key + "=" + valueText(key, value));
  };
  if (!overrides.is_none()) {
    if (!py::isinstance<py::dict>(overrides)) {
      raise(PyExc_TypeError,
            "overrides: expected a dict of style keys, e.g. {\"painterly.layers\": 3}, or None, "
            "got " +
                typeName(overrides));
    }
    for (const auto item : overrides.cast<py::dict>()) {
      add(stringArg(item.first, "overrides: a key"), item.second);
    }
  }
  for (const auto item : kwargs) {
    std::string key = stringArg(item.first, "a keyword");
    for (std::size_t at = key.find("__"); at != std::string::npos; at = key.find("__", at + 1))
      key.replace(at, 2, ".");
    add(key, item.second);
  }
  return out;
}

void applyStyleKeywords(Style& style, const py::object& overrides, const py::kwargs& kwargs) {
  py::kwargs rest;
  Style changed = style;
  for (const auto item : kwargs) {
    if (stringArg(item.first, "a keyword") != "palette_from") {
      rest[item.first] = item.second;
      continue;
    }
    changed.painterly.palette.image = pathArg(item.second, "palette_from");
    if (!changed.painterly.palette.active())
      changed.painterly.palette.strength = kPaletteFromStrength;
  }
  applyOverrides(changed, overrideStrings(overrides, rest));
  resolvePalette(changed.painterly.palette);
  style = changed;
}

Style styleFrom(const py::object& style) {
  if (py::isinstance<Style>(style)) return style.cast<Style>();
  const bool named = PyUnicode_Check(style.ptr()) || PyBytes_Check(style.ptr()) ||
                     py::hasattr(style, "__fspath__");
  if (!named) {
    raise(
        PyExc_TypeError,
        "style: expected a style name, a JSON file's path or a pbpr.Style, got " + typeName(style));
  }
  return loadStyle(pathArg(style, "style"));
}

void bindStyle(py::module_& m) {
  py::class_<Style>(m, "Style", R"doc(
A style: every setting of pass one (eibpr.*) and pass two (painterly.*), as
the JSON presets hold them (docs/styles.md). Keys are dotted paths:
style["painterly.layers"], style["painterly.post.saturation"] = 1.2 (set
with --set's rules and checks: a bad key or value raises ValueError).

Style(name_or_path="default") or Style.load(name_or_path): a built-in style
(Style.builtin_names()) or a JSON file.)doc")
      .def(py::init([](const py::object& nameOrPath) { return styleFrom(nameOrPath); }),
           py::arg("name_or_path") = "default")
      .def_static(
          "load", [](const py::object& nameOrPath) { return styleFrom(nameOrPath); },
          py::arg("name_or_path"), "A built-in style by name, or a JSON preset file")
      .def_static("builtin_names", &builtinStyleNames, "The names of the built-in styles")
      .def("__getitem__", &getItem, py::arg("key"))
      .def("__setitem__", &setItem, py::arg("key"), py::arg("value"))
      .def("__contains__",
           [](const Style& s, const py::object& key) {
             return static_cast<bool>(lookup(s, stringArg(key, "key")));
           })
      .def(
          "keys",
          [](const Style& s) {
            py::list out;
            leafKeys(styleTree(s), "", out);
            return out;
          },
          "Every key, dotted, in the preset's order")
      .def(
          "to_json", [](const Style& s) { return textOf(toJson(s)); },
          "The style as JSON text (a preset)")
      .def("copy", [](const Style& s) { return Style(s); })
      .def_property_readonly("name", [](const Style& s) { return textOf(s.name); })
      .def("__repr__", [](const Style& s) { return textOf(styleRepr(s)); });
}

}  // namespace pbpr::python
