// The XML section of an E57 file parsed with pugixml into the root's facts
// and its data3D scans (e57_sections.h). Element names are matched without
// their namespace prefix; an element that is absent takes the standard's
// default (0 for numbers, empty for strings).
#include <pbpr/error.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <pugixml.hpp>

#include "io/formats/e57/e57_sections.h"

namespace pbpr::io::e57 {
namespace {

const char* localName(const char* name) {
  const char* colon = std::strrchr(name, ':');
  return colon ? colon + 1 : name;
}

pugi::xml_node child(pugi::xml_node parent, const char* name) {
  for (pugi::xml_node c = parent.first_child(); c; c = c.next_sibling())
    if (c.type() == pugi::node_element && std::strcmp(localName(c.name()), name) == 0) return c;
  return {};
}

// Where in the XML a value comes from, for the messages.
struct Where {
  const std::string& path;
  std::string context;  // e.g. `scan 0 ("bunny")`
  std::string say(const std::string& element) const {
    return path + ": " + (context.empty() ? "" : context + ": ") + element;
  }
};

std::string trimmed(const char* text) {
  std::string s(text);
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
}

std::int64_t parseInteger(const Where& where, const std::string& element, const char* text,
                          std::int64_t empty) {
  const std::string s = trimmed(text);
  if (s.empty()) return empty;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno != 0 || *end != '\0')
    throw Error(where.say(element) + ": '" + s + "' is not a 64-bit integer");
  return v;
}

double parseFloat(const Where& where, const std::string& element, const char* text) {
  const std::string s = trimmed(text);
  if (s.empty()) return 0.0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (*end != '\0') throw Error(where.say(element) + ": '" + s + "' is not a number");
  return v;
}

std::uint64_t parseCount(const Where& where, const std::string& element, const char* text) {
  const std::int64_t v = parseInteger(where, element, text, -1);
  if (v < 0) throw Error(where.say(element) + ": '" + trimmed(text) + "' is not a count");
  return static_cast<std::uint64_t>(v);
}

// The value of an Integer, ScaledInteger or Float element.
double numberOf(const Where& where, pugi::xml_node node, const std::string& element) {
  const char* type = node.attribute("type").value();
  if (std::strcmp(type, "Float") == 0) return parseFloat(where, element, node.child_value());
  const double raw = static_cast<double>(parseInteger(where, element, node.child_value(), 0));
  if (std::strcmp(type, "Integer") == 0) return raw;
  if (std::strcmp(type, "ScaledInteger") == 0) {
    const pugi::xml_attribute scale = node.attribute("scale");
    const pugi::xml_attribute offset = node.attribute("offset");
    return raw * (scale ? parseFloat(where, element + "'s scale", scale.value()) : 1.0) +
           (offset ? parseFloat(where, element + "'s offset", offset.value()) : 0.0);
  }
  throw Error(where.say(element) + " has type '" + type + "', not a number");
}

// Reads `name` under `parent` into `out` when present; says whether it was.
bool readNumber(const Where& where, pugi::xml_node parent, const char* name,
                const std::string& prefix, double& out) {
  const pugi::xml_node node = child(parent, name);
  if (!node) return false;
  out = numberOf(where, node, prefix + name);
  return true;
}

std::string stringOf(pugi::xml_node parent, const char* name) {
  return child(parent, name).child_value();
}

Limits readLimits(const Where& where, pugi::xml_node parent, const std::string& minName,
                  const std::string& maxName) {
  Limits limits;
  if (!parent) return limits;
  const bool hasMin = readNumber(where, parent, minName.c_str(), "", limits.minimum);
  const bool hasMax = readNumber(where, parent, maxName.c_str(), "", limits.maximum);
  limits.present = hasMin || hasMax;
  return limits;
}

std::int64_t integerAttribute(const Where& where, pugi::xml_node node, const char* name,
                              const std::string& element, std::int64_t absent) {
  const pugi::xml_attribute a = node.attribute(name);
  if (!a) return absent;
  return parseInteger(where, element + "'s " + name, a.value(), absent);
}

Field readField(const Where& where, pugi::xml_node node) {
  Field f;
  f.name = node.name();  // an extension field keeps its prefix (nor:normalX)
  const std::string element = "prototype field '" + f.name + "'";
  const std::string type = node.attribute("type").value();
  if (type == "Float") {
    const std::string precision = node.attribute("precision").value();
    if (precision != "" && precision != "double" && precision != "single")
      throw Error(where.say(element) + " has precision '" + precision +
                  "', neither single nor double");
    f.doublePrecision = precision != "single";
    return f;
  }
  if (type != "Integer" && type != "ScaledInteger")
    throw Error(where.say(element) + " has type '" + type +
                "': a prototype field is read as Float, ScaledInteger or Integer only");
  f.type = type == "Integer" ? FieldType::Integer : FieldType::ScaledInteger;
  f.minimum =
      integerAttribute(where, node, "minimum", element, std::numeric_limits<std::int64_t>::min());
  f.maximum =
      integerAttribute(where, node, "maximum", element, std::numeric_limits<std::int64_t>::max());
  if (f.minimum > f.maximum)
    throw Error(where.say(element) + " has minimum " + std::to_string(f.minimum) +
                " above its maximum " + std::to_string(f.maximum));
  if (f.type == FieldType::ScaledInteger) {
    const pugi::xml_attribute scale = node.attribute("scale");
    const pugi::xml_attribute offset = node.attribute("offset");
    if (scale) f.scale = parseFloat(where, element + "'s scale", scale.value());
    if (offset) f.offset = parseFloat(where, element + "'s offset", offset.value());
    if (!std::isfinite(f.scale) || !std::isfinite(f.offset))
      throw Error(where.say(element) + " has a scale or offset that is not finite");
  }
  return f;
}

void readPose(const Where& where, pugi::xml_node pose, Scan& scan) {
  scan.hasPose = static_cast<bool>(pose);
  if (!pose) return;
  if (const pugi::xml_node r = child(pose, "rotation")) {
    readNumber(where, r, "w", "pose rotation ", scan.rotation.w);
    readNumber(where, r, "x", "pose rotation ", scan.rotation.x);
    readNumber(where, r, "y", "pose rotation ", scan.rotation.y);
    readNumber(where, r, "z", "pose rotation ", scan.rotation.z);
  }
  if (const pugi::xml_node t = child(pose, "translation")) {
    readNumber(where, t, "x", "pose translation ", scan.translation.x);
    readNumber(where, t, "y", "pose translation ", scan.translation.y);
    readNumber(where, t, "z", "pose translation ", scan.translation.z);
  }
}

void readBounds(const Where& where, pugi::xml_node b, Scan& scan) {
  scan.hasCartesianBounds = static_cast<bool>(b);
  if (!b) return;
  readNumber(where, b, "xMinimum", "cartesianBounds ", scan.boundsMin.x);
  readNumber(where, b, "xMaximum", "cartesianBounds ", scan.boundsMax.x);
  readNumber(where, b, "yMinimum", "cartesianBounds ", scan.boundsMin.y);
  readNumber(where, b, "yMaximum", "cartesianBounds ", scan.boundsMax.y);
  readNumber(where, b, "zMinimum", "cartesianBounds ", scan.boundsMin.z);
  readNumber(where, b, "zMaximum", "cartesianBounds ", scan.boundsMax.z);
}

// indexBounds' rowMaximum / columnMaximum + 1, or 0 when absent.
std::int64_t gridExtent(const Where& where, pugi::xml_node bounds, const char* name) {
  double maximum = 0.0;
  if (!bounds || !readNumber(where, bounds, name, "indexBounds ", maximum)) return 0;
  if (!(maximum >= 0.0 && maximum < 2147483647.0))
    throw Error(where.say(std::string("indexBounds ") + name) + " is " + std::to_string(maximum) +
                ", not an index of a scanner's grid");
  return static_cast<std::int64_t>(maximum) + 1;
}

void readPoints(const Where& where, pugi::xml_node points, Scan& scan) {
  if (!points || std::strcmp(points.attribute("type").value(), "CompressedVector") != 0)
    throw Error(where.say("points") + " is missing or not a CompressedVector");
  scan.fileOffset = parseCount(where, "points' fileOffset", points.attribute("fileOffset").value());
  scan.recordCount =
      parseCount(where, "points' recordCount", points.attribute("recordCount").value());
  const pugi::xml_node prototype = child(points, "prototype");
  if (!prototype) throw Error(where.say("points") + " has no prototype");
  for (pugi::xml_node f = prototype.first_child(); f; f = f.next_sibling())
    if (f.type() == pugi::node_element) scan.prototype.push_back(readField(where, f));
}

Scan readScan(const std::string& path, pugi::xml_node node, std::size_t index) {
  Scan scan;
  scan.guid = stringOf(node, "guid");
  scan.name = stringOf(node, "name");
  const Where where{path, scanLabel(scan, index)};
  scan.description = stringOf(node, "description");
  scan.sensorVendor = stringOf(node, "sensorVendor");
  scan.sensorModel = stringOf(node, "sensorModel");
  scan.sensorSerialNumber = stringOf(node, "sensorSerialNumber");
  readPose(where, child(node, "pose"), scan);
  readBounds(where, child(node, "cartesianBounds"), scan);
  scan.intensityLimits =
      readLimits(where, child(node, "intensityLimits"), "intensityMinimum", "intensityMaximum");
  const pugi::xml_node spherical = child(node, "sphericalBounds");
  scan.hasSphericalBounds = static_cast<bool>(spherical);
  scan.rangeLimits = readLimits(where, spherical, "rangeMinimum", "rangeMaximum");
  scan.elevationLimits = readLimits(where, spherical, "elevationMinimum", "elevationMaximum");
  scan.azimuthLimits = readLimits(where, spherical, "azimuthStart", "azimuthEnd");
  const pugi::xml_node colors = child(node, "colorLimits");
  scan.colorRedLimits = readLimits(where, colors, "colorRedMinimum", "colorRedMaximum");
  scan.colorGreenLimits = readLimits(where, colors, "colorGreenMinimum", "colorGreenMaximum");
  scan.colorBlueLimits = readLimits(where, colors, "colorBlueMinimum", "colorBlueMaximum");
  const pugi::xml_node indexBounds = child(node, "indexBounds");
  scan.gridRows = gridExtent(where, indexBounds, "rowMaximum");
  scan.gridColumns = gridExtent(where, indexBounds, "columnMaximum");
  readPoints(where, child(node, "points"), scan);
  return scan;
}

}  // namespace

std::string scanLabel(const Scan& scan, std::size_t index) {
  std::string label = "scan " + std::to_string(index);
  if (!scan.name.empty()) label += " (\"" + scan.name + "\")";
  return label;
}

XmlFacts parseXmlSection(const std::string& path, std::string& text) {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed =
      doc.load_buffer_inplace(text.data(), text.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!parsed)
    throw Error(path + ": the XML section does not parse: " + parsed.description() + " at byte " +
                std::to_string(parsed.offset) + " of the section");
  const pugi::xml_node root = child(doc, "e57Root");
  if (!root) throw Error(path + ": the XML section has no e57Root element");
  XmlFacts facts;
  facts.guid = stringOf(root, "guid");
  facts.formatName = stringOf(root, "formatName");
  facts.libraryVersion = stringOf(root, "e57LibraryVersion");
  facts.creationDateTime =
      trimmed(child(child(root, "creationDateTime"), "dateTimeValue").child_value());
  std::size_t index = 0;
  for (pugi::xml_node s = child(root, "data3D").first_child(); s; s = s.next_sibling())
    if (s.type() == pugi::node_element) facts.scans.push_back(readScan(path, s, index++));
  return facts;
}

}  // namespace pbpr::io::e57
