// E57 scans into points. e57::File (e57_file.h) checks the pages, parses
// the XML and decodes each scan's compressed vector into runs of records,
// one array of values per prototype field; this file decides what the
// fields mean:
//
//   cartesianX/Y/Z, else sphericalRange/Azimuth/Elevation (radians:
//     x = r cos(elevation) cos(azimuth), y = r cos(elevation) sin(azimuth),
//     z = r sin(elevation)), then the scan's pose: world = R p + t, R the
//     unit quaternion's rotation;
//   cartesianInvalidState / sphericalInvalidState: only 0 (valid) is a
//     point; 1 (a direction without a range) and 2 (nothing) are left out;
//   intensity, mapped onto 0..1 by intensityLimits (else the field's own
//     range; a Float without limits is kept as written); isIntensityInvalid
//     makes it NaN, which the loader counts as no intensity;
//   colorRed/Green/Blue, mapped onto 0..255 by colorLimits (else the
//     field's range; a Float without limits is taken as 0..1);
//     isColorInvalid makes it black;
//   returnIndex (0 the first return) as the return number (1 the first);
//   rowIndex and columnIndex as the scan's grid cell, the grid's size from
//     indexBounds (or the largest index read);
//   nor:normalX/Y/Z (the normals extension), turned by the pose's rotation.
//
// Other fields (timeStamp, returnCount, ...) are read past.
#include "io/formats/e57/e57_reader.h"

#include <pbpr/error.h>
#include <pbpr/world_points.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include "io/formats/e57/e57_file.h"
#include "io/point_sink.h"
#include "sys/memory.h"

namespace pbpr::io {
namespace {

// v -> (v - minimum) * scale: a value between two limits onto 0..1.
struct UnitMap {
  double minimum = 0.0;
  double scale = 1.0;
  double operator()(double v) const { return (v - minimum) * scale; }
};

// The range a field's values span: an integer's minimum to maximum (a
// ScaledInteger's scaled); false for a Float, which states none.
bool fieldRange(const e57::Field& f, double& lo, double& hi) {
  if (f.type == e57::FieldType::Float) return false;
  const bool scaled = f.type == e57::FieldType::ScaledInteger;
  const double a =
      static_cast<double>(f.minimum) * (scaled ? f.scale : 1.0) + (scaled ? f.offset : 0.0);
  const double b =
      static_cast<double>(f.maximum) * (scaled ? f.scale : 1.0) + (scaled ? f.offset : 0.0);
  lo = std::min(a, b);
  hi = std::max(a, b);
  return true;
}

// The map of a field onto 0..1: the XML's limits, else the field's own
// range, else (a Float without limits) 0..1. A range of one value maps
// every value to 0 (what v - minimum gives; there is nothing to spread).
UnitMap unitMap(const e57::Limits& limits, const e57::Field& field) {
  double lo = 0.0, hi = 1.0;
  if (limits.present) {
    lo = limits.minimum;
    hi = limits.maximum;
  } else if (!fieldRange(field, lo, hi)) {
    lo = 0.0;
    hi = 1.0;
  }
  return {lo, hi > lo ? 1.0 / (hi - lo) : 0.0};
}

// Where the fields the points use sit in a scan's prototype (-1: absent),
// and what turns their values into a point.
struct ScanLayout {
  std::array<int, 3> coordinate{-1, -1, -1};  ///< x y z, or range azimuth elevation
  bool spherical = false;
  int invalidState = -1;
  int intensity = -1;
  int intensityInvalid = -1;
  std::array<int, 3> color{-1, -1, -1};
  int colorInvalid = -1;
  int returnIndex = -1;
  int row = -1, column = -1;
  std::array<int, 3> normal{-1, -1, -1};
  UnitMap intensityMap;
  std::array<UnitMap, 3> colorMap;
  glm::dmat3 rotation{1.0};
  glm::dvec3 translation{0.0};
  /// Single-precision cartesian values left as they are (no pose): what
  /// CloudSink::endPass may re-express in place.
  bool floats = false;

