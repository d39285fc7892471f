// The XML section: the root's facts and one data3D child a scan, in the
// element names and types of ASTM E2807 (the layout libE57Format's files
// have, e.g. ../shared/data/e57/ColouredCubeFloat.e57).
#include <cstdio>
#include <sstream>

#include "e57_sections.h"

namespace pbpr::test::e57_detail {
namespace {

std::string number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

class XmlText {
 public:
  void open(const std::string& name, const std::string& attributes) {
    line("<" + name + " " + attributes + ">");
    depth_ += 1;
  }
  void close(const std::string& name) {
    depth_ -= 1;
    line("</" + name + ">");
  }
  void text(const std::string& name, const std::string& value) {
    line("<" + name + " type=\"String\"><![CDATA[" + value + "]]></" + name + ">");
  }
  void floating(const std::string& name, double v) {
    line("<" + name + " type=\"Float\">" + number(v) + "</" + name + ">");
  }
  void integer(const std::string& name, long long v) {
    line("<" + name + " type=\"Integer\">" + std::to_string(v) + "</" + name + ">");
  }
  void limit(const std::string& name, double v, bool asInteger) {
    if (asInteger) {
      integer(name, static_cast<long long>(v));
    } else {
      floating(name, v);
    }
  }
  void line(const std::string& s) { out_ << std::string(2 * depth_, ' ') << s << '\n'; }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
  int depth_ = 0;
};

std::string fieldElement(const E57Field& f) {
  std::string type;
  std::string attributes;
  switch (f.kind) {
    case E57FieldKind::FloatDouble:
    case E57FieldKind::FloatSingle:
      type = "Float";
      if (f.kind == E57FieldKind::FloatSingle) attributes += " precision=\"single\"";
      if (f.floatMinimum) attributes += " minimum=\"" + number(*f.floatMinimum) + "\"";
      if (f.floatMaximum) attributes += " maximum=\"" + number(*f.floatMaximum) + "\"";
      break;
    case E57FieldKind::Integer:
    case E57FieldKind::ScaledInteger:
      type = f.kind == E57FieldKind::Integer ? "Integer" : "ScaledInteger";
      attributes += " minimum=\"" + std::to_string(f.minimum) + "\" maximum=\"" +
                    std::to_string(f.maximum) + "\"";
      if (f.kind == E57FieldKind::ScaledInteger) {
        attributes += " scale=\"" + number(f.scale) + "\" offset=\"" + number(f.offset) + "\"";
      }
      break;
  }
  if (!f.typeOverride.empty()) type = f.typeOverride;
  return "<" + f.name + " type=\"" + type + "\"" + attributes + "/>";
}

void pose(XmlText& x, const E57Scan& s) {
  if (!s.rotation && !s.translation) return;
  const glm::dquat q = s.rotation.value_or(glm::dquat(1.0, 0.0, 0.0, 0.0));
  const glm::dvec3 t = s.translation.value_or(glm::dvec3(0.0));
  x.open("pose", "type=\"Structure\"");
  x.open("rotation", "type=\"Structure\"");
  x.floating("w", q.w);
  x.floating("x", q.x);
  x.floating("y", q.y);
  x.floating("z", q.z);
  x.close("rotation");
  x.open("translation", "type=\"Structure\"");
  x.floating("x", t.x);
  x.floating("y", t.y);
  x.floating("z", t.z);
  x.close("translation");
  x.close("pose");
}

void bounds(XmlText& x, const E57Scan& s, const ScanSummary& m) {
  if (s.writeBounds && !m.x.empty()) {
    x.open("cartesianBounds", "type=\"Structure\"");
    x.floating("xMinimum", m.x.minimum);
    x.floating("xMaximum", m.x.maximum);
    x.floating("yMinimum", m.y.minimum);
    x.floating("yMaximum", m.y.maximum);
    x.floating("zMinimum", m.z.minimum);
    x.floating("zMaximum", m.z.maximum);
    x.close("cartesianBounds");
  }
  if (s.writeBounds && !m.range.empty()) {
    x.open("sphericalBounds", "type=\"Structure\"");
    x.floating("rangeMinimum", m.range.minimum);
    x.floating("rangeMaximum", m.range.maximum);
    x.floating("elevationMinimum", m.elevation.minimum);
    x.floating("elevationMaximum", m.elevation.maximum);
    x.floating("azimuthStart", m.azimuth.minimum);
    x.floating("azimuthEnd", m.azimuth.maximum);
    x.close("sphericalBounds");
  }
  if (s.writeIndexBounds && (!m.row.empty() || !m.column.empty() || !m.returns.empty())) {
    x.open("indexBounds", "type=\"Structure\"");
    const auto pair = [&](const char* lo, const char* hi, const Range& r) {
      if (r.empty()) return;
      x.integer(lo, static_cast<long long>(r.minimum));
      x.integer(hi, static_cast<long long>(r.maximum));
    };
    pair("rowMinimum", "rowMaximum", m.row);
    pair("columnMinimum", "columnMaximum", m.column);
    pair("returnMinimum", "returnMaximum", m.returns);
    x.close("indexBounds");
  }
}

void limits(XmlText& x, const E57Scan& s) {
  if (s.intensityLimits) {
    const E57Limits& l = *s.intensityLimits;
    x.open("intensityLimits", "type=\"Structure\"");
    x.limit("intensityMinimum", l.minimum, l.integer);
    x.limit("intensityMaximum", l.maximum, l.integer);
    x.close("intensityLimits");
  }
  if (s.colorLimits) {
    const E57Limits& l = *s.colorLimits;
    x.open("colorLimits", "type=\"Structure\"");
    for (const char* c : {"Red", "Green", "Blue"}) {
      x.limit(std::string("color") + c + "Minimum", l.minimum, l.integer);
      x.limit(std::string("color") + c + "Maximum", l.maximum, l.integer);
    }
    x.close("colorLimits");
  }
}

void scanElement(XmlText& x, const E57Scan& s, std::size_t index, const ScanSummary& m) {
  x.open("vectorChild", "type=\"Structure\"");
  x.text("guid", s.guid.empty() ? "{pbpr-test-scan-" + std::to_string(index) + "}" : s.guid);
  if (!s.name.empty()) x.text("name", s.name);
  if (!s.description.empty()) x.text("description", s.description);
  if (!s.sensorVendor.empty()) x.text("sensorVendor", s.sensorVendor);
  if (!s.sensorModel.empty()) x.text("sensorModel", s.sensorModel);
  if (!s.sensorSerialNumber.empty()) x.text("sensorSerialNumber", s.sensorSerialNumber);
  pose(x, s);
  bounds(x, s, m);
  limits(x, s);
  const std::uint64_t count = s.recordCountOverride.value_or(m.recordCount);
  x.open("points", "type=\"CompressedVector\" fileOffset=\"" + std::to_string(m.fileOffset) +
                       "\" recordCount=\"" + std::to_string(count) + "\"");
  x.open("prototype", "type=\"Structure\"");
  for (const E57Field& f : s.fields) x.line(fieldElement(f));
  x.close("prototype");
  x.open("codecs", "type=\"Vector\" allowHeterogeneousChildren=\"1\"");
  x.close("codecs");
  x.close("points");
  x.close("vectorChild");
}

}  // namespace

std::string xmlDocument(const E57Spec& spec, const std::vector<const E57Scan*>& scans,
                        const std::vector<ScanSummary>& summaries) {
  XmlText x;
  x.line("<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
  x.open("e57Root", "type=\"Structure\" xmlns=\"http://www.astm.org/COMMIT/E57/2010-e57-v1.0\"");
  x.text("formatName", "ASTM E57 3D Imaging Data File");
  x.text("guid", spec.guid);
  x.integer("versionMajor", 1);
  x.integer("versionMinor", 0);
  x.text("e57LibraryVersion", spec.libraryVersion);
  x.open("creationDateTime", "type=\"Structure\"");
  x.floating("dateTimeValue", 1.0e9);  // fixed, so that a spec always gives the same bytes
  x.integer("isAtomicClockReferenced", 0);
  x.close("creationDateTime");
  x.open("data3D", "type=\"Vector\" allowHeterogeneousChildren=\"1\"");
  for (std::size_t i = 0; i < scans.size(); ++i) scanElement(x, *scans[i], i, summaries[i]);
  x.close("data3D");
  x.open("images2D", "type=\"Vector\" allowHeterogeneousChildren=\"1\"");
  x.close("images2D");
  x.close("e57Root");
  return x.str();
}

}  // namespace pbpr::test::e57_detail
