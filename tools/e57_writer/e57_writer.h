#pragma once
// A small ASTM E57 writer for making test inputs (the test suite's, the
// benchmarks', the fuzz seeds; hence pbpr::test): the 48-byte header,
// 1024-byte pages each ending in the CRC-32C of its first 1020 bytes, one
// compressed-vector section per scan (its 32-byte section header, data
// packets of at most 64 KiB holding one byte stream per prototype field,
// an index packet) and the XML section describing the scans. Written from
// the standard (ASTM E2807) and independent of the library's reader: its
// CRC, bit packing and XML are its own, so a test of the reader against it
// checks the two against each other.

#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <optional>
#include <string>
#include <vector>

namespace pbpr::test {

enum class E57FieldKind {
  FloatDouble,    ///< Float, precision="double": 8 bytes a record
  FloatSingle,    ///< Float, precision="single": 4 bytes a record
  Integer,        ///< bit-packed in ceil(log2(maximum - minimum + 1)) bits
  ScaledInteger,  ///< as Integer; value = raw * scale + offset
};

/// One field of a scan's prototype and its value in every record.
struct E57Field {
  std::string name;  ///< cartesianX, sphericalRange, intensity, colorRed, rowIndex, ...
  E57FieldKind kind = E57FieldKind::FloatDouble;
  /// Integer and ScaledInteger: the raw range the XML states.
  std::int64_t minimum = 0;
  std::int64_t maximum = 0;
  double scale = 1.0;  ///< ScaledInteger
  double offset = 0.0;
  /// Float: the optional minimum and maximum attributes.
  std::optional<double> floatMinimum, floatMaximum;
  /// The XML type attribute when it must differ from the kind's own
  /// ("Float", "Integer", "ScaledInteger"): a damaged file's unknown type.
  std::string typeOverride;
  std::vector<double> floats;          ///< Float kinds: one value a record
  std::vector<std::int64_t> integers;  ///< Integer kinds: one raw value a record

  std::size_t recordCount() const;
  /// The bits one record takes in the field's byte stream.
  int bits() const;
  /// Record i's value as a reader reports it: a single-precision Float
  /// rounded to float, a ScaledInteger's raw * scale + offset.
  double value(std::size_t i) const;
};

E57Field e57Double(const std::string& name, std::vector<double> values);
E57Field e57Single(const std::string& name, std::vector<double> values);
E57Field e57Integer(const std::string& name, std::vector<std::int64_t> values, std::int64_t minimum,
                    std::int64_t maximum);
/// raw = round((value - offset) / scale); throws when a raw value falls
/// outside [minimum, maximum].
E57Field e57Scaled(const std::string& name, const std::vector<double>& values, double scale,
                   double offset, std::int64_t minimum, std::int64_t maximum);

/// A range the XML states (intensityLimits, colorLimits): as Integer
/// elements when `integer`, as Float ones otherwise.
struct E57Limits {
  double minimum = 0.0;
  double maximum = 0.0;
  bool integer = true;
};

/// One data3D entry: its facts and its points.
struct E57Scan {
  std::string guid;  ///< empty: made from the scan's index
  std::string name;
  std::string description;
  std::string sensorVendor;
  std::string sensorModel;
  std::string sensorSerialNumber;
  std::optional<glm::dquat> rotation;  ///< the pose's (w, x, y, z); with or without translation
  std::optional<glm::dvec3> translation;
  std::vector<E57Field> fields;  ///< the prototype, in order; all of one record count
  /// cartesianBounds / sphericalBounds from the valid points (invalid state
  /// 0 or absent) where the coordinate fields are there.
  bool writeBounds = true;
  std::optional<E57Limits> intensityLimits;
  std::optional<E57Limits> colorLimits;  ///< the same range for red, green and blue
  /// indexBounds from rowIndex / columnIndex / returnIndex where present.
  bool writeIndexBounds = true;
  std::size_t recordsPerPacket = 0;  ///< 0: as many as fit maxPacketBytes
  std::size_t maxPacketBytes = 65536;
  bool indexPacket = true;  ///< an index packet after the data packets
  /// Overrides the recordCount attribute (a scan whose XML claims more
  /// records than its section holds).
  std::optional<std::uint64_t> recordCountOverride;