  bool hasColor() const { return color[0] >= 0; }
  bool hasGrid() const { return row >= 0 && column >= 0; }
  bool hasNormals() const { return normal[0] >= 0; }
};

int slot(const e57::Scan& scan, const char* name) {
  return scan.fieldIndex(name);
}

// The three fields of a family, or {-1, -1, -1} when not all three are there
// (`some`: at least one is).
std::array<int, 3> family(const e57::Scan& scan, const std::array<const char*, 3>& names,
                          bool& some) {
  const std::array<int, 3> s{slot(scan, names[0]), slot(scan, names[1]), slot(scan, names[2])};
  some = s[0] >= 0 || s[1] >= 0 || s[2] >= 0;
  if (s[0] < 0 || s[1] < 0 || s[2] < 0) return {-1, -1, -1};
  return s;
}

std::string scanName(const e57::Scan& scan, std::size_t index) {
  return "scan " + std::to_string(index) + (scan.name.empty() ? "" : " '" + scan.name + "'");
}

bool identityPose(const e57::Scan& scan) {
  return !scan.hasPose ||
         (scan.rotation == glm::dquat(1.0, 0.0, 0.0, 0.0) && scan.translation == glm::dvec3(0.0));
}

void placeCoordinates(const std::string& path, const e57::Scan& scan, std::size_t index,
                      ScanLayout& L) {
  bool someCartesian = false, someSpherical = false;
  L.coordinate = family(scan, {"cartesianX", "cartesianY", "cartesianZ"}, someCartesian);
  if (L.coordinate[0] >= 0) {
    L.invalidState = slot(scan, "cartesianInvalidState");
  } else {
    L.coordinate =
        family(scan, {"sphericalRange", "sphericalAzimuth", "sphericalElevation"}, someSpherical);
    L.spherical = L.coordinate[0] >= 0;
    L.invalidState = slot(scan, "sphericalInvalidState");
  }
  if (L.coordinate[0] < 0) {
    throw Error(path + ": " + scanName(scan, index) + "'s prototype has " +
                (someCartesian || someSpherical
                     ? "only some of cartesianX/Y/Z or sphericalRange/Azimuth/Elevation"
                     : "neither cartesianX/Y/Z nor sphericalRange/Azimuth/Elevation") +
                ": its records are no points");
  }
  if (scan.hasPose) {
    const double norm = glm::length(scan.rotation);
    if (!(std::abs(norm - 1.0) < 1e-3)) {
      std::ostringstream m;
      m << path << ": " << scanName(scan, index) << "'s pose rotation (w x y z) " << scan.rotation.w
        << " " << scan.rotation.x << " " << scan.rotation.y << " " << scan.rotation.z
        << " is not a unit quaternion (length " << norm << ")";
      throw Error(m.str());
    }
    L.rotation = glm::mat3_cast(scan.rotation / norm);
    L.translation = scan.translation;
  }
  const bool single = !scan.prototype[L.coordinate[0]].doublePrecision;
  L.floats = !L.spherical && identityPose(scan) && single &&
             scan.prototype[L.coordinate[0]].type == e57::FieldType::Float &&
             scan.prototype[L.coordinate[1]].type == e57::FieldType::Float &&
             scan.prototype[L.coordinate[2]].type == e57::FieldType::Float &&
             !scan.prototype[L.coordinate[1]].doublePrecision &&
             !scan.prototype[L.coordinate[2]].doublePrecision;
}

ScanLayout layoutOf(const std::string& path, const e57::Scan& scan, std::size_t index) {
  ScanLayout L;
  placeCoordinates(path, scan, index, L);
  L.intensity = slot(scan, "intensity");
  if (L.intensity >= 0) {
    L.intensityInvalid = slot(scan, "isIntensityInvalid");
    L.intensityMap = unitMap(scan.intensityLimits, scan.prototype[L.intensity]);
  }
  bool someColor = false, someNormal = false;
  L.color = family(scan, {"colorRed", "colorGreen", "colorBlue"}, someColor);
  if (L.hasColor()) {
    L.colorInvalid = slot(scan, "isColorInvalid");
    const e57::Limits* limits[3] = {&scan.colorRedLimits, &scan.colorGreenLimits,
                                    &scan.colorBlueLimits};
    for (int c = 0; c < 3; ++c) L.colorMap[c] = unitMap(*limits[c], scan.prototype[L.color[c]]);
  }
  L.returnIndex = slot(scan, "returnIndex");
  L.row = slot(scan, "rowIndex");
  L.column = slot(scan, "columnIndex");
  L.normal = family(scan, {"nor:normalX", "nor:normalY", "nor:normalZ"}, someNormal);
  return L;
}

SinkAttributes attributesOf(const ScanLayout& L) {
  SinkAttributes a;
  a.color = L.hasColor();
  a.intensity = L.intensity >= 0;
  a.normals = L.hasNormals();
  a.grid = L.hasGrid();
  a.returnNumber = L.returnIndex >= 0;
  return a;
}

// The bits one record takes in the file: at least one per record when the
// record count is to bound what is reserved.
std::uint64_t recordBits(const e57::Scan& scan) {
  std::uint64_t bits = 0;
  for (const e57::Field& f : scan.prototype) bits += static_cast<std::uint64_t>(f.bits());
  return bits;
}

std::uint8_t channel(double unit) {
  const double v = std::round(unit * 255.0);
  return static_cast<std::uint8_t>(v >= 255.0 ? 255.0 : v > 0.0 ? v : 0.0);
}

// A grid index as read: a whole number from 0 to 2^31 - 2.
std::int32_t gridIndex(double v, const char* field, std::uint64_t record, const std::string& who) {
  if (!(v >= 0.0 && v < 2147483647.0) || v != std::floor(v)) {
    std::ostringstream m;
    m << who << ": record " << record << "'s " << field << " " << v
      << " is not a whole number from 0 to 2147483646";
    throw Error(m.str());
  }
  return static_cast<std::int32_t>(v);
}

// The records of one scan into a sink, block after block.
template <class Sink>
class ScanDecoder {
 public:
  ScanDecoder(const ScanLayout& layout, Sink& sink, std::string who)
      : L_(layout), sink_(sink), who_(std::move(who)) {}

