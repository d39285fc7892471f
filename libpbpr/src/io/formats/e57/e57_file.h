#pragma once
// An ASTM E57 file's two layers below the points: the paged file (a 48-byte
// header, 1024-byte pages each ending in the CRC-32C of its first 1020
// bytes, logical offsets that skip those 4 bytes a page), the XML section
// parsed into the scans it describes, and a scan's compressed-vector
// section decoded into runs of records, one array of values per field.
// e57_reader.cpp turns those into points (poses, spherical coordinates,
// invalid states, colour and intensity limits, grids).

#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <memory>
#include <string>
#include <vector>

namespace pbpr::io::e57 {

/// The 48 bytes at the start of the file.
struct Header {
  std::uint32_t major = 0;
  std::uint32_t minor = 0;
  std::uint64_t physicalLength = 0;
  std::uint64_t xmlPhysicalOffset = 0;
  std::uint64_t xmlLogicalLength = 0;
  std::uint64_t pageSize = 0;
};

enum class FieldType { Float, ScaledInteger, Integer };

/// One field of a scan's prototype (e.g. cartesianX, colorRed).
struct Field {
  std::string name;
  FieldType type = FieldType::Float;
  bool doublePrecision = true;  ///< Float: "double" (the default) or "single"
  std::int64_t minimum = 0;     ///< Integer and ScaledInteger: the raw range
  std::int64_t maximum = 0;
  double scale = 1.0;  ///< ScaledInteger: value = raw * scale + offset
  double offset = 0.0;
  /// The bits a record takes in the field's byte stream: 32 or 64 for a
  /// Float, ceil(log2(maximum - minimum + 1)) for the integers (0 when
  /// minimum == maximum: the value is constant and takes no bytes).
  int bits() const;
};

/// A range of values the XML states (intensityLimits, colorLimits, ...).
struct Limits {
  bool present = false;
  double minimum = 0.0;
  double maximum = 0.0;
};

/// One data3D entry.
struct Scan {
  std::string guid;
  std::string name;
  std::string description;
  std::string sensorVendor;
  std::string sensorModel;
  std::string sensorSerialNumber;
  bool hasPose = false;
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};  ///< pose: w, x, y, z (glm's constructor order)
  glm::dvec3 translation{0.0};
  std::uint64_t recordCount = 0;
  std::uint64_t fileOffset = 0;  ///< physical offset of the compressed-vector section
  std::vector<Field> prototype;
  bool hasCartesianBounds = false;
  glm::dvec3 boundsMin{0.0};
  glm::dvec3 boundsMax{0.0};
  /// sphericalBounds: range, elevation and azimuth (azimuthStart..End).
  bool hasSphericalBounds = false;
  Limits rangeLimits, elevationLimits, azimuthLimits;
  Limits intensityLimits;
  Limits colorRedLimits, colorGreenLimits, colorBlueLimits;
  /// indexBounds: rowMaximum + 1 and columnMaximum + 1 (0: none given).
  std::int64_t gridRows = 0;
  std::int64_t gridColumns = 0;

  /// The prototype's field of that name, or null.
  const Field* field(const std::string& fieldName) const;
  /// The index of the prototype's field of that name, or -1.
  int fieldIndex(const std::string& fieldName) const;
};

/// A run of consecutive records of one scan, as decoded from its data
/// packets: values[k] holds `count` values of prototype field k, already
/// scaled (ScaledInteger: raw * scale + offset; Integer: the integer).
/// The arrays are valid during the callback only.
struct RecordBlock {
  std::uint64_t first = 0;  ///< index of the block's first record in the scan
  std::size_t count = 0;
  std::vector<const double*> values;  ///< one per prototype field, in prototype order
};

/// An open E57 file: the header checked and the XML section read (every
/// page it touches CRC-checked) and parsed with pugixml. Throws pbpr::Error
/// naming the file and what is wrong (the page whose CRC fails, the XML
/// parser's message and offset, a prototype field of an unknown type, ...).
/// The const members may be called from several threads at once.
class File {
 public:
  explicit File(const std::string& path);
  ~File();
  File(const File&) = delete;
  File& operator=(const File&) = delete;

  const std::string& path() const;
  const Header& header() const;
  const std::vector<Scan>& scans() const;
  /// The root's own facts: guid, formatName, e57LibraryVersion,
  /// creationDateTime (as text, empty when absent).
  const std::string& guid() const;
  const std::string& formatName() const;
  const std::string& libraryVersion() const;
  const std::string& creationDateTime() const;  ///< dateTimeValue: GPS seconds, as written

  /// Reads `bytes` logical bytes starting at a physical offset, across
  /// pages, each page's CRC checked once. Throws naming the page.
  void readLogical(std::uint64_t physicalOffset, void* out, std::size_t bytes) const;

  /// Decodes scan `scanIndex`'s compressed vector in record order and calls
  /// `onBlock` for each run of records (a data packet's worth or more).
  /// Throws naming the file, the scan and what is wrong (a section header
  /// that lies, a packet past the end or of an unknown type, a byte stream
  /// shorter than the record count needs).
  void readRecords(std::size_t scanIndex,
                   const std::function<void(const RecordBlock&)>& onBlock) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// CRC-32C (Castagnoli) of `bytes` bytes, as E57 pages store it.
std::uint32_t crc32c(const void* data, std::size_t bytes);

}  // namespace pbpr::io::e57