  std::size_t recordCount() const;
};

struct E57Spec {
  std::string guid = "{pbpr-test-file}";
  std::string libraryVersion = "pbpr e57_writer";
  std::vector<E57Scan> scans;
};

/// A whole file in memory. Throws std::invalid_argument for a spec it
/// cannot write (fields of unequal lengths, a raw value out of range, a
/// packet limit too small for one record).
std::string e57Bytes(const E57Spec& spec);

/// Writes the spec's file to `path`; returns its size in bytes. Throws
/// std::runtime_error when it cannot write.
std::uint64_t writeE57(const std::string& path, const E57Spec& spec);

/// A large one-scan file written packet by packet (files of millions of
/// points, none of them held): `layout` gives the scan's facts and fields
/// (their values unused), and `fill(first, n, fields)` sets each field's
/// `floats` or `integers` to the values of records [first, first + n).
/// Returns the file's size in bytes; throws std::runtime_error when it
/// cannot write.
using E57RecordFill =
    std::function<void(std::uint64_t first, std::size_t n, std::vector<E57Field>& fields)>;
std::uint64_t writeE57Streamed(const std::string& path, const E57Scan& layout, std::uint64_t count,
                               const E57RecordFill& fill);

/// A large one-scan file of `count` double-precision cartesian points made
/// by `point(i)`, written packet by packet (files of millions of points),
/// with its cartesianBounds. Returns the file's size in bytes.
std::uint64_t writeE57Cartesian(const std::string& path, std::uint64_t count,
                                const std::function<glm::dvec3(std::uint64_t)>& point);

/// A cartesian double scan's three fields from points (the common case).
std::vector<E57Field> e57CartesianFields(const std::vector<glm::dvec3>& points);

/// A file with every kind of field and scan, for round trips: scan 0
/// cartesian double with cartesianInvalidState (0, 1 and 2), intensity as
/// ScaledInteger with intensityLimits, colour as 8-bit Integer with
/// colorLimits, returnIndex, and a pose; scan 1 spherical (range as
/// ScaledInteger, azimuth single, elevation double) with
/// sphericalInvalidState, a rowIndex x columnIndex grid and its
/// indexBounds, Integer intensity, another pose, packets of an odd record
/// count (bit-packed records cut between packets); scan 2 cartesian as
/// ScaledInteger, single Float and Integer with Float colour in [0, 1], no
/// pose; scan 3 with no points; scan 4 (records / 10 points, one packet)
/// with constant (zero-bit) intensity and returnIndex and a translation
/// alone. `records` points a scan (scan 1's grid rounds it to whole rows).
E57Spec e57EveryKindSpec(std::size_t records = 5000);

/// A point as the standard defines it from a spec's records: the scan's
/// pose applied to its cartesian coordinates (or to its spherical ones
/// converted: x = r cos(elevation) cos(azimuth), y = r cos(elevation)
/// sin(azimuth), z = r sin(elevation)); colour and intensity normalised to
/// [0, 1] by colorLimits and intensityLimits (by the field's own range
/// where the scan states none; a range of one value gives 0, a Float's
/// without minimum and maximum is 0..1). What a reader's output is compared
/// with.
struct E57ExpectedPoint {
  std::size_t scan = 0;
  std::size_t record = 0;
  glm::dvec3 position{0.0};
  std::optional<glm::dvec3> colour;
  std::optional<double> intensity;
  std::optional<std::int64_t> returnIndex, row, column;
};
/// The points whose invalid state is 0 (or absent), scan by scan, in record
/// order.
std::vector<E57ExpectedPoint> e57ExpectedPoints(const E57Spec& spec);

/// CRC-32C (Castagnoli, reflected 0x82F63B78), as each page's last 4 bytes
/// store it, most significant byte first.
std::uint32_t e57Crc32c(const void* data, std::size_t bytes);

}  // namespace pbpr::test