  void block(const e57::RecordBlock& b) {
    const double* c0 = b.values[L_.coordinate[0]];
    const double* c1 = b.values[L_.coordinate[1]];
    const double* c2 = b.values[L_.coordinate[2]];
    const double* state = L_.invalidState >= 0 ? b.values[L_.invalidState] : nullptr;
    for (std::size_t i = 0; i < b.count; ++i) {
      if (state != nullptr && state[i] != 0.0) {
        ++invalid_;
        continue;
      }
      glm::dvec3 p(c0[i], c1[i], c2[i]);
      if (L_.spherical) {
        const double r = p.x, ce = std::cos(p.z);
        p = glm::dvec3(r * ce * std::cos(p.y), r * ce * std::sin(p.y), r * std::sin(p.z));
      }
      p = L_.rotation * p + L_.translation;
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        sink_.dropNonFinite();
        continue;
      }
      sink_.add(p);
      attributes(b, i);
    }
  }

  /// Forgets what the last pass counted (the sink asked for a second).
  void restart() {
    invalid_ = 0;
    maxRow_ = maxColumn_ = -1;
  }

  std::uint64_t invalid() const { return invalid_; }
  std::int32_t rowsSeen() const { return maxRow_ + 1; }
  std::int32_t columnsSeen() const { return maxColumn_ + 1; }

