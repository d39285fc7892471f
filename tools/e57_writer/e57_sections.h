#pragma once
// The E57 writer's compressed-vector sections and XML: a scan's records
// come from a RecordSource a packet's worth at a time, so a file of
// millions of points is written without holding them.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "e57_paged.h"
#include "e57_writer.h"

namespace pbpr::test::e57_detail {

/// Records [first, first + count) of a scan, field by field.
class RecordSource {
 public:
  virtual ~RecordSource() = default;
  virtual void load(std::uint64_t first, std::size_t count) = 0;
  /// Float fields: record `first + i`'s value.
  virtual double floatAt(std::size_t field, std::size_t i) const = 0;
  /// Integer fields: record `first + i`'s raw value.
  virtual std::int64_t rawAt(std::size_t field, std::size_t i) const = 0;
};

struct Range {
  double minimum = std::numeric_limits<double>::infinity();
  double maximum = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (v < minimum) minimum = v;
    if (v > maximum) maximum = v;
  }
  bool empty() const { return minimum > maximum; }
};

/// What the XML states about a scan beside its prototype, gathered while
/// its records are encoded.
struct ScanSummary {
  std::uint64_t recordCount = 0;
  std::uint64_t fileOffset = 0;  ///< physical offset of the section header
  Range x, y, z;                 ///< valid cartesian points
  Range range, azimuth, elevation;
  Range row, column, returns;
};

/// Writes one compressed-vector section of `recordCount` records whose
/// fields are `layout.fields` (their values unused: `source` gives them).
ScanSummary writeSection(PagedWriter& out, const E57Scan& layout, std::uint64_t recordCount,
                         RecordSource& source);

/// The XML section for the scans and their summaries.
std::string xmlDocument(const E57Spec& spec, const std::vector<const E57Scan*>& scans,
                        const std::vector<ScanSummary>& summaries);

}  // namespace pbpr::test::e57_detail
