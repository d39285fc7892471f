#pragma once
// A small LAS writer for making test inputs (the test suite's, the
// micro-benchmark's, the fuzz seeds; hence pbpr::test): the public header
// of LAS 1.0 to 1.4, VLRs, point records of formats 0 to 10 (extra bytes
// zero-filled) and EVLRs, from points given in world coordinates. Only what
// the reader is tested on; no PCL, no library internals.

#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace pbpr::test {

struct LasPoint {
  glm::dvec3 xyz{0.0};  ///< world coordinates; written as round((xyz - offset) / scale)
  std::uint16_t intensity = 0;
  std::uint8_t returnNumber = 1;
  std::uint8_t numberOfReturns = 1;
  std::uint8_t classification = 0;
  double gpsTime = 0.0;
  glm::u16vec3 rgb{0};
};

struct LasSpec {
  int versionMinor = 2;  ///< LAS 1.x
  int pointFormat = 3;   ///< 0..10
  int extraBytes = 0;    ///< per record, beyond the format's own
  glm::dvec3 scale{0.001};
  glm::dvec3 offset{0.0};
  int vlrs = 0;                      ///< VLRs of 16 payload bytes each, before the points
  int evlrs = 0;                     ///< EVLRs of 16 payload bytes each, after the points (1.4)
  std::uint8_t formatByteFlags = 0;  ///< or-ed into the point format byte (0x80: LAZ)
};

/// The standard record length of a point format.
int lasRecordLength(int pointFormat);

/// A whole file in memory (header bounds from the points).
std::string lasBytes(const LasSpec& spec, const std::vector<LasPoint>& points);

/// Writes `count` points, made by `point(i)`, to `path` in blocks (files of
/// millions of points); the header's bounds come from the points. Returns
/// the file's size in bytes; throws std::runtime_error when it cannot write.
std::uint64_t writeLas(const std::string& path, const LasSpec& spec, std::uint64_t count,
                       const std::function<LasPoint(std::uint64_t)>& point);

/// Byte offsets of header fields, for tests that break a file on purpose.
namespace las_offsets {
inline constexpr std::size_t kHeaderSize = 94;
inline constexpr std::size_t kPointDataOffset = 96;
inline constexpr std::size_t kPointFormat = 104;
inline constexpr std::size_t kRecordLength = 105;
inline constexpr std::size_t kLegacyCount = 107;
inline constexpr std::size_t kScale = 131;
inline constexpr std::size_t kCount64 = 247;
}  // namespace las_offsets

}  // namespace pbpr::test