 private:
  void attributes(const e57::RecordBlock& b, std::size_t i) {
    if (L_.intensity >= 0) {
      const bool none = L_.intensityInvalid >= 0 && b.values[L_.intensityInvalid][i] != 0.0;
      sink_.addIntensity(none ? std::numeric_limits<float>::quiet_NaN()
                              : static_cast<float>(L_.intensityMap(b.values[L_.intensity][i])));
    }
    if (L_.hasColor()) {
      if (L_.colorInvalid >= 0 && b.values[L_.colorInvalid][i] != 0.0) {
        sink_.addColor(glm::u8vec3(0));
      } else {
        sink_.addColor(glm::u8vec3(channel(L_.colorMap[0](b.values[L_.color[0]][i])),
                                   channel(L_.colorMap[1](b.values[L_.color[1]][i])),
                                   channel(L_.colorMap[2](b.values[L_.color[2]][i]))));
      }
    }
    if (L_.returnIndex >= 0) {
      const double r = b.values[L_.returnIndex][i];
      sink_.addReturnNumber(static_cast<std::uint8_t>(r >= 254.0 ? 255.0
                                                      : r >= 0.0 ? r + 1.0
                                                                 : 0.0));
    }
    if (L_.hasGrid()) {
      const std::int32_t row = gridIndex(b.values[L_.row][i], "rowIndex", b.first + i, who_);
      const std::int32_t col = gridIndex(b.values[L_.column][i], "columnIndex", b.first + i, who_);
      maxRow_ = std::max(maxRow_, row);
      maxColumn_ = std::max(maxColumn_, col);
      sink_.addCell(row, col);
    }
    if (L_.hasNormals()) {
      sink_.addNormal(L_.rotation * glm::dvec3(b.values[L_.normal[0]][i], b.values[L_.normal[1]][i],
                                               b.values[L_.normal[2]][i]));
    }
  }

  const ScanLayout& L_;
  Sink& sink_;
  std::string who_;
  std::uint64_t invalid_ = 0;
  std::int32_t maxRow_ = -1, maxColumn_ = -1;
};

// Where the first pass should put the cloud's origin: the centre the
// bounds (placed by the pose) call for; endPass checks it. A cartesian
// scan's cartesianBounds, a spherical one's sphericalBounds (a cube of the
// largest range around the scanner). None for floats kept as they are
// (endPass re-expresses those from 0) and for bounds no scan has (writers
// leave +-1.8e308 for "not computed").
glm::dvec3 originHint(const e57::Scan& scan, const ScanLayout& L) {
  constexpr double kFarthest = 1e12;
  glm::dvec3 boxMin(0.0), boxMax(0.0);
  if (L.spherical && scan.hasSphericalBounds && scan.rangeLimits.present) {
    boxMax = glm::dvec3(scan.rangeLimits.maximum);
    boxMin = -boxMax;
  } else if (!L.spherical && scan.hasCartesianBounds && !L.floats) {
    boxMin = scan.boundsMin;
    boxMax = scan.boundsMax;
  } else {
    return glm::dvec3(0.0);
  }
  glm::dvec3 lo(kFarthest), hi(-kFarthest);
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 c((corner & 1) ? boxMax.x : boxMin.x, (corner & 2) ? boxMax.y : boxMin.y,
                       (corner & 4) ? boxMax.z : boxMin.z);
    const glm::dvec3 w = L.rotation * c + L.translation;
    if (!(glm::all(glm::lessThan(glm::abs(w), glm::dvec3(kFarthest))))) return glm::dvec3(0.0);
    lo = glm::min(lo, w);
    hi = glm::max(hi, w);
  }
  return chooseOrigin(lo, hi);
}

// What one scan's reading found, for the metadata.
struct ScanResult {
  bool spherical = false;
  std::uint64_t points = 0;
  std::uint64_t invalid = 0;
  int gridColumns = 0, gridRows = 0;
};

int gridSize(std::int64_t fromBounds, std::int32_t seen, const char* what, const std::string& who) {
  const std::int64_t n = std::max<std::int64_t>(fromBounds, seen);
  if (n > std::numeric_limits<int>::max())
    throw Error(who + ": indexBounds give " + std::to_string(n) + " " + what + ", beyond 2^31 - 1");
  return static_cast<int>(n);
}

class E57Reading {
 public:
  E57Reading(const std::string& path, ReadContext& context)
      : path_(path), context_(context), file_(path) {
    const e57::Header& h = file_.header();
    context_.reader = "E57 " + std::to_string(h.major) + "." + std::to_string(h.minor);
    for (const e57::Scan& s : file_.scans()) records_ += s.recordCount;
    describeFile();
  }

  const e57::File& file() const { return file_; }

  /// Scan `index` into the sink, its source named `source`.
  template <class Sink>
  ScanResult readScan(std::size_t index, Sink& sink, const std::string& source) {
    const e57::Scan& scan = file_.scans()[index];
    const std::string who = path_ + ": " + scanName(scan, index);
    const ScanLayout L = layoutOf(path_, scan, index);
    const SinkAttributes a = attributesOf(L);
    const std::uint64_t capacity = reserveFor(scan, who);
    sys::checkMemory(path_, capacity, Sink::bytesFor(capacity, a));
    sink.begin(capacity, a);
    sink.hintOrigin(originHint(scan, L));
    ScanDecoder<Sink> decoder(L, sink, who);
    decode(index, decoder, "reading");
    if (sink.endPass(L.floats)) {
      decoder.restart();
      decode(index, decoder, "re-reading");
      sink.endPass(true);
    }
    ScanResult r;
    r.spherical = L.spherical;
    r.invalid = decoder.invalid();
    if (L.hasGrid()) {
      r.gridColumns = gridSize(scan.gridColumns, decoder.columnsSeen(), "columns", who);
      r.gridRows = gridSize(scan.gridRows, decoder.rowsSeen(), "rows", who);
    }
    sink.finish(source, r.gridColumns, r.gridRows);
    done_ += scan.recordCount;
    return r;
  }

  void describeScan(std::size_t index, const ScanResult& r) {
    const std::string key = "e57.scan." + std::to_string(index) + ".";
    context_.setMetadata(key + "coordinates", r.spherical ? "spherical" : "cartesian");
    context_.setMetadata(key + "points", std::to_string(r.points));
    context_.setMetadata(key + "invalid", std::to_string(r.invalid));
    if (r.gridColumns > 0) {
      context_.setMetadata(key + "grid",
                           std::to_string(r.gridColumns) + " " + std::to_string(r.gridRows));
    }
  }

  /// The error for a file none of whose records is a point.
  [[noreturn]] void failEmpty(std::uint64_t invalid) const {
    const std::size_t n = file_.scans().size();
    if (n == 0) throw Error(path_ + ": an E57 file without scans (its data3D list is empty)");
    if (records_ == 0) {
      throw Error(path_ + ": its " + std::to_string(n) + (n == 1 ? " scan holds" : " scans hold") +
                  " no points (recordCount 0)");
    }
    if (invalid == records_) {
      throw Error(path_ + ": all " + std::to_string(records_) +
                  " of its records are marked invalid (cartesianInvalidState or "
                  "sphericalInvalidState not 0)");
    }
    throw Error(path_ + ": none of its " + std::to_string(records_) + " records is a finite point");
  }

 private:
  std::uint64_t reserveFor(const e57::Scan& scan, const std::string& who) const {
    const std::uint64_t bits = recordBits(scan);
    if (bits == 0 && scan.recordCount > 0) {
      throw Error(who + ": every field of its prototype is constant: its " +
                  std::to_string(scan.recordCount) + " records would all be one point");
    }
    // Each record takes `bits` in the file: a count the file cannot hold is
    // not reserved (the decoder names what is wrong with it).
    const std::uint64_t most = file_.header().physicalLength / bits * 8 + 8;
    return std::min(scan.recordCount, most);
  }

  template <class Decoder>
  void decode(std::size_t index, Decoder& decoder, const char* stage) {
    const std::uint64_t total = file_.header().physicalLength;
    const auto bytesAt = [&](std::uint64_t records) {
      return records_ == 0 ? total
                           : static_cast<std::uint64_t>(static_cast<double>(total) *
                                                        static_cast<double>(records) /
                                                        static_cast<double>(records_));
    };
    context_.report(path_, stage, bytesAt(done_), total);
    file_.readRecords(index, [&](const e57::RecordBlock& b) {
      decoder.block(b);
      context_.report(path_, stage, bytesAt(done_ + b.first + b.count), total);
    });
  }

  void describeFile();

  const std::string& path_;
  ReadContext& context_;
  e57::File file_;
  std::uint64_t records_ = 0;
  std::uint64_t done_ = 0;  ///< records of the scans read before this one
};

std::string fieldText(const e57::Field& f) {
  std::ostringstream t;
  t.precision(17);
  t << f.name << "(";
  switch (f.type) {
    case e57::FieldType::Float: t << (f.doublePrecision ? "double" : "single"); break;
    case e57::FieldType::Integer: t << "Integer " << f.minimum << ".." << f.maximum; break;
    case e57::FieldType::ScaledInteger:
      t << "ScaledInteger " << f.minimum << ".." << f.maximum << " x " << f.scale;
      if (f.offset != 0.0) t << " + " << f.offset;
      break;
  }
  t << ")";
  return t.str();
}

void E57Reading::describeFile() {
  const e57::Header& h = file_.header();
  context_.setMetadata("e57.version", std::to_string(h.major) + "." + std::to_string(h.minor));
  if (!file_.guid().empty()) context_.setMetadata("e57.guid", file_.guid());
  if (!file_.libraryVersion().empty()) context_.setMetadata("e57.library", file_.libraryVersion());
  context_.setMetadata("e57.scans", std::to_string(file_.scans().size()));
  for (std::size_t k = 0; k < file_.scans().size(); ++k) {
    const e57::Scan& s = file_.scans()[k];
    const std::string key = "e57.scan." + std::to_string(k) + ".";
    const auto text = [&](const char* name, const std::string& value) {
      if (!value.empty()) context_.setMetadata(key + name, value);
    };
    text("name", s.name);
    text("guid", s.guid);
    text("description", s.description);
    text("sensor_vendor", s.sensorVendor);
    text("sensor_model", s.sensorModel);
    text("sensor_serial", s.sensorSerialNumber);
    context_.setMetadata(key + "records", std::to_string(s.recordCount));
    if (s.hasPose) {
      context_.setMetadata(key + "rotation",
                           exactText(s.rotation.w) + " " + exactText(s.rotation.x) + " " +
                               exactText(s.rotation.y) + " " + exactText(s.rotation.z));
      context_.setMetadata(key + "translation", exactText(s.translation));
    }
    if (s.hasCartesianBounds) {
      context_.setMetadata(key + "bounds_min", exactText(s.boundsMin));
      context_.setMetadata(key + "bounds_max", exactText(s.boundsMax));
    }
    std::string fields;
    for (const e57::Field& f : s.prototype) fields += (fields.empty() ? "" : " ") + fieldText(f);
    context_.setMetadata(key + "fields", fields);
  }
}

}  // namespace

bool readE57IntoCloud(const std::string& path, ReadContext& context, PointCloud& cloud,
                      std::size_t& dropped) {
  E57Reading reading(path, context);
  const std::size_t n = reading.file().scans().size();
  cloud = PointCloud{};
  dropped = 0;
  std::uint64_t invalid = 0;
  for (std::size_t k = 0; k < n; ++k) {
    PointCloud one;
    CloudSink sink(one);
    ScanResult r = reading.readScan(k, sink, n == 1 ? path : path + "#" + std::to_string(k));
    r.points = one.size();
    reading.describeScan(k, r);
    dropped += sink.dropped();
    invalid += r.invalid;
    if (k == 0) {
      cloud = std::move(one);  // append() would copy the first scan
      continue;
    }
    if (cloud.empty()) cloud.origin = one.origin;  // the scans before held no point
    cloud.append(one);
  }
  if (cloud.empty()) {
    if (dropped > 0) return true;  // the loader names the NaN points
    reading.failEmpty(invalid);
  }
  cloud.name = path;
  return true;
}

bool readE57IntoScan(const std::string& path, ReadContext& context, RawScan& scan) {
  E57Reading reading(path, context);
  const std::size_t n = reading.file().scans().size();
  if (n != 1) {
    if (n == 0) reading.failEmpty(0);
    throw Error(path + ": holds " + std::to_string(n) +
                " scans, registered by the file itself; a .conf line places one scan: load the "
                ".e57 on its own");
  }
  ScanSink sink(scan);
  ScanResult r = reading.readScan(0, sink, path);
  r.points = scan.xyz.size();
  reading.describeScan(0, r);
  if (scan.xyz.empty() && scan.droppedNonFinite == 0) reading.failEmpty(r.invalid);
  return true;
}

}  // namespace pbpr::io
